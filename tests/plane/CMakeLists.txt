# Tests of the plane module (multi-plane RANSAC, labels, obstacles) and segment_planes.
if(TARGET motionslam::plane)
  motionslam_add_test(plane plane_segmenter LABEL unit LIBS motionslam::plane motionslam::core)
  motionslam_add_test(plane map_planes LABEL unit LIBS motionslam::plane motionslam::core)
  motionslam_add_test(plane obstacle_ahead LABEL unit LIBS motionslam::plane motionslam::core)
  # The System's plane stage on rendered frames (three short deterministic runs).
  if(TARGET motionslam::system AND TARGET motionslam::sim)
    motionslam_add_test(plane system_planes LABEL integration THREADS
      LIBS motionslam::system motionslam::plane motionslam::sim)
  endif()
  if(TARGET motionslam::sim)
    motionslam_add_test(plane static_room LABEL unit LIBS motionslam::plane motionslam::sim)
  endif()
  if(TARGET segment_planes AND NOT MOTIONSLAM_UNIT_TESTS_ONLY)
    motionslam_add_test(plane segment_planes_cli LABEL integration
      LIBS motionslam::plane motionslam::io motionslam::core)
    add_dependencies(test_plane_segment_planes_cli segment_planes)
  endif()
  # The map that rgbd_slam builds from the synthetic static_room (about 20 s).
  if(TARGET rgbd_slam AND TARGET make_sequence AND NOT MOTIONSLAM_UNIT_TESTS_ONLY)
    motionslam_add_test(plane rgbd_slam_map LABEL integration
      LIBS motionslam::plane motionslam::io motionslam::core)
    add_dependencies(test_plane_rgbd_slam_map rgbd_slam make_sequence)
  endif()
endif()

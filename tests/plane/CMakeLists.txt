# Tests of the plane module (multi-plane RANSAC, labels, obstacles) and segment_planes.
if(TARGET motionslam::plane)
  motionslam_add_test(plane plane_segmenter LABEL unit LIBS motionslam::plane motionslam::core)
endif()

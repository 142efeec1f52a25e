# lcm: conversions between core/control types and the generated LCM types, and the node classes
# the LCM programs wrap (testable in-process with memq://).
motionslam_add_module(lcm
  SOURCES node.cc conversions.cc follower_node.cc mbot_sim_node.cc app_common.cc camera_perception.cc
          wire_check.cc rgbd_codec.cc camera_driver_node.cc
  PUBLIC motionslam::core motionslam::control motionslam::lcmtypes PkgConfig::LCM opencv_core
  PRIVATE motionslam::sim motionslam::io opencv_imgcodecs opencv_imgproc)
if(TARGET PkgConfig::OPENNI2)
  target_link_libraries(motionslam_lcm PRIVATE PkgConfig::OPENNI2)
  target_compile_definitions(motionslam_lcm PRIVATE MOTIONSLAM_HAVE_OPENNI2=1)
  message(STATUS "motionslam: camera_driver with OpenNI2 ${OPENNI2_VERSION}")
else()
  message(STATUS "motionslam: camera_driver without OpenNI2 (libopenni2-dev not found)")
endif()

# lcm_slam: the SLAM, plane and viewer nodes (slam_node, plane_node, viewer --lcm), over the
# system, plane and viewer modules.
if(TARGET motionslam::system AND TARGET motionslam::plane AND TARGET motionslam::viewer)
  motionslam_add_module(lcm_slam
    SOURCES slam_node.cc plane_node.cc viewer_node.cc
    PUBLIC motionslam::lcm motionslam::system motionslam::plane motionslam::viewer)
endif()

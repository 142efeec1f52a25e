# lcm: conversions between core/control types and the generated LCM types, and the node classes
# the LCM programs wrap (testable in-process with memq://).
motionslam_add_module(lcm
  SOURCES node.cc conversions.cc follower_node.cc mbot_sim_node.cc app_common.cc camera_perception.cc
  PUBLIC motionslam::core motionslam::control motionslam::lcmtypes PkgConfig::LCM
  PRIVATE motionslam::sim opencv_imgcodecs)

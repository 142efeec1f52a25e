motionslam_add_module(motion
  SOURCES mobile_tracker.cc
  PUBLIC motionslam::tracking motionslam::feature)

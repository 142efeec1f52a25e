motionslam_add_module(motion
  SOURCES mobile_tracker.cc mobile_output.cc
  PUBLIC motionslam::tracking motionslam::feature
  PRIVATE opencv_imgproc)

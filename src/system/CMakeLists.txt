motionslam_add_module(system
  SOURCES system.cc sequence_run.cc
  PUBLIC motionslam::tracking motionslam::mapping motionslam::motion motionslam::io
  PRIVATE opencv_imgproc opencv_features2d)

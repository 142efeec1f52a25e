motionslam_add_module(tracking
  SOURCES tracker.cc
  PUBLIC motionslam::map motionslam::optim
  PRIVATE opencv_calib3d)

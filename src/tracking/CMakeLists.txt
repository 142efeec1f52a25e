motionslam_add_module(tracking
  SOURCES tracker.cc image_depth_clusters.cc moving_foreground.cc
  PUBLIC motionslam::map motionslam::optim
  PRIVATE opencv_calib3d)

motionslam_add_module(tracking
  SOURCES tracker.cc image_depth_clusters.cc
  PUBLIC motionslam::map motionslam::optim
  PRIVATE opencv_calib3d)

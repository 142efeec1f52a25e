motionslam_add_module(optim
  SOURCES pose_optimizer.cc
  PUBLIC motionslam::core
  PRIVATE Ceres::ceres)

motionslam_add_module(optim
  SOURCES pose_optimizer.cc bundle_adjuster.cc pose_graph.cc
  PUBLIC motionslam::core
  PRIVATE Ceres::ceres)

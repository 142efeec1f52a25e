motionslam_add_module(mapping
  SOURCES local_mapper.cc
  PUBLIC motionslam::map motionslam::optim Threads::Threads)

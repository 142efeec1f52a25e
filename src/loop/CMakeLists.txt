motionslam_add_module(loop
  SOURCES vocabulary.cc keyframe_database.cc loop_closer.cc
  PUBLIC motionslam::map motionslam::optim motionslam::feature
  PUBLIC Threads::Threads
  PRIVATE flann::flann_cpp)

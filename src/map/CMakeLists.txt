motionslam_add_module(map
  SOURCES frame.cc
  PUBLIC motionslam::core motionslam::feature
  PRIVATE opencv_imgproc opencv_calib3d)

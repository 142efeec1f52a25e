motionslam_add_module(map
  SOURCES frame.cc map_point.cc key_frame.cc map.cc map_file.cc
  PUBLIC motionslam::core motionslam::feature
  PRIVATE opencv_imgproc opencv_calib3d)

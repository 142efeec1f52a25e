motionslam_add_module(io
  SOURCES text_lines.cc trajectory.cc tum_sequence.cc ply.cc flow_file.cc
  PUBLIC motionslam::core opencv_core
  PRIVATE opencv_imgcodecs opencv_imgproc)

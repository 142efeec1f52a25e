motionslam_add_module(eval
  SOURCES trajectory_eval.cc trajectory_plot.cc
  PUBLIC motionslam::core motionslam::io
  PRIVATE opencv_imgproc opencv_imgcodecs)

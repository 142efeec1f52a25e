motionslam_add_module(filter
  SOURCES keypoint_filter.cc geometric.cc filter_stage.cc filter_floor.cc
  PUBLIC motionslam::core motionslam::perception opencv_core
  PRIVATE opencv_imgproc opencv_calib3d opencv_video)

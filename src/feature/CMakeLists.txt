motionslam_add_module(feature
  SOURCES orb_extractor.cc keypoint_grid.cc matcher.cc
  PUBLIC motionslam::core opencv_core opencv_features2d
  PRIVATE opencv_imgproc opencv_calib3d)

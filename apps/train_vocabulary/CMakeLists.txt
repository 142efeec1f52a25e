motionslam_add_app(train_vocabulary SOURCES main.cc
  LIBS motionslam::loop motionslam::feature opencv_imgcodecs opencv_imgproc)

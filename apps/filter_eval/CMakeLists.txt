motionslam_add_app(filter_eval SOURCES main.cc
  LIBS motionslam::system motionslam::filter motionslam::perception motionslam::eval
       opencv_imgproc opencv_imgcodecs)

motionslam_add_app(rgbd_slam SOURCES main.cc LIBS motionslam::system motionslam::eval)

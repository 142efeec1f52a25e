motionslam_add_app(evaluate SOURCES main.cc LIBS motionslam::eval)

motionslam_add_app(make_sequence SOURCES main.cc LIBS motionslam::sim)

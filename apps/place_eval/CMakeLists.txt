motionslam_add_app(place_eval SOURCES main.cc LIBS motionslam::loop motionslam::io)

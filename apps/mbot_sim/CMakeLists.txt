motionslam_add_app(mbot_sim SOURCES main.cc LIBS motionslam::lcm)

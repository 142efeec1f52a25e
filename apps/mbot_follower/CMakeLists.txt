motionslam_add_app(mbot_follower SOURCES main.cc LIBS motionslam::lcm)

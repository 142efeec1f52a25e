motionslam_add_app(camera_driver SOURCES main.cc LIBS motionslam::lcm motionslam::core)

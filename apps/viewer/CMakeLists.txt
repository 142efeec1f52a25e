motionslam_add_app(viewer SOURCES main.cc LIBS motionslam::viewer motionslam::lcm_slam)

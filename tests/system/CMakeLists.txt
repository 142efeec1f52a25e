motionslam_add_test(system system LABEL integration LIBS motionslam::system motionslam::sim)

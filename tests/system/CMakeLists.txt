motionslam_add_test(system system LABEL integration THREADS LIBS motionslam::system motionslam::sim)
motionslam_add_test(system accuracy LABEL slow LIBS motionslam::system motionslam::sim motionslam::eval TIMEOUT 900)

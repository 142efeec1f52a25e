motionslam_add_test(system system LABEL integration THREADS LIBS motionslam::system motionslam::sim)
motionslam_add_test(system accuracy LABEL slow LIBS motionslam::system motionslam::sim motionslam::eval TIMEOUT 900)
motionslam_add_test(system mobile_real LABEL slow LIBS motionslam::system motionslam::sim opencv_imgcodecs TIMEOUT 600)

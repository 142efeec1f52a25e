motionslam_add_test(motion mobile_tracker LABEL unit LIBS motionslam::motion)

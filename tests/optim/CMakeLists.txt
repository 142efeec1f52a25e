motionslam_add_test(optim pose_optimizer LABEL unit LIBS motionslam::optim)
motionslam_add_test(optim bundle_adjuster LABEL unit LIBS motionslam::optim)

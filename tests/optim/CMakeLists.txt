motionslam_add_test(optim pose_optimizer LABEL unit LIBS motionslam::optim)

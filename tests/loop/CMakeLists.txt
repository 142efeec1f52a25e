motionslam_add_test(loop vocabulary LABEL unit LIBS motionslam::loop)
motionslam_add_test(loop pose_graph LABEL unit LIBS motionslam::optim)
motionslam_add_test(loop loop_closer LABEL unit THREADS LIBS motionslam::loop motionslam::sim)
motionslam_add_test(loop map_file LABEL unit LIBS motionslam::map)

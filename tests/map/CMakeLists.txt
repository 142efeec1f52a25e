motionslam_add_test(map frame LABEL unit LIBS motionslam::map opencv_imgproc)
motionslam_add_test(map map_graph LABEL unit LIBS motionslam::map opencv_imgproc)

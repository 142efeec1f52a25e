motionslam_add_test(map frame LABEL unit LIBS motionslam::map opencv_imgproc)

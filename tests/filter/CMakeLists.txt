motionslam_add_test(filter keypoint_filter LABEL unit LIBS motionslam::filter opencv_imgproc)

motionslam_add_test(feature orb_extractor LABEL unit LIBS motionslam::feature opencv_imgproc opencv_imgcodecs)
motionslam_add_test(feature matcher LABEL unit LIBS motionslam::feature opencv_imgproc)

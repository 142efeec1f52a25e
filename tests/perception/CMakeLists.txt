motionslam_add_test(perception perception LABEL unit THREADS
  LIBS motionslam::perception motionslam::filter motionslam::io opencv_imgproc opencv_imgcodecs)

foreach(t se3 random settings camera atomic_file cli timing text)
  motionslam_add_test(core ${t} LABEL unit LIBS motionslam::core)
endforeach()
motionslam_add_test(core image_file LABEL unit LIBS motionslam::core opencv_imgcodecs)

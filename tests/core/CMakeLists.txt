foreach(t se3 random settings camera atomic_file cli timing text)
  motionslam_add_test(core ${t} LABEL unit LIBS motionslam::core)
endforeach()

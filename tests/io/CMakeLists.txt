motionslam_add_test(io trajectory LABEL unit LIBS motionslam::io)
motionslam_add_test(io tum_sequence LABEL unit LIBS motionslam::io opencv_imgcodecs)
motionslam_add_test(io ply LABEL unit LIBS motionslam::io)
motionslam_add_test(io flow_file LABEL unit LIBS motionslam::io)

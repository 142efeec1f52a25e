# system and accuracy also run under ASan + UBSan (the tracker, mapper and loop closer on whole
# sequences); accuracy there on the static room only.
motionslam_add_test(system system LABEL integration THREADS SANITIZE LIBS motionslam::system
                    motionslam::sim)
motionslam_add_test(system accuracy LABEL slow SANITIZE SANITIZE_FILTER Accuracy.StaticRoom
                    LIBS motionslam::system motionslam::sim motionslam::eval TIMEOUT 900)
motionslam_add_test(system mobile_real LABEL slow LIBS motionslam::system motionslam::sim opencv_imgcodecs TIMEOUT 600)

# Every file-reading program on every kind of bad input (bad_input_matrix.sh says what is
# checked): clear message, non-zero exit, no crash or hang, no half-written output.
if(TARGET rgbd_slam AND TARGET make_sequence AND TARGET evaluate AND TARGET segment_planes
   AND TARGET camera_driver)
  add_test(NAME system/bad_input_matrix
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_matrix.sh $<TARGET_FILE_DIR:rgbd_slam>
                   ${PROJECT_BINARY_DIR}/test_scratch/bad_input_matrix)
  set_tests_properties(system/bad_input_matrix PROPERTIES LABELS integration TIMEOUT 600 COST 100
    ENVIRONMENT "MOTIONSLAM_SOURCE_DIR=${PROJECT_SOURCE_DIR};MOTIONSLAM_SHARED_DIR=${MOTIONSLAM_SHARED_DIR}")
endif()

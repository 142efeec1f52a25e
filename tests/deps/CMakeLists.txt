# Each dependency of the design is found, linked and does real work, so that the build is settled
# before the modules that need it land (plane: PCL; optim: Ceres + SuiteSparse; feature: FLANN;
# lcm: LCM and the generated types; perception: OpenCV contrib and dnn).
motionslam_add_test(deps ceres LABEL unit LIBS Ceres::ceres)
motionslam_add_test(deps pcl LABEL unit LIBS ${PCL_LIBRARIES})
if(TARGET test_deps_pcl)  # not in the ThreadSanitizer build (threads tests only)
  target_include_directories(test_deps_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(test_deps_pcl PRIVATE ${PCL_DEFINITIONS})
endif()
motionslam_add_test(deps flann LABEL unit LIBS flann::flann_cpp)
motionslam_add_test(deps lcm LABEL unit LIBS motionslam::lcmtypes PkgConfig::LCM)
motionslam_add_test(deps opencv LABEL unit
  LIBS opencv_core opencv_imgproc opencv_video opencv_optflow opencv_rgbd opencv_ximgproc opencv_dnn
       opencv_features2d opencv_calib3d)
if(TARGET motionslam_lcmtypes_jar)
  add_test(NAME deps/lcm_java_jar
    COMMAND ${CMAKE_COMMAND} -DJAR=${Java_JAR_EXECUTABLE} -DFILE=${PROJECT_BINARY_DIR}/lcmtypes/motionslam_lcmtypes.jar
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_jar.cmake)
  set_tests_properties(deps/lcm_java_jar PROPERTIES LABELS unit)
endif()

foreach(t se3 random settings camera atomic_file cli timing text stats)
  motionslam_add_test(core ${t} LABEL unit LIBS motionslam::core)
endforeach()
motionslam_add_test(core image_file LABEL unit LIBS motionslam::core opencv_imgcodecs)
motionslam_add_test(core ci_skip LABEL unit LIBS motionslam::core)

# docs/settings.md is what the schema says: rgbd_slam --print-settings must reproduce it byte for
# byte (after a schema change: build/bin/rgbd_slam --print-settings > docs/settings.md).
if(TARGET rgbd_slam)
  add_test(NAME core/settings_reference
           COMMAND sh -c "\"$1\" --print-settings | diff -u \"$2\" - && echo 'docs/settings.md is current' || { echo 'docs/settings.md differs from the schema: run build/bin/rgbd_slam --print-settings > docs/settings.md'; exit 1; }"
                   sh $<TARGET_FILE:rgbd_slam> ${PROJECT_SOURCE_DIR}/docs/settings.md)
  set_tests_properties(core/settings_reference PROPERTIES LABELS unit TIMEOUT 30)
endif()

# The API documentation builds from the public headers without a Doxygen warning
# (scripts/docs.sh; setup_deps installs doxygen).
find_program(MOTIONSLAM_DOXYGEN doxygen)
if(MOTIONSLAM_DOXYGEN)
  add_test(NAME docs/api COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(docs/api PROPERTIES LABELS unit TIMEOUT 120)
endif()

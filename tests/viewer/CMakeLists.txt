if(NOT TARGET motionslam::viewer)
  return()
endif()
motionslam_add_test(viewer scene LIBS motionslam::viewer)
motionslam_add_test(viewer server THREADS LIBS motionslam::viewer Boost::boost)

# The page in a real browser (headless Chromium through Selenium): a live rgbd_slam --viewer run
# on a synthetic walking sequence, a screenshot, the replay folder, and the page's frame rate on
# a 100,000-point map (reported, not a pass/fail figure).
# Debian's python3 (its python3-selenium), not another python3 earlier on the PATH.
find_program(MOTIONSLAM_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MOTIONSLAM_SYSTEM_PYTHON)
  find_program(MOTIONSLAM_SYSTEM_PYTHON python3)
endif()
if(TARGET rgbd_slam AND TARGET make_sequence AND TARGET viewer)
  add_test(NAME viewer/browser
           COMMAND ${MOTIONSLAM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py
                   --bin $<TARGET_FILE_DIR:rgbd_slam>
                   --work ${PROJECT_BINARY_DIR}/test_scratch/viewer_browser)
  set_tests_properties(viewer/browser PROPERTIES LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77
    ENVIRONMENT "MOTIONSLAM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
motionslam_add_test(viewer system_viewer LABEL integration THREADS
                    LIBS motionslam::viewer motionslam::sim Boost::boost)

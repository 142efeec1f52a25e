# Tests of the lcm module: conversions, the node base (decoding, counters, mailbox), the follower
# and simulated-MBot nodes in-process over memq://, and one multi-process run inside a private
# network namespace (integration; skipped where unshare is not allowed).
if(TARGET motionslam::lcm)
  motionslam_add_test(lcm node LABEL unit LIBS motionslam::lcm)
  motionslam_add_test(lcm follower_node LABEL unit LIBS motionslam::lcm)
  motionslam_add_test(lcm mbot_sim_node LABEL unit LIBS motionslam::lcm opencv_imgcodecs)
  motionslam_add_test(lcm camera_driver_node LABEL unit LIBS motionslam::lcm opencv_imgcodecs
                      opencv_imgproc)
  if(TARGET motionslam::lcm_slam)
    motionslam_add_test(lcm slam_node LABEL unit LIBS motionslam::lcm_slam opencv_imgcodecs)
    motionslam_add_test(lcm plane_node LABEL unit LIBS motionslam::lcm_slam)
    # A listener for the pipeline test: counts and latencies (not a test by itself).
    add_executable(lcm_pipeline_probe pipeline_probe.cc)
    target_link_libraries(lcm_pipeline_probe PRIVATE motionslam::lcm)
    target_compile_options(lcm_pipeline_probe PRIVATE ${MOTIONSLAM_WARNINGS})
    set_target_properties(lcm_pipeline_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                        ${PROJECT_BINARY_DIR}/tests)
    if(TARGET camera_driver AND TARGET slam_node AND TARGET plane_node AND TARGET make_sequence
       AND TARGET mbot_sim AND TARGET mbot_follower)
      motionslam_add_test(lcm pipeline_multiprocess LABEL integration LIBS motionslam::core
                          TIMEOUT 240)
      add_dependencies(test_lcm_pipeline_multiprocess camera_driver slam_node plane_node
                       make_sequence mbot_sim mbot_follower lcm_pipeline_probe)
    endif()
  endif()
  if(TARGET mbot_sim AND TARGET mbot_follower)
    motionslam_add_test(lcm multiprocess LABEL integration LIBS motionslam::core TIMEOUT 120)
    add_dependencies(test_lcm_multiprocess mbot_sim mbot_follower)
  endif()
endif()

# scripts/lcm-spy: the class path resolves (lcm.spy.Spy, jchart2d, the project's types) without
# starting the GUI; a jar without the types fails the check; bad options fail.
if(TARGET motionslam_lcmtypes_jar AND Java_JAVAC_EXECUTABLE)
  set(_spy ${PROJECT_SOURCE_DIR}/scripts/lcm-spy)
  add_test(NAME lcm/lcm_spy_classpath
           COMMAND ${_spy} --check --jar ${PROJECT_BINARY_DIR}/lcmtypes/motionslam_lcmtypes.jar)
  add_test(NAME lcm/lcm_spy_check_needs_types COMMAND ${_spy} --check --jar ${LCM_JAR})
  add_test(NAME lcm/lcm_spy_bad_option COMMAND ${_spy} --no-such-option)
  set_tests_properties(lcm/lcm_spy_classpath lcm/lcm_spy_check_needs_types lcm/lcm_spy_bad_option
                       PROPERTIES LABELS unit TIMEOUT 60)
  set_tests_properties(lcm/lcm_spy_check_needs_types lcm/lcm_spy_bad_option
                       PROPERTIES WILL_FAIL TRUE)
endif()

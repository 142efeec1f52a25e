# Tests of the lcm module: conversions, the node base (decoding, counters, mailbox), the follower
# and simulated-MBot nodes in-process over memq://, and one multi-process run inside a private
# network namespace (integration; skipped where unshare is not allowed, failed instead with CI=true).
if(TARGET motionslam::lcm)
  motionslam_add_test(lcm node LABEL unit THREADS LIBS motionslam::lcm)
  motionslam_add_test(lcm follower_node LABEL unit THREADS LIBS motionslam::lcm)
  motionslam_add_test(lcm mbot_sim_node LABEL unit THREADS LIBS motionslam::lcm opencv_imgcodecs)
  motionslam_add_test(lcm camera_driver_node LABEL unit THREADS LIBS motionslam::lcm opencv_imgcodecs
                      opencv_imgproc)
  if(TARGET motionslam::lcm_slam)
    motionslam_add_test(lcm slam_node LABEL unit THREADS LIBS motionslam::lcm_slam opencv_imgcodecs)
    motionslam_add_test(lcm plane_node LABEL unit THREADS LIBS motionslam::lcm_slam)
    motionslam_add_test(lcm viewer_node LABEL unit LIBS motionslam::lcm_slam)
    # A listener for the pipeline test: counts and latencies (not a test by itself).
    add_executable(lcm_pipeline_probe pipeline_probe.cc)
    target_link_libraries(lcm_pipeline_probe PRIVATE motionslam::lcm)
    target_compile_options(lcm_pipeline_probe PRIVATE ${MOTIONSLAM_WARNINGS})
    set_target_properties(lcm_pipeline_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                        ${PROJECT_BINARY_DIR}/tests)
    # A hostile fourth computer for the pipeline test's flood fault (not a test by itself).
    add_executable(lcm_flood flood.cc)
    target_link_libraries(lcm_flood PRIVATE motionslam::lcm opencv_imgproc)
    target_include_directories(lcm_flood PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_compile_options(lcm_flood PRIVATE ${MOTIONSLAM_WARNINGS})
    set_target_properties(lcm_flood PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    if(TARGET plane_node)
      motionslam_add_test(lcm plane_node_burst_multiprocess LABEL integration
                          LIBS motionslam::core TIMEOUT 120)
      add_dependencies(test_lcm_plane_node_burst_multiprocess plane_node lcm_pipeline_probe)
    endif()
    if(TARGET camera_driver AND TARGET slam_node AND TARGET plane_node AND TARGET make_sequence
       AND TARGET mbot_sim AND TARGET mbot_follower)
      # Two pipelines: one namespace over loopback, and three simulated hosts on a bridge.
      motionslam_add_test(lcm pipeline_multiprocess LABEL integration LIBS motionslam::core
                          TIMEOUT 400)
      add_dependencies(test_lcm_pipeline_multiprocess camera_driver slam_node plane_node
                       make_sequence mbot_sim mbot_follower lcm_pipeline_probe lcm_flood)
    endif()
    # The full camera loop: mbot_sim --perception camera -> slam_node -> mbot_follower (issue 7's
    # acceptance run, 30 simulated seconds, in real time). Opt-in: rendering and SLAM take ~1.6 of
    # the 2 cores, and the outcome depends on the machine's load. On 2026-12-15 (2-core machine
    # shared with other jobs, load 3.2-3.5) 5 of 6 runs passed; the failed one ended 2.15 m away.
    option(MOTIONSLAM_CAMERA_LOOP_TEST "register lcm/camera_loop_multiprocess (load-dependent)" OFF)
    if(MOTIONSLAM_CAMERA_LOOP_TEST AND TARGET slam_node AND TARGET plane_node AND TARGET mbot_sim
       AND TARGET mbot_follower)
      motionslam_add_test(lcm camera_loop_multiprocess LABEL integration LIBS motionslam::core
                          TIMEOUT 240)
      set_tests_properties(lcm/camera_loop_multiprocess PROPERTIES RUN_SERIAL TRUE)
      add_dependencies(test_lcm_camera_loop_multiprocess slam_node plane_node mbot_sim
                       mbot_follower)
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

# The programs' command lines: --help, bad options and values (exit 2), a clean timed run on
# memq:// (no network), a bad settings value (exit 1), and camera_driver --device without a
# camera (a clear error, exit 1).
set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
function(lcm_cli_test name code regex)
  add_test(NAME lcm/${name} COMMAND ${_expect} ${code} ${regex} ${ARGN})
  set_tests_properties(lcm/${name} PROPERTIES LABELS unit TIMEOUT 30)
endfunction()
foreach(prog camera_driver slam_node plane_node)
  if(TARGET ${prog})
    lcm_cli_test(${prog}_help 0 "--lcm-url" $<TARGET_FILE:${prog}> --help)
    lcm_cli_test(${prog}_bad_option 2 "error: unknown option --no-such-option"
                 $<TARGET_FILE:${prog}> --no-such-option)
  endif()
endforeach()
foreach(prog slam_node plane_node)
  if(TARGET ${prog})
    lcm_cli_test(${prog}_timed_run 0 "published" $<TARGET_FILE:${prog}> --lcm-url memq://
                 --duration 0.3)
    lcm_cli_test(${prog}_bad_value 1 "Lcm.Slam.MapRequestTimeoutS" $<TARGET_FILE:${prog}>
                 --lcm-url memq:// --set Lcm.Slam.MapRequestTimeoutS=-1)
  endif()
endforeach()
if(TARGET camera_driver)
  set(_cam $<TARGET_FILE:camera_driver> --lcm-url memq://)
  lcm_cli_test(camera_driver_device_without_camera 1
               "no OpenNI2 device attached|built without OpenNI2" ${_cam} --device)
  lcm_cli_test(camera_driver_needs_a_source 2 "give either a sequence folder or --device" ${_cam})
  lcm_cli_test(camera_driver_bad_rate 2 "--rate" ${_cam} --rate 0 /tmp)
  lcm_cli_test(camera_driver_missing_sequence 1 "no/such/sequence" ${_cam} --set Camera.fx=500
               --set Camera.fy=500 --set Camera.cx=320 --set Camera.cy=240 --set Camera.bf=40
               ${PROJECT_BINARY_DIR}/no/such/sequence)
endif()

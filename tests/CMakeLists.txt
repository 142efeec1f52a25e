# gtest suite: tests/<module>/<name>_test.cc, registered as ctest "<module>/<name>" with a label
# (unit, integration or slow). motionslam_add_test() is the one way to add a test.
include(GoogleTest)

# motionslam_add_test(<module> <name> [LABEL unit|integration|slow] [THREADS] [LIBS ...]
#                     [TIMEOUT s] [SANITIZE [SANITIZE_FILTER gtest-filter]])
# THREADS: the test runs our worker threads (mapping, loop closing, planes, LCM nodes) and gets
# the label `threads` too: the ThreadSanitizer run (scripts/test.sh --tsan) builds and runs these.
# SANITIZE: a test beyond the unit label that the ASan + UBSan run (scripts/test.sh --sanitize)
# builds and runs too (label `sanitize`), in that build only the gtest cases SANITIZE_FILTER
# names (e.g. the accuracy test on its shortest sequence).
function(motionslam_add_test module name)
  cmake_parse_arguments(T "THREADS;SANITIZE" "LABEL;TIMEOUT;SANITIZE_FILTER" "LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(MOTIONSLAM_SANITIZE_THREAD)
    # ThreadSanitizer runs our threads 5-15 times slower (system/system: 260-300 s).
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 3")
  endif()
  if(MOTIONSLAM_UNIT_TESTS_ONLY AND NOT T_LABEL STREQUAL "unit" AND NOT T_SANITIZE)
    return()
  endif()
  if(MOTIONSLAM_THREAD_TESTS_ONLY AND NOT T_THREADS)
    return()
  endif()
  set(labels ${T_LABEL})
  if(T_THREADS)
    list(APPEND labels threads)
  endif()
  if(T_SANITIZE)
    list(APPEND labels sanitize)
  endif()
  set(target test_${module}_${name})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
  target_link_libraries(${target} PRIVATE ${T_LIBS} motionslam_test_support GTest::gtest_main)
  target_compile_options(${target} PRIVATE ${MOTIONSLAM_WARNINGS})
  if(TARGET motionslam_test_pch)
    # -pthread everywhere: LCM's pkg-config flags add it (it defines _REENTRANT), and a precompiled
    # header is only used where the defines match.
    target_compile_options(${target} PRIVATE -pthread)
    target_precompile_headers(${target} REUSE_FROM motionslam_test_pch)
  endif()
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  set(args "")
  if(MOTIONSLAM_SANITIZE AND T_SANITIZE_FILTER)
    set(args --gtest_filter=${T_SANITIZE_FILTER})
  endif()
  add_test(NAME ${module}/${name} COMMAND ${target} ${args})
  # COST orders a bare run (no CTestCostData.txt yet, as in CI): slow tests start first, then
  # integration, then unit, so that the long ones do not start last and stretch `ctest -j`.
  if(T_LABEL STREQUAL "slow")
    set(cost 1000)
  elseif(T_LABEL STREQUAL "integration")
    set(cost 100)
  else()
    set(cost 1)
  endif()
  set_tests_properties(${module}/${name} PROPERTIES LABELS "${labels}" TIMEOUT ${T_TIMEOUT} COST ${cost}
    ENVIRONMENT "MOTIONSLAM_SOURCE_DIR=${PROJECT_SOURCE_DIR};MOTIONSLAM_BINARY_DIR=${PROJECT_BINARY_DIR};MOTIONSLAM_SHARED_DIR=${MOTIONSLAM_SHARED_DIR}")
endfunction()

add_library(motionslam_test_support STATIC support/test_support.cc)
target_include_directories(motionslam_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(motionslam_test_support PUBLIC GTest::gtest motionslam::core)
target_compile_definitions(motionslam_test_support PRIVATE
  MOTIONSLAM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MOTIONSLAM_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}"
  MOTIONSLAM_TEST_SHARED_DIR="${MOTIONSLAM_SHARED_DIR}")

# The headers nearly every test includes, parsed once (a third of a test's compile time). The
# owner is an executable so that its flags (-fPIE, warnings, defines) are exactly the tests'; a
# test whose flags differ (e.g. PCL's defines) silently parses the headers itself.
if(MOTIONSLAM_TEST_PCH)
  add_executable(motionslam_test_pch support/pch_main.cc)
  target_link_libraries(motionslam_test_pch PRIVATE motionslam_test_support GTest::gtest_main)
  target_compile_options(motionslam_test_pch PRIVATE ${MOTIONSLAM_WARNINGS} -pthread)
  target_precompile_headers(motionslam_test_pch PRIVATE support/test_pch.h)
endif()

file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  get_filename_component(dir_name ${dir} NAME)
  # fuzz/: the libFuzzer build of its own (MOTIONSLAM_FUZZ, top-level CMakeLists.txt).
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir_name IN_LIST MOTIONSLAM_SKIP_DIRS
     AND NOT dir_name STREQUAL "fuzz")
    add_subdirectory(${dir})
  endif()
endforeach()

# libFuzzer targets, one per reader or decoder (MOTIONSLAM_FUZZ=ON, Clang; scripts/fuzz.sh runs
# them). Each links the modules it reads with, built with coverage and ASan + UBSan. The LCM
# target compiles the wire checks and the RGB-D codec from src/lcm directly: the rest of the lcm
# module (nodes, SLAM, rendering) is not needed to decode a message.
add_library(motionslam_fuzz_support STATIC fuzz_support.cc)
target_compile_options(motionslam_fuzz_support PUBLIC ${MOTIONSLAM_FUZZ_FLAGS})
target_link_options(motionslam_fuzz_support PUBLIC -fsanitize=fuzzer,address,undefined)

set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
function(motionslam_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cc ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE motionslam_fuzz_support ${F_LIBS})
  target_compile_options(fuzz_${name} PRIVATE ${MOTIONSLAM_WARNINGS})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  # ctest: the corpus replays without a finding (every regression input stays fixed).
  add_test(NAME fuzz/${name}_corpus COMMAND fuzz_${name} -runs=0 ${_corpus}/${name})
  set_tests_properties(fuzz/${name}_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

motionslam_fuzz_target(tum_sequence LIBS motionslam::io)
motionslam_fuzz_target(trajectory LIBS motionslam::io)
motionslam_fuzz_target(settings LIBS motionslam::core)
motionslam_fuzz_target(ply LIBS motionslam::io)
motionslam_fuzz_target(flo LIBS motionslam::io)
motionslam_fuzz_target(image LIBS motionslam::io opencv_imgcodecs)
motionslam_fuzz_target(map_file LIBS motionslam::map)
motionslam_fuzz_target(lcm
  SOURCES ${PROJECT_SOURCE_DIR}/src/lcm/rgbd_codec.cc ${PROJECT_SOURCE_DIR}/src/lcm/wire_check.cc
  LIBS motionslam::core motionslam::lcmtypes opencv_imgcodecs)

# The binary seed inputs (scripts/fuzz.sh --seeds writes them into corpus/).
add_executable(fuzz_make_seeds make_seeds.cc ${PROJECT_SOURCE_DIR}/src/lcm/rgbd_codec.cc)
target_link_libraries(fuzz_make_seeds PRIVATE motionslam::map motionslam::io motionslam::lcmtypes
                      opencv_imgcodecs opencv_imgproc -fsanitize=address,undefined)
set_target_properties(fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

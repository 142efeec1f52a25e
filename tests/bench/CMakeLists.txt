# Google Benchmark programs (bench/<name>), built when MOTIONSLAM_BUILD_BENCHMARKS is on.
if(MOTIONSLAM_BUILD_BENCHMARKS)
  if(TARGET motionslam::sim)
    add_executable(sim_bench sim_bench.cc)
    target_link_libraries(sim_bench PRIVATE motionslam::sim benchmark::benchmark opencv_imgcodecs)
    target_compile_options(sim_bench PRIVATE ${MOTIONSLAM_WARNINGS})
    target_compile_definitions(sim_bench PRIVATE
      MOTIONSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(sim_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endif()
endif()
# plane_bench: plane segmentation time and accuracy (scripts/plane_bench.sh plots it).
if(MOTIONSLAM_BUILD_BENCHMARKS AND TARGET motionslam::plane)
  add_executable(plane_bench plane_bench.cc)
  target_link_libraries(plane_bench PRIVATE motionslam::plane motionslam::core)
  target_include_directories(plane_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/plane)
  target_compile_options(plane_bench PRIVATE ${MOTIONSLAM_WARNINGS})
  set_target_properties(plane_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()

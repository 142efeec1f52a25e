# motionslam: RGB-D SLAM for scenes that move.
cmake_minimum_required(VERSION 3.25)
# C is enabled as well: PCL's VTK dependency probes with the C compiler.
project(motionslam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOTIONSLAM_BUILD_APPS "Build the programs in apps/" ON)
option(MOTIONSLAM_BUILD_TESTS "Build the gtest suite and register it with ctest" ON)
option(MOTIONSLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
option(MOTIONSLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOTIONSLAM_UNIT_TESTS_ONLY "Build only the tests labelled unit (the sanitizer run)" OFF)
option(MOTIONSLAM_SANITIZE_THREAD "Build with ThreadSanitizer (scripts/test.sh --tsan)" OFF)
option(MOTIONSLAM_THREAD_TESTS_ONLY "Build only the tests labelled threads (the ThreadSanitizer run)" OFF)
if(MOTIONSLAM_SANITIZE AND MOTIONSLAM_SANITIZE_THREAD)
  message(FATAL_ERROR "MOTIONSLAM_SANITIZE and MOTIONSLAM_SANITIZE_THREAD exclude each other")
endif()
option(MOTIONSLAM_FAST_LINK "Link with gold (binutils) where the compiler accepts it: several times faster than the default linker on our ~150 executables" ON)
option(MOTIONSLAM_TEST_PCH "Precompile the headers every test includes (gtest, Eigen, OpenCV core)" ON)
set(MOTIONSLAM_SKIP_DIRS "" CACHE STRING
  "Developers only: folder names (e.g. plane;control) skipped in src/, apps/ and tests/ while someone else has them half-written")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(MotionslamDependencies)
include(MotionslamModule)
include(MotionslamLcmTypes)

set(MOTIONSLAM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Shared data and models (tests that need it skip when it is absent)")

if(MOTIONSLAM_FAST_LINK)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=gold" MOTIONSLAM_LINKER_HAS_GOLD)
  if(MOTIONSLAM_LINKER_HAS_GOLD)
    add_link_options(-fuse-ld=gold)
  endif()
endif()

motionslam_lcm_types(lcmtypes)
add_subdirectory(src)
if(MOTIONSLAM_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(MOTIONSLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- umbrella target, install and package export -------------------------------------------
get_property(_modules GLOBAL PROPERTY MOTIONSLAM_MODULES)
add_library(motionslam_motionslam INTERFACE)
add_library(motionslam::motionslam ALIAS motionslam_motionslam)
set_target_properties(motionslam_motionslam PROPERTIES EXPORT_NAME motionslam)
target_link_libraries(motionslam_motionslam INTERFACE ${_modules})
install(TARGETS motionslam_motionslam EXPORT motionslamTargets)
install(DIRECTORY include/motionslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/motionslam/config)

include(CMakePackageConfigHelpers)
set(MOTIONSLAM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/motionslam)
install(EXPORT motionslamTargets NAMESPACE motionslam:: DESTINATION ${MOTIONSLAM_CMAKE_DIR})
if(TARGET PkgConfig::OPENNI2 AND TARGET motionslam_lcm)
  set(MOTIONSLAM_WITH_OPENNI2 TRUE)
else()
  set(MOTIONSLAM_WITH_OPENNI2 FALSE)
endif()
configure_package_config_file(cmake/motionslamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/motionslamConfig.cmake INSTALL_DESTINATION ${MOTIONSLAM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/motionslamConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/motionslamConfig.cmake
  ${PROJECT_BINARY_DIR}/motionslamConfigVersion.cmake DESTINATION ${MOTIONSLAM_CMAKE_DIR})

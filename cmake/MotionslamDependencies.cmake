# Finds every dependency of the design once, so that the build is settled for all modules.
# scripts/setup_deps.sh installs the Debian 12 packages that provide them.
set(MOTIONSLAM_OPENCV_COMPONENTS
    core imgproc imgcodecs features2d calib3d video videoio optflow rgbd ximgproc dnn)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS ${MOTIONSLAM_OPENCV_COMPONENTS})
find_package(Ceres 2.0 REQUIRED COMPONENTS SuiteSparse)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# liblcm-dev 1.3.1 ships no CMake config: pkg-config for the library, lcm-gen as a program.
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN_EXECUTABLE lcm-gen REQUIRED)
find_package(Java 11 COMPONENTS Development)
# OpenNI2 (libopenni2-dev): optional, camera_driver's live camera path.
pkg_check_modules(OPENNI2 QUIET IMPORTED_TARGET libopenni2)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)
# PCL: only the plane module links it. VTK underneath needs the C language (see project()).
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common sample_consensus segmentation search kdtree io)
find_package(flann REQUIRED)
# Boost.Beast (header-only, libboost-dev): the viewer's HTTP + WebSocket server.
find_package(Boost 1.70 REQUIRED)
if(MOTIONSLAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MOTIONSLAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
message(STATUS "motionslam: OpenCV ${OpenCV_VERSION}, Eigen ${Eigen3_VERSION}, Ceres ${Ceres_VERSION}, "
               "LCM ${LCM_VERSION}, PCL ${PCL_VERSION}, FLANN ${flann_VERSION}")

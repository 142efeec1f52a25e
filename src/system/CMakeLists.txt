motionslam_add_module(system
  SOURCES system.cc sequence_run.cc
  PUBLIC motionslam::tracking motionslam::mapping motionslam::filter motionslam::motion motionslam::loop motionslam::io
  PRIVATE motionslam::plane opencv_imgproc opencv_features2d)
target_compile_definitions(motionslam_system PRIVATE
  MOTIONSLAM_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  MOTIONSLAM_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/motionslam/config")

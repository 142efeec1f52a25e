motionslam_add_module(core
  SOURCES core/error.cc core/se3.cc core/random.cc core/timing.cc core/atomic_file.cc
          core/settings.cc core/settings_schema.cc core/camera.cc
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE opencv_imgcodecs)

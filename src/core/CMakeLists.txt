motionslam_add_module(core
  SOURCES error.cc se3.cc random.cc timing.cc atomic_file.cc settings.cc settings_schema.cc
          settings_schema_tracking.cc settings_schema_planes.cc settings_schema_control.cc settings_schema_filters.cc
          settings_schema_loop.cc
          camera.cc cli.cc text.cc settings_schema_mobile.cc settings_check.cc settings_reference.cc
          image_file.cc file_limits.cc
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE opencv_imgcodecs)

motionslam_add_module(feature
  SOURCES orb_extractor.cc keypoint_grid.cc matcher.cc
  PUBLIC motionslam::core opencv_core opencv_features2d
  PRIVATE opencv_imgproc opencv_calib3d)

# Hamming distances are the inner loop of matching: use the POPCNT instruction on x86-64 (every
# x86-64 CPU since 2008). MOTIONSLAM_POPCNT=OFF builds a portable binary for older ones.
option(MOTIONSLAM_POPCNT "Use the x86-64 POPCNT instruction for descriptor distances" ON)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mpopcnt MOTIONSLAM_COMPILER_HAS_POPCNT)
if(MOTIONSLAM_POPCNT AND MOTIONSLAM_COMPILER_HAS_POPCNT AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(orb_extractor.cc matcher.cc PROPERTIES COMPILE_OPTIONS -mpopcnt)
endif()

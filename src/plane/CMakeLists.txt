# plane: multi-plane RANSAC segmentation, labels, obstacle test. The only module that links PCL;
# PCL stays out of the public header.
motionslam_add_module(plane
  SOURCES plane_segmenter.cc plane_options.cc plane_geometry.cc pcl_ransac.cc obstacles.cc
          plane_json.cc
  PUBLIC motionslam::core Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES})
target_include_directories(motionslam_plane SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(motionslam_plane PRIVATE ${PCL_DEFINITIONS})

# plane: multi-plane RANSAC segmentation, labels, obstacle test. The only module that links PCL;
# PCL stays out of the public header. Only the four PCL libraries it uses, not ${PCL_LIBRARIES}:
# that list drags VTK, Boost and OpenNI targets into the exported link interface, which an
# installed motionslam's users could not resolve (the package config does not look for PCL).
motionslam_add_module(plane
  SOURCES plane_segmenter.cc plane_options.cc plane_geometry.cc pcl_ransac.cc obstacles.cc
          plane_json.cc map_planes.cc
  PUBLIC motionslam::core Eigen3::Eigen
  PRIVATE pcl_common pcl_sample_consensus pcl_search pcl_kdtree)
target_include_directories(motionslam_plane SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(motionslam_plane PRIVATE ${PCL_DEFINITIONS})

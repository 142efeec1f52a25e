# The tracking module's private parts (src/tracking/*.h), tested directly.
motionslam_add_test(tracking image_depth_clusters LABEL unit LIBS motionslam::tracking)
# Not created in a build that runs only other labels (the ThreadSanitizer build).
if(TARGET test_tracking_image_depth_clusters)
  target_include_directories(test_tracking_image_depth_clusters PRIVATE
    ${PROJECT_SOURCE_DIR}/src/tracking)
endif()

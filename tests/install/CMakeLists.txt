# Installs the build into a scratch prefix and builds a tiny outside project against it with
# find_package(motionslam), as a robot program would.
if(MOTIONSLAM_UNIT_TESTS_ONLY)
  return()
endif()
add_test(NAME install/find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/external
          -DWORK=${PROJECT_BINARY_DIR}/test_scratch/install -DGENERATOR=${CMAKE_GENERATOR}
          -DCONFIG=${PROJECT_SOURCE_DIR}/config/TUM3.yaml
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install/find_package PROPERTIES LABELS integration TIMEOUT 600 COST 100)

motionslam_add_module(sim
  SOURCES yaml_tree.cc scenario.cc texture.cc polyline.cc cutout.cc background.cc world.cc
          renderer.cc perception_sim.cc async_writer.cc sequence_writer.cc
  PUBLIC motionslam::core motionslam::io opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs Threads::Threads)
# Where scenario names are looked up (sim::scenario_search_dirs).
target_compile_definitions(motionslam_sim PRIVATE
  MOTIONSLAM_SOURCE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios"
  MOTIONSLAM_INSTALL_SCENARIO_DIR="${CMAKE_INSTALL_FULL_DATADIR}/motionslam/config/scenarios")

# viewer: the browser viewer (change sets of the map and frame, a Boost.Beast HTTP + WebSocket server,
# the page under page/, recording for replay).
motionslam_add_module(viewer
  SOURCES scene.cc server.cc recorder.cc viewer.cc
  PUBLIC motionslam::core motionslam::system
  PRIVATE Boost::boost motionslam::plane opencv_imgcodecs opencv_imgproc Threads::Threads)
target_compile_definitions(motionslam_viewer PRIVATE
  MOTIONSLAM_SOURCE_VIEWER_PAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/page"
  MOTIONSLAM_INSTALL_VIEWER_PAGE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/motionslam/viewer")
install(DIRECTORY page/ DESTINATION ${CMAKE_INSTALL_DATADIR}/motionslam/viewer)

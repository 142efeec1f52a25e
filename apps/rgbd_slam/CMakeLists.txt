motionslam_add_app(rgbd_slam SOURCES main.cc plane_viz.cc
  LIBS motionslam::system motionslam::plane motionslam::eval motionslam::viewer opencv_imgproc)

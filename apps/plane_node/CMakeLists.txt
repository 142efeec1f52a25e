if(TARGET motionslam::lcm_slam)
  motionslam_add_app(plane_node SOURCES main.cc LIBS motionslam::lcm_slam)
endif()

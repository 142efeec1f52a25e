motionslam_add_app(segment_planes SOURCES main.cc LIBS motionslam::plane motionslam::io)

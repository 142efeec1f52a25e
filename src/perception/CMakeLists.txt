motionslam_add_module(perception
  SOURCES perception.cc detector.cc segmenter_flow.cc sources.cc inference_worker.cc carry.cc
  PUBLIC motionslam::core opencv_core
  PRIVATE motionslam::io opencv_imgproc opencv_imgcodecs opencv_dnn opencv_video Threads::Threads)

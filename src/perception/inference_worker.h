// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The inference thread of Perception (Perception.Async): the detector and the segmenter run on
// the newest frame handed to it, while tracking goes on with older results.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/perception/perception.h"

namespace motionslam::perception_detail {

/// What one inference saw, in the pixels of the frame it ran on.
struct InferenceResult {
  uint64_t frame = 0;  ///< Perception's frame counter of that frame
  double t = 0;        ///< its timestamp (s)
  std::vector<Detection2D> detections;
  cv::Mat segmentation;  ///< empty without a segmenter
  double detector_ms = 0, segmenter_ms = 0;
};

/// Detector and segmenter (either may be null) on one frame; `parallel`: the segmenter beside the
/// detector on a second thread (Perception.Threaded).
InferenceResult infer_frame(ObjectDetector* detector, SemanticSegmenter* segmenter, bool parallel,
                            const cv::Mat& bgr, double t);

/// Runs detector and segmenter (either may be null) on thread "ms-infer". submit() never waits
/// for inference: a frame handed in while the thread is busy replaces the one still waiting, so
/// the thread always takes the newest frame.
class InferenceWorker {
 public:
  /// `parallel`: the segmenter runs beside the detector on a second thread (Perception.Threaded).
  /// `nice`: the thread's nice value (0: unchanged); the segmenter's thread inherits it.
  InferenceWorker(ObjectDetector* detector, SemanticSegmenter* segmenter, bool parallel,
                  int nice = 0);
  ~InferenceWorker();
  InferenceWorker(const InferenceWorker&) = delete;
  InferenceWorker& operator=(const InferenceWorker&) = delete;

  /// Hands a frame (BGR; copied) to the thread.
  void submit(uint64_t frame, double t, const cv::Mat& bgr);
  /// The newest finished result not taken yet (moved out; results come in frame order), if any.
  /// Throws the Error of a failed inference (once).
  std::optional<InferenceResult> take();
  /// Waits until every submitted frame is inferred (tests and shutdown; not for tracking).
  void drain();

 private:
  struct Job {
    uint64_t frame = 0;
    double t = 0;
    cv::Mat bgr;
  };
  void loop();

  ObjectDetector* detector_;
  SemanticSegmenter* segmenter_;
  bool parallel_;
  int nice_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::optional<Job> pending_;
  std::optional<InferenceResult> latest_;
  std::string error_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace motionslam::perception_detail

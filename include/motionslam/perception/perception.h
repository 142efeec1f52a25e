// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Perception sources for the keypoint filters: an object detector (OpenCV DNN Darknet YOLO or
/// ONNX, per-frame boxes from a file, or the simulator's detections), a semantic segmenter (OpenCV
/// DNN ONNX such as DeepLabV3 or PSPNet, masks from files, or the simulator's), dense optical flow
/// (OpenCV DIS or Farneback, or Middlebury .flo files), and for synthetic sequences the
/// ground-truth masks of moving objects. Pixels: u right, v down, in the image as delivered
/// (distorted). Settings: the Perception.* keys (src/core/settings_schema_filters.cc).

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/core/settings.h"

namespace motionslam {

/// One detected object.
struct Detection2D {
  std::string class_name;
  int class_id = 0;      ///< index in the detector's class list
  float confidence = 0;  ///< [0, 1]
  cv::Rect box;          ///< pixels, clipped to the image
  bool dynamic = false;  ///< class is one of Perception.Detector.DynamicClasses
};

/// Everything perception saw in one frame; each part may be empty.
struct PerceptionResult {
  std::vector<Detection2D> detections;
  cv::Mat segmentation;                      ///< CV_8UC1 class index per pixel (empty: none)
  std::vector<std::string> segment_classes;  ///< name of each class index
  std::vector<uint8_t> segment_dynamic;      ///< per class index: 1 = potentially dynamic
  cv::Mat flow;       ///< CV_32FC2, from this frame to the previous one, at this frame's pixels
  cv::Mat gt_moving;  ///< CV_8UC1, 255 on objects moving at this time (synthetic truth)
  /// Inference / computation time on the caller's thread (ms). With Perception.Async the
  /// networks run elsewhere: detector_ms and segmenter_ms are 0 and worker_ms is the inference
  /// time of the result that arrived with this frame (0: none arrived).
  double detector_ms = 0, segmenter_ms = 0, flow_ms = 0, worker_ms = 0;
  /// Age (s) of the frame the detections and segmentation were inferred on (0: this frame; -1:
  /// none, or the newest was older than Perception.MaxAgeS or could not be carried here).
  double age_s = -1;
  bool fresh = false;  ///< a new inference result arrived with this frame
};

class ObjectDetector {
 public:
  virtual ~ObjectDetector() = default;
  /// Detections in a BGR image taken at `timestamp` (s).
  virtual std::vector<Detection2D> detect(const cv::Mat& bgr, double timestamp) = 0;
  /// Class names by class_id.
  virtual const std::vector<std::string>& classes() const = 0;
};

class SemanticSegmenter {
 public:
  virtual ~SemanticSegmenter() = default;
  /// Class index per pixel (CV_8UC1, the image's size).
  virtual cv::Mat segment(const cv::Mat& bgr, double timestamp) = 0;
  virtual const std::vector<std::string>& classes() const = 0;
};

class DenseFlow {
 public:
  virtual ~DenseFlow() = default;
  /// Flow (CV_32FC2) from `gray` to `prev_gray` at the pixels of `gray`: the pixel (u, v) of
  /// this frame was at (u, v) + flow(v, u) in the previous one.
  virtual cv::Mat flow(const cv::Mat& gray, const cv::Mat& prev_gray, double timestamp) = 0;
};

/// Which perception outputs a consumer needs.
struct PerceptionNeeds {
  bool detector = false, segmenter = false, flow = false, ground_truth = false;
};

/// Settings of the perception pipeline (Perception.*).
struct PerceptionOptions {
  std::string model_dir;  ///< Perception.ModelDir, or $MOTIONSLAM_MODELS when set
  std::string data_dir;   ///< Perception.DataDir: folder of file/sim sources (the sequence)
  int every_nth = 1;      ///< run the detector and segmenter every k-th frame
  bool threaded = true;   ///< run segmentation beside detection on a second thread
  /// Perception.Async: the networks (darknet, onnx sources) run on their own thread; each frame
  /// takes the newest result, carried to it by the optical flow. Off with System.Deterministic.
  bool async = true;
  double max_age_s = 0.5;  ///< Perception.MaxAgeS: an older result is not used (s)
  /// Perception.AsyncNice: the inference thread's nice value (Linux, per thread), so that on a
  /// loaded machine tracking gets the CPU first and inference the rest (0: as the process).
  int async_nice = 10;

  std::string detector_type = "none";  ///< none | darknet | onnx | file | sim
  std::string detector_model, detector_config, detector_classes, detector_file;
  int detector_input = 320;  ///< network input (square), pixels
  double detector_confidence = 0.3, detector_nms = 0.45;
  std::vector<std::string> dynamic_classes{"person"};

  std::string segmenter_type = "none";  ///< none | onnx | file | sim
  std::string segmenter_model, segmenter_classes, segmenter_dir;
  int segmenter_input = 257;
  std::vector<double> segmenter_mean{127.5, 127.5, 127.5}, segmenter_scale{1.0 / 127.5};
  bool segmenter_swap_rb = true;
  std::vector<int> dynamic_class_ids{15};  ///< with no names file: class ids that count

  std::string flow_type =
      "none";  ///< none | dis_ultrafast | dis_fast | dis_medium | farneback | file
  std::string flow_dir;

  static PerceptionOptions from_settings(const Settings& s);
  /// Sets Perception.DataDir to `sequence_dir` when it is absent or empty (make_sequence writes
  /// it empty): file-backed and simulated perception and the oracle read the sequence folder.
  static void default_data_dir(Settings& s, const std::string& sequence_dir);
  /// Throws Error naming the key.
  void validate() const;
};

/// `path` as given when absolute or when it exists; else under `model_dir`.
std::string resolve_model_path(const std::string& path, const std::string& model_dir);
/// `path` as given when absolute; else under `data_dir`.
std::string resolve_data_path(const std::string& path, const std::string& data_dir);

std::unique_ptr<ObjectDetector> make_detector(const PerceptionOptions& o);
std::unique_ptr<SemanticSegmenter> make_segmenter(const PerceptionOptions& o);
std::unique_ptr<DenseFlow> make_dense_flow(const PerceptionOptions& o);

/// Ground-truth masks of a synthetic sequence (gt/masks, gt/objects.txt under `dir`): the pixels
/// of objects moving at a time (speed above 1 mm/s or turning).
class GroundTruthMasks {
 public:
  explicit GroundTruthMasks(const std::string& sequence_dir);
  /// CV_8UC1, 255 on moving objects; throws Error when the time has no mask.
  cv::Mat moving_mask(double timestamp) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// The pipeline of one System: the configured sources, run per frame. Models and files are
/// opened in the constructor, so a missing or unloadable one is an Error at start-up.
class Perception {
 public:
  Perception(const PerceptionOptions& o, const PerceptionNeeds& needs);
  ~Perception();
  /// Runs what is needed on one frame. `prev_gray` empty: no flow this frame (and, with async
  /// inference, older results cannot be carried to it). Consecutive calls are consecutive frames.
  PerceptionResult run(const cv::Mat& bgr, const cv::Mat& gray, const cv::Mat& prev_gray,
                       double timestamp);
  /// Whether run() reads `bgr` (a detector or segmenter is open); else its grey serves.
  bool needs_color() const { return detector_ || segmenter_; }
  /// Whether the networks run on their own thread (Perception.Async with a darknet or onnx
  /// source, not deterministic).
  bool asynchronous() const { return static_cast<bool>(async_); }
  /// Waits until the inference thread has finished every frame handed to it (tests).
  void wait_for_inference();

 private:
  struct Async;
  void run_inline(const cv::Mat& bgr, double t, PerceptionResult& r);
  void run_async(const cv::Mat& bgr, double t, const cv::Mat& flow, PerceptionResult& r);
  void set_segment_classes(PerceptionResult& r) const;

  PerceptionOptions opt_;
  PerceptionNeeds needs_;
  std::unique_ptr<ObjectDetector> detector_;
  std::unique_ptr<SemanticSegmenter> segmenter_;
  std::unique_ptr<DenseFlow> flow_;
  std::unique_ptr<DenseFlow> carry_flow_;  // async without a flow source: flow to carry results
  std::unique_ptr<GroundTruthMasks> gt_;
  std::unique_ptr<Async> async_;
  uint64_t frame_ = 0;
  PerceptionResult last_;  // for every_nth > 1
  double last_t_ = 0;
};

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/perception/perception.h"

#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "inference_worker.h"
#include "motionslam/core/error.h"
#include "motionslam/core/image_file.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"
#include "motionslam/perception/carry.h"
#include "sources.h"

namespace motionslam {
namespace fs = std::filesystem;

void PerceptionOptions::default_data_dir(Settings& s, const std::string& sequence_dir) {
  if (!s.has("Perception.DataDir") || s.get_string("Perception.DataDir").empty())
    s.set("Perception.DataDir", sequence_dir);
}

PerceptionOptions PerceptionOptions::from_settings(const Settings& s) {
  PerceptionOptions o;
  o.model_dir = s.get_string("Perception.ModelDir");
  if (const char* env = std::getenv("MOTIONSLAM_MODELS"); env && *env) o.model_dir = env;
  o.data_dir = s.get_string("Perception.DataDir");
  o.every_nth = s.get_int("Perception.EveryNth");
  o.threaded = s.get_bool("Perception.Threaded");
  o.async = s.get_bool("Perception.Async") && !s.get_bool("System.Deterministic");
  o.max_age_s = s.get_real("Perception.MaxAgeS");
  o.async_nice = s.get_int("Perception.AsyncNice");
  o.detector_type = s.get_string("Perception.Detector.Type");
  o.detector_model = s.get_string("Perception.Detector.Model");
  o.detector_config = s.get_string("Perception.Detector.Config");
  o.detector_classes = s.get_string("Perception.Detector.Classes");
  o.detector_file = s.get_string("Perception.Detector.File");
  o.detector_input = s.get_int("Perception.Detector.InputSize");
  o.detector_confidence = s.get_real("Perception.Detector.Confidence");
  o.detector_nms = s.get_real("Perception.Detector.Nms");
  o.dynamic_classes = s.get_strings("Perception.Detector.DynamicClasses");
  o.segmenter_type = s.get_string("Perception.Segmenter.Type");
  o.segmenter_model = s.get_string("Perception.Segmenter.Model");
  o.segmenter_classes = s.get_string("Perception.Segmenter.Classes");
  o.segmenter_dir = s.get_string("Perception.Segmenter.Dir");
  o.segmenter_input = s.get_int("Perception.Segmenter.InputSize");
  o.segmenter_mean = s.get_reals("Perception.Segmenter.Mean");
  o.segmenter_scale = s.get_reals("Perception.Segmenter.Scale");
  o.segmenter_swap_rb = s.get_bool("Perception.Segmenter.SwapRB");
  o.dynamic_class_ids.clear();
  for (double v : s.get_reals("Perception.Segmenter.DynamicClassIds"))
    o.dynamic_class_ids.push_back(static_cast<int>(v));
  o.flow_type = s.get_string("Perception.Flow.Type");
  o.flow_dir = s.get_string("Perception.Flow.Dir");
  o.validate();
  return o;
}

void PerceptionOptions::validate() const {
  if (every_nth < 1) throw Error("Perception.EveryNth must be >= 1");
  if (!(max_age_s >= 0)) throw Error("Perception.MaxAgeS must be >= 0");
  if (async_nice < 0 || async_nice > 19) throw Error("Perception.AsyncNice must be in [0, 19]");
  if (detector_input < 32 || detector_input % 32 != 0)
    throw Error(cat("Perception.Detector.InputSize: ", detector_input,
                    " must be a multiple of 32 and >= 32"));
  if (segmenter_input < 16) throw Error("Perception.Segmenter.InputSize must be >= 16");
  if (segmenter_mean.size() != 3)
    throw Error("Perception.Segmenter.Mean must have 3 values (per channel, network order)");
  if (segmenter_scale.size() != 1 && segmenter_scale.size() != 3)
    throw Error("Perception.Segmenter.Scale must have 1 or 3 values");
  for (int id : dynamic_class_ids)
    if (id < 0 || id > 255)
      throw Error(cat("Perception.Segmenter.DynamicClassIds: ", id, " is not in [0, 255]"));
}

std::string resolve_model_path(const std::string& path, const std::string& model_dir) {
  if (path.empty() || fs::path(path).is_absolute() || model_dir.empty()) return path;
  return (fs::path(model_dir) / path).string();
}

std::string resolve_data_path(const std::string& path, const std::string& data_dir) {
  if (path.empty() || fs::path(path).is_absolute() || data_dir.empty()) return path;
  return (fs::path(data_dir) / path).string();
}

// ---- ground truth ----

struct GroundTruthMasks::Impl {
  perception_detail::StampedFiles masks;
  std::map<double, std::set<int>> moving;  // object ids moving at each timestamp
};

GroundTruthMasks::GroundTruthMasks(const std::string& dir) {
  auto impl = std::make_shared<Impl>();
  impl->masks = perception_detail::StampedFiles((fs::path(dir) / "gt/masks").string(), ".png",
                                                "ground-truth masks");
  const std::string objects = (fs::path(dir) / "gt/objects.txt").string();
  std::ifstream in(objects);
  if (!in) throw Error::at(objects, 0, "cannot read the ground-truth object poses");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double t, v[10];
    int id;
    is >> t >> id;
    for (double& x : v) is >> x;
    if (!is) throw Error::at(objects, n, "expected 'timestamp id tx ty tz qx qy qz qw vx vy vz'");
    const double speed = std::sqrt(v[7] * v[7] + v[8] * v[8] + v[9] * v[9]);
    auto& set = impl->moving[t];
    if (speed > 1e-3) set.insert(id);
  }
  // A turning object without linear speed: compare its orientation with the next timestamp's.
  impl_ = impl;
}

cv::Mat GroundTruthMasks::moving_mask(double t) const {
  const std::string path = impl_->masks.find(t);
  if (path.empty()) throw Error(cat("ground truth: no mask for t=", format_number(t)));
  cv::Mat ids = read_image_file(path, cv::IMREAD_UNCHANGED, "id mask");
  if (ids.type() != CV_8UC1) throw Error::at(path, 0, "not an 8-bit id mask");
  std::set<int> moving;
  auto it = impl_->moving.lower_bound(t - 5e-4);
  if (it != impl_->moving.end() && std::abs(it->first - t) <= 5e-4) moving = it->second;
  uint8_t lut[256] = {};
  for (int id : moving)
    if (id > 0 && id < 256) lut[id] = 255;
  cv::Mat out(ids.size(), CV_8UC1);
  for (int y = 0; y < ids.rows; ++y) {
    const uint8_t* s = ids.ptr<uint8_t>(y);
    uint8_t* d = out.ptr<uint8_t>(y);
    for (int x = 0; x < ids.cols; ++x) d[x] = lut[s[x]];
  }
  return out;
}

// ---- pipeline ----

namespace {
bool is_network(const std::string& type) {
  return type == "darknet" || type == "onnx";
}
// Flow fields kept to carry a result inferred on an older frame (16 frames: 0.53 s at 30 Hz,
// beyond Perception.MaxAgeS's default; 2.5 MB each at 640 x 480).
constexpr size_t kCarryFrames = 16;
}  // namespace

// The inference thread and the newest result, carried to the frame `at`.
struct Perception::Async {
  perception_detail::InferenceWorker worker;
  std::deque<std::pair<uint64_t, cv::Mat>> flows;  // frame -> its flow to the frame before
  bool valid = false;
  uint64_t at = 0;
  double t = 0;  // timestamp of the frame it was inferred on
  std::vector<Detection2D> detections;
  cv::Mat segmentation;
  Async(ObjectDetector* d, SemanticSegmenter* s, bool parallel, int nice)
      : worker(d, s, parallel, nice) {}
  const cv::Mat* flow_of(uint64_t frame) const {
    for (const auto& [f, m] : flows)
      if (f == frame) return &m;
    return nullptr;
  }
};

Perception::Perception(const PerceptionOptions& o, const PerceptionNeeds& needs)
    : opt_(o), needs_(needs) {
  if (needs.detector) {
    if (o.detector_type == "none")
      throw Error(
          "the keypoint filter needs a detector: set Perception.Detector.Type "
          "(darknet | onnx | file | sim)");
    detector_ = make_detector(o);
  }
  if (needs.segmenter) {
    if (o.segmenter_type == "none")
      throw Error(
          "the keypoint filter needs a segmenter: set Perception.Segmenter.Type "
          "(onnx | file | sim)");
    segmenter_ = make_segmenter(o);
  }
  if (needs.flow) {
    if (o.flow_type == "none")
      throw Error(
          "the keypoint filter needs dense flow: set Perception.Flow.Type "
          "(dis_ultrafast | dis_fast | dis_medium | farneback | file)");
    flow_ = make_dense_flow(o);
  }
  if (needs.ground_truth) {
    if (o.data_dir.empty())
      throw Error(
          "Filters.Type=oracle needs the ground truth of a synthetic sequence: "
          "Perception.DataDir (rgbd_slam sets it to --sequence)");
    gt_ = std::make_unique<GroundTruthMasks>(o.data_dir);
  }
  // Files and the simulator cost nothing: only networks go to the inference thread.
  const bool networks =
      (detector_ && is_network(o.detector_type)) || (segmenter_ && is_network(o.segmenter_type));
  if (o.async && networks) {
    async_ = std::make_unique<Async>(detector_.get(), segmenter_.get(), o.threaded, o.async_nice);
    if (!flow_) {
      PerceptionOptions fo = o;
      fo.flow_type = "dis_ultrafast";
      carry_flow_ = make_dense_flow(fo);
    }
  }
}

Perception::~Perception() = default;

void Perception::wait_for_inference() {
  if (async_) async_->worker.drain();
}

PerceptionResult Perception::run(const cv::Mat& bgr, const cv::Mat& gray, const cv::Mat& prev_gray,
                                 double t) {
  PerceptionResult r;
  cv::Mat flow;
  if (DenseFlow* source = flow_ ? flow_.get() : carry_flow_.get(); source && !prev_gray.empty()) {
    Stopwatch sw;
    flow = source->flow(gray, prev_gray, t);
    r.flow_ms = sw.elapsed_ms();
  }
  if (flow_) r.flow = flow;
  if (async_)
    run_async(bgr, t, flow, r);
  else if (detector_ || segmenter_)
    run_inline(bgr, t, r);
  ++frame_;
  if (gt_) r.gt_moving = gt_->moving_mask(t);
  return r;
}

void Perception::set_segment_classes(PerceptionResult& r) const {
  r.segment_classes = segmenter_->classes();
  r.segment_dynamic.assign(256, 0);
  for (int id : opt_.dynamic_class_ids) r.segment_dynamic[id] = 1;
  for (size_t c = 0; c < r.segment_classes.size() && c < 256; ++c)
    for (const auto& d : opt_.dynamic_classes)
      if (r.segment_classes[c] == d) r.segment_dynamic[c] = 1;
}

void Perception::run_inline(const cv::Mat& bgr, double t, PerceptionResult& r) {
  const bool infer = frame_ % static_cast<uint64_t>(opt_.every_nth) == 0;
  if (!infer) {  // reuse the last detections and segmentation
    r.detections = last_.detections;
    r.segmentation = last_.segmentation;
    r.segment_classes = last_.segment_classes;
    r.segment_dynamic = last_.segment_dynamic;
    r.age_s = t - last_t_;
    return;
  }
  perception_detail::InferenceResult inf =
      perception_detail::infer_frame(detector_.get(), segmenter_.get(), opt_.threaded, bgr, t);
  r.detections = std::move(inf.detections);
  r.segmentation = inf.segmentation;
  r.detector_ms = inf.detector_ms;
  r.segmenter_ms = inf.segmenter_ms;
  if (segmenter_) set_segment_classes(r);
  r.age_s = 0;
  r.fresh = true;
  last_ = r;
  last_t_ = t;
}

// The frame goes to the inference thread (replacing one still waiting there); the newest result
// that has come back is carried from its frame to this one through the flow fields of the frames
// between (a missing flow, as after a lost frame, ends it) and used while it is no older than
// Perception.MaxAgeS.
void Perception::run_async(const cv::Mat& bgr, double t, const cv::Mat& flow, PerceptionResult& r) {
  Async& a = *async_;
  a.worker.submit(frame_, t, bgr);
  a.flows.emplace_back(frame_, flow);
  while (a.flows.size() > kCarryFrames) a.flows.pop_front();
  if (auto res = a.worker.take()) {
    a.valid = true;
    a.at = res->frame;
    a.t = res->t;
    a.detections = std::move(res->detections);
    a.segmentation = std::move(res->segmentation);
    r.fresh = true;
    r.worker_ms = res->detector_ms + res->segmenter_ms;
  }
  while (a.valid && a.at < frame_) {
    const cv::Mat* f = a.flow_of(a.at + 1);
    if (!f || f->empty()) {
      a.valid = false;
      break;
    }
    a.detections = carry_detections(a.detections, *f);
    if (!a.segmentation.empty()) a.segmentation = carry_labels(a.segmentation, *f);
    ++a.at;
  }
  if (!a.valid || t - a.t > opt_.max_age_s) return;
  r.detections = a.detections;
  r.segmentation = a.segmentation;
  if (segmenter_) set_segment_classes(r);
  r.age_s = t - a.t;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Object detectors: OpenCV DNN (Darknet YOLO, ONNX YOLO-style or FastestDet-style heads) and
// per-frame boxes from a text file (the simulator writes one per sequence).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/perception/perception.h"
#include "sources.h"

namespace motionslam {
namespace {
using perception_detail::read_names;

std::vector<uint8_t> dynamic_flags(const std::vector<std::string>& classes,
                                   const std::vector<std::string>& dynamic) {
  std::vector<uint8_t> f(classes.size(), 0);
  for (size_t i = 0; i < classes.size(); ++i)
    f[i] = std::find(dynamic.begin(), dynamic.end(), classes[i]) != dynamic.end();
  return f;
}

cv::Rect clip_box(double x0, double y0, double x1, double y1, const cv::Size& size) {
  const int u0 = std::clamp(static_cast<int>(std::floor(x0)), 0, size.width - 1);
  const int v0 = std::clamp(static_cast<int>(std::floor(y0)), 0, size.height - 1);
  const int u1 = std::clamp(static_cast<int>(std::ceil(x1)), 0, size.width - 1);
  const int v1 = std::clamp(static_cast<int>(std::ceil(y1)), 0, size.height - 1);
  return {u0, v0, std::max(1, u1 - u0 + 1), std::max(1, v1 - v0 + 1)};
}

// A network through cv::dnn; decodes YOLO rows (cx cy w h obj scores...) from Darknet or ONNX,
// and FastestDet's dense head (1 x (5 + C) x H x W: obj, dx, dy, w, h, class scores).
class DnnDetector : public ObjectDetector {
 public:
  DnnDetector(const PerceptionOptions& o, bool darknet) : opt_(o) {
    const std::string model = resolve_model_path(o.detector_model, o.model_dir);
    const std::string key = "Perception.Detector.Model";
    if (o.detector_model.empty())
      throw Error(cat(key, " is empty (Perception.Detector.Type=", o.detector_type,
                      " needs a model file)"));
    if (!std::filesystem::is_regular_file(model))
      throw Error(cat(key, ": model file ", model,
                      " does not exist (relative paths resolve "
                      "against Perception.ModelDir or $MOTIONSLAM_MODELS: '",
                      o.model_dir, "')"));
    std::string cfg;
    if (darknet) {
      cfg = resolve_model_path(o.detector_config, o.model_dir);
      if (o.detector_config.empty() || !std::filesystem::is_regular_file(cfg))
        throw Error(cat("Perception.Detector.Config: Darknet cfg file '", cfg, "' does not exist"));
    }
    try {
      net_ = darknet ? cv::dnn::readNetFromDarknet(cfg, model) : cv::dnn::readNetFromONNX(model);
    } catch (const cv::Exception& e) {
      throw Error(cat(key, ": OpenCV DNN cannot load ", model, ": ", e.what()));
    }
    if (net_.empty()) throw Error(cat(key, ": OpenCV DNN cannot load ", model));
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    const std::string names = resolve_model_path(o.detector_classes, o.model_dir);
    if (o.detector_classes.empty())
      throw Error("Perception.Detector.Classes is empty (the class names file of the model)");
    classes_ = read_names(names, "Perception.Detector.Classes");
    dynamic_ = dynamic_flags(classes_, o.dynamic_classes);
    scale_ = darknet ? 1.0 / 255 : 1.0 / 255;
    swap_rb_ = darknet;  // Darknet is trained on RGB; FastestDet's ONNX takes OpenCV's BGR
    out_names_ = net_.getUnconnectedOutLayersNames();
  }

  const std::vector<std::string>& classes() const override { return classes_; }

  std::vector<Detection2D> detect(const cv::Mat& bgr, double) override {
    const int in = opt_.detector_input;
    cv::Mat blob =
        cv::dnn::blobFromImage(bgr, scale_, cv::Size(in, in), cv::Scalar(), swap_rb_, false);
    std::vector<cv::Mat> outs;
    try {
      net_.setInput(blob);
      net_.forward(outs, out_names_);
    } catch (const cv::Exception& e) {
      throw Error(cat("Perception.Detector.Model: inference failed: ", e.what()));
    }
    std::vector<cv::Rect2d> boxes;
    std::vector<float> scores;
    std::vector<int> ids;
    for (const cv::Mat& out : outs) decode(out, bgr.size(), boxes, scores, ids);
    // Class-wise non-maximum suppression.
    std::vector<Detection2D> dets;
    std::map<int, std::vector<int>> by_class;
    for (size_t i = 0; i < ids.size(); ++i) by_class[ids[i]].push_back(static_cast<int>(i));
    for (const auto& [cls, idx] : by_class) {
      std::vector<cv::Rect2d> b;
      std::vector<float> s;
      for (int i : idx) b.push_back(boxes[i]), s.push_back(scores[i]);
      std::vector<int> keep;
      cv::dnn::NMSBoxes(b, s, static_cast<float>(opt_.detector_confidence),
                        static_cast<float>(opt_.detector_nms), keep);
      for (int k : keep) {
        Detection2D d;
        d.class_id = cls;
        d.class_name = cls < static_cast<int>(classes_.size()) ? classes_[cls] : cat("class", cls);
        d.confidence = s[k];
        d.box = clip_box(b[k].x, b[k].y, b[k].x + b[k].width, b[k].y + b[k].height, bgr.size());
        d.dynamic = cls < static_cast<int>(dynamic_.size()) && dynamic_[cls];
        dets.push_back(d);
      }
    }
    return dets;
  }

 private:
  void decode(const cv::Mat& out, const cv::Size& img, std::vector<cv::Rect2d>& boxes,
              std::vector<float>& scores, std::vector<int>& ids) const {
    const float thr = static_cast<float>(opt_.detector_confidence);
    if (out.dims == 4) {  // FastestDet: 1 x (5 + C) x H x W
      const int C = out.size[1] - 5, H = out.size[2], W = out.size[3];
      if (C < 1) throw Error("Perception.Detector.Model: unsupported 4-D output layout");
      const float* p = out.ptr<float>();
      const size_t plane = static_cast<size_t>(H) * W;
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const size_t o = static_cast<size_t>(y) * W + x;
          int best = 0;
          for (int c = 1; c < C; ++c)
            if (p[(5 + c) * plane + o] > p[(5 + best) * plane + o]) best = c;
          const float obj = p[o], cls = p[(5 + best) * plane + o];
          const float score =
              std::pow(std::max(obj, 0.f), 0.6f) * std::pow(std::max(cls, 0.f), 0.4f);
          if (score < thr) continue;
          const double cx = (x + std::tanh(p[plane + o])) / W * img.width;
          const double cy = (y + std::tanh(p[2 * plane + o])) / H * img.height;
          const double w = 1.0 / (1.0 + std::exp(-p[3 * plane + o])) * img.width;
          const double h = 1.0 / (1.0 + std::exp(-p[4 * plane + o])) * img.height;
          boxes.emplace_back(cx - w / 2, cy - h / 2, w, h);
          scores.push_back(score);
          ids.push_back(best);
        }
      return;
    }
    // YOLO rows: N x (5 + C), normalised cx cy w h, objectness, class scores.
    cv::Mat rows = out.dims == 3 ? out.reshape(1, out.size[1]) : out;
    if (rows.cols < 6) throw Error("Perception.Detector.Model: unsupported output layout");
    const bool normalised = rows.rows > 0 && rows.at<float>(0, 2) <= 2.0f;
    for (int r = 0; r < rows.rows; ++r) {
      const float* row = rows.ptr<float>(r);
      cv::Point best;
      double score = 0;
      cv::minMaxLoc(cv::Mat(1, rows.cols - 5, CV_32F, const_cast<float*>(row + 5)), nullptr, &score,
                    nullptr, &best);
      if (out.dims == 3) score *= row[4];  // YOLOv5-style heads keep objectness apart
      if (score < thr) continue;
      const double sx =
          normalised ? img.width : static_cast<double>(img.width) / opt_.detector_input;
      const double sy =
          normalised ? img.height : static_cast<double>(img.height) / opt_.detector_input;
      const double w = row[2] * sx, h = row[3] * sy;
      boxes.emplace_back(row[0] * sx - w / 2, row[1] * sy - h / 2, w, h);
      scores.push_back(static_cast<float>(score));
      ids.push_back(best.x);
    }
  }

  PerceptionOptions opt_;
  cv::dnn::Net net_;
  std::vector<std::string> classes_, out_names_;
  std::vector<uint8_t> dynamic_;
  double scale_ = 1.0 / 255;
  bool swap_rb_ = true;
};

// Boxes from "timestamp class confidence u0 v0 u1 v1" lines (inclusive pixel bounds).
class FileDetector : public ObjectDetector {
 public:
  FileDetector(const std::string& path, const PerceptionOptions& o) {
    std::ifstream in(path);
    if (!in) throw Error(cat("Perception.Detector.File: cannot read detections file ", path));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream is(line);
      double t, conf, u0, v0, u1, v1;
      std::string cls;
      if (!(is >> t >> cls >> conf >> u0 >> v0 >> u1 >> v1) || u1 < u0 || v1 < v0)
        throw Error::at(path, n, "expected 'timestamp class confidence u0 v0 u1 v1'");
      auto it = std::find(classes_.begin(), classes_.end(), cls);
      if (it == classes_.end()) it = classes_.insert(classes_.end(), cls);
      Entry e{static_cast<int>(it - classes_.begin()), static_cast<float>(conf), u0, v0, u1, v1};
      by_time_[t].push_back(e);
    }
    dynamic_ = dynamic_flags(classes_, o.dynamic_classes);
    confidence_ = o.detector_confidence;
  }
  const std::vector<std::string>& classes() const override { return classes_; }
  std::vector<Detection2D> detect(const cv::Mat& bgr, double t) override {
    std::vector<Detection2D> out;
    auto it = by_time_.lower_bound(t - 5e-4);
    if (it == by_time_.end() || std::abs(it->first - t) > 5e-4) return out;
    for (const Entry& e : it->second) {
      if (e.conf < confidence_) continue;
      Detection2D d;
      d.class_id = e.cls;
      d.class_name = classes_[e.cls];
      d.confidence = e.conf;
      d.box = clip_box(e.u0, e.v0, e.u1, e.v1, bgr.size());
      d.dynamic = dynamic_[e.cls];
      out.push_back(d);
    }
    return out;
  }

 private:
  struct Entry {
    int cls;
    float conf;
    double u0, v0, u1, v1;
  };
  std::map<double, std::vector<Entry>> by_time_;
  std::vector<std::string> classes_;
  std::vector<uint8_t> dynamic_;
  double confidence_ = 0;
};

}  // namespace

std::unique_ptr<ObjectDetector> make_detector(const PerceptionOptions& o) {
  if (o.detector_type == "none") return nullptr;
  if (o.detector_type == "darknet") return std::make_unique<DnnDetector>(o, true);
  if (o.detector_type == "onnx") return std::make_unique<DnnDetector>(o, false);
  if (o.detector_type == "file") {
    if (o.detector_file.empty())
      throw Error("Perception.Detector.File is empty (Perception.Detector.Type=file needs it)");
    return std::make_unique<FileDetector>(resolve_data_path(o.detector_file, o.data_dir), o);
  }
  if (o.detector_type == "sim") {
    if (o.data_dir.empty())
      throw Error(
          "Perception.DataDir is empty: Perception.Detector.Type=sim reads the "
          "sequence's perception/detections.txt (rgbd_slam sets it to --sequence)");
    return std::make_unique<FileDetector>(
        resolve_data_path("perception/detections.txt", o.data_dir), o);
  }
  throw Error(cat("Perception.Detector.Type: unknown type '", o.detector_type, "'"));
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Semantic segmenters (OpenCV DNN ONNX; class-index PNGs from files) and dense optical flow
// (OpenCV DIS, Farneback; Middlebury .flo files).
#include <algorithm>
#include <filesystem>
#include <sstream>

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/image_file.h"
#include "motionslam/core/text.h"
#include "motionslam/io/flow_file.h"
#include "motionslam/perception/perception.h"
#include "sources.h"

namespace motionslam {
namespace {
using perception_detail::read_names;
using perception_detail::StampedFiles;

// Names file lines are "name" or "index name".
std::vector<std::string> class_names(const std::string& path, const std::string& what) {
  std::vector<std::string> names = read_names(path, what);
  for (auto& n : names) {
    std::istringstream is(n);
    std::string a, b;
    is >> a >> b;
    double idx = 0;
    if (!b.empty() && parse_number(a, idx)) n = b;
  }
  return names;
}

// DeepLab / PSPNet style: 1 x C x H x W (or 1 x H x W x C) scores; argmax per pixel.
class OnnxSegmenter : public SemanticSegmenter {
 public:
  explicit OnnxSegmenter(const PerceptionOptions& o) : opt_(o) {
    const std::string key = "Perception.Segmenter.Model";
    if (o.segmenter_model.empty())
      throw Error(cat(key, " is empty (Perception.Segmenter.Type=onnx needs a model file)"));
    const std::string model = resolve_model_path(o.segmenter_model, o.model_dir);
    if (!std::filesystem::is_regular_file(model))
      throw Error(cat(key, ": model file ", model,
                      " does not exist (relative paths resolve "
                      "against Perception.ModelDir or $MOTIONSLAM_MODELS: '",
                      o.model_dir, "')"));
    try {
      net_ = cv::dnn::readNetFromONNX(model);
    } catch (const cv::Exception& e) {
      throw Error(cat(key, ": OpenCV DNN cannot load ", model, ": ", e.what()));
    }
    if (net_.empty()) throw Error(cat(key, ": OpenCV DNN cannot load ", model));
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    if (!o.segmenter_classes.empty())
      classes_ = class_names(resolve_model_path(o.segmenter_classes, o.model_dir),
                             "Perception.Segmenter.Classes");
  }
  const std::vector<std::string>& classes() const override { return classes_; }
  cv::Mat segment(const cv::Mat& bgr, double) override {
    const int in = opt_.segmenter_input;
    const auto& m = opt_.segmenter_mean;
    cv::Mat blob = cv::dnn::blobFromImage(bgr, 1.0, cv::Size(in, in), cv::Scalar(m[0], m[1], m[2]),
                                          opt_.segmenter_swap_rb, false);
    // Per-channel scale (ImageNet std) or one scale for all channels.
    for (int c = 0; c < 3; ++c) {
      const double s = opt_.segmenter_scale[opt_.segmenter_scale.size() == 3 ? c : 0];
      cv::Mat plane(in, in, CV_32F, blob.ptr<float>(0, c));
      plane *= s;
    }
    cv::Mat out;
    try {
      net_.setInput(blob);
      out = net_.forward();
    } catch (const cv::Exception& e) {
      throw Error(cat("Perception.Segmenter.Model: inference failed: ", e.what()));
    }
    if (out.dims != 4) throw Error("Perception.Segmenter.Model: expected a 4-D score output");
    const bool nhwc = out.size[3] < out.size[1] && out.size[1] == out.size[2];
    const int C = nhwc ? out.size[3] : out.size[1];
    const int H = nhwc ? out.size[1] : out.size[2], W = nhwc ? out.size[2] : out.size[3];
    if (C > 255) throw Error("Perception.Segmenter.Model: more than 255 classes");
    cv::Mat label(H, W, CV_8UC1);
    const float* p = out.ptr<float>();
    const size_t plane = static_cast<size_t>(H) * W;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t o = static_cast<size_t>(y) * W + x;
        int best = 0;
        float bv = nhwc ? p[o * C] : p[o];
        for (int c = 1; c < C; ++c) {
          const float v = nhwc ? p[o * C + c] : p[c * plane + o];
          if (v > bv) bv = v, best = c;
        }
        label.at<uint8_t>(y, x) = static_cast<uint8_t>(best);
      }
    if (classes_.empty())
      for (int c = 0; c < C; ++c) classes_.push_back(cat("class", c));
    cv::Mat full;
    cv::resize(label, full, bgr.size(), 0, 0, cv::INTER_NEAREST);
    return full;
  }

 private:
  PerceptionOptions opt_;
  cv::dnn::Net net_;
  std::vector<std::string> classes_;
};

class FileSegmenter : public SemanticSegmenter {
 public:
  FileSegmenter(const std::string& dir, const std::string& names)
      : files_(dir, ".png", "Perception.Segmenter.Dir") {
    if (!names.empty()) classes_ = class_names(names, "Perception.Segmenter.Classes");
  }
  const std::vector<std::string>& classes() const override { return classes_; }
  cv::Mat segment(const cv::Mat& bgr, double t) override {
    const std::string path = files_.find(t);
    if (path.empty())
      throw Error(cat("Perception.Segmenter.Dir: no mask for t=", format_number(t)));
    cv::Mat m =
        read_image_file(path, cv::IMREAD_UNCHANGED, "segmentation", int64_t(bgr.cols) * bgr.rows);
    if (m.type() != CV_8UC1 || m.size() != bgr.size())
      throw Error::at(path, 0, "segmentation must be an 8-bit one-channel PNG of the image size");
    return m;
  }

 private:
  StampedFiles files_;
  std::vector<std::string> classes_;
};

class OpenCvFlow : public DenseFlow {
 public:
  explicit OpenCvFlow(const std::string& type) : farneback_(type == "farneback") {
    if (!farneback_) {
      const int preset = type == "dis_ultrafast" ? cv::DISOpticalFlow::PRESET_ULTRAFAST
                         : type == "dis_fast"    ? cv::DISOpticalFlow::PRESET_FAST
                                                 : cv::DISOpticalFlow::PRESET_MEDIUM;
      dis_ = cv::DISOpticalFlow::create(preset);
    }
  }
  cv::Mat flow(const cv::Mat& gray, const cv::Mat& prev_gray, double) override {
    cv::Mat f;
    if (farneback_)
      cv::calcOpticalFlowFarneback(gray, prev_gray, f, 0.5, 4, 15, 3, 5, 1.2, 0);
    else
      dis_->calc(gray, prev_gray, f);
    return f;
  }

 private:
  bool farneback_;
  cv::Ptr<cv::DISOpticalFlow> dis_;
};

class FileFlow : public DenseFlow {
 public:
  explicit FileFlow(const std::string& dir) : files_(dir, ".flo", "Perception.Flow.Dir") {}
  cv::Mat flow(const cv::Mat& gray, const cv::Mat&, double t) override {
    const std::string path = files_.find(t);
    if (path.empty()) throw Error(cat("Perception.Flow.Dir: no .flo for t=", format_number(t)));
    cv::Mat f = read_flo(path);
    if (f.size() != gray.size()) throw Error::at(path, 0, "flow size differs from the image's");
    return f;
  }

 private:
  StampedFiles files_;
};

}  // namespace

std::unique_ptr<SemanticSegmenter> make_segmenter(const PerceptionOptions& o) {
  const std::string& t = o.segmenter_type;
  if (t == "none") return nullptr;
  if (t == "onnx") return std::make_unique<OnnxSegmenter>(o);
  if (t == "file") {
    if (o.segmenter_dir.empty())
      throw Error("Perception.Segmenter.Dir is empty (Perception.Segmenter.Type=file needs it)");
    return std::make_unique<FileSegmenter>(
        resolve_data_path(o.segmenter_dir, o.data_dir),
        o.segmenter_classes.empty() ? "" : resolve_data_path(o.segmenter_classes, o.data_dir));
  }
  if (t == "sim") {
    if (o.data_dir.empty())
      throw Error(
          "Perception.DataDir is empty: Perception.Segmenter.Type=sim reads the "
          "sequence's perception/segmentation (rgbd_slam sets it to --sequence)");
    return std::make_unique<FileSegmenter>(resolve_data_path("perception/segmentation", o.data_dir),
                                           resolve_data_path("perception/classes.txt", o.data_dir));
  }
  throw Error(cat("Perception.Segmenter.Type: unknown type '", t, "'"));
}

std::unique_ptr<DenseFlow> make_dense_flow(const PerceptionOptions& o) {
  const std::string& t = o.flow_type;
  if (t == "none") return nullptr;
  if (t == "file") {
    if (o.flow_dir.empty())
      throw Error("Perception.Flow.Dir is empty (Perception.Flow.Type=file needs it)");
    return std::make_unique<FileFlow>(resolve_data_path(o.flow_dir, o.data_dir));
  }
  if (t == "dis_ultrafast" || t == "dis_fast" || t == "dis_medium" || t == "farneback")
    return std::make_unique<OpenCvFlow>(t);
  throw Error(cat("Perception.Flow.Type: unknown type '", t, "'"));
}

}  // namespace motionslam

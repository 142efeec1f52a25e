// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/sim/perception_sim.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/random.h"

namespace motionslam::sim {
namespace {
constexpr uint64_t kDetectStream = 0x646574656374ULL;
constexpr uint64_t kSegmentStream = 0x7365676D656EULL;
}  // namespace

std::vector<InstanceBox> instance_boxes(const cv::Mat& instances) {
  CV_Assert(instances.type() == CV_8UC1);
  std::array<InstanceBox, 256> b;
  for (int i = 0; i < 256; ++i) {
    b[i].id = i;
    b[i].u0 = b[i].v0 = std::numeric_limits<int>::max();
    b[i].u1 = b[i].v1 = -1;
  }
  for (int v = 0; v < instances.rows; ++v) {
    const uint8_t* row = instances.ptr<uint8_t>(v);
    for (int u = 0; u < instances.cols; ++u) {
      const uint8_t id = row[u];
      if (!id) continue;
      InstanceBox& x = b[id];
      x.u0 = std::min(x.u0, u);
      x.u1 = std::max(x.u1, u);
      x.v0 = std::min(x.v0, v);
      x.v1 = std::max(x.v1, v);
      ++x.visible_pixels;
    }
  }
  std::vector<InstanceBox> out;
  for (int i = 1; i < 256; ++i)
    if (b[i].visible_pixels > 0) out.push_back(b[i]);
  return out;
}

PerceptionSimulator::PerceptionSimulator(const World& world)
    : PerceptionSimulator(world, world.scenario().perception, world.scenario().seed) {}

PerceptionSimulator::PerceptionSimulator(const World& world, const PerceptionSpec& noise,
                                         uint64_t seed)
    : noise_(noise), seed_(seed) {
  classes_.push_back("background");
  class_of_id_.push_back(0);
  for (const auto& o : world.scenario().objects) {
    auto it = std::find(classes_.begin(), classes_.end(), o.class_name);
    if (it == classes_.end()) {
      classes_.push_back(o.class_name);
      it = classes_.end() - 1;
    }
    class_of_id_.push_back(static_cast<int>(it - classes_.begin()));
  }
}

std::vector<Detection> PerceptionSimulator::detect(const std::vector<InstanceBox>& boxes, int width,
                                                   int height, uint64_t stream) const {
  Rng rng = Rng::for_stream(seed_ ^ kDetectStream, stream);
  std::vector<Detection> out;
  auto clip = [&](Detection& d) {
    d.u0 = std::clamp(d.u0, 0, width - 1);
    d.u1 = std::clamp(d.u1, 0, width - 1);
    d.v0 = std::clamp(d.v0, 0, height - 1);
    d.v1 = std::clamp(d.v1, 0, height - 1);
    if (d.u0 > d.u1) std::swap(d.u0, d.u1);
    if (d.v0 > d.v1) std::swap(d.v0, d.v1);
  };
  for (const auto& b : boxes) {
    // Draw every number for every instance, so that one instance's noise does not shift another's.
    const bool miss = rng.bernoulli(noise_.miss_prob);
    double j[4];
    for (double& x : j) x = rng.normal() * noise_.box_jitter_px;
    const double conf = rng.uniform(noise_.confidence_min, noise_.confidence_max);
    if (miss || b.visible_pixels < noise_.min_visible_px) continue;
    Detection d;
    d.id = b.id;
    d.class_index = class_of(b.id);
    d.class_name = classes_[d.class_index];
    d.confidence = conf;
    d.u0 = static_cast<int>(std::lround(b.u0 + j[0]));
    d.v0 = static_cast<int>(std::lround(b.v0 + j[1]));
    d.u1 = static_cast<int>(std::lround(b.u1 + j[2]));
    d.v1 = static_cast<int>(std::lround(b.v1 + j[3]));
    clip(d);
    out.push_back(d);
  }
  if (classes_.size() > 1 && noise_.false_positives_per_frame > 0) {
    const double lambda = noise_.false_positives_per_frame;
    const int n =
        static_cast<int>(std::floor(lambda)) + (rng.bernoulli(lambda - std::floor(lambda)) ? 1 : 0);
    for (int i = 0; i < n; ++i) {
      Detection d;
      d.class_index = 1 + static_cast<int>(rng.uniform_int(classes_.size() - 1));
      d.class_name = classes_[d.class_index];
      d.confidence =
          rng.uniform(noise_.confidence_min, 0.5 * (noise_.confidence_min + noise_.confidence_max));
      const double w = rng.uniform(20, 0.4 * width), h = rng.uniform(20, 0.6 * height);
      d.u0 = static_cast<int>(rng.uniform(0, width - w));
      d.v0 = static_cast<int>(rng.uniform(0, height - h));
      d.u1 = d.u0 + static_cast<int>(w);
      d.v1 = d.v0 + static_cast<int>(h);
      clip(d);
      out.push_back(d);
    }
  }
  return out;
}

cv::Mat PerceptionSimulator::segment(const cv::Mat& instances,
                                     const std::vector<InstanceBox>& boxes, uint64_t stream) const {
  CV_Assert(instances.type() == CV_8UC1);
  Rng rng = Rng::for_stream(seed_ ^ kSegmentStream, stream);
  cv::Mat seg = cv::Mat::zeros(instances.size(), CV_8UC1);
  const int k = noise_.contour_px;
  const cv::Mat kernel =
      k == 0 ? cv::Mat()
             : cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                         cv::Size(2 * std::abs(k) + 1, 2 * std::abs(k) + 1));
  for (const auto& b : boxes) {
    if (rng.bernoulli(noise_.segmentation_miss_prob)) continue;
    const int m = std::abs(k) + 1;
    const cv::Rect roi =
        cv::Rect(b.u0 - m, b.v0 - m, b.u1 - b.u0 + 1 + 2 * m, b.v1 - b.v0 + 1 + 2 * m) &
        cv::Rect(0, 0, instances.cols, instances.rows);
    cv::Mat mask = instances(roi) == b.id;
    if (k > 0) cv::erode(mask, mask, kernel);
    if (k < 0) cv::dilate(mask, mask, kernel);
    cv::Mat dst = seg(roi);
    const auto cls = static_cast<uint8_t>(class_of(b.id));
    for (int v = 0; v < roi.height; ++v) {
      const uint8_t* mr = mask.ptr<uint8_t>(v);
      uint8_t* dr = dst.ptr<uint8_t>(v);
      for (int u = 0; u < roi.width; ++u)
        if (mr[u] && !dr[u]) dr[u] = cls;
    }
  }
  return seg;
}

}  // namespace motionslam::sim

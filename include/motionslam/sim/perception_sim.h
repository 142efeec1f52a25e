// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Ground-truth boxes of instance masks, and a simulated detector and semantic segmenter: the
/// truth plus configurable noise (missed detections, jittered boxes, false positives, masks that
/// miss the object's contour by k pixels), so that keypoint filters can be tested without a
/// network. Pixel coordinates: u right, v down, inclusive bounds.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"

namespace motionslam::sim {

/// The tight box of one instance's visible pixels.
struct InstanceBox {
  int id = 0;                          ///< object id (1..N)
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;  ///< inclusive pixel bounds
  int visible_pixels = 0;
};

/// Boxes of every instance with at least one pixel in `instances` (CV_8UC1), in id order.
std::vector<InstanceBox> instance_boxes(const cv::Mat& instances);

/// One simulated detection.
struct Detection {
  std::string class_name;
  int class_index = 0;                 ///< index in PerceptionSimulator::classes()
  double confidence = 0;               ///< in [0, 1]
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;  ///< inclusive pixel bounds, inside the image
  int id = 0;                          ///< object id it came from, 0 for a false positive
};

class PerceptionSimulator {
 public:
  /// Classes and noise from the world's scenario (perception section and seed).
  explicit PerceptionSimulator(const World& world);
  PerceptionSimulator(const World& world, const PerceptionSpec& noise, uint64_t seed);

  /// Class names: index 0 is "background", then each class of the world's objects once, in the
  /// order of the first object that has it.
  const std::vector<std::string>& classes() const { return classes_; }
  /// Class index of object `id` (1..N).
  int class_of(int id) const { return class_of_id_.at(static_cast<size_t>(id)); }

  /// Detector output for one frame. Noise comes from stream `stream` (the frame index).
  std::vector<Detection> detect(const std::vector<InstanceBox>& boxes, int width, int height,
                                uint64_t stream) const;
  /// Semantic segmentation (CV_8UC1 class index per pixel): each instance's mask shrunk by
  /// contour_px (grown when negative), some instances left out (segmentation_miss_prob).
  cv::Mat segment(const cv::Mat& instances, const std::vector<InstanceBox>& boxes,
                  uint64_t stream) const;

 private:
  PerceptionSpec noise_;
  uint64_t seed_;
  std::vector<std::string> classes_;
  std::vector<int> class_of_id_;  // [0] unused
};

}  // namespace motionslam::sim

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Pieces shared by the filters: the geometric tests and the object vote.
#pragma once

#include <vector>

#include "motionslam/filter/keypoint_filter.h"

namespace motionslam::filter_detail {

/// Keypoint pixel rounded into the image (column, row).
inline cv::Point pixel_of(const cv::KeyPoint& k, const cv::Size& s) {
  return {std::clamp(static_cast<int>(std::lround(k.pt.x)), 0, s.width - 1),
          std::clamp(static_cast<int>(std::lround(k.pt.y)), 0, s.height - 1)};
}

/// For each keypoint: 1 when it lies in the bbox_reduction region of some dynamic box.
std::vector<uint8_t> reduced_box_hits(const FilterInput& in, int threshold_px,
                                      std::vector<int>* box_of = nullptr);

/// Geometric test results: per keypoint 1 = moves, 0 = static, -1 = no evidence.
struct GeometricResult {
  std::vector<int8_t> moves;
  std::vector<float> score;  ///< residual over the threshold (moves: > 1)
};

/// flow_rigid: needs seen->flow and depth.
class RigidFlowTest {
 public:
  explicit RigidFlowTest(const FilterOptions& o) : o_(o) {}
  GeometricResult run(const FilterInput& in) const;

 private:
  FilterOptions o_;
};

/// epipolar: LK from this frame to the previous, F by RANSAC, point-to-line distance.
class EpipolarTest {
 public:
  explicit EpipolarTest(const FilterOptions& o) : o_(o) {}
  GeometricResult run(const FilterInput& in);

 private:
  FilterOptions o_;
  std::vector<cv::Mat> prev_pyramid_;
  cv::Mat prev_gray_ref_;
  uint64_t calls_ = 0;  // RANSAC sub-stream of System.Seed
};

/// Object vote: regions are the dynamic detection boxes (reduced to the segmentation when there
/// is one) and the connected segments of every non-background class. A region with at least
/// `min_points` moving keypoints that are at least `fraction` of its keypoints with evidence
/// gets all its keypoints marked `ObjectVote`.
void object_vote(const FilterInput& in, const GeometricResult& g, const FilterOptions& o,
                 FilterVerdicts& out);

}  // namespace motionslam::filter_detail

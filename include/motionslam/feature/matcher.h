// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Descriptor matching for tracking. Projection search: each query (a map point projected into the
/// current frame, with its descriptor, predicted pyramid level and the orientation it had where it
/// was last seen) is matched to the best keypoint in a level-scaled window, with absolute distance
/// thresholds and a ratio test. A rotation-consistency histogram (30 bins of the orientation
/// change, ORB-SLAM's rule: keep the three dominant bins) then rejects matches whose rotation
/// disagrees with the rest: those are the frame's **rotation outliers**, reported, not erased.

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/feature/keypoint_grid.h"

namespace motionslam {

/// Hamming distance thresholds of ORB-SLAM: 50 (strict) and 100 (lax) of 256 bits.
constexpr int kOrbThLow = 50;
constexpr int kOrbThHigh = 100;

struct ProjectionQuery {
  cv::Point2f uv;                       ///< predicted position, level-0 undistorted pixels
  int level = 0;                        ///< predicted pyramid level
  const uint8_t* descriptor = nullptr;  ///< 32 bytes
  float ref_angle = -1.0f;    ///< orientation (deg) where last matched; < 0: no rotation check
  float radius_scale = 1.0f;  ///< extra window factor (e.g. larger right after relocalisation)
  /// Candidate level range; both >= 0 replace level +- level_slack (e.g. a camera moving
  /// forward sees points at the same or a finer level).
  int min_level = -1, max_level = -1;
};

struct ProjectionMatchOptions {
  float radius_px = 7.0f;  ///< window half-size at level 0; scaled by scale_factor^level
  int level_slack = 1;     ///< candidates may be up to this many levels from the predicted one
  int max_distance = kOrbThHigh;  ///< accept a match only at or below this Hamming distance
  float ratio = 0.9f;             ///< best < ratio * second best, unless both lie on the same level
  bool check_orientation = true;
  int histogram_bins = 30;
  /// Each keypoint is matched at most once: the query with the lower distance keeps it.
  bool unique_keypoints = true;
  void validate() const;
};

struct ProjectionMatchResult {
  std::vector<int> keypoint;  ///< per query: matched keypoint index, or -1
  std::vector<int> distance;  ///< per query: Hamming distance of the match (or -1)
  std::vector<int>
      rotation_outliers;  ///< queries matched by descriptor but rejected by the histogram
  std::vector<int> rotation_outlier_keypoints;  ///< the keypoint each of them had matched
  int matches = 0;                              ///< queries with a keypoint after all checks
};

/// The three dominant bins of an orientation-change histogram, ORB-SLAM's rule: the 2nd and 3rd
/// count only when they hold at least 10 % of the largest. Returns bin indices (-1 if absent).
std::array<int, 3> dominant_rotation_bins(const std::vector<std::vector<int>>& histogram);

/// Orientation change `to - from` (deg) as a histogram bin in [0, bins).
int rotation_bin(float from_deg, float to_deg, int bins);

/// Projection search of `queries` against a frame's keypoints (grid over undistorted positions,
/// their angles, levels and descriptors). `scale_factors[l]` is the pyramid scale of level l.
/// `usable` (optional, one entry per keypoint): keypoints with 0 are never matched (e.g. already
/// matched, or marked dynamic by a keypoint filter).
ProjectionMatchResult match_by_projection(const std::vector<ProjectionQuery>& queries,
                                          const KeypointGrid& grid,
                                          const std::vector<cv::KeyPoint>& keypoints,
                                          const cv::Mat& descriptors,
                                          const std::vector<double>& scale_factors,
                                          const ProjectionMatchOptions& opt = {},
                                          const std::vector<uint8_t>* usable = nullptr);

struct DescriptorMatchOptions {
  int max_distance = kOrbThLow;  ///< accept only at or below this Hamming distance
  float ratio = 0.75f;           ///< best < ratio * second best
  bool check_orientation = true;
  int histogram_bins = 30;
  void validate() const;
};

/// Matching without a pose (reference-keyframe tracking, relocalisation): brute force over the
/// train descriptors for each query row, a ratio test, one query per train row (the closer one
/// wins), then the rotation-consistency histogram. Rows whose mask entry is 0 take no part
/// (masks optional). Result indexed by query row; rotation outliers are query rows.
ProjectionMatchResult match_descriptors(const cv::Mat& query,
                                        const std::vector<cv::KeyPoint>& query_kps,
                                        const std::vector<uint8_t>* query_mask,
                                        const cv::Mat& train,
                                        const std::vector<cv::KeyPoint>& train_kps,
                                        const std::vector<uint8_t>* train_mask,
                                        const DescriptorMatchOptions& opt = {});

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Private to the tracking module: connected groups of keypoints that are near in the image and
/// at a similar depth (the moving-foreground test's candidates).

#include <vector>

#include <opencv2/core/types.hpp>

namespace motionslam::tracking_detail {

/// Groups of indices into `uv` / `depth_m`: two keypoints are linked when they are at most
/// `radius_px` apart in the image and their depths differ by at most `depth_step` times the
/// nearer one; a group is a connected set. Every depth must be > 0. Groups are ordered by their
/// smallest index, and each lists its indices in increasing order (deterministic).
std::vector<std::vector<int>> image_depth_clusters(const std::vector<cv::Point2f>& uv,
                                                   const std::vector<float>& depth_m,
                                                   float radius_px, float depth_step);

}  // namespace motionslam::tracking_detail

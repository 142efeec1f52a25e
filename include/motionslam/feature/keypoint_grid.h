// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A uniform grid over (undistorted) keypoint positions for fast "keypoints near (u, v)" queries,
/// as projection search needs. Coordinates in level-0 pixels.

#include <vector>

#include <opencv2/core.hpp>

namespace motionslam {

class KeypointGrid {
 public:
  KeypointGrid() = default;
  /// Bins `points` (with the pyramid level of each) into cells of about `cell_px` pixels over
  /// [x0, x1) x [y0, y1). Points outside are kept in no cell.
  KeypointGrid(const std::vector<cv::Point2f>& points, const std::vector<int>& levels, float x0,
               float y0, float x1, float y1, float cell_px = 10.0f);

  /// Indices of points within `radius` (a square window, as ORB-SLAM) of (u, v) whose level is in
  /// [min_level, max_level] (max_level < 0: no upper bound). Ascending index order.
  std::vector<int> in_area(float u, float v, float radius, int min_level = 0,
                           int max_level = -1) const;
  /// The same into a caller's buffer (cleared first), for loops that query many times.
  void in_area(float u, float v, float radius, int min_level, int max_level,
               std::vector<int>& out) const;

  size_t size() const { return points_.size(); }

 private:
  std::vector<cv::Point2f> points_;
  std::vector<int> levels_;
  float x0_ = 0, y0_ = 0, inv_cell_w_ = 1, inv_cell_h_ = 1;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<int>> cells_;
};

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/feature/keypoint_grid.h"

#include <algorithm>
#include <cmath>

namespace motionslam {
namespace {
constexpr int kMaxCells = 1024;  // a side: 8192 px at 8 px a cell

// The cell index of an image coordinate, in double and clamped to [-1, n] before the cast: a
// coordinate far outside the image (a keypoint from a crafted map file, a projection of a point
// almost in the camera plane) must not overflow int. Non-finite values give -1 (outside).
int cell_of(float coordinate, float origin, float inv_cell, int n) {
  const double c = std::floor((double(coordinate) - double(origin)) * double(inv_cell));
  if (!(c >= -1.0)) return -1;
  return c > double(n) ? n : static_cast<int>(c);
}
}  // namespace

KeypointGrid::KeypointGrid(const std::vector<cv::Point2f>& points, const std::vector<int>& levels,
                           float x0, float y0, float x1, float y1, float cell_px)
    : points_(points), levels_(levels), x0_(x0), y0_(y0) {
  // In double and capped: bounds come from a camera (or a checked map file), but a grid is
  // never more than kMaxCells cells a side whatever they are.
  const auto cells = [cell_px](float a, float b) {
    const double n = std::ceil((double(b) - double(a)) / double(cell_px));
    return n >= 1 ? static_cast<int>(std::min(n, double(kMaxCells))) : 1;
  };
  cols_ = cells(x0, x1);
  rows_ = cells(y0, y1);
  inv_cell_w_ = cols_ / std::max(1e-6f, x1 - x0);
  inv_cell_h_ = rows_ / std::max(1e-6f, y1 - y0);
  cells_.assign(static_cast<size_t>(cols_ * rows_), {});
  for (int i = 0; i < static_cast<int>(points_.size()); ++i) {
    const int c = cell_of(points_[i].x, x0_, inv_cell_w_, cols_);
    const int r = cell_of(points_[i].y, y0_, inv_cell_h_, rows_);
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) continue;
    cells_[r * cols_ + c].push_back(i);
  }
}

std::vector<int> KeypointGrid::in_area(float u, float v, float radius, int min_level,
                                       int max_level) const {
  std::vector<int> out;
  in_area(u, v, radius, min_level, max_level, out);
  return out;
}

void KeypointGrid::in_area(float u, float v, float radius, int min_level, int max_level,
                           std::vector<int>& out) const {
  out.clear();
  if (cells_.empty() || !std::isfinite(u) || !std::isfinite(v) || !(radius >= 0)) return;
  const int c0 = std::max(0, cell_of(u - radius, x0_, inv_cell_w_, cols_));
  const int c1 = std::min(cols_ - 1, cell_of(u + radius, x0_, inv_cell_w_, cols_));
  const int r0 = std::max(0, cell_of(v - radius, y0_, inv_cell_h_, rows_));
  const int r1 = std::min(rows_ - 1, cell_of(v + radius, y0_, inv_cell_h_, rows_));
  if (c0 > c1 || r0 > r1) return;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
      for (int i : cells_[r * cols_ + c]) {
        const int level = levels_[i];
        if (level < min_level || (max_level >= 0 && level > max_level)) continue;
        if (std::abs(points_[i].x - u) <= radius && std::abs(points_[i].y - v) <= radius)
          out.push_back(i);
      }
  std::sort(out.begin(), out.end());
}

}  // namespace motionslam

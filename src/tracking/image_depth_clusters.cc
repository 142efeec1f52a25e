// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "image_depth_clusters.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

#include "motionslam/core/error.h"

namespace motionslam::tracking_detail {

namespace {

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the smallest index
  }
};

bool linked(const std::vector<cv::Point2f>& uv, const std::vector<float>& depth_m, int i, int j,
            float r2, float depth_step) {
  const float du = uv[j].x - uv[i].x, dv = uv[j].y - uv[i].y;
  if (du * du + dv * dv > r2) return false;
  return std::abs(depth_m[i] - depth_m[j]) <= depth_step * std::min(depth_m[i], depth_m[j]);
}

// The sets as lists of members in ascending order, ordered by their smallest member (the root).
std::vector<std::vector<int>> groups_by_root(DisjointSets& sets, int n) {
  std::vector<int> slot(n, -1);
  std::vector<std::vector<int>> out;
  for (int i = 0; i < n; ++i) {
    const int r = sets.find(i);
    if (slot[r] < 0) slot[r] = static_cast<int>(out.size()), out.emplace_back();
    out[slot[r]].push_back(i);
  }
  return out;
}

// The same clustering over an ordered map of the occupied cells, for points spread too far for
// a dense grid.
std::vector<std::vector<int>> image_depth_clusters_sparse(const std::vector<cv::Point2f>& uv,
                                                          const std::vector<float>& depth_m,
                                                          float radius_px, float depth_step) {
  const int n = static_cast<int>(uv.size());
  std::map<std::pair<long, long>, std::vector<int>> grid;
  auto cell = [&](int i) {
    return std::make_pair(static_cast<long>(std::floor(double(uv[i].x) / radius_px)),
                          static_cast<long>(std::floor(double(uv[i].y) / radius_px)));
  };
  for (int i = 0; i < n; ++i) grid[cell(i)].push_back(i);
  DisjointSets sets(uv.size());
  const float r2 = radius_px * radius_px;
  for (int i = 0; i < n; ++i) {
    const auto [x, y] = cell(i);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find({x + dx, y + dy});
        if (it == grid.end()) continue;
        for (int j : it->second)
          if (j > i && linked(uv, depth_m, i, j, r2, depth_step)) sets.join(i, j);
      }
  }
  return groups_by_root(sets, n);
}

}  // namespace

std::vector<std::vector<int>> image_depth_clusters(const std::vector<cv::Point2f>& uv,
                                                   const std::vector<float>& depth_m,
                                                   float radius_px, float depth_step) {
  if (uv.size() != depth_m.size()) throw Error("image_depth_clusters: sizes differ");
  if (!(radius_px > 0) || !(depth_step >= 0)) throw Error("image_depth_clusters: bad radius");
  const int n = static_cast<int>(uv.size());
  if (n == 0) return {};
  // Grid cells of the linking radius: neighbours are in the 3x3 cells around a point. The cells
  // are a dense array over the points' extent, the points listed cell by cell (a counting sort).
  std::vector<int> cx(n), cy(n);
  for (int i = 0; i < n; ++i) {
    // Clamped far outside any image, so that the extent stays small whatever the input.
    cx[i] = static_cast<int>(std::clamp(std::floor(uv[i].x / radius_px), -1e5f, 1e5f));
    cy[i] = static_cast<int>(std::clamp(std::floor(uv[i].y / radius_px), -1e5f, 1e5f));
  }
  const auto [x_lo, x_hi] = std::minmax_element(cx.begin(), cx.end());
  const auto [y_lo, y_hi] = std::minmax_element(cy.begin(), cy.end());
  const int x0 = *x_lo, y0 = *y_lo;
  const long w = *x_hi - x0 + 1, h = *y_hi - y0 + 1;
  if (w * h > 4L * n + 4096) {
    // Scattered far apart (not an image's keypoints): an ordered map of the occupied cells.
    return image_depth_clusters_sparse(uv, depth_m, radius_px, depth_step);
  }
  std::vector<int> start(static_cast<size_t>(w * h) + 1, 0), order(n);
  const auto cell_index = [&](int x, int y) {
    return static_cast<size_t>((y - y0) * w + (x - x0));
  };
  for (int i = 0; i < n; ++i) ++start[cell_index(cx[i], cy[i]) + 1];
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < n; ++i) order[fill[cell_index(cx[i], cy[i])]++] = i;
  }
  DisjointSets sets(uv.size());
  const float r2 = radius_px * radius_px;
  for (int i = 0; i < n; ++i) {
    // Each pair of neighbouring cells once: the point's own cell (later points only) and the
    // four cells after it (right, and the row below); the sets do not depend on the order.
    static const int kForward[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (const auto& [dx, dy] : kForward) {
      const int x = cx[i] + dx, y = cy[i] + dy;
      if (x < x0 || x >= x0 + w || y >= y0 + h) continue;
      const size_t c = cell_index(x, y);
      for (int k = start[c]; k < start[c + 1]; ++k) {
        const int j = order[k];
        if ((dx == 0 && dy == 0 && j <= i) || !linked(uv, depth_m, i, j, r2, depth_step)) continue;
        sets.join(i, j);
      }
    }
  }
  return groups_by_root(sets, n);
}

}  // namespace motionslam::tracking_detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "image_depth_clusters.h"

#include <algorithm>
#include <cmath>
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

}  // namespace

std::vector<std::vector<int>> image_depth_clusters(const std::vector<cv::Point2f>& uv,
                                                   const std::vector<float>& depth_m,
                                                   float radius_px, float depth_step) {
  if (uv.size() != depth_m.size()) throw Error("image_depth_clusters: sizes differ");
  if (!(radius_px > 0) || !(depth_step >= 0)) throw Error("image_depth_clusters: bad radius");
  const int n = static_cast<int>(uv.size());
  if (n == 0) return {};
  // Grid cells of the linking radius: neighbours are in the 3x3 cells around a point. The points
  // are sorted cell by cell and a cell's points found by binary search, so that points however
  // far apart cost no more than near ones (the cell index is clamped, which keeps neighbours
  // neighbours: the linking test itself is exact).
  struct Entry {
    int y, x, i;
  };
  const auto cell_of = [&](float c) {
    return static_cast<int>(std::clamp(std::floor(double(c) / radius_px), -1e9, 1e9));
  };
  std::vector<Entry> cells(n);
  for (int i = 0; i < n; ++i) cells[i] = {cell_of(uv[i].y), cell_of(uv[i].x), i};
  const auto before = [](const Entry& a, const Entry& b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
  };
  std::sort(cells.begin(), cells.end(), before);
  DisjointSets sets(uv.size());
  const float r2 = radius_px * radius_px;
  for (const Entry& own : cells) {
    // Each pair of neighbouring cells once: the point's own cell (later points only) and the
    // four cells after it (right, and the row below); the sets do not depend on the order.
    static const int kForward[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    const int i = own.i;
    for (const auto& [dx, dy] : kForward) {
      const auto [first, last] =
          std::equal_range(cells.begin(), cells.end(), Entry{own.y + dy, own.x + dx, 0}, before);
      for (auto it = first; it != last; ++it) {
        const int j = it->i;
        if ((dx == 0 && dy == 0 && j <= i) || !linked(uv, depth_m, i, j, r2, depth_step)) continue;
        sets.join(i, j);
      }
    }
  }
  return groups_by_root(sets, n);
}

}  // namespace motionslam::tracking_detail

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

}  // namespace

std::vector<std::vector<int>> image_depth_clusters(const std::vector<cv::Point2f>& uv,
                                                   const std::vector<float>& depth_m,
                                                   float radius_px, float depth_step) {
  if (uv.size() != depth_m.size()) throw Error("image_depth_clusters: sizes differ");
  if (!(radius_px > 0) || !(depth_step >= 0)) throw Error("image_depth_clusters: bad radius");
  const int n = static_cast<int>(uv.size());
  // Grid cells of the linking radius: neighbours are in the 3x3 cells around a point.
  std::map<std::pair<int, int>, std::vector<int>> grid;
  auto cell = [&](int i) {
    return std::make_pair(static_cast<int>(std::floor(uv[i].x / radius_px)),
                          static_cast<int>(std::floor(uv[i].y / radius_px)));
  };
  for (int i = 0; i < n; ++i) grid[cell(i)].push_back(i);
  DisjointSets sets(uv.size());
  const float r2 = radius_px * radius_px;
  for (int i = 0; i < n; ++i) {
    const auto [cx, cy] = cell(i);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find({cx + dx, cy + dy});
        if (it == grid.end()) continue;
        for (int j : it->second) {
          if (j <= i) continue;
          const float du = uv[j].x - uv[i].x, dv = uv[j].y - uv[i].y;
          if (du * du + dv * dv > r2) continue;
          if (std::abs(depth_m[i] - depth_m[j]) > depth_step * std::min(depth_m[i], depth_m[j]))
            continue;
          sets.join(i, j);
        }
      }
  }
  std::map<int, std::vector<int>> by_root;
  for (int i = 0; i < n; ++i) by_root[sets.find(i)].push_back(i);
  std::vector<std::vector<int>> out;
  out.reserve(by_root.size());
  for (auto& [root, members] : by_root) out.push_back(std::move(members));
  return out;
}

}  // namespace motionslam::tracking_detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include <algorithm>
#include <utility>

#include "motionslam/plane/plane_segmenter.h"

namespace motionslam {

ObstacleResult find_obstacles(const std::vector<Eigen::Vector3f>& points,
                              const PlaneSegmentation& seg, const Eigen::Isometry3f& T_wr,
                              const ObstacleOptions& o) {
  o.validate();
  std::vector<uint8_t> skip(points.size(), 0);  // ground points, and plane points when asked
  for (const Plane& p : seg.planes) {
    if (p.label != PlaneLabel::Ground && o.count_plane_points) continue;
    for (int i : p.inliers)
      if (i >= 0 && static_cast<size_t>(i) < points.size()) skip[i] = 1;
  }
  const Eigen::Isometry3f T_rw = T_wr.inverse();
  std::vector<std::pair<float, int>> inside;
  for (size_t i = 0; i < points.size(); ++i) {
    if (skip[i] || !points[i].allFinite()) continue;
    const Eigen::Vector3f r = T_rw * points[i];
    if (r.x() >= o.min_range_m && r.x() <= o.length_m && std::abs(r.y()) <= o.half_width_m &&
        r.z() >= o.min_height_m && r.z() <= o.max_height_m)
      inside.emplace_back(r.x(), static_cast<int>(i));
  }
  std::sort(inside.begin(), inside.end());
  ObstacleResult out;
  out.points.reserve(inside.size());
  for (const auto& [x, i] : inside) out.points.push_back(i);
  if (!inside.empty()) out.nearest_m = inside.front().first;
  out.blocked = static_cast<int>(inside.size()) >= o.min_points;
  return out;
}

}  // namespace motionslam

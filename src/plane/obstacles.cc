// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "motionslam/plane/obstacle_ahead.h"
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

Eigen::Isometry3f robot_pose_from_camera(const SE3& T_wc, double height_m) {
  // Robot axes in the camera frame: x forward = z, y left = -x, z up = -y; origin on the
  // ground, height_m below the camera (+y is down).
  Eigen::Matrix3d R_cr;
  R_cr << 0, -1, 0,  //
      0, 0, -1,      //
      1, 0, 0;
  Eigen::Isometry3d T_cr = Eigen::Isometry3d::Identity();
  T_cr.linear() = R_cr;
  T_cr.translation() = Eigen::Vector3d(0, height_m, 0);
  Eigen::Isometry3d T_wc_d = Eigen::Isometry3d::Identity();
  T_wc_d.linear() = T_wc.rotation_matrix();
  T_wc_d.translation() = T_wc.translation();
  return (T_wc_d * T_cr).cast<float>();
}

bool obstacle_ahead(const ObstacleAheadInput& in, const ObstacleAheadOptions& o) {
  if (!in.points || !in.segmentation) return false;
  const Eigen::Isometry3f T_wr = robot_pose_from_camera(in.T_wc, o.camera_height_m);
  const ObstacleResult r = find_obstacles(*in.points, *in.segmentation, T_wr, o.corridor);
  if (!r.blocked) return false;
  // Leave out the points near a mobile object, compared in the robot's ground plane (an object's
  // position is the median of its points, up on its body; its feet are as near horizontally).
  const Eigen::Isometry3f T_rw = T_wr.inverse();
  std::vector<Eigen::Vector2f> objects;
  for (const Vec3& w : in.mobile_w) {
    const Eigen::Vector3f p = T_rw * w.cast<float>();
    objects.emplace_back(p.x(), p.y());
  }
  const float r2 = float(o.mobile_clearance_m * o.mobile_clearance_m);
  // Whether the current depth image confirms the point: false when it sees through it (nothing at
  // or in front of it: map points left where a person stood), when it has no reading around the
  // point's pixel (a hole: in the camera loop, the floor 0.8-1 m ahead of the low camera, seen at
  // a grazing angle, read no depth, and floor points the mapper triangulated 7 cm too high there
  // held the robot back while the person walked away), and when the point lies outside the
  // view or nearer than 0.1 m (points the robot is about to pass under or beside; the camera
  // 0.2 m up sees the corridor's bottom only from about 0.3 m on). A real obstacle comes into
  // the corridor while still in view, at up to its length, and holds the robot there.
  const PinholeRgbd& cam = in.camera;
  const cv::Mat& depth = in.depth;
  const SE3 T_cw = in.T_wc.inverse();
  const auto confirmed = [&](const Eigen::Vector3f& pw) {
    if (depth.empty() || depth.type() != CV_16UC1) return true;  // nothing to check against
    const Vec3 pc = T_cw * pw.cast<double>();
    if (!(pc.z() > 0.1)) return false;
    const int u = static_cast<int>(std::lround(cam.fx * pc.x() / pc.z() + cam.cx));
    const int v = static_cast<int>(std::lround(cam.fy * pc.y() / pc.z() + cam.cy));
    if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) return false;
    double nearest = std::numeric_limits<double>::infinity();
    for (int dv = -2; dv <= 2; ++dv)
      for (int du = -2; du <= 2; ++du) {
        const int y = std::clamp(v + dv, 0, depth.rows - 1),
                  x = std::clamp(u + du, 0, depth.cols - 1);
        const uint16_t d = depth.at<uint16_t>(y, x);
        if (d > 0) nearest = std::min(nearest, d / cam.depth_factor);
      }
    // No reading at all: unconfirmed where the camera could have read one; nearer than its
    // range, the point counts (a depth camera reads nothing that close to it).
    if (!std::isfinite(nearest)) return pc.z() < o.depth_min_m;
    return nearest <= pc.z() * 1.05 + 0.15;
  };
  int left = 0;
  for (int i : r.points) {
    const Eigen::Vector3f& pw = (*in.points)[size_t(i)];
    const Eigen::Vector3f p = T_rw * pw;
    // Beyond the followed target (less the clearance) is where the robot does not go: it stops
    // at its following distance. Without this a person standing in the corridor, or a wall just
    // behind them, would hold the robot back.
    if (p.x() > in.target_x_m - o.mobile_clearance_m) continue;
    bool near = false;
    if (o.mobile_clearance_m > 0)
      for (const Eigen::Vector2f& q : objects) near = near || (p.head<2>() - q).squaredNorm() < r2;
    if (near || !confirmed(pw)) continue;
    if (++left >= o.corridor.min_points) return true;
  }
  return false;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Small helpers shared by the sim tests: hand-built scenarios and analytic ray casting.

#include <cmath>
#include <limits>
#include <string>

#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"
#include "test_support.h"

namespace motionslam::sim::testing {

/// An empty room (no furniture, no objects), a still camera at `pos` looking along +x, exact
/// depth, no dropout, no perception noise.
inline Scenario empty_room(const Vec3& pos = Vec3(-1.5, 0.0, 1.4),
                           const Vec3& look = Vec3(3, 0, 1.4)) {
  Scenario s;
  s.name = "test";
  s.frames = 5;
  s.room.furniture = "none";
  s.camera_path.type = "still";
  s.camera_path.position = pos;
  s.camera_path.look_at = look;
  s.sensor.depth_noise = 0;
  s.sensor.edge_dropout = 0;
  s.perception.miss_prob = 0;
  s.perception.box_jitter_px = 0;
  s.perception.segmentation_miss_prob = 0;
  s.perception.contour_px = 0;
  return s;
}

/// A static box object standing on the floor.
inline ObjectSpec static_box(const Vec3& bottom_center, const Vec3& size, double yaw_deg = 0) {
  ObjectSpec o;
  o.kind = "box";
  o.class_name = "box";
  o.motion = "static";
  o.position = bottom_center;
  o.size = size;
  o.yaw_deg = yaw_deg;
  return o;
}

/// Distance along the unit ray (origin o, direction d) to the first hit of the oriented box
/// (pose T_wb, extents `size`, origin at the centre of its bottom face), or +inf.
inline double ray_box(const Vec3& o, const Vec3& d, const SE3& T_wb, const Vec3& size) {
  const SE3 T_bw = T_wb.inverse();
  const Vec3 ob = T_bw * o - Vec3(0, 0, size.z() / 2);
  const Vec3 db = T_bw.rotation() * d;
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double h = size[k] / 2;
    if (std::abs(db[k]) < 1e-15) {
      if (std::abs(ob[k]) > h) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (-h - ob[k]) / db[k], b = (h - ob[k]) / db[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

inline std::string scenario_file(const std::string& name) {
  return motionslam::testing::source_dir() + "/config/scenarios/" + name + ".yaml";
}

}  // namespace motionslam::sim::testing

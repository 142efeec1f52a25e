// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Planes of the synthetic static_room: frames rendered along the scenario's camera path, their
// exact depth back-projected into the world (z up, floor at z = 0) and segmented. The floor and
// every room wall that the camera sees must be found with the right label. (The same check on
// the map that rgbd_slam builds from static_room is to come with rgbd_slam.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "motionslam/plane/plane_segmenter.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"

namespace motionslam {
namespace {

using V = Eigen::Vector3f;

struct RoomCloud {
  std::vector<V> points;
  Vec3 size;          // room extent (m)
  V first_camera_up;  // -y of the first frame's camera, in the world
};

// Every 6th pixel of 5 frames spread over the sequence, in world coordinates: the exact depth, or
// the sensor's (Kinect noise model: sigma 1.2 mm at 0.4 m to 35 mm at 4.6 m, quantised, gaps).
RoomCloud static_room_cloud(bool sensor_depth = false) {
  const sim::World world(sim::load_scenario(sim::resolve_scenario_path("static_room")));
  sim::Renderer renderer(world);
  const PinholeRgbd& cam = renderer.camera();
  RoomCloud out;
  out.size = world.scenario().room.size;
  const int frames = world.scenario().frames;
  out.first_camera_up =
      (world.camera_pose(world.frame_time(0)).rotation_matrix() * Vec3(0, -1, 0)).cast<float>();
  for (int f = 0; f < 5; ++f) {
    const int i = f * (frames - 1) / 4;
    const double t = world.frame_time(i);
    const SE3 T_wc = world.camera_pose(t);
    const sim::RenderedFrame r = renderer.render(world, t, T_wc, static_cast<uint64_t>(i));
    for (int v = 0; v < r.depth_true_m.rows; v += 6)
      for (int u = 0; u < r.depth_true_m.cols; u += 6) {
        const float z = sensor_depth
                            ? static_cast<float>(r.depth.at<uint16_t>(v, u) / r.depth_factor)
                            : r.depth_true_m.at<float>(v, u);
        if (!(z > 0) || !std::isfinite(z)) continue;
        out.points.push_back((T_wc * cam.unproject(u, v, z)).cast<float>());
      }
  }
  return out;
}

struct Surface {
  const char* name;
  V normal;  // pointing into the room
  float d;
  PlaneLabel label;
};

void expect_room_planes(const RoomCloud& room, const PlaneSegmentation& seg,
                        float min_inlier_fraction = 0.7f, float visible_band_m = 0.005f) {
  const float hx = static_cast<float>(room.size.x() / 2),
              hy = static_cast<float>(room.size.y() / 2);
  const float top = static_cast<float>(room.size.z());
  const Surface surfaces[] = {
      {"floor", V(0, 0, 1), 0.0f, PlaneLabel::Ground},
      {"ceiling", V(0, 0, -1), top, PlaneLabel::Horizontal},  // horizontal, normal made up: d < 0
      {"wall x+", V(-1, 0, 0), hx, PlaneLabel::Wall},
      {"wall x-", V(1, 0, 0), hx, PlaneLabel::Wall},
      {"wall y+", V(0, -1, 0), hy, PlaneLabel::Wall},
      {"wall y-", V(0, 1, 0), hy, PlaneLabel::Wall},
  };
  int checked_walls = 0;
  for (const Surface& s : surfaces) {
    size_t visible = 0;
    for (const V& p : room.points) visible += std::abs(s.normal.dot(p) + s.d) < visible_band_m;
    if (visible < room.points.size() / 50) continue;  // the camera hardly sees it
    checked_walls += s.label == PlaneLabel::Wall;
    bool found = false;
    for (const Plane& p : seg.planes) {
      const V sn = s.label == PlaneLabel::Horizontal ? V(-s.normal) : s.normal;
      const float sd = s.label == PlaneLabel::Horizontal ? -s.d : s.d;
      if (p.normal.dot(sn) < std::cos(1.0f * static_cast<float>(M_PI) / 180) ||
          std::abs(p.d - sd) > 0.02f)
        continue;
      found = true;
      EXPECT_EQ(p.label, s.label) << s.name << " labelled " << to_string(p.label);
      EXPECT_GT(static_cast<float>(p.inliers.size()), min_inlier_fraction * visible) << s.name;
    }
    EXPECT_TRUE(found) << s.name << " (" << visible << " points) not found";
  }
  EXPECT_GE(checked_walls, 2);
  ASSERT_GE(seg.ground, 0);
  EXPECT_NEAR(seg.ground_height_m, 0.0f, 0.01f);
}

TEST(StaticRoom, FloorAndVisibleWallsFoundAndLabelled) {
  const RoomCloud room = static_room_cloud();
  ASSERT_GT(room.points.size(), 20000u);
  PlaneOptions o;
  o.up = V::UnitZ();
  const PlaneSegmentation seg = PlaneSegmenter(o).segment(room.points);
  EXPECT_FALSE(seg.up_estimated);
  expect_room_planes(room, seg);

  // Without the up direction, from a gravity-aligned first frame: the hint is the first camera's
  // up (-y of the camera frame; the camera looks slightly down), refined by the planes.
  PlaneOptions h;
  h.up_hint = room.first_camera_up;
  ASSERT_GT(h.up_hint.z(), 0.99f);
  ASSERT_LT(h.up_hint.z(), 0.9999f);
  const PlaneSegmentation est = PlaneSegmenter(h).segment(room.points);
  ASSERT_TRUE(est.up_estimated);
  EXPECT_GT(est.up.z(), 0.9999f);
  expect_room_planes(room, est);
}

TEST(StaticRoom, WithSensorNoiseTheRoomPlanesAreStillFound) {
  const RoomCloud room = static_room_cloud(true);
  ASSERT_GT(room.points.size(), 15000u);
  PlaneOptions o;
  o.up = V::UnitZ();
  const PlaneSegmentation seg = PlaneSegmenter(o).segment(room.points);
  // Far surfaces are several centimetres thick (sigma above the 3 cm threshold at the far wall):
  // count them within 5 cm and expect 40 % of that in their plane.
  expect_room_planes(room, seg, 0.4f, 0.05f);
}

}  // namespace
}  // namespace motionslam

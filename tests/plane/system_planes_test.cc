// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The System's plane stage on rendered static_room frames (deterministic mode): planes after map
// updates, the mobile-object tracker gets the static planes' map-point ids (and equations with
// Planes.MobileExclusion planes), and the trajectory is the same with Planes.Enabled 0.
#include <gtest/gtest.h>

#include <algorithm>

#include "motionslam/core/error.h"
#include "motionslam/plane/map_planes.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"
#include "motionslam/system/system.h"
#include "test_support.h"

namespace motionslam {
namespace {

constexpr int kFrames = 45;

struct PlaneRun {
  Trajectory trajectory;
  std::shared_ptr<const MapPlanes> planes;
  StaticStructure structure;
  std::vector<uint64_t> static_ids;
  size_t segmentations = 0, plane_frames = 0;
  uint64_t requested = 0;
  std::shared_ptr<const MapPlanes> final_planes;
};

PlaneRun run(const std::vector<std::string>& sets, bool deterministic = true) {
  static sim::World world(sim::load_scenario(sim::resolve_scenario_path("static_room"),
                                             {"frames=" + std::to_string(kFrames)}));
  static sim::Renderer renderer(world);
  Settings s = Settings::load(testing::source_dir() + "/config/synthetic.yaml");
  s.set("System.Deterministic", deterministic ? "1" : "0");
  for (const auto& kv : sets) s.set_assignment(kv);
  System slam(s);
  PlaneRun r;
  for (int i = 0; i < kFrames; ++i) {
    const double t = world.frame_time(i);
    const TrackResult res = slam.track(
        renderer.render(world, t, world.camera_pose(t), static_cast<uint64_t>(i)).to_rgbd(t));
    if (res.timings.plane_ms > 0) ++r.plane_frames;
  }
  r.planes = slam.planes();
  r.structure = slam.static_structure();
  r.static_ids = slam.static_plane_point_ids();
  r.segmentations = slam.plane_timings().count();
  slam.shutdown();
  if (!deterministic) {  // the final map, segmented on this thread after the planes thread stopped
    r.requested = slam.plane_stats().requested;
    r.final_planes = slam.segment_planes();
  }
  r.trajectory = slam.camera_trajectory();
  return r;
}

TEST(SystemPlanes, StaticPlanePointsReachTheMobileTracker) {
  const PlaneRun on = run({"Planes.Enabled=1", "Planes.MobileExclusion=planes"});
  ASSERT_TRUE(on.planes);
  EXPECT_GT(on.segmentations, 1u);               // after the first keyframe and later ones
  EXPECT_EQ(on.plane_frames, on.segmentations);  // in order, on the calling thread
  bool ground = false;
  size_t static_planes = 0;
  for (const MapPlane& p : on.planes->planes) {
    ground |= p.label == PlaneLabel::Ground;
    if (!p.is_static) continue;
    ++static_planes;
    // Every point of a static plane is excluded from mobile candidates...
    for (uint64_t id : p.point_ids) ASSERT_EQ(on.structure.point_ids.count(id), 1u) << id;
    // ...and so is the plane itself.
    EXPECT_NE(std::find(on.structure.planes.begin(), on.structure.planes.end(),
                        p.coefficients.cast<double>()),
              on.structure.planes.end());
  }
  std::string found;
  for (const MapPlane& p : on.planes->planes)
    found += cat(to_string(p.label), " ", p.point_ids.size(), "; ");
  // 45 frames map the floor well; the walls (ctest plane/rgbd_slam_map) need more.
  EXPECT_TRUE(ground) << on.planes->n_points << " map points, planes: " << found;
  EXPECT_GT(static_planes, 0u);
  EXPECT_EQ(on.structure.planes.size(), static_planes);
  EXPECT_EQ(on.structure.point_ids.size(), on.static_ids.size());
  EXPECT_FALSE(on.static_ids.empty());

  // Only ground planes static, ids only.
  const PlaneRun ground_only = run({"Planes.StaticLabels=ground"});
  ASSERT_TRUE(ground_only.planes);
  EXPECT_TRUE(ground_only.structure.planes.empty());
  for (const MapPlane& p : ground_only.planes->planes)
    for (uint64_t id : p.point_ids)
      EXPECT_EQ(ground_only.structure.point_ids.count(id), p.label == PlaneLabel::Ground ? 1u : 0u);

  // Off: no planes, nothing excluded, and the same trajectory bit for bit (no mobile objects in
  // this room, so the exclusion changes nothing).
  const PlaneRun off = run({"Planes.Enabled=0"});
  EXPECT_FALSE(off.planes);
  EXPECT_TRUE(off.structure.point_ids.empty());
  EXPECT_EQ(off.segmentations, 0u);
  ASSERT_EQ(off.trajectory.poses.size(), on.trajectory.poses.size());
  for (size_t i = 0; i < off.trajectory.poses.size(); ++i)
    ASSERT_EQ(off.trajectory.poses[i].matrix(), on.trajectory.poses[i].matrix()) << i;
}

// With mapping and planes on their own threads: requests are posted after map updates (how many
// run depends on timing), tracking never waits, and the final map can be segmented after shutdown.
TEST(SystemPlanes, PlanesThreadFollowsTheMap) {
  const PlaneRun r = run({"Planes.Enabled=1"}, false);
  EXPECT_GT(r.requested, 0u);
  EXPECT_EQ(r.plane_frames, 0u);  // never on the calling thread
  ASSERT_TRUE(r.final_planes);
  EXPECT_GT(r.final_planes->n_points, 100u);
  EXPECT_FALSE(r.final_planes->planes.empty());
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// ViewerNode in-process over memq://: the pipeline's channels become the viewer's scene (pose and
// trajectory, map points coloured by the planes that answer them, plane boxes from their
// inliers, mobile objects, target and odometry in the status), a new map starts it again, and
// malformed messages are counted and skipped.
#include "motionslam/lcm/viewer_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>

#include "lcm_test_support.h"
#include "motionslam/lcm/channels.h"

namespace motionslam::lcmio {
namespace {

using viewer::SectionType;

uint32_t u32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::map<SectionType, std::string> full_scene(const viewer::Scene& scene) {
  uint64_t since = 0;
  std::map<SectionType, std::string> m;
  for (auto& [t, p] : viewer::decode_sections(scene.encode_since(since))) m[t] = p;
  return m;
}

struct Fixture {
  std::shared_ptr<::lcm::LCM> lc = connect("memq://");
  testing::ManualClock clock;
  viewer::Scene scene;
  int changes = 0;
  ViewerNode node{lc, scene, [this] { ++changes; }, clock};

  void pose(int64_t seq, double x, int32_t map_id = 0, int8_t state = 1) {
    motionslam_lcm::slam_pose_t m{};
    m.utime = 1000000 * seq;
    m.frame_seq = seq;
    m.state = state;
    m.position[0] = x;
    m.orientation[0] = 1;
    m.map_id = map_id;
    lc->publish(channels::kSlamPose, &m);
  }
  void points(int64_t seq, int n) {
    motionslam_lcm::map_points_t m{};
    m.seq = seq;
    m.n = n;
    for (int i = 0; i < n; ++i) m.xyz.push_back({static_cast<float>(i % 10), 1.0f, 2.0f + i / 10});
    lc->publish(channels::kSlamMapPoints, &m);
  }
};

TEST(ViewerNode, ChannelsBecomeTheScene) {
  Fixture f;
  f.pose(1, 0.0);
  f.pose(2, 0.1);
  f.points(7, 50);
  motionslam_lcm::planes_t planes{};
  planes.seq = 7;
  planes.n_planes = 1;
  motionslam_lcm::plane_t p{};
  p.normal[1] = -1;
  p.d = 1;
  p.label = motionslam_lcm::plane_t::LABEL_GROUND;
  p.centroid[0] = 4.5f;
  p.centroid[1] = 1;
  p.centroid[2] = 4.0f;
  for (int i = 0; i < 50; ++i) p.inlier_indices.push_back(i);
  p.n_inliers = 50;
  planes.planes.push_back(p);
  f.lc->publish(channels::kSlamPlanes, &planes);
  motionslam_lcm::mobile_objects_t objs{};
  objs.n = 1;
  motionslam_lcm::mobile_object_t o{};
  o.id = 4;
  o.position[2] = 2;
  o.velocity[0] = 0.5;
  objs.objects.push_back(o);
  f.lc->publish(channels::kMobileObjects, &objs);
  motionslam_lcm::follow_target_t t{};
  t.has_target = true;
  t.target_id = 4;
  t.obstacle_stale = true;
  f.lc->publish(channels::kFollowTarget, &t);
  motionslam_lcm::odometry_t od{};
  od.x = 1.5f;
  f.lc->publish(channels::kOdometry, &od);
  f.node.drain();
  f.node.tick(f.clock());
  EXPECT_GT(f.changes, 5);
  auto s = full_scene(f.scene);
  EXPECT_EQ(u32(s.at(SectionType::PointsUpsert), 0), 50u);
  // Every point is on the ground plane: coloured as map.ply colours ground (60, 180, 75).
  const std::string& pts = s.at(SectionType::PointsUpsert);
  const size_t rgb = 4 + 4 * 50 + 12 * 50;
  EXPECT_EQ(static_cast<uint8_t>(pts[rgb]), 60);
  EXPECT_EQ(static_cast<uint8_t>(pts[rgb + 1]), 180);
  const std::string& pl = s.at(SectionType::Planes);
  ASSERT_EQ(u32(pl, 0), 1u);
  float half[3];
  std::memcpy(half, pl.data() + 8 + 15 * 4, 12);  // label byte padded to 4, then 15 floats
  EXPECT_NEAR(std::max(half[0], half[1]), 4.5f, 1e-4) << "x spans 0..9";
  EXPECT_NEAR(std::min(half[0], half[1]), 2.0f, 1e-4) << "z spans 2..6";
  EXPECT_EQ(u32(s.at(SectionType::Objects), 0), 1u);
  EXPECT_EQ(u32(s.at(SectionType::Objects), 4), 4u);
  const std::string& tr = s.at(SectionType::Trajectory);
  EXPECT_EQ(u32(tr, 4), 2u);
  const std::string& st = s.at(SectionType::Status);
  EXPECT_NE(st.find("\"target\": 4"), std::string::npos) << st;
  EXPECT_NE(st.find("\"obstacle_stale\": true"), std::string::npos) << st;
  EXPECT_NE(st.find("\"odometry\": [1.5"), std::string::npos) << st;
  EXPECT_EQ(u32(s.at(SectionType::Pose), 0), 2u);
}

TEST(ViewerNode, NewMapStartsTheSceneAgain) {
  Fixture f;
  f.pose(1, 0.0);
  f.pose(2, 0.1);
  f.points(1, 20);
  f.node.drain();
  uint64_t since = 0;
  f.scene.encode_since(since);
  f.pose(3, 5.0, 1);  // slam_node restarted with a new map
  f.node.drain();
  const auto secs = viewer::decode_sections(f.scene.encode_since(since));
  ASSERT_FALSE(secs.empty());
  EXPECT_EQ(secs.front().first, SectionType::Reset);
  auto s = full_scene(f.scene);
  EXPECT_EQ(s.count(SectionType::PointsUpsert), 0u) << "the old map's points are gone";
  EXPECT_EQ(u32(s.at(SectionType::Trajectory), 4), 1u);
}

TEST(ViewerNode, MalformedMessagesAreCountedAndSkipped) {
  Fixture f;
  f.pose(1, std::nan(""));
  testing::publish_bytes(*f.lc, channels::kSlamMapPoints, std::vector<uint8_t>(7, 0xff));
  f.node.drain();
  EXPECT_EQ(f.node.malformed_total(), 2u);
  EXPECT_EQ(f.scene.version(), 0u) << "nothing reached the scene";
}

}  // namespace
}  // namespace motionslam::lcmio

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/viewer/scene.h"

#include <algorithm>
#include <cstring>
#include <map>

#include <gtest/gtest.h>

#include "motionslam/core/error.h"

namespace motionslam {
namespace viewer {
namespace {

uint32_t u32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

// The sections of one update by type (the last of each type).
std::map<SectionType, std::string> sections(const std::string& update) {
  std::map<SectionType, std::string> m;
  for (auto& [t, p] : decode_sections(update)) m[t] = p;
  return m;
}

// Ids listed in an upsert or remove section (u32 n, u32 id[n], ...).
std::vector<uint32_t> ids(const std::string& payload) {
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < u32(payload, 0); ++i) out.push_back(u32(payload, 4 + 4 * i));
  return out;
}

MapView map_of(std::vector<uint64_t> point_ids, float x = 0) {
  MapView m;
  for (uint64_t id : point_ids) {
    m.point_ids.push_back(id);
    m.point_xyz.emplace_back(x, static_cast<float>(id), 1);
  }
  m.keyframe_ids = {7};
  m.keyframe_T_wc = {SE3()};
  return m;
}

TEST(ViewerScene, FirstUpdateIsWholeSceneAfterReset) {
  Scene s;
  s.set_map(map_of({1, 2, 3}));
  uint64_t since = 0;
  const std::string u = s.encode_since(since);
  ASSERT_FALSE(u.empty());
  EXPECT_EQ(u32(u, 0), 0x3156534Du);
  const auto secs = decode_sections(u);
  ASSERT_FALSE(secs.empty());
  EXPECT_EQ(secs.front().first, SectionType::Reset);
  auto m = sections(u);
  std::vector<uint32_t> pts = ids(m[SectionType::PointsUpsert]);
  std::sort(pts.begin(), pts.end());
  EXPECT_EQ(pts, (std::vector<uint32_t>{1, 2, 3}));
  EXPECT_EQ(ids(m[SectionType::KeyframesUpsert]), (std::vector<uint32_t>{7}));
  EXPECT_EQ(since, s.version());
  EXPECT_TRUE(s.encode_since(since).empty()) << "nothing changed since";
}

TEST(ViewerScene, LaterUpdatesCarryOnlyChangesAndRemovals) {
  Scene s;
  s.set_map(map_of({1, 2, 3}));
  uint64_t since = 0;
  s.encode_since(since);
  MapView m = map_of({2, 3, 4});
  m.point_xyz[1].x() = 5;  // point 3 moved
  s.set_map(m);
  const auto secs = sections(s.encode_since(since));
  EXPECT_EQ(secs.count(SectionType::Reset), 0u);
  std::vector<uint32_t> up = ids(secs.at(SectionType::PointsUpsert));
  std::sort(up.begin(), up.end());
  EXPECT_EQ(up, (std::vector<uint32_t>{3, 4})) << "point 2 did not change";
  EXPECT_EQ(ids(secs.at(SectionType::PointsRemove)), (std::vector<uint32_t>{1}));
  EXPECT_EQ(secs.count(SectionType::KeyframesUpsert), 0u) << "the keyframe did not move";
}

TEST(ViewerScene, SlowClientGetsMergedChanges) {
  Scene s;
  s.set_map(map_of({1, 2}));
  uint64_t fast = 0, slow = 0;
  s.encode_since(fast);
  s.encode_since(slow);
  for (int k = 0; k < 50; ++k) {  // the fast client takes every change, the slow one none
    s.set_map(map_of({1, 2, static_cast<uint64_t>(10 + k)}));
    s.encode_since(fast);
  }
  const auto secs = sections(s.encode_since(slow));
  // Points 10..48 came and went: the slow client needs only point 59's upsert, and no removal
  // of points it never had except those removed after it last looked.
  EXPECT_EQ(ids(secs.at(SectionType::PointsUpsert)), (std::vector<uint32_t>{59}));
  std::vector<uint32_t> removed = ids(secs.at(SectionType::PointsRemove));
  EXPECT_EQ(removed.size(), 49u) << "ids removed since (harmless for ids the client never had)";
}

TEST(ViewerScene, ResetMakesEveryClientStartAgain) {
  Scene s;
  s.set_map(map_of({1, 2}));
  uint64_t since = 0;
  s.encode_since(since);
  s.reset();
  s.set_map(map_of({5}));
  const auto all = decode_sections(s.encode_since(since));
  EXPECT_EQ(all.front().first, SectionType::Reset);
  const auto secs = sections(s.encode_since(since = 0));
  EXPECT_EQ(ids(secs.at(SectionType::PointsUpsert)), (std::vector<uint32_t>{5}));
  EXPECT_EQ(secs.count(SectionType::PointsRemove), 0u);
}

TEST(ViewerScene, TrajectorySendsFromTheFirstChangedEntry) {
  Scene s;
  s.set_trajectory({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
  uint64_t since = 0;
  s.encode_since(since);
  s.append_trajectory({3, 0, 0});
  auto t = sections(s.encode_since(since)).at(SectionType::Trajectory);
  EXPECT_EQ(u32(t, 0), 3u);                                        // start
  EXPECT_EQ(u32(t, 4), 1u);                                        // one new entry
  s.set_trajectory({{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 0, 0}});  // a correction of entry 1
  t = sections(s.encode_since(since)).at(SectionType::Trajectory);
  EXPECT_EQ(u32(t, 0), 1u);
  EXPECT_EQ(u32(t, 4), 3u);
}

TEST(ViewerScene, AShorterTrajectoryTellsTheClientToDropItsTail) {
  Scene s;
  s.set_trajectory({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
  uint64_t since = 0;
  s.encode_since(since);
  s.set_trajectory({{0, 0, 0}, {1, 0, 0}});
  const auto t = sections(s.encode_since(since)).at(SectionType::Trajectory);
  EXPECT_EQ(u32(t, 0), 2u);  // keep [0, 2)
  EXPECT_EQ(u32(t, 4), 0u);  // and nothing after
}

TEST(ViewerScene, FrameSectionsAreAlignedAndComplete) {
  Scene s;
  FrameView f;
  f.index = 12;
  f.timestamp = 1305031102.175304;
  f.has_pose = true;
  f.jpeg = "abcde";  // 5 bytes: the next section must still start 4-aligned
  f.jpeg_width = 320;
  f.jpeg_height = 240;
  f.full_width = 640;
  f.keypoints = {{10, 20, KeypointKind::Dynamic, 5}, {30, 40, KeypointKind::TrackedStatic, 0}};
  ViewObject o;
  o.id = 3;
  o.points = {{1, 2, 3}};
  f.objects = {o};
  f.status_json = "{\"state\": \"OK\"}";
  s.set_frame(f);
  uint64_t since = 0;
  const std::string u = s.encode_since(since);
  EXPECT_EQ(u.size() % 4, 0u);
  auto m = sections(u);
  const std::string& pose = m.at(SectionType::Pose);
  EXPECT_EQ(u32(pose, 0), 12u);
  EXPECT_EQ(u32(pose, 4), 1u);
  double t;
  std::memcpy(&t, pose.data() + 8, 8);
  EXPECT_EQ(t, f.timestamp);
  EXPECT_EQ(pose.size(), 16u + 64u);
  const std::string& img = m.at(SectionType::Image);
  EXPECT_EQ(u32(img, 12), 5u);
  EXPECT_EQ(img.substr(16), "abcde");
  const std::string& kp = m.at(SectionType::Keypoints);
  EXPECT_EQ(u32(kp, 0), 2u);
  EXPECT_EQ(static_cast<uint8_t>(kp[4 + 16]), static_cast<uint8_t>(KeypointKind::Dynamic));
  EXPECT_EQ(static_cast<uint8_t>(kp[4 + 16 + 2]), 5);
  const std::string& obj = m.at(SectionType::Objects);
  EXPECT_EQ(u32(obj, 0), 1u);
  EXPECT_EQ(u32(obj, 4), 3u);
  EXPECT_EQ(u32(obj, 4 + 4 + 48), 1u);  // one point
  EXPECT_EQ(m.at(SectionType::Status), f.status_json);
}

TEST(ViewerScene, MalformedUpdatesAreRefused) {
  EXPECT_THROW(decode_sections("xx"), Error);
  std::string u("MSV1", 4);
  std::memcpy(&u[0], "\x4D\x53\x56\x31", 4);
  u += std::string("\x01\0\0\0", 4);  // one section
  u += std::string("\x01\0\0\0", 4);  // type
  u += std::string("\xff\0\0\0", 4);  // 255 bytes, none there
  EXPECT_THROW(decode_sections(u), Error);
}

}  // namespace
}  // namespace viewer
}  // namespace motionslam

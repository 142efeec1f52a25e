// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Multi-plane segmentation on synthetic clouds with known planes: labels, accuracy, connected
// parts, duplicates, up estimation, determinism, bad input, options, obstacles, JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/plane/plane_segmenter.h"
#include "plane_scenes.h"
#include "test_support.h"

namespace motionslam {
namespace {

using testing::SyntheticCloud;
using V = Eigen::Vector3f;

// A 4 m x 4 m room corner: floor, two walls, two tables 1 m apart at the same height, 1 cm noise,
// 10 % outliers. Returns the ids of floor, wall x, wall y, table 1, table 2 in `ids`.
SyntheticCloud room(std::vector<int>& ids, uint64_t seed = 3) {
  Rng rng(seed);
  SyntheticCloud c;
  const V x = V::UnitX(), y = V::UnitY(), z = V::UnitZ();
  ids.push_back(c.add_rectangle(V(0, 0, 0), x, y, 2.0f, 2.0f, 8000, 0.01f, rng));       // floor
  ids.push_back(c.add_rectangle(V(2, 0, 1.25f), y, z, 2.0f, 1.25f, 4000, 0.01f, rng));  // x = 2
  ids.push_back(c.add_rectangle(V(0, 2, 1.25f), z, x, 2.0f, 1.25f, 3500, 0.01f, rng));  // y = 2
  ids.push_back(c.add_rectangle(V(-0.9f, -0.5f, 0.75f), x, y, 0.4f, 0.3f, 900, 0.01f, rng));
  ids.push_back(c.add_rectangle(V(0.9f, -0.5f, 0.75f), x, y, 0.4f, 0.3f, 900, 0.01f, rng));
  c.add_outliers(V(-2, -2, 0), V(2, 2, 2.5f), 1900, rng);
  return c;
}

PlaneOptions z_up() {
  PlaneOptions o;
  o.up = V::UnitZ();
  return o;
}

void expect_accurate(const SyntheticCloud& c, const PlaneSegmentation& s, int id,
                     PlaneLabel label) {
  const testing::PlaneMatch m = testing::match_plane(c, s, id);
  ASSERT_GE(m.found, 0) << "plane " << id << " not found";
  EXPECT_LE(m.normal_error_deg, 1.0) << "plane " << id;
  EXPECT_GE(m.f1, 0.95) << "plane " << id << " precision " << m.precision << " recall " << m.recall;
  EXPECT_EQ(s.planes[m.found].label, label) << "plane " << id;
}

TEST(PlaneSegmenter, RoomPlanesLabelledAndAccurate) {
  std::vector<int> id;
  const SyntheticCloud c = room(id);
  const PlaneSegmentation s = PlaneSegmenter(z_up()).segment(c.points);
  EXPECT_FALSE(s.up_estimated);
  expect_accurate(c, s, id[0], PlaneLabel::Ground);
  expect_accurate(c, s, id[1], PlaneLabel::Wall);
  expect_accurate(c, s, id[2], PlaneLabel::Wall);
  expect_accurate(c, s, id[3], PlaneLabel::Horizontal);
  expect_accurate(c, s, id[4], PlaneLabel::Horizontal);
  // Two tables at the same height are two planes, not one.
  EXPECT_NE(testing::match_plane(c, s, id[3]).found, testing::match_plane(c, s, id[4]).found);
  ASSERT_GE(s.ground, 0);
  EXPECT_EQ(s.planes[s.ground].label, PlaneLabel::Ground);
  EXPECT_NEAR(s.ground_height_m, 0.0f, 0.005f);
  // Orientation: horizontal normals up, walls facing the room's inside.
  const Plane& table = s.planes[testing::match_plane(c, s, id[3]).found];
  EXPECT_GT(table.normal.z(), 0.99f);
  EXPECT_NEAR(-table.d, 0.75f, 0.005f);
  EXPECT_LT(s.planes[testing::match_plane(c, s, id[1]).found].normal.x(), -0.99f);
  // Extent: the table is 0.8 m x 0.6 m around (-0.9, -0.5, 0.75).
  EXPECT_NEAR(table.box.half_size.x(), 0.4f, 0.03f);
  EXPECT_NEAR(table.box.half_size.y(), 0.3f, 0.03f);
  EXPECT_LT((table.box.center - V(-0.9f, -0.5f, 0.75f)).norm(), 0.03f);
  EXPECT_LT((table.centroid - V(-0.9f, -0.5f, 0.75f)).norm(), 0.03f);
  EXPECT_NEAR(table.rms_m, 0.01f, 0.003f);
  // Every point is in exactly one of planes / non_planar / invalid.
  std::vector<int> seen(c.points.size(), 0);
  for (const Plane& p : s.planes)
    for (int i : p.inliers) ++seen[i];
  for (int i : s.non_planar) ++seen[i];
  for (int v : seen) ASSERT_EQ(v, 1);
  EXPECT_TRUE(s.invalid.empty());
  // Most outliers stay non-planar.
  size_t outliers_non_planar = 0;
  for (int i : s.non_planar) outliers_non_planar += c.truth[i] < 0;
  EXPECT_GT(outliers_non_planar, 1700u);
}

TEST(PlaneSegmenter, AxisModelFindsTheSamePlanes) {
  std::vector<int> id;
  const SyntheticCloud c = room(id);
  PlaneOptions o = z_up();
  o.model = PlaneModel::Axis;
  const PlaneSegmentation s = PlaneSegmenter(o).segment(c.points);
  expect_accurate(c, s, id[0], PlaneLabel::Ground);
  expect_accurate(c, s, id[1], PlaneLabel::Wall);
  expect_accurate(c, s, id[2], PlaneLabel::Wall);
  expect_accurate(c, s, id[3], PlaneLabel::Horizontal);
  expect_accurate(c, s, id[4], PlaneLabel::Horizontal);
}

TEST(PlaneSegmenter, RampIsUnlabelledAndOnlyTheAnyModelFindsIt) {
  Rng rng(12);
  SyntheticCloud c;
  c.add_rectangle(V(0, 0, 0), V::UnitX(), V::UnitY(), 2.0f, 2.0f, 4000, 0.01f, rng);  // floor
  const V along = V(1, 0, 0.5f).normalized();                                         // 26.6 deg
  const int ramp = c.add_rectangle(V(0, 0, 1.5f), along, V::UnitY(), 1.0f, 1.0f, 3000, 0.01f, rng);
  PlaneOptions o = z_up();
  const PlaneSegmentation any = PlaneSegmenter(o).segment(c.points);
  expect_accurate(c, any, ramp, PlaneLabel::Unlabelled);
  o.model = PlaneModel::Axis;  // horizontal and vertical planes only
  const PlaneSegmentation axis = PlaneSegmenter(o).segment(c.points);
  for (const Plane& p : axis.planes) EXPECT_NE(p.label, PlaneLabel::Unlabelled);
  EXPECT_LT(testing::match_plane(c, axis, ramp).recall, 0.5);
}

TEST(PlaneSegmenter, UpEstimatedFromTheDominantHorizontalPlane) {
  std::vector<int> id;
  const SyntheticCloud c = room(id);
  const PlaneSegmentation s = PlaneSegmenter().segment(c.points);
  ASSERT_TRUE(s.up_estimated);
  EXPECT_GT(s.up.z(), 0.999f);
  expect_accurate(c, s, id[0], PlaneLabel::Ground);
  expect_accurate(c, s, id[1], PlaneLabel::Wall);
  expect_accurate(c, s, id[3], PlaneLabel::Horizontal);
}

TEST(PlaneSegmenter, UpHintPicksTheFloorWhenAWallDominates) {
  // A camera facing a wall: the wall has more points than the floor.
  Rng rng(8);
  SyntheticCloud c;
  const int wall =
      c.add_rectangle(V(2, 0, 1.25f), V::UnitY(), V::UnitZ(), 2.0f, 1.25f, 8000, 0.01f, rng);
  const int floor =
      c.add_rectangle(V(0, 0, 0), V::UnitX(), V::UnitY(), 2.0f, 2.0f, 3000, 0.01f, rng);
  // Without a hint the dominant direction wins: the wall's normal is taken for up.
  const PlaneSegmentation plain = PlaneSegmenter().segment(c.points);
  ASSERT_TRUE(plain.up_estimated);
  EXPECT_GT(std::abs(plain.up.x()), 0.999f);
  // A rough up 20 deg off (a tilted first camera frame) is refined to the floor's normal.
  PlaneOptions o;
  o.up_hint = V(0.34f, 0.0f, 0.94f);
  const PlaneSegmentation s = PlaneSegmenter(o).segment(c.points);
  ASSERT_TRUE(s.up_estimated);
  EXPECT_GT(s.up.z(), 0.9999f);
  expect_accurate(c, s, floor, PlaneLabel::Ground);
  expect_accurate(c, s, wall, PlaneLabel::Wall);
  // No plane near the hint: the hint itself is up.
  o.up_hint = V(0, 1, 1);
  o.up_hint_tolerance_deg = 10;
  const PlaneSegmentation h = PlaneSegmenter(o).segment(c.points);
  EXPECT_LT((h.up - V(0, 1, 1).normalized()).norm(), 1e-6f);
  EXPECT_EQ(h.ground, -1);
}

TEST(PlaneSegmenter, UpsideDownCloudGetsItsUpRight) {
  std::vector<int> id;
  SyntheticCloud c = room(id);
  for (auto& p : c.points) p = V(p.x(), -p.y(), -p.z());  // rotated by 180 deg about x
  const PlaneSegmentation s = PlaneSegmenter().segment(c.points);
  ASSERT_TRUE(s.up_estimated);
  EXPECT_LT(s.up.z(), -0.999f);
  ASSERT_GE(s.ground, 0);
  EXPECT_EQ(testing::match_plane(c, s, id[0]).found, s.ground);
}

TEST(PlaneSegmenter, BenchmarkSceneMeetsTheAccuracyTargets) {
  const SyntheticCloud c = testing::benchmark_cloud(10, 3000, 0.2, 11);
  const PlaneSegmentation s = PlaneSegmenter().segment(c.points);
  EXPECT_EQ(s.planes.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    const testing::PlaneMatch m = testing::match_plane(c, s, k);
    ASSERT_GE(m.found, 0) << k;
    EXPECT_LE(m.normal_error_deg, 1.0) << k;
    EXPECT_GE(m.f1, 0.95) << k;
  }
}

TEST(PlaneSegmenter, ScatteredOutliersMakeNoPlane) {
  // A slab through uniform outliers holds as many points as the band around it: never a plane,
  // however the seed falls (the RANSAC winner is the densest slab it met).
  for (uint64_t seed : {1u, 2u, 3u, 2026u}) {
    const SyntheticCloud c = testing::benchmark_cloud(1, 20000, 0.2, seed);
    PlaneOptions o;
    o.seed = seed;
    const PlaneSegmentation s = PlaneSegmenter(o).segment(c.points);
    EXPECT_EQ(s.planes.size(), 1u) << "seed " << seed;
  }
  Rng rng(4);
  SyntheticCloud only;
  only.add_outliers(V(0, 0, 0), V(3, 3, 3), 20000, rng);
  EXPECT_TRUE(PlaneSegmenter().segment(only.points).planes.empty());
}

TEST(PlaneSegmenter, SameInputSameSeedSamePlanes) {
  std::vector<int> id;
  const SyntheticCloud c = room(id);
  PlaneOptions o = z_up();
  o.seed = 42;
  const PlaneSegmentation a = PlaneSegmenter(o).segment(c.points);
  const PlaneSegmentation b = PlaneSegmenter(o).segment(c.points);
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (size_t k = 0; k < a.planes.size(); ++k) {
    EXPECT_EQ(a.planes[k].inliers, b.planes[k].inliers);
    EXPECT_EQ(a.planes[k].normal, b.planes[k].normal);
    EXPECT_EQ(a.planes[k].d, b.planes[k].d);
  }
  EXPECT_EQ(a.non_planar, b.non_planar);
}

TEST(PlaneSegmenter, NoisyPlaneFoundInLayersIsMergedIntoOne) {
  // 3 cm noise with a 3 cm threshold: one pass leaves layers of the same plane on both sides.
  Rng rng(5);
  SyntheticCloud c;
  c.add_rectangle(V(0, 0, 0), V::UnitX(), V::UnitY(), 1.5f, 1.5f, 6000, 0.03f, rng);
  PlaneOptions o = z_up();  // default MergeDistance 0.05 m: the layers' rms joins them
  const PlaneSegmentation s = PlaneSegmenter(o).segment(c.points);
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_GT(s.planes[0].inliers.size(), 5700u);
  EXPECT_GT(s.planes[0].normal.z(), 0.9999f);
  o.merge_angle_deg = 0;  // no merging: the layers stay apart
  o.merge_distance_m = 0;
  EXPECT_GT(PlaneSegmenter(o).segment(c.points).planes.size(), 1u);
}

TEST(PlaneSegmenter, EmptyAndTinyCloudsGiveNoPlanes) {
  const PlaneSegmenter seg;
  PlaneSegmentation s = seg.segment({});
  EXPECT_TRUE(s.planes.empty());
  EXPECT_TRUE(s.non_planar.empty());
  EXPECT_EQ(s.ground, -1);
  EXPECT_TRUE(std::isnan(s.ground_height_m));
  s = seg.segment({V(0, 0, 0), V(1, 0, 0)});
  EXPECT_TRUE(s.planes.empty());
  EXPECT_EQ(s.non_planar, (std::vector<int>{0, 1}));
}

TEST(PlaneSegmenter, NonFinitePointsAreInvalidNeverInliers) {
  Rng rng(2);
  SyntheticCloud c;
  c.add_rectangle(V(0, 0, 1), V::UnitX(), V::UnitY(), 1.0f, 1.0f, 2000, 0.005f, rng);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  c.points[10] = V(nan, 0, 1);
  c.points[20] = V(0, inf, 1);
  c.points.push_back(V(-inf, nan, inf));
  PlaneSegmentation s = PlaneSegmenter(z_up()).segment(c.points);
  EXPECT_EQ(s.invalid, (std::vector<int>{10, 20, 2000}));
  ASSERT_EQ(s.planes.size(), 1u);
  for (int i : s.planes[0].inliers) EXPECT_TRUE(c.points[i].allFinite());
  EXPECT_EQ(s.planes[0].inliers.size(), 1998u);
  EXPECT_EQ(s.point_plane(c.points.size())[10], -1);
  EXPECT_EQ(s.point_plane(c.points.size())[0], 0);
  // Only non-finite points: all invalid.
  s = PlaneSegmenter().segment({V(nan, nan, nan), V(inf, 0, 0)});
  EXPECT_TRUE(s.planes.empty());
  EXPECT_EQ(s.invalid.size(), 2u);
}

TEST(PlaneSegmenter, DegenerateCloudsGiveNoPlanes) {
  std::vector<V> line, same, huge;
  for (int i = 0; i < 5000; ++i) line.push_back(V(0.001f * i, 0.002f * i, 1.0f));
  for (int i = 0; i < 500; ++i) same.push_back(V(1, 2, 3));
  for (int i = 0; i < 500; ++i) huge.push_back(V(1e30f * (i % 7), -1e30f * (i % 5), 1e30f));
  const PlaneSegmenter seg;
  PlaneSegmentation s = seg.segment(line);
  EXPECT_TRUE(s.planes.empty());
  EXPECT_EQ(s.non_planar.size(), line.size());
  s = seg.segment(same);
  EXPECT_TRUE(s.planes.empty());
  EXPECT_EQ(s.non_planar.size(), same.size());
  s = seg.segment(huge);  // no crash, no hang; whatever it finds is consistent
  size_t total = s.non_planar.size() + s.invalid.size();
  for (const Plane& p : s.planes) total += p.inliers.size();
  EXPECT_EQ(total, huge.size());
}

TEST(PlaneSegmenter, MillionPointsFinish) {
  Rng rng(9);
  SyntheticCloud c;
  c.add_rectangle(V(0, 0, 0), V::UnitX(), V::UnitY(), 5.0f, 5.0f, 800000, 0.01f, rng);
  c.add_outliers(V(-5, -5, -1), V(5, 5, 3), 200000, rng);
  PlaneOptions o = z_up();
  o.max_planes = 3;
  const PlaneSegmentation s = PlaneSegmenter(o).segment(c.points);
  ASSERT_GE(s.planes.size(), 1u);
  EXPECT_EQ(s.planes[0].label, PlaneLabel::Ground);
  EXPECT_GT(s.planes[0].inliers.size(), 790000u);
}

TEST(PlaneOptions, InvalidValuesNameTheKey) {
  PlaneOptions o;
  o.distance_threshold_m = 0;
  EXPECT_NE(testing::error_of([&] { o.validate(); }).find("Planes.DistanceThreshold"),
            std::string::npos);
  o = PlaneOptions();
  o.up = V(std::numeric_limits<float>::quiet_NaN(), 0, 1);
  EXPECT_NE(testing::error_of([&] { PlaneSegmenter s(o); }).find("Planes.Up"), std::string::npos);
  o = PlaneOptions();
  o.scoring_points = 2;
  EXPECT_NE(testing::error_of([&] { o.validate(); }).find("Planes.ScoringPoints"),
            std::string::npos);
  ObstacleOptions ob;
  ob.max_height_m = -1;
  EXPECT_NE(testing::error_of([&] { ob.validate(); }).find("Planes.Obstacle.MaxHeight"),
            std::string::npos);
}

TEST(PlaneOptions, FromSettings) {
  Settings s;
  PlaneOptions d = PlaneOptions::from_settings(s);
  EXPECT_EQ(d.distance_threshold_m, PlaneOptions().distance_threshold_m);
  EXPECT_EQ(d.up, V::Zero());
  EXPECT_EQ(d.model, PlaneModel::Any);
  s.set("Planes.Up", "0,-2,0");
  s.set("Planes.Model", "axis");
  s.set("Planes.MaxPlanes", "7");
  s.set("System.Seed", "12");
  s.set("Planes.Obstacle.Length", "2.5");
  const PlaneOptions o = PlaneOptions::from_settings(s);
  EXPECT_EQ(o.up, V(0, -2, 0));
  EXPECT_EQ(o.model, PlaneModel::Axis);
  EXPECT_EQ(o.max_planes, 7);
  EXPECT_EQ(o.seed, 12u);
  EXPECT_EQ(ObstacleOptions::from_settings(s).length_m, 2.5);
  EXPECT_NE(testing::error_of([&] {
              s.set("Planes.Up", "0,1");
              PlaneOptions::from_settings(s);
            }).find("Planes.Up"),
            std::string::npos);
  EXPECT_NE(testing::error_of([&] {
              s.set("Planes.DistanceThreshold", "-1");
            }).find("Planes.DistanceThreshold"),
            std::string::npos);
}

TEST(Obstacles, CorridorAheadOfTheRobot) {
  Rng rng(4);
  SyntheticCloud c;
  c.add_rectangle(V(0, 0, 0), V::UnitX(), V::UnitY(), 3.0f, 3.0f, 6000, 0.005f, rng);  // floor
  c.add_rectangle(V(0, 3, 1), V::UnitZ(), V::UnitX(), 1.0f, 3.0f, 3000, 0.005f, rng);  // y = 3
  c.add_outliers(V(1.5f, -0.7f, 0.1f), V(1.8f, -0.4f, 0.4f), 60, rng);  // a box, at x 1.5..1.8
  const PlaneSegmentation s = PlaneSegmenter(z_up()).segment(c.points);
  ASSERT_GE(s.ground, 0);
  // Robot at (0, -0.55) heading +x (robot frame = world frame there): the box is ahead.
  Eigen::Isometry3f T_wr = Eigen::Isometry3f::Identity();
  T_wr.translation() = V(0, -0.55f, 0);
  ObstacleOptions o;
  o.length_m = 2.0;
  ObstacleResult r = find_obstacles(c.points, s, T_wr, o);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.points.size(), 60u);
  EXPECT_NEAR(r.nearest_m, 1.5f, 0.02f);
  o.length_m = 1.4;  // stops short of the box; the floor never counts
  EXPECT_FALSE(find_obstacles(c.points, s, T_wr, o).blocked);
  // Turned towards +y (yaw 90 deg): the wall at y = 3 is 2.5 m ahead of (0, 0.5).
  T_wr.linear() = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), V::UnitZ()).toRotationMatrix();
  T_wr.translation() = V(0, 0.5f, 0);
  o.length_m = 3.0;
  r = find_obstacles(c.points, s, T_wr, o);
  EXPECT_TRUE(r.blocked);
  EXPECT_NEAR(r.nearest_m, 2.5f, 0.03f);
  o.count_plane_points = false;  // only non-planar points: the wall is ignored
  EXPECT_FALSE(find_obstacles(c.points, s, T_wr, o).blocked);
}

TEST(PlaneJson, HasTheDocumentedFields) {
  std::vector<int> id;
  const SyntheticCloud c = room(id);
  const PlaneSegmentation s = PlaneSegmenter(z_up()).segment(c.points);
  const std::string j = to_json(s, 1.5);
  for (const char* key :
       {"\"time_ms\": 1.5", "\"planes\": [", "\"normal\": [", "\"d\": ", "\"label\": \"ground\"",
        "\"label\": \"wall\"", "\"inliers\": ", "\"inlier_indices\": [", "\"up\": [0, 0, 1]"})
    EXPECT_NE(j.find(key), std::string::npos) << key;
  EXPECT_NE(to_json(PlaneSegmentation{}, 0).find("\"planes\": []"), std::string::npos);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Keyframes and map points: observations, covisibility weights, the spanning tree, culling a
// keyframe (its children find new parents, its points lose an observation) and point fusion.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/random.h"
#include "motionslam/map/map.h"

namespace motionslam {
namespace {

PinholeRgbd camera() {
  PinholeRgbd c;
  c.fx = c.fy = 525, c.cx = 319.5, c.cy = 239.5, c.bf = 40, c.depth_factor = 5000;
  c.th_depth_m = 3;
  return c;
}

// A textured frame with depth everywhere, at pose T_cw.
std::shared_ptr<Frame> make_frame(uint64_t id, const SE3& T_cw, const OrbExtractor& orb) {
  Rng rng(7);
  RgbdImage img;
  img.timestamp = 0.1 * static_cast<double>(id + 1);
  img.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 110, 130));
  for (int i = 0; i < 1500; ++i) {
    const cv::Point p(int(rng.uniform_int(640)), int(rng.uniform_int(480)));
    cv::circle(img.color, p, 2 + int(rng.uniform_int(8)),
               cv::Scalar::all(double(rng.uniform_int(256))), cv::FILLED);
  }
  img.depth_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
  auto f = std::make_shared<Frame>(img, camera(), orb, id);
  f->set_pose(T_cw);
  return f;
}

struct Graph {
  Map map;
  std::vector<KeyFramePtr> kfs;
  std::vector<MapPointPtr> points;
};

// Four keyframes; keyframe k observes points [40 k, 40 k + 120) at keypoints of the same index,
// so neighbours share 80 points, keyframes two apart 40, three apart none.
void build(Graph& g) {
  const OrbExtractor orb;
  for (uint64_t k = 0; k < 4; ++k) {
    auto f = make_frame(k, SE3(Eigen::Quaterniond::Identity(), Vec3(-0.05 * k, 0, 0)), orb);
    ASSERT_GE(f->size(), 300u);
    auto kf = std::make_shared<KeyFrame>(*f, g.map.new_keyframe_id());
    g.map.add_keyframe(kf);
    g.kfs.push_back(kf);
  }
  for (int i = 0; i < 240; ++i) {
    auto p = std::make_shared<MapPoint>(g.map.new_point_id(), Vec3(0.01 * i, 0, 2), 0, 0);
    g.points.push_back(p);
    g.map.add_point(p);
  }
  for (int k = 0; k < 4; ++k) {
    for (int i = 40 * k; i < 40 * k + 120; ++i) {
      g.kfs[k]->set_map_point(i, g.points[i]);
      g.points[i]->add_observation(g.kfs[k].get(), i);
    }
    g.kfs[k]->update_connections();
  }
}

TEST(MapGraph, CovisibilityWeightsAndSpanningTree) {
  Graph g;
  build(g);
  EXPECT_EQ(g.kfs[1]->weight(g.kfs[0].get()), 80);
  EXPECT_EQ(g.kfs[2]->weight(g.kfs[0].get()), 40);
  EXPECT_EQ(g.kfs[3]->weight(g.kfs[0].get()), 0);
  EXPECT_EQ(g.kfs[0]->weight(g.kfs[1].get()), 80);  // symmetric
  const auto best = g.kfs[1]->best_covisibles(-1);
  ASSERT_EQ(best.size(), 3u);
  EXPECT_EQ(best[0]->id(), 0u);  // 80 (ties broken by smaller id)
  EXPECT_EQ(best[1]->id(), 2u);  // 80
  EXPECT_EQ(best[2]->id(), 3u);  // 40
  EXPECT_TRUE(g.kfs[0]->is_root());
  EXPECT_EQ(g.kfs[0]->parent(), nullptr);
  EXPECT_EQ(g.kfs[1]->parent(), g.kfs[0].get());  // strongest neighbour at first connection
  EXPECT_EQ(g.kfs[3]->parent(), g.kfs[2].get());
  EXPECT_EQ(g.kfs[2]->covisibles_with_weight(50).size(), 2u);
}

TEST(MapGraph, CullingReattachesChildrenAndDropsObservations) {
  Graph g;
  build(g);
  KeyFrame* k1 = g.kfs[1].get();
  ASSERT_EQ(g.kfs[2]->parent(), k1);
  EXPECT_FALSE(g.kfs[0]->set_bad());  // the root is never culled
  const SE3 T_c1_w = k1->T_cw();
  ASSERT_TRUE(k1->set_bad());
  g.map.erase_keyframe(k1->id());
  // Keyframe 2 moves under keyframe 0 (its only link to a candidate), 3 stays under 2.
  EXPECT_EQ(g.kfs[2]->parent(), g.kfs[0].get());
  EXPECT_EQ(g.kfs[3]->parent(), g.kfs[2].get());
  EXPECT_EQ(g.kfs[0]->weight(k1), 0);
  // The culled keyframe keeps its pose relative to its parent for the trajectory.
  EXPECT_LT(((k1->T_c_parent() * g.kfs[0]->T_cw()).translation() - T_c1_w.translation()).norm(),
            1e-12);
  // Points it observed lost the observation; those seen only by it and one other turn bad.
  EXPECT_FALSE(g.points[100]->observed_by(k1));
  EXPECT_TRUE(g.points[45]->is_bad());   // keyframes 0 and 1 only -> one left
  EXPECT_FALSE(g.points[90]->is_bad());  // keyframes 0, 1, 2
  EXPECT_GT(g.map.purge_bad_points(), 0u);
  EXPECT_FALSE(g.map.points().count(g.points[45]->id()));
}

TEST(MapGraph, FusionMovesObservationsToTheSurvivor) {
  Graph g;
  build(g);
  MapPointPtr a = g.points[130], b = g.points[200];  // a: keyframes 1-3, b: keyframes 2-3
  const int idx_b_in_3 = b->index_in(g.kfs[3].get());
  b->replace_with(a);
  EXPECT_TRUE(b->is_bad());
  EXPECT_EQ(b->replaced_by(), a);
  // Keyframe 3 saw both: it keeps a and drops its view of b.
  EXPECT_EQ(g.kfs[3]->map_point(idx_b_in_3), nullptr);
  EXPECT_EQ(a->n_observations(), 3);
  EXPECT_FALSE(a->descriptor().empty());
}

TEST(MapGraph, ReferenceIndexFollowsTheReferenceKeyFrame) {
  Graph g;
  build(g);
  // Point 90: keyframes 0, 1, 2 at keypoint 90; keyframe 0 made it.
  MapPoint& p = *g.points[90];
  const auto agrees = [&] {
    return p.reference_index() == (p.reference() ? p.index_in(p.reference()) : -1);
  };
  ASSERT_EQ(p.reference(), g.kfs[0].get());
  EXPECT_EQ(p.reference_index(), 90);
  p.add_observation(g.kfs[0].get(), 91);  // the reference's keypoint changes
  EXPECT_EQ(p.reference_index(), 91);
  p.erase_observation(g.kfs[0].get());  // the reference goes: the next observer takes over
  EXPECT_EQ(p.reference(), g.kfs[1].get());
  EXPECT_TRUE(agrees());
  p.erase_observation(g.kfs[2].get());  // not the reference: unchanged; one observer left -> bad
  EXPECT_TRUE(p.is_bad());
  EXPECT_EQ(p.reference_index(), -1);
  EXPECT_TRUE(agrees());
  // Weighted observations, by the early-stopping count too (depth everywhere: 2 each).
  const MapPoint& q = *g.points[100];  // keyframes 0, 1 and 2
  EXPECT_EQ(q.weighted_observations(), 6);
  EXPECT_GE(q.weighted_observations(6), 6);
  EXPECT_LT(q.weighted_observations(7), 7);
  EXPECT_EQ(q.weighted_observations(3), 4);  // stops at the first count >= 3
  EXPECT_EQ(q.weighted_observations(0), 0);  // nothing to count
}

TEST(MapGraph, NormalAndScaleRange) {
  Graph g;
  build(g);
  MapPointPtr p = g.points[100];
  p->update_normal_and_depth();
  EXPECT_NEAR(p->normal().norm(), 1.0, 0.05);  // cameras look along +z at the point
  EXPECT_GT(p->normal().z(), 0.9);
  EXPECT_GT(p->max_distance(), p->min_distance());
  const double log_scale = std::log(1.2);
  EXPECT_EQ(p->predict_level(p->max_distance() / 1.2 * 1.0001, log_scale, 8), 0);
  EXPECT_GT(p->predict_level(p->min_distance() * 1.5, log_scale, 8), 0);
}

}  // namespace
}  // namespace motionslam

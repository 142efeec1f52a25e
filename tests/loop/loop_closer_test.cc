// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Place recognition and loop verification on rendered views of the synthetic loop scenario:
// keyframes at the start of the lap, half way round (other walls) and at its end (back at the
// start, with a drifted pose estimate). The database ranks the start first for the end views,
// and verification recovers the drift-free pose; a view of other walls is rejected.
#include "motionslam/loop/loop_closer.h"

#include <gtest/gtest.h>

#include "motionslam/core/camera.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::source_dir;

class LoopScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    settings_ = new Settings(Settings::load(source_dir() + "/config/synthetic.yaml"));
    voc_ = new Vocabulary(Vocabulary::load(source_dir() + "/config/orb_vocabulary.msv"));
  }
  static void TearDownTestSuite() {
    delete settings_;
    delete voc_;
  }

  LoopScene()
      : world_(sim::load_scenario(sim::resolve_scenario_path("loop"))),
        renderer_(world_),
        cam_(PinholeRgbd::from_settings(*settings_)),
        orb_(OrbOptions::from_settings(*settings_)) {}

  std::shared_ptr<Frame> frame(int i, const SE3& drift) {
    const double t = world_.frame_time(i);
    const SE3 T_wc = world_.camera_pose(t);
    auto f = std::make_shared<Frame>(
        renderer_.render(world_, t, T_wc, static_cast<uint64_t>(i)).to_rgbd(t), cam_, orb_, i);
    f->set_pose(T_wc.inverse() * drift);  // drift maps the estimate's world into the true one
    return f;
  }

  // A keyframe of frame i with a map point from the depth of each keypoint.
  KeyFramePtr keyframe(int i, const SE3& drift = SE3()) {
    auto f = frame(i, drift);
    auto kf = std::make_shared<KeyFrame>(*f, map_.new_keyframe_id());
    map_.add_keyframe(kf);
    for (size_t k = 0; k < kf->size(); ++k) {
      if (!(kf->depth(k) > 0)) continue;
      auto p = std::make_shared<MapPoint>(map_.new_point_id(), kf->unproject_world(k), kf->id(),
                                          f->id());
      p->add_observation(kf.get(), static_cast<int>(k));
      kf->set_map_point(k, p);
      p->compute_distinctive_descriptor();
      p->update_normal_and_depth();
      map_.add_point(p);
    }
    return kf;
  }

  SE3 true_T_cw(int i) const { return world_.camera_pose(world_.frame_time(i)).inverse(); }

  static Settings* settings_;
  static Vocabulary* voc_;
  sim::World world_;
  sim::Renderer renderer_;
  PinholeRgbd cam_;
  OrbExtractor orb_;
  Map map_;
};
Settings* LoopScene::settings_ = nullptr;
Vocabulary* LoopScene::voc_ = nullptr;

const SE3 kDrift(Eigen::Quaterniond(Eigen::AngleAxisd(0.06, Vec3(0.2, 0.3, 1).normalized())),
                 Vec3(0.15, -0.10, 0.05));

TEST_F(LoopScene, DatabaseRanksTheSamePlaceFirst) {
  KeyFrameDatabase db(*voc_);
  std::vector<KeyFramePtr> start, middle;
  for (int i : {0, 20}) start.push_back(keyframe(i));
  for (int i : {225, 450, 675}) middle.push_back(keyframe(i));
  for (const auto& kf : start) db.add(kf, keyframe_bow(*voc_, *kf));
  for (const auto& kf : middle) db.add(kf, keyframe_bow(*voc_, *kf));
  ASSERT_EQ(db.size(), 5u);
  const KeyFramePtr end = keyframe(895, kDrift);
  const BowVector q = keyframe_bow(*voc_, *end);
  const auto loop = db.loop_candidates(*end, q, 0.0);
  ASSERT_FALSE(loop.empty());
  EXPECT_TRUE(loop.front() == start[0] || loop.front() == start[1]) << loop.front()->frame_id();
  // The same place scores clearly above the other walls.
  const double same = Vocabulary::score(q, db.bow(start[0]->id()));
  for (const auto& kf : middle) EXPECT_GT(same, 1.4 * Vocabulary::score(q, db.bow(kf->id())));
  const auto f = frame(900, kDrift);
  const LoopOptions lo;
  LoopCloser closer(map_, *voc_, lo);
  for (const auto& kf : start) closer.database().add(kf, keyframe_bow(*voc_, *kf));
  for (const auto& kf : middle) closer.database().add(kf, keyframe_bow(*voc_, *kf));
  const auto reloc = closer.relocalization_candidates(*f);
  ASSERT_FALSE(reloc.empty());
  EXPECT_TRUE(reloc.front() == start[0] || reloc.front() == start[1]);
  // The LSH index with descriptor voting ranks the same place first too.
  KeyFrameDatabase lsh(*voc_, PlaceIndex::Lsh);
  for (const auto& kf : start) lsh.add(kf, {});
  for (const auto& kf : middle) lsh.add(kf, {});
  const auto lsh_loop = lsh.loop_candidates(*end, q);
  ASSERT_FALSE(lsh_loop.empty());
  EXPECT_TRUE(lsh_loop.front() == start[0] || lsh_loop.front() == start[1])
      << lsh_loop.front()->frame_id();
  const auto lsh_reloc =
      lsh.relocalization_candidates(PlaceQuery{&f->descriptors(), &f->is_static(), nullptr});
  ASSERT_FALSE(lsh_reloc.empty());
  EXPECT_TRUE(lsh_reloc.front() == start[0] || lsh_reloc.front() == start[1]);
  EXPECT_THROW(lsh.relocalization_candidates(q), Error);  // a vector alone is no lsh query
  // A culled keyframe leaves the databases.
  ASSERT_TRUE(middle[1]->parent() == nullptr);
  middle[1]->change_parent(start[0]);
  ASSERT_TRUE(middle[1]->set_bad());
  EXPECT_EQ(db.purge_bad(), 1u);
  EXPECT_EQ(db.size(), 4u);
  EXPECT_EQ(lsh.purge_bad(), 1u);
  for (const auto& [kf, score] :
       lsh.scores(PlaceQuery{&f->descriptors(), &f->is_static(), nullptr}))
    EXPECT_NE(kf, middle[1]);
  // Not reproducible, so refused in deterministic runs; an unknown index is an error.
  Settings s = *settings_;
  s.set("Loop.Database", "lsh");
  s.set("System.Deterministic", "1");
  EXPECT_THROW(LoopOptions::from_settings(s), Error);
  s.set("System.Deterministic", "0");
  EXPECT_EQ(LoopOptions::from_settings(s).database, PlaceIndex::Lsh);
  EXPECT_THROW(parse_place_index("flann"), Error);
}

TEST_F(LoopScene, VerificationRecoversTheDriftFreePoseAndRejectsOtherPlaces) {
  const KeyFramePtr start = keyframe(0);
  const KeyFramePtr other = keyframe(450);
  const KeyFramePtr end = keyframe(890, kDrift);
  LoopCloser closer(map_, *voc_, LoopOptions());
  LoopCloser::Match m;
  ASSERT_TRUE(closer.verify(end, start, m));
  EXPECT_GE(m.ransac_inliers, 20);
  EXPECT_GE(m.matches, 40);
  const SE3 truth = true_T_cw(890);
  const double before = (end->center() - truth.inverse().translation()).norm();
  const double after = (m.T_cw.inverse().translation() - truth.inverse().translation()).norm();
  EXPECT_GT(before, 0.15);
  EXPECT_LT(after, 0.02);
  EXPECT_LT((m.T_cw * truth.inverse()).angle(), 0.01);
  LoopCloser::Match none;
  EXPECT_FALSE(closer.verify(end, other, none));
}

}  // namespace
}  // namespace motionslam

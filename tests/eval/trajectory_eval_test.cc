// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/eval/trajectory_eval.h"

#include <gtest/gtest.h>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"

namespace motionslam {
namespace {

// A wavy 30 Hz trajectory with rotation.
Trajectory make_gt(int n, double t0 = 100.0) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = i / 30.0;
    const Vec3 p(std::sin(s), 0.5 * std::cos(0.7 * s), 0.1 * s);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * std::sin(s), Vec3::UnitZ()) *
                               Eigen::AngleAxisd(0.2 * s, Vec3::UnitX()));
    t.push_back(t0 + s, SE3(q, p));
  }
  return t;
}

Trajectory transform(const Trajectory& t, const SE3& T, double scale = 1.0) {
  Trajectory out;
  for (size_t i = 0; i < t.size(); ++i) {
    const SE3& P = t.poses[i];
    out.push_back(t.stamps[i], SE3(T.rotation() * P.rotation(),
                                   scale * (T.rotation() * P.translation()) + T.translation()));
  }
  return out;
}

TEST(ErrorStats, KnownValues) {
  const ErrorStats s = ErrorStats::of({3, 1, 4, 1, 5, 9});
  EXPECT_EQ(s.count, 6u);
  EXPECT_DOUBLE_EQ(s.mean, 23.0 / 6);
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 9);
  EXPECT_DOUBLE_EQ(s.sse, 133);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(133.0 / 6));
  EXPECT_NEAR(s.std, std::sqrt(133.0 / 6 - (23.0 / 6) * (23.0 / 6)), 1e-12);
  EXPECT_DOUBLE_EQ(ErrorStats::of({2, 7, 4}).median, 4);
}

TEST(Umeyama, RecoversSimilarity) {
  Rng rng(4);
  std::vector<Vec3> src, dst;
  const Mat3 R = Eigen::AngleAxisd(1.1, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 t(0.5, -2, 3);
  for (int i = 0; i < 50; ++i) {
    src.emplace_back(rng.normal(), rng.normal(), rng.normal());
    dst.push_back(2.5 * R * src.back() + t);
  }
  const Similarity s = umeyama(src, dst, true);
  EXPECT_NEAR(s.s, 2.5, 1e-12);
  EXPECT_LT((s.R - R).norm(), 1e-12);
  EXPECT_LT((s.t - t).norm(), 1e-12);
  const Similarity rigid = umeyama(src, dst, false);
  EXPECT_EQ(rigid.s, 1.0);
  EXPECT_LT((rigid.R - R).norm(), 1e-12);  // rotation is scale-independent
  EXPECT_NEAR(rigid.R.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, NeverReturnsAReflection) {
  // Mirror image of a point set: the best proper rotation, det = +1.
  std::vector<Vec3> src = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {-1, 2, 0}};
  std::vector<Vec3> dst;
  for (const auto& p : src) dst.emplace_back(-p.x(), p.y(), p.z());
  EXPECT_NEAR(umeyama(src, dst, false).R.determinant(), 1.0, 1e-12);
  EXPECT_THROW(umeyama({{0, 0, 0}, {1, 1, 1}}, {{0, 0, 0}, {1, 1, 1}}, false), Error);
  EXPECT_THROW(umeyama({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, true),
               Error);
}

TEST(Association, NearestFollowsEvoUniqueFollowsTum) {
  // gt at 0, 0.1, 0.2; estimate at 0.004 and 0.006 both nearest to gt 0.
  const std::vector<double> gt = {0.0, 0.1, 0.2}, est = {0.004, 0.006, 0.196};
  const PosePairs nearest = associate_trajectories(gt, est, 0.02, AssociationMethod::Nearest);
  ASSERT_EQ(nearest.size(), 3u);
  EXPECT_EQ(nearest[0], (std::pair<size_t, size_t>{0, 0}));
  EXPECT_EQ(nearest[1], (std::pair<size_t, size_t>{0, 1}));  // gt pose 0 used twice, as evo does
  const PosePairs unique = associate_trajectories(gt, est, 0.02, AssociationMethod::Unique);
  ASSERT_EQ(unique.size(), 2u);
  EXPECT_EQ(unique[0], (std::pair<size_t, size_t>{0, 0}));
  EXPECT_EQ(unique[1], (std::pair<size_t, size_t>{2, 2}));
  // Ties go to the earlier pose (evo), and the window is inclusive.
  const PosePairs tie =
      associate_trajectories({1.0, 2.0, 3.0}, {1.5}, 0.5, AssociationMethod::Nearest);
  ASSERT_EQ(tie.size(), 1u);
  EXPECT_EQ(tie[0].first, 0u);
}

TEST(Ate, InvariantToRigidMotionUnderSe3AlignmentOnly) {
  const Trajectory gt = make_gt(300);
  const SE3 T(Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Vec3(0, 1, 1).normalized())),
              Vec3(3, -1, 2));
  const Trajectory est = transform(gt, T);
  TrajectoryEvalOptions opt;
  const TrajectoryEvaluation ev = evaluate_trajectory(gt, est, opt);
  EXPECT_EQ(ev.pairs.size(), 300u);
  EXPECT_LT(ev.ate.trans.rmse, 1e-9);
  EXPECT_LT(ev.ate.rot_deg.max, 1e-6);
  EXPECT_LT(ev.rpe.trans.max, 1e-9);
  opt.alignment = Alignment::None;
  EXPECT_GT(evaluate_trajectory(gt, est, opt).ate.trans.rmse, 1.0);
  // A scaled copy needs Sim3.
  const Trajectory scaled = transform(gt, T, 0.5);
  opt.alignment = Alignment::SE3;
  EXPECT_GT(evaluate_trajectory(gt, scaled, opt).ate.trans.rmse, 0.05);
  opt.alignment = Alignment::Sim3;
  const TrajectoryEvaluation sim = evaluate_trajectory(gt, scaled, opt);
  EXPECT_NEAR(sim.alignment.s, 2.0, 1e-9);
  EXPECT_LT(sim.ate.trans.rmse, 1e-9);
  EXPECT_LT(sim.rpe.trans.rmse, 1e-9);
}

TEST(Ate, ConstantOffsetGivesThatError) {
  const Trajectory gt = make_gt(90);
  Trajectory est = gt;
  for (size_t i = 0; i < est.size(); ++i)
    est.poses[i] = SE3(est.poses[i].rotation(),
                       est.poses[i].translation() + Vec3(0, 0, (i % 2 ? 0.01 : -0.01)));
  TrajectoryEvalOptions opt;
  opt.alignment = Alignment::None;
  const TrajectoryEvaluation ev = evaluate_trajectory(gt, est, opt);
  EXPECT_NEAR(ev.ate.trans.rmse, 0.01, 1e-12);
  EXPECT_NEAR(ev.ate.trans.std, 0.0, 1e-12);
}

TEST(Rpe, DriftPerDeltaAndPairCounts) {
  // The estimate gains 1 mm of x per frame in its own frame; RPE per 30 frames is 30 mm.
  const Trajectory gt = make_gt(301);
  Trajectory est;
  for (size_t i = 0; i < gt.size(); ++i) {
    est.push_back(gt.stamps[i], SE3(Eigen::Quaterniond::Identity(), Vec3(0.001 * i, 0, 0)));
  }
  Trajectory gt_straight;
  for (size_t i = 0; i < gt.size(); ++i) gt_straight.push_back(gt.stamps[i], SE3());
  TrajectoryEvalOptions opt;
  opt.alignment = Alignment::None;
  opt.delta = 30;
  opt.delta_unit = DeltaUnit::Frames;
  TrajectoryEvaluation ev = evaluate_trajectory(gt_straight, est, opt);
  EXPECT_EQ(ev.rpe.pairs, 10u);  // (0,30), (30,60), ..., (270,300)
  EXPECT_NEAR(ev.rpe.trans.rmse, 0.030, 1e-12);
  opt.all_pairs = true;
  EXPECT_EQ(evaluate_trajectory(gt_straight, est, opt).rpe.pairs, 271u);
  opt.delta = 1;
  opt.delta_unit = DeltaUnit::Seconds;
  ev = evaluate_trajectory(gt_straight, est, opt);
  EXPECT_EQ(ev.rpe.pairs, 271u);  // every frame with a frame 1 s later
  EXPECT_NEAR(ev.rpe.trans.rmse, 0.030, 1e-9);
  EXPECT_NEAR(ev.rpe.rot_deg.max, 0.0, 1e-9);
}

TEST(Rpe, RotationErrorInDegrees) {
  Trajectory gt, est;
  for (int i = 0; i < 61; ++i) {
    gt.push_back(i / 30.0, SE3());
    est.push_back(
        i / 30.0,
        SE3(Eigen::Quaterniond(Eigen::AngleAxisd(i * M_PI / 180.0, Vec3::UnitY())), Vec3::Zero()));
  }
  TrajectoryEvalOptions opt;
  opt.alignment = Alignment::None;
  opt.delta = 10;
  opt.delta_unit = DeltaUnit::Frames;
  const TrajectoryEvaluation ev = evaluate_trajectory(gt, est, opt);
  EXPECT_NEAR(ev.rpe.rot_deg.mean, 10.0, 1e-9);
  EXPECT_NEAR(ev.ate.rot_deg.max, 60.0, 1e-9);
}

TEST(TrajectoryEval, ClearErrorsAndJson) {
  const Trajectory gt = make_gt(30);
  Trajectory far = make_gt(30, 5000.0);
  EXPECT_THROW(evaluate_trajectory(gt, far), Error);
  TrajectoryEvalOptions bad;
  bad.delta = 2.5;
  bad.delta_unit = DeltaUnit::Frames;
  EXPECT_THROW(evaluate_trajectory(gt, gt, bad), Error);
  bad = {};
  bad.max_diff = 0;
  EXPECT_THROW(bad.validate(), Error);
  const std::string json = to_json(evaluate_trajectory(gt, gt));
  for (const char* key : {"\"ate\"", "\"rmse\"", "\"rpe\"", "\"trans\"", "\"rot\"", "\"alignment\"",
                          "\"association\"", "\"matched\": 30"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace motionslam

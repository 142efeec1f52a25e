// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/pose_optimizer.h"

#include <gtest/gtest.h>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"

namespace motionslam {
namespace {

PinholeRgbd camera() {
  PinholeRgbd c;
  c.fx = c.fy = 525, c.cx = 319.5, c.cy = 239.5, c.bf = 40, c.th_depth_m = 3, c.depth_factor = 5000;
  return c;
}

struct Problem {
  SE3 T_true;
  std::vector<PoseObservation> obs;
  std::vector<uint8_t> planted_outlier;
};

// n points in front of the camera seen with 1 px noise; a fraction replaced by gross outliers.
Problem make_problem(int n, double outlier_fraction, uint64_t seed) {
  Rng rng(seed);
  const PinholeRgbd cam = camera();
  Problem p;
  p.T_true = SE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3(0.2, 1, 0.1).normalized())),
                 Vec3(0.2, -0.1, 0.5));
  const SE3 T_wc = p.T_true.inverse();
  for (int i = 0; i < n; ++i) {
    const double z = rng.uniform(0.8, 6.0);
    const Vec3 pc = cam.unproject(rng.uniform(0, 640), rng.uniform(0, 480), z);
    PoseObservation o;
    o.p_w = T_wc * pc;
    const int level = static_cast<int>(rng.uniform_int(4));
    const double sigma = std::pow(1.2, level);
    o.inv_sigma2 = 1.0 / (sigma * sigma);
    const Eigen::Vector2d uv = cam.project(pc);
    o.uv = uv + Eigen::Vector2d(rng.normal(0, 0.7 * sigma), rng.normal(0, 0.7 * sigma));
    o.u_right = z < cam.th_depth_m ? uv.x() - cam.bf / z + rng.normal(0, 0.7 * sigma) : -1.0;
    const bool outlier = rng.bernoulli(outlier_fraction);
    if (outlier)
      o.uv += Eigen::Vector2d(rng.uniform(15, 60) * (rng.bernoulli(0.5) ? 1 : -1),
                              rng.uniform(-60, 60));
    p.obs.push_back(o);
    p.planted_outlier.push_back(outlier);
  }
  return p;
}

TEST(PoseOptimizer, RecoversPerturbedPoseAndFlagsOutliers) {
  const Problem p = make_problem(400, 0.3, 1);
  const SE3 perturb = SE3::exp((Vec6() << 0.05, -0.04, 0.06, 0.03, -0.02, 0.04).finished());
  const PoseOptimizationResult r = optimize_pose(perturb * p.T_true, p.obs, camera());
  ASSERT_TRUE(r.converged);
  const SE3 err = r.T_cw * p.T_true.inverse();
  EXPECT_LT(err.translation().norm(), 0.01);
  EXPECT_LT(err.angle() * 180 / M_PI, 0.2);
  int tp = 0, fp = 0, fn = 0;
  for (size_t i = 0; i < p.obs.size(); ++i) {
    const bool flagged = !r.inlier[i];
    tp += flagged && p.planted_outlier[i];
    fp += flagged && !p.planted_outlier[i];
    fn += !flagged && p.planted_outlier[i];
  }
  EXPECT_EQ(fn, 0) << "every planted outlier is a position outlier";
  EXPECT_LT(fp, 0.08 * 400) << "few true observations are rejected (chi2 at 95 %)";
  EXPECT_GT(tp, 80);
  EXPECT_EQ(r.n_inliers, static_cast<int>(std::count(r.inlier.begin(), r.inlier.end(), 1)));
}

TEST(PoseOptimizer, WithoutRobustnessOutliersWouldWin) {
  // The same problem, one plain least-squares round: the pose is pulled away, which is what the
  // robust rounds prevent (the test above passes only because of them).
  const Problem p = make_problem(400, 0.3, 1);
  PoseOptimizerOptions opt;
  opt.rounds = 1;
  opt.robust_rounds = 0;
  const PoseOptimizationResult r = optimize_pose(p.T_true, p.obs, camera(), opt);
  EXPECT_GT((r.T_cw * p.T_true.inverse()).translation().norm(), 0.01);
}

TEST(PoseOptimizer, DeterministicAndTooFewPoints) {
  const Problem p = make_problem(100, 0.1, 2);
  const PoseOptimizationResult a = optimize_pose(p.T_true, p.obs, camera());
  const PoseOptimizationResult b = optimize_pose(p.T_true, p.obs, camera());
  EXPECT_EQ(a.T_cw.matrix(), b.T_cw.matrix());
  EXPECT_EQ(a.inlier, b.inlier);
  std::vector<PoseObservation> two(p.obs.begin(), p.obs.begin() + 2);
  const PoseOptimizationResult c = optimize_pose(p.T_true, two, camera());
  EXPECT_FALSE(c.converged);
  EXPECT_EQ(c.T_cw.matrix(), p.T_true.matrix());
  EXPECT_THROW(optimize_pose(SE3(Eigen::Quaterniond::Identity(), Vec3(NAN, 0, 0)), p.obs, camera()),
               Error);
}

TEST(PoseOptimizer, PointsBehindTheCameraAreOutliers) {
  Problem p = make_problem(60, 0.0, 3);
  PoseObservation behind = p.obs[0];
  behind.p_w = p.T_true.inverse() * Vec3(0.1, 0.1, -2.0);
  p.obs.push_back(behind);
  const PoseOptimizationResult r = optimize_pose(p.T_true, p.obs, camera());
  EXPECT_EQ(r.inlier.back(), 0);
  EXPECT_TRUE(std::isinf(r.chi2.back()));
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/bundle_adjuster.h"

#include <gtest/gtest.h>

#include <atomic>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"

namespace motionslam {
namespace {

PinholeRgbd camera() {
  PinholeRgbd c;
  c.fx = c.fy = 525, c.cx = 319.5, c.cy = 239.5, c.bf = 40, c.th_depth_m = 3, c.depth_factor = 5000;
  return c;
}

struct Synthetic {
  BundleProblem problem;
  std::vector<SE3> true_poses;
  std::vector<Vec3> true_points;
  std::vector<uint8_t> planted_outlier;
};

// Five cameras along a line looking at points 2-5 m away; poses (but the first two, held
// fixed) and points perturbed; 1 px noise; a few gross outliers.
Synthetic make(uint64_t seed, double outlier_fraction) {
  Rng rng(seed);
  Synthetic s;
  s.problem.camera = camera();
  for (int k = 0; k < 5; ++k) {
    const SE3 T_wc(Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * k, Vec3::UnitY())),
                   Vec3(0.15 * k, 0.02 * k, 0));
    s.true_poses.push_back(T_wc.inverse());
  }
  for (int i = 0; i < 300; ++i)
    s.true_points.push_back(Vec3(rng.uniform(-2, 3), rng.uniform(-1.5, 1.5), rng.uniform(2, 5)));
  for (size_t k = 0; k < s.true_poses.size(); ++k) {
    BundleProblem::Pose pose;
    pose.fixed = k < 2;
    pose.T_cw =
        pose.fixed
            ? s.true_poses[k]
            : SE3::exp((Vec6() << rng.normal(0, 0.02), rng.normal(0, 0.02), rng.normal(0, 0.02),
                        rng.normal(0, 0.01), rng.normal(0, 0.01), rng.normal(0, 0.01))
                           .finished()) *
                  s.true_poses[k];
    s.problem.poses.push_back(pose);
  }
  for (const Vec3& p : s.true_points)
    s.problem.points.push_back(p +
                               Vec3(rng.normal(0, 0.03), rng.normal(0, 0.03), rng.normal(0, 0.03)));
  const PinholeRgbd cam = camera();
  for (size_t k = 0; k < s.true_poses.size(); ++k)
    for (size_t i = 0; i < s.true_points.size(); ++i) {
      const Vec3 pc = s.true_poses[k] * s.true_points[i];
      const Eigen::Vector2d uv = cam.project(pc);
      if (uv.x() < 0 || uv.x() >= 640 || uv.y() < 0 || uv.y() >= 480) continue;
      BundleProblem::Observation o;
      o.pose = static_cast<int>(k), o.point = static_cast<int>(i);
      o.uv = uv + Eigen::Vector2d(rng.normal(0, 1), rng.normal(0, 1));
      o.u_right = pc.z() < 3 ? uv.x() - cam.bf / pc.z() + rng.normal(0, 1) : -1;
      const bool outlier = rng.bernoulli(outlier_fraction);
      if (outlier) o.uv += Eigen::Vector2d(rng.uniform(20, 50), rng.uniform(-50, 50));
      s.problem.observations.push_back(o);
      s.planted_outlier.push_back(outlier);
    }
  return s;
}

TEST(BundleAdjuster, ReducesReprojectionErrorAndRecoversPoses) {
  Synthetic s = make(3, 0.0);
  const std::vector<SE3> fixed = {s.problem.poses[0].T_cw, s.problem.poses[1].T_cw};
  const BundleResult r = bundle_adjust(s.problem);
  EXPECT_GT(r.initial_rmse_px, 5.0);
  EXPECT_LT(r.final_rmse_px, 1.6);  // 1 px noise per axis -> about sqrt(2)
  EXPECT_LT(r.final_rmse_px, 0.3 * r.initial_rmse_px);
  for (int k = 0; k < 2; ++k)  // fixed poses did not move
    EXPECT_EQ(s.problem.poses[k].T_cw.translation(), fixed[k].translation());
  for (size_t k = 2; k < s.true_poses.size(); ++k) {
    const SE3 e = s.problem.poses[k].T_cw * s.true_poses[k].inverse();
    EXPECT_LT(e.translation().norm(), 0.01) << "pose " << k;
    EXPECT_LT(e.angle(), 0.002) << "pose " << k;
  }
}

TEST(BundleAdjuster, FlagsPlantedOutliers) {
  Synthetic s = make(4, 0.1);
  const BundleResult r = bundle_adjust(s.problem);
  int caught = 0, planted = 0, false_alarms = 0;
  for (size_t i = 0; i < s.planted_outlier.size(); ++i) {
    planted += s.planted_outlier[i];
    if (s.planted_outlier[i] && !r.inlier[i]) ++caught;
    if (!s.planted_outlier[i] && !r.inlier[i]) ++false_alarms;
  }
  ASSERT_GT(planted, 20);
  EXPECT_GE(caught, planted * 95 / 100);
  // The thresholds are 95 % chi-square quantiles: about 5 % of good observations exceed them.
  EXPECT_LT(false_alarms, static_cast<int>(s.planted_outlier.size()) * 8 / 100);
  for (size_t k = 2; k < s.true_poses.size(); ++k) {
    const SE3 e = s.problem.poses[k].T_cw * s.true_poses[k].inverse();
    EXPECT_LT(e.translation().norm(), 0.02) << "pose " << k;
  }
}

TEST(BundleAdjuster, AbortFlagStopsEarly) {
  Synthetic s = make(5, 0.0);
  std::atomic<bool> stop{true};
  BundleOptions opt;
  opt.abort = &stop;
  const BundleResult r = bundle_adjust(s.problem, opt);
  EXPECT_TRUE(r.aborted);
  EXPECT_LE(r.iterations, 2);
}

TEST(BundleAdjuster, RejectsBadInput) {
  Synthetic s = make(6, 0.0);
  s.problem.observations[0].point = 100000;
  EXPECT_THROW(bundle_adjust(s.problem), Error);
  s = make(6, 0.0);
  s.problem.points[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(bundle_adjust(s.problem), Error);
}

}  // namespace
}  // namespace motionslam

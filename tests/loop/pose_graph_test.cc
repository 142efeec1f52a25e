// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Pose graph: a drifting chain of poses closed by a loop edge comes back to the truth, fixed
// nodes stay put, bad graphs are errors.
#include "motionslam/optim/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {

// Camera i on a circle of radius 2 m, looking outward (T_cw).
SE3 truth(int i, int n) {
  const double a = 2 * M_PI * i / n;
  const Mat3 R_wc =
      (Eigen::AngleAxisd(a, Vec3::UnitZ()) * Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitX()))
          .toRotationMatrix();
  const SE3 T_wc(R_wc, Vec3(2 * std::cos(a), 2 * std::sin(a), 1.0));
  return T_wc.inverse();
}

TEST(PoseGraph, LoopEdgeRemovesDrift) {
  constexpr int n = 40;
  PoseGraph g;
  // Odometry with a small bias per step: the estimate drifts.
  const SE3 bias = SE3::exp((Vec6() << 0.01, -0.005, 0.004, 0.002, 0.003, -0.002).finished());
  SE3 est = truth(0, n);
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      const SE3 T_rel = truth(i, n) * truth(i - 1, n).inverse();  // T_i,i-1
      est = bias * T_rel * est;
      g.edges.push_back({i, i - 1, T_rel, 1.0});
    }
    g.nodes.push_back({est, i == 0});
  }
  const double drift_before =
      (g.nodes[n - 1].T_cw.inverse().translation() - truth(n - 1, n).inverse().translation())
          .norm();
  EXPECT_GT(drift_before, 0.2);
  g.edges.push_back({n - 1, 0, truth(n - 1, n) * truth(0, n).inverse(), 1.0});  // the loop
  const PoseGraphResult r = optimize_pose_graph(g);
  ASSERT_TRUE(r.usable);
  EXPECT_LT(r.final_cost, r.initial_cost);
  double worst = 0;
  for (int i = 0; i < n; ++i)
    worst = std::max(
        worst,
        (g.nodes[i].T_cw.inverse().translation() - truth(i, n).inverse().translation()).norm());
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT((g.nodes[0].T_cw.translation() - truth(0, n).translation()).norm(), 1e-12);
}

TEST(PoseGraph, BadGraphsAreErrors) {
  PoseGraph g;
  g.nodes.resize(2);
  g.edges.push_back({0, 2, SE3(), 1.0});
  EXPECT_NE(testing::error_of([&] { optimize_pose_graph(g); }).find("edge 0"), std::string::npos);
  g.edges[0] = {0, 0, SE3(), 1.0};
  EXPECT_FALSE(testing::error_of([&] { optimize_pose_graph(g); }).empty());
  g.edges[0] = {0, 1, SE3(), 0.0};
  EXPECT_NE(testing::error_of([&] { optimize_pose_graph(g); }).find("weight"), std::string::npos);
}

}  // namespace
}  // namespace motionslam

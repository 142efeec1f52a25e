// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/se3.h"

#include <gtest/gtest.h>

#include "motionslam/core/random.h"

namespace motionslam {
namespace {

SE3 random_pose(Rng& rng, double max_angle = 3.0) {
  Vec3 axis(rng.normal(), rng.normal(), rng.normal());
  axis.normalize();
  const double angle = rng.uniform(0.0, max_angle);
  return SE3(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)),
             Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)));
}

TEST(Se3, ExpLogRoundTrip) {
  Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    const SE3 T = random_pose(rng);
    const SE3 back = SE3::exp(T.log());
    EXPECT_LT((back.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-10) << i;
  }
  // Near identity and near pi the closed forms switch branches.
  for (double angle : {0.0, 1e-10, 1e-6, M_PI - 1e-9}) {
    Vec6 xi;
    xi << 0.3, -0.2, 0.1, angle, 0, 0;
    EXPECT_LT((SE3::exp(xi).log() - xi).norm(), 1e-8) << angle;
  }
}

TEST(Se3, InverseAndComposition) {
  Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    const SE3 A = random_pose(rng), B = random_pose(rng);
    const Vec3 p(rng.normal(), rng.normal(), rng.normal());
    EXPECT_LT(((A * B) * p - A * (B * p)).norm(), 1e-12);
    EXPECT_LT((A.inverse() * (A * p) - p).norm(), 1e-12);
    EXPECT_LT(((A * B).matrix() - A.matrix() * B.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Se3, AngleAndFiniteness) {
  const SE3 R(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3::UnitZ())), Vec3::Zero());
  EXPECT_NEAR(R.angle(), 0.7, 1e-12);
  EXPECT_NEAR(so3_log(R.rotation_matrix()).norm(), 0.7, 1e-12);
  EXPECT_TRUE(R.is_finite());
  const SE3 bad(Eigen::Quaterniond::Identity(), Vec3(std::nan(""), 0, 0));
  EXPECT_FALSE(bad.is_finite());
}

TEST(Se3, FromMatrixReorthonormalises) {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix() * 1.001;
  T(0, 3) = 2;
  const SE3 s = SE3::from_matrix(T);
  EXPECT_NEAR(s.rotation().norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.angle(), 0.3, 1e-6);
  EXPECT_EQ(s.translation().x(), 2);
}

TEST(Se3, SkewIsCrossProduct) {
  const Vec3 a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The follow-target rule without LCM (control/target_choice.h): which mobile object is followed,
// and where it is from the robot.
#include "motionslam/control/target_choice.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motionslam::control {
namespace {

TargetCandidate object(int32_t id, int n_points, const Vec3& p, const Vec3& v = Vec3::Zero()) {
  TargetCandidate c;
  c.id = id, c.n_points = n_points, c.position_w = p, c.velocity_w = v;
  return c;
}

TEST(TargetChoice, MostPointsThenNearestAndTheCurrentOneIsKept) {
  TargetChooser c;
  EXPECT_EQ(c.choose({}, Vec3::Zero()), -1);
  EXPECT_EQ(c.current(), -1);
  const auto a = object(3, 20, Vec3(0, 0, 2)), b = object(5, 40, Vec3(0, 0, 3));
  EXPECT_EQ(c.choose({a, b}, Vec3::Zero()), 1);  // most points
  EXPECT_EQ(c.current(), 5);
  const auto a_more = object(3, 90, Vec3(0, 0, 2));
  EXPECT_EQ(c.choose({a_more, b}, Vec3::Zero()), 1);  // still reported: kept
  EXPECT_EQ(c.choose({a_more}, Vec3::Zero()), 0);     // gone: the other one
  c.reset();
  const auto near = object(7, 20, Vec3(0, 0, 1)), far = object(8, 20, Vec3(0, 0, 4));
  EXPECT_EQ(c.choose({far, near}, Vec3::Zero()), 1);  // a tie: the nearer
}

TEST(TargetChoice, ANewTargetMustMoveTheChosenOneMayStop) {
  TargetChooser fast(0.15);
  auto slow = object(8, 90, Vec3(0, 0, 2), Vec3(0.05, 0, 0));
  auto walking = object(9, 10, Vec3(0, 0, 3), Vec3(0, 0, 0.3));
  EXPECT_EQ(fast.choose({slow}, Vec3::Zero()), -1);  // whatever its points
  EXPECT_EQ(fast.choose({slow, walking}, Vec3::Zero()), 1);
  walking.velocity_w = Vec3::Zero();  // stops: still followed
  EXPECT_EQ(fast.choose({slow, walking}, Vec3::Zero()), 1);
  EXPECT_EQ(fast.current(), 9);
  EXPECT_EQ(fast.choose({slow}, Vec3::Zero()), -1);  // gone: the slow one does not take over
}

TEST(TargetChoice, TheTargetInTheRobotFrame) {
  // Robot 1 m along world x, turned 90 deg left: world +y is the robot's forward.
  Eigen::Isometry3f T_wr = Eigen::Isometry3f::Identity();
  T_wr.linear() = Eigen::AngleAxisf(float(M_PI / 2), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  T_wr.translation() = Eigen::Vector3f(1, 0, 0);
  const FollowTarget t =
      target_in_robot_frame(object(4, 30, Vec3(1, 2, 0.5), Vec3(0.3, 0, 0)), T_wr.inverse());
  EXPECT_TRUE(t.has_target);
  EXPECT_EQ(t.target_id, 4);
  EXPECT_NEAR(t.x, 2, 1e-6);  // 2 m ahead
  EXPECT_NEAR(t.y, 0, 1e-6);
  EXPECT_NEAR(t.angle, 0, 1e-6);
  EXPECT_NEAR(t.vx, 0, 1e-6);  // moving along world x: to the robot's right
  EXPECT_NEAR(t.vy, -0.3, 1e-6);
  EXPECT_FALSE(t.blocked());
}

}  // namespace
}  // namespace motionslam::control

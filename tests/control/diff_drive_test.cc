// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Differential-drive kinematics and encoder odometry.
#include <gtest/gtest.h>

#include <cmath>

#include "motionslam/control/diff_drive.h"
#include "motionslam/core/settings.h"
#include "test_support.h"

namespace motionslam::control {
namespace {

TEST(DiffDrive, WrapAngle) {
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * M_PI + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(-2 * M_PI - 0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
}

TEST(DiffDrive, RelativeAndComposeAreInverse) {
  const Pose2 a{1.0, -2.0, 0.7}, b{-0.5, 3.0, -2.9};
  const Pose2 d = relative_pose(a, b);
  const Pose2 back = compose(a, d);
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.theta, b.theta, 1e-12);
  // A point straight ahead of a robot facing +y is at +x in its frame.
  const Pose2 r = relative_pose({0, 0, M_PI / 2}, {0, 2, 0});
  EXPECT_NEAR(r.x, 2, 1e-12);
  EXPECT_NEAR(r.y, 0, 1e-12);
}

TEST(DiffDrive, WheelSpeedsRoundTrip) {
  DiffDriveParams p;
  const WheelSpeeds w = to_wheel_speeds({0.3, 1.0}, p);
  EXPECT_NEAR(w.left, 0.3 - 0.08, 1e-12);  // CCW turn: right wheel faster
  EXPECT_NEAR(w.right, 0.3 + 0.08, 1e-12);
  const Twist2 t = to_twist(w, p);
  EXPECT_NEAR(t.v, 0.3, 1e-12);
  EXPECT_NEAR(t.w, 1.0, 1e-12);
}

TEST(DiffDrive, ArcIsExact) {
  // Quarter circle of radius 1 to the left: ends at (1, 1) facing +y.
  const double b = 0.2, R = 1.0, q = M_PI / 2;
  const Pose2 p = integrate_arc({0, 0, 0}, (R - b / 2) * q, (R + b / 2) * q, b);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-12);
  const Pose2 s = integrate_arc({1, 1, M_PI}, 0.5, 0.5, b);
  EXPECT_NEAR(s.x, 0.5, 1e-12);
  EXPECT_NEAR(s.y, 1.0, 1e-12);
}

TEST(DiffDrive, EncoderOdometryIntegratesTicks) {
  DiffDriveParams p;
  p.ticks_per_rev = 1000;
  EncoderOdometry odo(p);
  EXPECT_TRUE(odo.update(5000, -7000));  // baseline only
  EXPECT_NEAR(odo.pose().x, 0, 1e-12);
  const double m = p.metres_per_tick();
  // One metre straight ahead in 10 readings.
  const int64_t n = static_cast<int64_t>(std::llround(1.0 / m));
  for (int i = 1; i <= 10; ++i) odo.update(5000 + n * i / 10, -7000 + n * i / 10);
  EXPECT_NEAR(odo.pose().x, 1.0, 2 * m);
  EXPECT_NEAR(odo.pose().y, 0.0, 1e-9);
  // Turn on the spot by +90 degrees.
  const int64_t k = static_cast<int64_t>(std::llround(p.wheel_base_m / 2 * M_PI / 2 / m));
  odo.update(5000 + n - k, -7000 + n + k);
  EXPECT_NEAR(odo.pose().theta, M_PI / 2, 4 * m / p.wheel_base_m);
  // An absurd jump is refused and does not move the pose.
  const Pose2 before = odo.pose();
  EXPECT_FALSE(odo.update(1LL << 60, 0));
  EXPECT_EQ(odo.pose().x, before.x);
  odo.reset();
  EXPECT_FALSE(odo.has_baseline());
  EXPECT_EQ(odo.pose().x, 0.0);
}

TEST(DiffDrive, ParamsFromSettingsAndValidation) {
  Settings s;
  s.set("MBot.WheelBaseM", "0.2");
  const DiffDriveParams p = DiffDriveParams::from_settings(s);
  EXPECT_EQ(p.wheel_base_m, 0.2);
  DiffDriveParams bad;
  bad.wheel_radius_m = 0;
  EXPECT_NE(motionslam::testing::error_of([&] { bad.validate(); }).find("MBot.WheelRadiusM"),
            std::string::npos);
}

}  // namespace
}  // namespace motionslam::control

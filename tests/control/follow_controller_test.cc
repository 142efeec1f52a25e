// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The follow controller: Idle / Explore / Follow state machine, PD loops, odometry re-zeroing,
// speed and acceleration limits, watchdog (time is injected: no wall clock).
#include <gtest/gtest.h>

#include <cmath>

#include "motionslam/control/follow_controller.h"
#include "motionslam/core/settings.h"
#include "test_support.h"

namespace motionslam::control {
namespace {

constexpr double kDt = 0.02;  // 50 Hz

FollowTarget none(bool obstacle = false) {
  FollowTarget t;
  t.obstacle_ahead = obstacle;
  return t;
}

FollowTarget at(double x, double y, double vx = 0, double vy = 0) {
  FollowTarget t;
  t.has_target = true;
  t.target_id = 3;
  t.x = x;
  t.y = y;
  t.angle = std::atan2(y, x);
  t.vx = vx;
  t.vy = vy;
  return t;
}

/// Feeds the same message and a fixed odometry pose at 50 Hz for `seconds`; returns the last
/// command.
Twist2 hold(FollowController& c, double& t, double seconds, const FollowTarget& msg,
            const Pose2& odom = {}) {
  Twist2 out;
  for (double end = t + seconds; t < end - 1e-9; t += kDt) {
    c.on_odometry(odom, t);
    c.on_target(msg, t);
    out = c.step(t);
  }
  return out;
}

TEST(FollowController, IdleUntilTheFirstMessage) {
  FollowController c{FollowControllerOptions{}};
  for (double t = 0; t < 2; t += kDt) {
    c.on_odometry({}, t);
    const Twist2 cmd = c.step(t);
    EXPECT_EQ(cmd.v, 0.0);
    EXPECT_EQ(cmd.w, 0.0);
  }
  EXPECT_EQ(c.state(), FollowState::Idle);
  c.on_target(none(), 2.0);
  EXPECT_EQ(c.state(), FollowState::Explore);
}

TEST(FollowController, ExploreForwardThenTurnRightWhileBlocked) {
  FollowControllerOptions o;
  FollowController c(o);
  double t = 0;
  c.on_odometry({}, t);
  c.on_target(none(), t);
  // First step: acceleration limited.
  Twist2 cmd = c.step(t);
  EXPECT_NEAR(cmd.v, o.max_linear_accel * kDt, 1e-12);
  cmd = hold(c, t, 1.0, none());
  EXPECT_EQ(c.status().explore, ExploreSubstate::Forward);
  EXPECT_NEAR(cmd.v, o.explore_speed, 1e-12);
  EXPECT_EQ(cmd.w, 0.0);
  cmd = hold(c, t, 1.0, none(true));
  EXPECT_EQ(c.status().explore, ExploreSubstate::TurnRight);
  EXPECT_NEAR(cmd.v, 0.0, 1e-12);
  EXPECT_NEAR(cmd.w, -o.explore_turn_rate, 1e-12);  // right = clockwise = negative
  cmd = hold(c, t, 1.0, none(false));
  EXPECT_EQ(c.status().explore, ExploreSubstate::Forward);
  EXPECT_NEAR(cmd.w, 0.0, 1e-12);
  // Stale obstacle information (no recent planes) is no "clear": it turns as if blocked.
  FollowTarget stale = none(false);
  stale.obstacle_stale = true;
  cmd = hold(c, t, 1.0, stale);
  EXPECT_EQ(c.status().explore, ExploreSubstate::TurnRight);
  EXPECT_NEAR(cmd.v, 0.0, 1e-12);
}

TEST(FollowController, FollowTurnsTowardsAndDrivesToTheTarget) {
  FollowControllerOptions o;
  o.heading_kd = o.distance_kd = 0;
  o.use_target_velocity = false;
  {
    FollowController c(o);
    double t = 0;
    const Twist2 cmd = hold(c, t, 2.0, at(1.5, 0));
    EXPECT_EQ(c.state(), FollowState::Follow);
    EXPECT_NEAR(cmd.v, std::min(o.max_linear_speed, o.distance_kp * 0.7), 1e-9);
    EXPECT_NEAR(cmd.w, 0.0, 1e-12);
    EXPECT_NEAR(c.status().distance_error_m, 0.7, 1e-12);
  }
  {
    FollowController c(o);
    double t = 0;
    const Twist2 left = hold(c, t, 2.0, at(0.8 * std::cos(0.3), 0.8 * std::sin(0.3)));
    EXPECT_NEAR(left.w, o.heading_kp * 0.3, 1e-9);  // P loop on heading
    EXPECT_NEAR(left.v, 0.0, 1e-9);                 // at the follow distance already
    const Twist2 right = hold(c, t, 2.0, at(1.0, -1.0));
    EXPECT_LT(right.w, 0.0);
  }
  {
    FollowController c(o);
    double t = 0;
    const Twist2 close = hold(c, t, 2.0, at(0.5, 0));
    EXPECT_NEAR(close.v, o.distance_kp * -0.3, 1e-9);  // backs off
    o.allow_reverse = false;
    FollowController fwd(o);
    t = 0;
    EXPECT_EQ(hold(fwd, t, 2.0, at(0.5, 0)).v, 0.0);
  }
}

TEST(FollowController, SpeedAndAccelerationLimits) {
  FollowControllerOptions o;
  o.max_linear_speed = 0.3;
  o.max_linear_accel = 0.5;
  o.max_angular_speed = 0.7;
  o.explore_turn_rate = 0.5;
  FollowController c(o);
  double t = 0;
  double last_v = 0;
  double max_dv = 0;
  for (int i = 0; i < 200; ++i, t += kDt) {
    c.on_odometry({}, t);
    c.on_target(at(5, 4), t);
    const Twist2 cmd = c.step(t);
    max_dv = std::max(max_dv, std::abs(cmd.v - last_v));
    last_v = cmd.v;
    EXPECT_LE(std::abs(cmd.v), 0.3 + 1e-12);
    EXPECT_LE(std::abs(cmd.w), 0.7 + 1e-12);
  }
  EXPECT_LE(max_dv, 0.5 * kDt + 1e-12);
}

TEST(FollowController, OdometryBetweenMessagesAndReZeroing) {
  FollowControllerOptions o;
  o.use_target_velocity = false;
  FollowController c(o);
  c.on_odometry({10, 5, M_PI / 2}, 0);  // any odometry origin
  c.on_target(at(2.0, 0), 0);
  c.step(0);
  EXPECT_NEAR(c.status().distance_error_m, 1.2, 1e-12);
  // The robot drives 0.5 m forward (along +y of its odometry frame): the error shrinks.
  c.on_odometry({10, 5.5, M_PI / 2}, 0.1);
  c.step(0.1);
  EXPECT_NEAR(c.motion_since_target().x, 0.5, 1e-12);
  EXPECT_NEAR(c.status().distance_error_m, 0.7, 1e-12);
  // A turn of +0.2 rad makes the (fixed) target appear 0.2 rad to the right.
  c.on_odometry({10, 5.5, M_PI / 2 + 0.2}, 0.2);
  c.step(0.2);
  EXPECT_NEAR(c.status().heading_error_rad, -0.2, 1e-12);
  // A new message: setpoints from it, odometry re-zeroed.
  c.on_target(at(1.0, 0.0), 0.3);
  c.step(0.3);
  EXPECT_NEAR(c.motion_since_target().x, 0.0, 1e-12);
  EXPECT_NEAR(c.status().distance_error_m, 0.2, 1e-12);
  EXPECT_NEAR(c.status().heading_error_rad, 0.0, 1e-12);
}

TEST(FollowController, TargetVelocityPredictionAndFeedForward) {
  FollowControllerOptions o;
  o.distance_kd = o.heading_kd = 0;
  FollowController c(o);
  c.on_odometry({}, 0);
  c.on_target(at(0.8, 0, 0.3, 0), 0);  // at the follow distance, walking away at 0.3 m/s
  c.step(0);
  c.on_odometry({}, 0.5);
  for (double t = kDt; t < 0.5; t += kDt) c.step(t);
  // Half a second later the predicted target is 0.15 m further: P term plus feed-forward.
  const Twist2 cmd = c.step(0.5);
  EXPECT_NEAR(c.status().distance_error_m, 0.15, 1e-9);
  EXPECT_NEAR(cmd.v, 0.3 + o.distance_kp * 0.15, 1e-9);
}

TEST(FollowController, DerivativeTermDampsTheApproach) {
  FollowControllerOptions o;
  o.distance_kp = 0;
  o.distance_kd = 1.0;
  o.derivative_filter = 1.0;
  o.use_target_velocity = false;
  o.max_linear_accel = 100;
  FollowController c(o);
  c.on_odometry({}, 0);
  c.on_target(at(3.0, 0), 0);
  c.step(0);
  // The robot closes in at 0.2 m/s: d(error)/dt = -0.2, so v = kd * -0.2.
  Twist2 cmd;
  for (int i = 1; i <= 10; ++i) {
    c.on_odometry({0.2 * i * kDt, 0, 0}, i * kDt);
    cmd = c.step(i * kDt);
  }
  EXPECT_NEAR(cmd.v, -0.2, 1e-6);
}

TEST(FollowController, FollowStopsAtObstacleAndLosesTheTargetAfterTheHold) {
  FollowControllerOptions o;
  FollowController c(o);
  double t = 0;
  hold(c, t, 1.0, at(2.0, 0));
  FollowTarget blocked = at(2.0, 0);
  blocked.obstacle_ahead = true;
  EXPECT_LE(hold(c, t, 1.0, blocked).v, 0.0);
  EXPECT_GT(hold(c, t, 1.0, at(2.0, 0)).v, 0.0);
  FollowTarget stale = at(2.0, 0);
  stale.obstacle_stale = true;  // no recent planes: no forward motion either
  EXPECT_LE(hold(c, t, 1.0, stale).v, 0.0);
  // Without target: Follow is kept for target_lost_hold_s, then Search, then Explore.
  hold(c, t, o.target_lost_hold_s * 0.5, none());
  EXPECT_EQ(c.state(), FollowState::Follow);
  hold(c, t, o.target_lost_hold_s, none());
  EXPECT_EQ(c.state(), FollowState::Search);
  hold(c, t, o.search_s, none());
  EXPECT_EQ(c.state(), FollowState::Explore);
}

TEST(FollowController, SearchTurnsTowardsTheLostTargetsSideThenExplores) {
  for (const double side : {0.6, -0.6}) {
    FollowControllerOptions o;
    FollowController c(o);
    double t = 0;
    hold(c, t, 1.0, at(2.0, side));
    hold(c, t, o.target_lost_hold_s + 0.1, none());
    ASSERT_EQ(c.state(), FollowState::Search) << side;
    Twist2 cmd = hold(c, t, 1.0, none(true));  // turning on the spot, blocked or not
    EXPECT_EQ(cmd.v, 0.0);
    EXPECT_NEAR(cmd.w, side > 0 ? o.search_turn_rate : -o.search_turn_rate, 1e-9) << side;
    hold(c, t, o.search_s - 1.0, none());
    EXPECT_EQ(c.state(), FollowState::Explore);
    cmd = hold(c, t, 1.0, none());
    EXPECT_NEAR(cmd.v, o.explore_speed, 1e-9);
    // Found again: Follow at once.
    hold(c, t, kDt, at(2.0, 0));
    EXPECT_EQ(c.state(), FollowState::Follow);
  }
  // Control.SearchS = 0: Follow falls back to Explore directly (Algorithm 2 as published).
  FollowControllerOptions o;
  o.search_s = 0;
  FollowController c(o);
  double t = 0;
  hold(c, t, 1.0, at(2.0, 0.6));
  hold(c, t, o.target_lost_hold_s + 0.1, none());
  EXPECT_EQ(c.state(), FollowState::Explore);
  o.search_turn_rate = 0;
  EXPECT_NE(motionslam::testing::error_of([&] { o.validate(); }).find("Control.SearchTurnRate"),
            std::string::npos);
}

TEST(FollowController, WatchdogStopsWithinItsTimeout) {
  FollowControllerOptions o;  // watchdog 0.5 s
  FollowController c(o);
  double t = 0;
  Twist2 cmd = hold(c, t, 3.0, at(3.0, 0.5));
  ASSERT_GT(cmd.v, 0.1);
  const double last_input = t - kDt;
  // Inputs stop; steps go on at 50 Hz.
  double stopped_at = -1;
  for (; t < last_input + 2.0; t += kDt) {
    cmd = c.step(t);
    if (cmd.v == 0 && cmd.w == 0) {
      stopped_at = t;
      break;
    }
  }
  ASSERT_GE(stopped_at, 0);
  const double stop_delay = stopped_at - last_input;
  std::printf("watchdog: motors stopped %.3f s after the last input (timeout %.2f s)\n", stop_delay,
              o.watchdog_s);
  EXPECT_LE(stop_delay, 0.6);
  EXPECT_GE(stop_delay, o.watchdog_s - 1e-6);  // and not before
  EXPECT_TRUE(c.status().watchdog_stopped);
  // Inputs come back: the robot moves again, from rest, acceleration limited.
  t += kDt;
  cmd = hold(c, t, kDt, at(3.0, 0));
  EXPECT_FALSE(c.status().watchdog_stopped);
  EXPECT_NEAR(cmd.v, o.max_linear_accel * kDt, 1e-9);
}

TEST(FollowController, StaleOdometryAloneTripsTheWatchdog) {
  FollowControllerOptions o;
  FollowController c(o);
  double t = 0;
  hold(c, t, 1.0, at(3.0, 0));
  for (; t < 2.0; t += kDt) {
    c.on_target(at(3.0, 0), t);
    c.step(t);
  }
  EXPECT_TRUE(c.status().watchdog_stopped);
  EXPECT_EQ(c.status().command.v, 0.0);
  o.require_odometry = false;
  FollowController no_odo(o);
  t = 0;
  for (; t < 2.0; t += kDt) {
    no_odo.on_target(at(3.0, 0), t);
    no_odo.step(t);
  }
  EXPECT_FALSE(no_odo.status().watchdog_stopped);
  EXPECT_GT(no_odo.status().command.v, 0.0);
}

TEST(FollowController, RefusesNonFiniteInput) {
  FollowController c{FollowControllerOptions{}};
  FollowTarget bad = at(1, 0);
  bad.vx = NAN;
  EXPECT_FALSE(c.on_target(bad, 0));
  EXPECT_EQ(c.state(), FollowState::Idle);
  EXPECT_FALSE(c.on_odometry({INFINITY, 0, 0}, 0));
}

TEST(FollowController, OptionsFromSettingsAndValidation) {
  Settings s;
  s.set("Control.FollowDistanceM", "1.1");
  s.set("Control.OdometrySource", "odometry");
  EXPECT_EQ(FollowControllerOptions::from_settings(s).follow_distance_m, 1.1);
  FollowControllerOptions o;
  o.explore_speed = 2 * o.max_linear_speed;
  EXPECT_NE(motionslam::testing::error_of([&] { o.validate(); }).find("Control.ExploreSpeed"),
            std::string::npos);
  EXPECT_NE(motionslam::testing::error_of([&] {
              s.set("Control.WatchdogS", "-1");
            }).find("Control.WatchdogS"),
            std::string::npos);
}

}  // namespace
}  // namespace motionslam::control

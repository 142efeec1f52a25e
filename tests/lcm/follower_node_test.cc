// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// FollowerNode in-process over memq:// with a manual clock: handlers feed the controller,
// commands go out at every tick, malformed input is counted and skipped, the watchdog stops the
// motors within 0.6 s of the inputs stopping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "lcm_test_support.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/conversions.h"
#include "motionslam/lcm/follower_node.h"

namespace motionslam::lcmio {
namespace {

using testing::encoded;
using testing::ManualClock;
using testing::publish_bytes;
using testing::Recorder;

struct Fixture {
  std::shared_ptr<::lcm::LCM> lc = connect("memq://");
  ManualClock clock;
  Recorder<motionslam_lcm::mbot_motor_command_t> commands{*lc, channels::kMotorCommand};
  FollowerNode node;
  int64_t ticks_l = 0, ticks_r = 0;

  explicit Fixture(const FollowerNodeOptions& o = FollowerNodeOptions{})
      : node(lc, o, clock, clock) {}

  void send_target(double x, double y, bool has = true, bool obstacle = false) {
    control::FollowTarget t;
    t.has_target = has;
    t.x = x;
    t.y = y;
    t.angle = std::atan2(y, x);
    t.obstacle_ahead = obstacle;
    lc->publish(channels::kFollowTarget, &(const motionslam_lcm::follow_target_t&)to_lcm(t, 0));
  }
  void send_encoders(int64_t dl, int64_t dr) {
    ticks_l += dl;
    ticks_r += dr;
    const auto m = make_encoders(ticks_l, ticks_r, dl, dr, 0);
    lc->publish(channels::kEncoders, &m);
  }
  /// 20 ms: inputs (if any), handle, tick.
  void cycle(bool inputs, double x = 2.0) {
    if (inputs) {
      send_target(x, 0.0);
      send_encoders(10, 10);
    }
    node.drain();
    node.tick(clock());
    node.drain();
    clock.advance_s(0.02);
  }
};

TEST(FollowerNode, IdleThenFollowsWithCommandsEveryTick) {
  Fixture f;
  for (int i = 0; i < 10; ++i) f.cycle(false);
  ASSERT_EQ(f.commands.got.size(), 10u);
  for (const auto& c : f.commands.got) EXPECT_EQ(c.trans_v, 0.0f);
  EXPECT_EQ(f.node.controller().state(), control::FollowState::Idle);
  for (int i = 0; i < 100; ++i) f.cycle(true);
  EXPECT_EQ(f.node.controller().state(), control::FollowState::Follow);
  ASSERT_EQ(f.commands.got.size(), 110u);
  EXPECT_GT(f.commands.got.back().trans_v, 0.2f);
  EXPECT_EQ(f.node.stats().at(channels::kFollowTarget).received, 100u);
  EXPECT_EQ(f.node.malformed_total(), 0u);
}

TEST(FollowerNode, MalformedAndTruncatedMessagesAreCountedAndSkipped) {
  Fixture f;
  for (int i = 0; i < 20; ++i) f.cycle(true);
  const auto before = f.node.controller().status();
  control::FollowTarget t;
  t.has_target = true;
  t.x = 0.1;  // would make the robot back off if it got through
  const auto good = to_lcm(t, 0);
  publish_bytes(*f.lc, channels::kFollowTarget, encoded(good, 12));
  publish_bytes(*f.lc, channels::kFollowTarget, std::vector<uint8_t>(100, 0x5a));
  publish_bytes(*f.lc, channels::kFollowTarget, {});
  motionslam_lcm::follow_target_t nan = good;
  nan.x = NAN;
  publish_bytes(*f.lc, channels::kFollowTarget, encoded(nan));
  publish_bytes(*f.lc, channels::kEncoders, std::vector<uint8_t>(3, 1));
  const auto jump = make_encoders(f.ticks_l + (1LL << 40), f.ticks_r, 0, 0, 0);
  f.lc->publish(channels::kEncoders, &jump);
  f.node.drain();
  EXPECT_EQ(f.node.stats().at(channels::kFollowTarget).malformed, 4u);
  EXPECT_EQ(f.node.stats().at(channels::kEncoders).malformed, 2u);
  EXPECT_EQ(f.node.encoder_jumps(), 1u);
  f.node.tick(f.clock());
  EXPECT_NEAR(f.node.controller().status().distance_error_m, before.distance_error_m, 0.05);
  EXPECT_GT(f.commands.got.back().trans_v, 0.0f);
}

TEST(FollowerNode, WatchdogStopsTheMotorsWithin06s) {
  Fixture f;
  for (int i = 0; i < 100; ++i) f.cycle(true, 3.0);
  ASSERT_GT(f.commands.got.back().trans_v, 0.2f);
  const double last_input = f.clock.seconds() - 0.02;
  double stopped = -1;
  for (int i = 0; i < 100 && stopped < 0; ++i) {
    const double t = f.clock.seconds();
    f.cycle(false);
    const auto& c = f.commands.got.back();
    if (c.trans_v == 0 && c.angular_v == 0) stopped = t;
  }
  ASSERT_GE(stopped, 0);
  std::printf("FollowerNode watchdog: motors stopped %.3f s after the last input\n",
              stopped - last_input);
  EXPECT_LE(stopped - last_input, 0.6);
  EXPECT_GE(stopped - last_input, 0.5 - 1e-6);
}

// A trip is counted once (when the watchdog begins to stop the motors, not at every stopped
// step), reported with the stamp clock's time, and counted again after inputs came back.
TEST(FollowerNode, WatchdogTripsAreCountedOnce) {
  Fixture f;
  std::vector<int64_t> trips;
  f.node.on_watchdog_trip([&](int64_t t) { trips.push_back(t); });
  const double t0 = f.clock.seconds();
  for (int i = 0; i < 50; ++i) f.cycle(true, 3.0);
  EXPECT_EQ(f.node.watchdog_trips(), 0u);
  for (int i = 0; i < 60; ++i) f.cycle(false);  // 1.2 s without inputs: one trip
  EXPECT_EQ(f.node.watchdog_trips(), 1u);
  ASSERT_EQ(trips.size(), 1u);
  EXPECT_NEAR(trips[0] * 1e-6, t0 + 49 * 0.02 + 0.5, 0.03);  // WatchdogS after the last input
  for (int i = 0; i < 20; ++i) f.cycle(true, 3.0);
  EXPECT_EQ(f.node.watchdog_trips(), 1u);
  for (int i = 0; i < 60; ++i) f.cycle(false);
  EXPECT_EQ(f.node.watchdog_trips(), 2u);
  EXPECT_EQ(trips.size(), 2u);
}

TEST(FollowerNode, OdometrySourceOdometry) {
  Settings s;
  s.set("Control.OdometrySource", "odometry");
  Fixture f(FollowerNodeOptions::from_settings(s));
  EXPECT_FALSE(f.node.options().odometry_from_encoders);
  for (int i = 0; i < 30; ++i) {
    f.send_target(2.0, 0.0);
    const auto o = to_lcm(control::Pose2{0.01 * i, 0, 0}, 0);
    f.lc->publish(channels::kOdometry, &o);
    f.node.drain();
    f.node.tick(f.clock());
    f.clock.advance_s(0.02);
  }
  EXPECT_FALSE(f.node.controller().status().watchdog_stopped);
  EXPECT_GT(f.commands.got.back().trans_v, 0.0f);
  // Encoders are not listened to in this mode.
  EXPECT_EQ(f.node.stats().count(channels::kEncoders), 0u);
}

TEST(FollowerNode, StopMotorsPublishesZero) {
  Fixture f;
  for (int i = 0; i < 50; ++i) f.cycle(true);
  f.node.stop_motors();
  f.node.drain();
  EXPECT_EQ(f.commands.got.back().trans_v, 0.0f);
  EXPECT_EQ(f.commands.got.back().angular_v, 0.0f);
}

}  // namespace
}  // namespace motionslam::lcmio

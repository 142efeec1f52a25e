// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// MbotSimNode in-process over memq://: obeys motor commands, publishes odometry, encoders and
// the oracle's FOLLOW_TARGET at their rates; malformed commands are counted and skipped; and a
// closed loop FollowerNode <-> MbotSimNode through LCM messages in simulated time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include "lcm_test_support.h"
#include "motionslam/core/error.h"

#include "motionslam/lcm/camera_perception.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/conversions.h"
#include "motionslam/lcm/follower_node.h"
#include "motionslam/lcm/mbot_sim_node.h"

namespace motionslam::lcmio {
namespace {

using testing::encoded;
using testing::ManualClock;
using testing::publish_bytes;
using testing::Recorder;

TEST(MbotSimNode, PublishesAtItsRatesAndObeysCommands) {
  auto lc = connect("memq://");
  ManualClock clock;
  Recorder<motionslam_lcm::odometry_t> odo(*lc, channels::kOdometry);
  Recorder<motionslam_lcm::mbot_encoder_t> enc(*lc, channels::kEncoders);
  Recorder<motionslam_lcm::follow_target_t> tgt(*lc, channels::kFollowTarget);
  MbotSimNodeOptions o;
  MbotSimNode node(lc, o, clock, clock);
  node.advance(1.0);
  node.drain();
  EXPECT_EQ(odo.got.size(), 50u);
  EXPECT_EQ(enc.got.size(), 50u);
  EXPECT_EQ(tgt.got.size(), 15u);
  ASSERT_FALSE(tgt.got.empty());
  EXPECT_TRUE(tgt.got[0].has_target);  // default path: the target starts ahead-right
  EXPECT_LT(tgt.got[0].y, 0.0f);
  for (int i = 0; i < 100; ++i) {
    const auto c = to_lcm(control::Twist2{0.2, 0}, 0);
    lc->publish(channels::kMotorCommand, &c);
    node.drain();
    node.advance(0.02);
  }
  node.drain();
  EXPECT_EQ(node.commands_received(), 100u);
  EXPECT_GT(node.sim().pose().x, 0.3);
  EXPECT_NEAR(odo.got.back().x, node.sim().odometry().x, 0.01);
  int64_t sum = 0;
  for (const auto& e : enc.got) sum += e.left_delta;
  EXPECT_EQ(sum, enc.got.back().leftticks);
  // Malformed commands are counted and skipped.
  publish_bytes(*lc, channels::kMotorCommand, {1, 2, 3});
  publish_bytes(*lc, channels::kMotorCommand, encoded(to_lcm(control::Twist2{9, 9}, 0), 20));
  auto bad = to_lcm(control::Twist2{0.1, 0}, 0);
  bad.trans_v = INFINITY;
  publish_bytes(*lc, channels::kMotorCommand, encoded(bad));
  node.drain();
  EXPECT_EQ(node.stats().at(channels::kMotorCommand).malformed, 3u);
  EXPECT_EQ(node.commands_received(), 100u);
  EXPECT_NE(node.summary().find("commands 100"), std::string::npos);
}

TEST(MbotSimNode, TickFollowsTheClockTimesSpeed) {
  auto lc = connect("memq://");
  ManualClock clock;
  MbotSimNodeOptions o;
  o.speed = 2.0;
  MbotSimNode node(lc, o, clock, clock);
  node.tick(clock());
  clock.advance_s(0.5);
  node.tick(clock());
  EXPECT_NEAR(node.sim().time(), 1.0, 0.006);
  clock.advance_s(100);  // a stall: at most one simulated second per tick
  node.tick(clock());
  EXPECT_NEAR(node.sim().time(), 2.0, 0.006);
  clock.advance_s(0.01);
  node.tick(clock());
  EXPECT_NEAR(node.sim().time(), 2.02, 0.006);
}

TEST(MbotSimNode, PerceptionHookReplacesTheOracle) {
  auto lc = connect("memq://");
  ManualClock clock;
  Recorder<motionslam_lcm::follow_target_t> tgt(*lc, channels::kFollowTarget);
  MbotSimNodeOptions o;
  o.perception = PerceptionMode::Camera;
  MbotSimNode node(lc, o, clock, clock);
  int calls = 0;
  node.set_perception_hook([&](MbotSimNode&, const control::MbotSim&) { ++calls; });
  node.advance(1.0);
  node.drain();
  EXPECT_EQ(calls, 15);
  EXPECT_TRUE(tgt.got.empty());
  EXPECT_THROW(parse_perception_mode("lidar"), Error);
}

TEST(MbotSimNode, ClosedLoopWithTheFollowerOverLcm) {
  // Both nodes on one memq connection; simulated time, 50 Hz control.
  auto lc = connect("memq://");
  ManualClock clock;
  MbotSimNodeOptions so;
  so.sim.room_x_m = 20;
  so.sim.room_y_m = 6;
  so.sim.start = {-8, 0, 0};
  so.sim.target_path = {{-6.5, 0.3}, {9, 0.3}};
  so.sim.target_loop = false;
  MbotSimNode sim(lc, so, clock, clock);
  FollowerNode follower(lc, FollowerNodeOptions{}, clock, clock);
  double max_err = 0;
  for (int i = 0; i < 50 * 45; ++i) {
    sim.advance(0.02);
    clock.advance_s(0.02);
    follower.drain();
    follower.tick(clock());
    sim.drain();
    if (sim.sim().time() > 20)
      max_err = std::max(max_err, std::abs(sim.sim().target_distance() - 0.8));
  }
  std::printf("closed loop over memq: steady-state max |distance error| %.4f m; %s\n", max_err,
              sim.summary().c_str());
  EXPECT_EQ(follower.controller().state(), control::FollowState::Follow);
  EXPECT_LE(max_err, 0.15);
  EXPECT_EQ(sim.sim().wall_contacts(), 0);
  EXPECT_EQ(sim.malformed_total() + follower.malformed_total(), 0u);
}

}  // namespace
}  // namespace motionslam::lcmio

namespace motionslam::lcmio {
namespace {

TEST(CameraPerception, RendersTheRobotCameraView) {
  MbotSimNodeOptions o;
  o.sim.target_path = {{1.5, 0.0}};  // a person standing 1.5 m ahead
  o.perception = PerceptionMode::Camera;
  auto lc = connect("memq://");
  testing::ManualClock clock;
  testing::Recorder<motionslam_lcm::rgbd_frame_t> frames(*lc, channels::kRgbdFrame);
  MbotSimNode node(lc, o, clock, clock);
  CameraPerceptionOptions co;
  CameraPerception cam(o.sim, co);
  node.set_perception_hook(cam.hook());
  node.advance(0.1);  // perception at t = 0 and 0.067
  node.drain();
  ASSERT_EQ(frames.got.size(), 2u);
  const auto& f = frames.got[0];
  EXPECT_EQ(f.seq, 0);
  EXPECT_EQ(f.color_encoding, static_cast<int>(motionslam_lcm::rgbd_frame_t::COLOR_JPEG));
  EXPECT_EQ(f.depth_encoding, static_cast<int>(motionslam_lcm::rgbd_frame_t::DEPTH_PNG16));
  const cv::Mat depth = cv::imdecode(f.depth, cv::IMREAD_UNCHANGED);
  const cv::Mat color = cv::imdecode(f.color, cv::IMREAD_COLOR);
  ASSERT_EQ(depth.type(), CV_16UC1);
  ASSERT_EQ(depth.cols, f.width);
  ASSERT_EQ(color.rows, f.height);
  // The centre column (upper half: the camera is low) sees the person's legs and hips at about
  // 1.5 m; the wall at x = 3 is beyond, seen off to the side at about 3 m.
  double centre = 1e9;
  for (int v = 0; v < f.height / 2; ++v)
    for (int u = f.width / 2 - 10; u <= f.width / 2 + 10; ++u)
      if (depth.at<uint16_t>(v, u) > 0)
        centre = std::min(centre, depth.at<uint16_t>(v, u) / f.depth_factor);
  EXPECT_GT(centre, 1.2);
  EXPECT_LT(centre, 1.7);
  const double side = depth.at<uint16_t>(f.height / 2, 20) / f.depth_factor;
  EXPECT_GT(side, 2.6);
  // Raw encoding: exact sizes.
  co.compress = false;
  CameraPerception raw(o.sim, co);
  const auto r = raw.render(node.sim(), 0);
  EXPECT_EQ(r.color_size, r.width * r.height * 3);
  EXPECT_EQ(r.depth_size, r.width * r.height * 2);
}

}  // namespace
}  // namespace motionslam::lcmio

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The node base over memq:// (no network): decoded subscriptions count and skip truncated,
// garbage, wrong-type and trailing-byte messages; the mailbox keeps only the newest item;
// conversions keep their values.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <thread>

#include "lcm_test_support.h"
#include "motionslam/core/error.h"
#include "motionslam/lcm/conversions.h"
#include "motionslam/lcm/mailbox.h"
#include "motionslam/lcm/node.h"
#include "motionslam_lcm/slam_pose_t.hpp"

namespace motionslam::lcmio {
namespace {

using testing::encoded;
using testing::publish_bytes;

class ProbeNode : public Node {
 public:
  explicit ProbeNode(std::shared_ptr<::lcm::LCM> lc) : Node(std::move(lc)) {
    subscribe<motionslam_lcm::odometry_t>("ODOMETRY",
                                          [this](const motionslam_lcm::odometry_t& m, int64_t) {
                                            if (!std::isfinite(m.x)) return false;
                                            got.push_back(m);
                                            return true;
                                          });
  }
  void tick(int64_t) override { ++ticks; }
  std::vector<motionslam_lcm::odometry_t> got;
  int ticks = 0;
};

TEST(LcmNode, CountsAndSkipsMalformedMessages) {
  auto lc = connect("memq://");
  ProbeNode n(lc);
  motionslam_lcm::odometry_t good{};
  good.x = 1.5f;
  publish_bytes(*lc, "ODOMETRY", encoded(good));
  publish_bytes(*lc, "ODOMETRY", encoded(good, 10));               // truncated
  publish_bytes(*lc, "ODOMETRY", {});                              // empty
  publish_bytes(*lc, "ODOMETRY", std::vector<uint8_t>(64, 0xab));  // garbage
  motionslam_lcm::slam_pose_t other{};
  publish_bytes(*lc, "ODOMETRY", encoded(other));  // another type: wrong fingerprint
  auto trailing = encoded(good);
  trailing.push_back(0);
  publish_bytes(*lc, "ODOMETRY", trailing);  // trailing bytes
  motionslam_lcm::odometry_t nan = good;
  nan.x = NAN;
  publish_bytes(*lc, "ODOMETRY", encoded(nan));  // rejected by the handler
  publish_bytes(*lc, "ODOMETRY", encoded(good));
  EXPECT_EQ(n.drain(), 8);
  ASSERT_EQ(n.got.size(), 2u);
  EXPECT_EQ(n.got[0].x, 1.5f);
  EXPECT_EQ(n.stats().at("ODOMETRY").received, 8u);
  EXPECT_EQ(n.stats().at("ODOMETRY").malformed, 6u);
  EXPECT_EQ(n.malformed_total(), 6u);
  EXPECT_NE(n.stats_line().find("6 malformed"), std::string::npos);
}

TEST(LcmNode, RunTicksUntilStopped) {
  auto lc = connect("memq://");
  ProbeNode n(lc);
  std::atomic<bool> stop{false};
  n.run(stop, 100, 0.05);  // ends by duration
  EXPECT_GE(n.ticks, 1);
  stop = true;
  const int before = n.ticks;
  n.run(stop, 100, 10);  // returns at once
  EXPECT_EQ(n.ticks, before);
}

TEST(LcmNode, ConnectFailsClearly) {
  EXPECT_THROW(connect("nonsense://"), Error);
}

TEST(LcmNode, StopSignalsRaiseTheFlag) {
  install_stop_signals();
  stop_requested() = false;
  std::raise(SIGTERM);
  EXPECT_TRUE(stop_requested().load());
  stop_requested() = false;
}

TEST(LcmMailbox, KeepsOnlyTheNewest) {
  LatestMailbox<int> box;
  EXPECT_FALSE(box.take().has_value());
  for (int i = 0; i < 1000; ++i) box.put(i);
  EXPECT_EQ(box.take().value(), 999);
  EXPECT_EQ(box.dropped(), 999u);
  EXPECT_FALSE(box.take().has_value());
  std::thread producer([&] { box.put(7); });
  auto v = box.wait_take(std::chrono::seconds(5));
  producer.join();
  if (!v) v = box.take();  // put may land after the wait returned
  EXPECT_EQ(v.value_or(-1), 7);
  box.close();
  EXPECT_FALSE(box.wait_take(std::chrono::seconds(5)).has_value());
}

TEST(LcmConversions, RoundTrip) {
  control::FollowTarget t;
  t.has_target = true;
  t.target_id = 4;
  t.x = 1.25;
  t.y = -0.5;
  t.angle = std::atan2(-0.5, 1.25);
  t.vx = 0.3;
  t.vy = 0.1;
  t.obstacle_ahead = true;
  const control::FollowTarget b = from_lcm(to_lcm(t, 123));
  EXPECT_EQ(to_lcm(t, 123).utime, 123);
  EXPECT_TRUE(b.has_target);
  EXPECT_EQ(b.target_id, 4);
  EXPECT_NEAR(b.x, 1.25, 1e-6);
  EXPECT_NEAR(b.vy, 0.1, 1e-6);
  EXPECT_TRUE(b.obstacle_ahead);
  control::FollowTarget none;
  none.target_id = 9;
  EXPECT_EQ(to_lcm(none, 0).target_id, -1);
  const control::Twist2 c = from_lcm(to_lcm(control::Twist2{0.2, -0.4}, 1));
  EXPECT_NEAR(c.v, 0.2, 1e-6);
  EXPECT_NEAR(c.w, -0.4, 1e-6);
  const control::Pose2 p = from_lcm(to_lcm(control::Pose2{1, 2, 3}, 1));
  EXPECT_NEAR(p.theta, 3, 1e-6);
  const auto e = make_encoders(10, 20, 1LL << 40, -3, 5);
  EXPECT_EQ(e.leftticks, 10);
  EXPECT_EQ(e.left_delta, INT32_MAX);
  EXPECT_EQ(e.right_delta, -3);
}

}  // namespace
}  // namespace motionslam::lcmio

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The simulated MBot: motor lag, encoders and odometry, walls, the target's path, oracle
// perception (robot frame, field of view, obstacle_ahead).
#include <gtest/gtest.h>

#include <cmath>

#include "motionslam/control/mbot_sim.h"
#include "motionslam/core/settings.h"
#include "test_support.h"

namespace motionslam::control {
namespace {

void run(MbotSim& sim, double seconds, double dt = 0.001) {
  const long n = std::lround(seconds / dt);
  for (long i = 0; i < n; ++i) sim.step(dt);
}

TEST(MbotSim, MotorLagIsFirstOrder) {
  MbotSimOptions o;
  o.target_path.clear();
  o.motor_lag_s = 0.1;
  MbotSim sim(o);
  sim.set_command({0.2, 0});
  run(sim, 0.1);
  EXPECT_NEAR(sim.velocity().v, 0.2 * (1 - std::exp(-1.0)), 1e-3);
  sim.set_command({0.2, 0});
  run(sim, 0.4);
  EXPECT_NEAR(sim.velocity().v, 0.2, 2e-3);
  EXPECT_NEAR(sim.pose().y, 0.0, 1e-12);
}

TEST(MbotSim, CommandTimeoutStopsTheRobot) {
  MbotSimOptions o;
  o.target_path.clear();
  o.command_timeout_s = 0.5;
  MbotSim sim(o);
  sim.set_command({0.3, 0});
  run(sim, 2.0);
  EXPECT_NEAR(sim.velocity().v, 0.0, 1e-3);
  EXPECT_LT(sim.pose().x, 0.3 * 0.5 + 0.05);
  EXPECT_FALSE(sim.set_command({NAN, 0}));
}

TEST(MbotSim, EncodersAndOdometryFollowTheTruth) {
  MbotSimOptions o;
  o.target_path.clear();
  o.start = {-1, -1, 0.3};
  MbotSim sim(o);
  for (int i = 0; i < 40; ++i) {
    sim.set_command({0.25, 0.6 * std::sin(i * 0.3)});
    run(sim, 0.1);
  }
  // Ticks: distance / (2 pi r) * ticks_per_rev.
  const double mpt = o.drive.metres_per_tick();
  EXPECT_GT(0.5 * (sim.left_ticks() + sim.right_ticks()), 0.8 / mpt);
  // Odometry starts at 0 in its own frame: compare with the truth relative to the start.
  const Pose2 truth = relative_pose(o.start, sim.pose());
  EXPECT_NEAR(sim.odometry().x, truth.x, 0.01);
  EXPECT_NEAR(sim.odometry().y, truth.y, 0.01);
  EXPECT_NEAR(sim.odometry().theta, truth.theta, 0.02);
}

TEST(MbotSim, WallContactIsCountedAndHeld) {
  MbotSimOptions o;
  o.target_path.clear();
  MbotSim sim(o);
  for (int i = 0; i < 200; ++i) {
    sim.set_command({0.5, 0});
    run(sim, 0.1);
  }
  EXPECT_EQ(sim.wall_contacts(), 1);
  EXPECT_GT(sim.wall_contact_steps(), 0);
  EXPECT_LE(sim.min_wall_clearance(), 0.0);
  EXPECT_NEAR(sim.pose().x, o.room_x_m / 2 - o.robot_radius_m, 1e-9);
  EXPECT_TRUE(sim.obstacle_ahead());
}

TEST(MbotSim, TargetWalksItsClosedPath) {
  MbotSimOptions o;
  o.target_path = {{0, 0}, {1, 0}, {1, 1}};
  o.target_speed = 0.5;
  o.target_start_s = 1.0;
  MbotSim sim(o);
  EXPECT_NEAR(sim.target_at(0.5).x, 0.0, 1e-12);
  EXPECT_NEAR(sim.target_at(2.0).x, 0.5, 1e-12);
  EXPECT_NEAR(sim.target_at(2.0).vx, 0.5, 1e-12);
  EXPECT_NEAR(sim.target_at(4.0).y, 0.5, 1e-12);
  EXPECT_NEAR(sim.target_at(4.0).vy, 0.5, 1e-12);
  // Perimeter 2 + sqrt(2): one lap later it is back where it was.
  const double lap = (2 + std::sqrt(2.0)) / 0.5;
  EXPECT_NEAR(sim.target_at(2.0 + lap).x, 0.5, 1e-9);
  o.target_loop = false;
  MbotSim open(o);
  EXPECT_NEAR(open.target_at(100).x, 1.0, 1e-12);
  EXPECT_NEAR(open.target_at(100).y, 1.0, 1e-12);
  EXPECT_EQ(open.target_at(100).vx, 0.0);
}

TEST(MbotSim, OraclePerceptionInTheRobotFrame) {
  MbotSimOptions o;
  o.target_path = {{1, 2}, {1, 2.4}};  // walks +y
  o.target_loop = false;
  o.target_start_s = 0;
  o.start = {1, 0, M_PI / 2};  // facing +y: the target is straight ahead
  MbotSim sim(o);
  sim.step(0.001);
  FollowTarget t = sim.perceive();
  ASSERT_TRUE(t.has_target);
  EXPECT_NEAR(t.x, 2.0, 1e-3);
  EXPECT_NEAR(t.y, 0.0, 1e-9);
  EXPECT_NEAR(t.angle, 0.0, 1e-9);
  EXPECT_NEAR(t.vx, 0.3, 1e-9);  // walking away from us
  EXPECT_NEAR(t.vy, 0.0, 1e-9);
  EXPECT_FALSE(t.obstacle_ahead);
  // Facing away: out of the field of view.
  MbotSimOptions back = o;
  back.start.theta = -M_PI / 2;
  MbotSim sim2(back);
  EXPECT_FALSE(sim2.perceive().has_target);
  // Facing -x near the wall at x = -3: obstacle ahead.
  MbotSimOptions wall = o;
  wall.start = {-2.6, 0, M_PI};
  EXPECT_TRUE(MbotSim(wall).perceive().obstacle_ahead);
  wall.start = {-2.0, 0, M_PI};
  EXPECT_FALSE(MbotSim(wall).perceive().obstacle_ahead);
}

TEST(MbotSim, OptionsFromSettingsAndErrors) {
  Settings s;
  s.set("MBot.TargetPath", "0,0,1,1");
  s.set("MBot.RoomSizeM", "4,3");
  const MbotSimOptions o = MbotSimOptions::from_settings(s);
  ASSERT_EQ(o.target_path.size(), 2u);
  EXPECT_EQ(o.room_y_m, 3.0);
  s.set("MBot.TargetPath", "0,0,1");
  EXPECT_NE(motionslam::testing::error_of([&] {
              MbotSimOptions::from_settings(s);
            }).find("MBot.TargetPath"),
            std::string::npos);
  s.set("MBot.TargetPath", "0,0,10,0");
  EXPECT_NE(motionslam::testing::error_of([&] {
              MbotSimOptions::from_settings(s);
            }).find("outside the room"),
            std::string::npos);
  s.set("MBot.TargetPath", "0,0");
  s.set("MBot.StartPose", "2.95,0,0");
  EXPECT_NE(motionslam::testing::error_of([&] {
              MbotSimOptions::from_settings(s);
            }).find("MBot.StartPose"),
            std::string::npos);
}

}  // namespace
}  // namespace motionslam::control

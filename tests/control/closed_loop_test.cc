// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Closed loop in simulated time (the done-when figures): a target walking at 0.3 m/s is
// followed with a steady-state distance error <= 0.15 m; two minutes of Explore in a walled room
// end without wall contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "closed_loop_support.h"

namespace motionslam::control {
namespace {

using testing::LoopRates;
using testing::run_loop;

MbotSimOptions straight_walk() {
  MbotSimOptions o;
  o.room_x_m = 20;
  o.room_y_m = 6;
  o.start = {-8, 0, 0};
  o.target_path = {{-6.5, 0.3}, {9, 0.3}};
  o.target_loop = false;
  o.target_speed = 0.3;
  o.target_start_s = 1.0;
  return o;
}

struct FollowFigures {
  double max_abs_error = 0, mean_abs_error = 0;
  int follow_steps = 0, samples = 0;
};

FollowFigures follow_run(const MbotSimOptions& so, const FollowControllerOptions& co,
                         double duration, double from_s, double to_s, const LoopRates& r = {}) {
  MbotSim sim(so);
  FollowController ctl(co);
  FollowFigures f;
  double sum = 0;
  run_loop(sim, ctl, duration, r, [&](const MbotSim& s, const FollowController& c) {
    if (c.state() == FollowState::Follow) ++f.follow_steps;
    if (s.time() < from_s || s.time() > to_s) return;
    const double e = std::abs(s.target_distance() - co.follow_distance_m);
    f.max_abs_error = std::max(f.max_abs_error, e);
    sum += e;
    ++f.samples;
  });
  f.mean_abs_error = f.samples ? sum / f.samples : 0;
  return f;
}

TEST(ClosedLoop, FollowsStraightWalkAt03WithinTolerance) {
  FollowControllerOptions co;
  // 50 s of walking: 15 m; the steady state is taken over the last 30 s.
  const FollowFigures f = follow_run(straight_walk(), co, 50, 20, 50);
  std::printf("straight walk 0.3 m/s: steady-state |distance error| max %.4f m, mean %.4f m\n",
              f.max_abs_error, f.mean_abs_error);
  ASSERT_GT(f.samples, 1000);
  EXPECT_GT(f.follow_steps, 0.9 * 50 / 0.002);
  EXPECT_LE(f.max_abs_error, 0.15);
}

TEST(ClosedLoop, FollowsWithLatencyAndNoise) {
  MbotSimOptions so = straight_walk();
  so.perception_noise_m = 0.02;
  LoopRates r;
  r.perception_latency_s = 0.1;
  FollowControllerOptions co;
  const FollowFigures f = follow_run(so, co, 50, 20, 50, r);
  std::printf("straight walk, 0.1 s latency, 2 cm noise: max %.4f m, mean %.4f m\n",
              f.max_abs_error, f.mean_abs_error);
  EXPECT_LE(f.max_abs_error, 0.15);
}

TEST(ClosedLoop, WithoutFeedForwardTheErrorIsLarger) {
  // The PD alone lags a ramp by v / kp: shows what the target-velocity feed-forward buys, and
  // that the figure above can fail.
  FollowControllerOptions co;
  co.use_target_velocity = false;
  const FollowFigures f = follow_run(straight_walk(), co, 50, 20, 50);
  std::printf("straight walk without feed-forward: max %.4f m, mean %.4f m\n", f.max_abs_error,
              f.mean_abs_error);
  EXPECT_GT(f.mean_abs_error, 0.15);
}

TEST(ClosedLoop, FollowsAroundTheRoomWithoutWallContact) {
  MbotSimOptions so;  // defaults: 6 x 5 m room, rectangular target loop at 0.3 m/s
  MbotSim sim(so);
  FollowController ctl{FollowControllerOptions{}};
  double max_err = 0;
  int lost = 0;
  run_loop(sim, ctl, 120, LoopRates{}, [&](const MbotSim& s, const FollowController& c) {
    if (s.time() < 20) return;
    if (c.state() != FollowState::Follow) ++lost;
    max_err = std::max(max_err, std::abs(s.target_distance() - 0.8));
  });
  std::printf(
      "room loop: max |distance error| %.4f m (corners included), min clearance %.4f m, "
      "contacts %lld, steps not following %d\n",
      max_err, sim.min_wall_clearance(), static_cast<long long>(sim.wall_contacts()), lost);
  EXPECT_EQ(sim.wall_contacts(), 0);
  EXPECT_EQ(lost, 0);
  EXPECT_LE(max_err, 0.5);
}

TEST(ClosedLoop, TwoMinutesOfExploreWithoutWallContact) {
  MbotSimOptions so;
  so.target_path.clear();
  so.start = {0.5, -0.7, 0.4};
  MbotSim sim(so);
  FollowController ctl{FollowControllerOptions{}};
  double travelled = 0;
  Pose2 last = sim.pose();
  int turning = 0;
  run_loop(sim, ctl, 120, LoopRates{}, [&](const MbotSim& s, const FollowController& c) {
    travelled += std::hypot(s.pose().x - last.x, s.pose().y - last.y);
    last = s.pose();
    if (c.status().explore == ExploreSubstate::TurnRight) ++turning;
  });
  std::printf(
      "explore 120 s: travelled %.2f m, min wall clearance %.4f m, contacts %lld, "
      "turning %.1f s\n",
      travelled, sim.min_wall_clearance(), static_cast<long long>(sim.wall_contacts()),
      turning * 0.002);
  EXPECT_EQ(ctl.state(), FollowState::Explore);
  EXPECT_EQ(sim.wall_contacts(), 0);
  EXPECT_GT(sim.min_wall_clearance(), 0.0);
  EXPECT_GT(travelled, 10.0);  // it really explored
  EXPECT_GT(turning, 0);       // and met walls
}

TEST(ClosedLoop, ExploreWithoutObstacleDetectionHitsTheWall) {
  // Shows that the contact check above can fail: a corridor shorter than the braking distance.
  MbotSimOptions so;
  so.target_path.clear();
  so.corridor_length_m = 0.01;
  so.corridor_half_width_m = 0.01;
  MbotSim sim(so);
  FollowControllerOptions co;
  co.explore_speed = 0.5;
  co.max_linear_accel = 0.3;
  FollowController ctl(co);
  run_loop(sim, ctl, 30, LoopRates{}, nullptr);
  EXPECT_GT(sim.wall_contacts(), 0);
}

}  // namespace
}  // namespace motionslam::control

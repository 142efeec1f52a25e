// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// A closed loop in simulated time: MbotSim <-> FollowController, with perception, odometry and
// control at their own rates, stepped directly (no LCM, no wall clock).

#include <cmath>
#include <deque>
#include <functional>
#include <utility>

#include "motionslam/control/follow_controller.h"
#include "motionslam/control/mbot_sim.h"

namespace motionslam::control::testing {

struct LoopRates {
  double sim_dt = 0.002;            // s
  double perception_hz = 15;        // FOLLOW_TARGET
  double odometry_hz = 50;          // MBOT_ENCODERS
  double control_hz = 50;           // MBOT_MOTOR_COMMAND
  double perception_latency_s = 0;  // the controller gets each target this much later
};

/// Runs the loop for `duration_s`; `each` is called after every sim step.
inline void run_loop(MbotSim& sim, FollowController& ctl, double duration_s, const LoopRates& r,
                     const std::function<void(const MbotSim&, const FollowController&)>& each) {
  EncoderOdometry odo(sim.options().drive);
  const long steps = std::lround(duration_s / r.sim_dt);
  double next_p = 0, next_o = 0, next_c = 0;
  std::deque<std::pair<double, FollowTarget>> in_flight;  // (delivery time, message)
  for (long i = 0; i < steps; ++i) {
    const double t = sim.time();
    if (t + 1e-12 >= next_p) {
      next_p += 1.0 / r.perception_hz;
      in_flight.emplace_back(t + r.perception_latency_s, sim.perceive());
    }
    while (!in_flight.empty() && t + 1e-12 >= in_flight.front().first) {
      ctl.on_target(in_flight.front().second, t);
      in_flight.pop_front();
    }
    if (t + 1e-12 >= next_o) {
      next_o += 1.0 / r.odometry_hz;
      odo.update(sim.left_ticks(), sim.right_ticks());
      ctl.on_odometry(odo.pose(), t);
    }
    if (t + 1e-12 >= next_c) {
      next_c += 1.0 / r.control_hz;
      sim.set_command(ctl.step(t));
    }
    sim.step(r.sim_dt);
    if (each) each(sim, ctl);
  }
}

}  // namespace motionslam::control::testing

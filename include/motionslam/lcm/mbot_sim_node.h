// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The simulated MBot over LCM (program mbot_sim): obeys MBOT_MOTOR_COMMAND; publishes ODOMETRY
/// and MBOT_ENCODERS, and, in oracle mode, FOLLOW_TARGET from the world. Other perception (the
/// camera mode: render RGB-D and publish RGBD_FRAME) plugs in through set_perception_hook().
/// Simulated time advances with the node's clock (times `speed`), or by advance() in tests.

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "motionslam/control/mbot_sim.h"
#include "motionslam/lcm/node.h"

namespace motionslam {
class Settings;

namespace lcmio {

enum class PerceptionMode {
  Oracle,  ///< FOLLOW_TARGET from the world (tests the controller alone)
  Camera,  ///< RGBD_FRAME rendered from the robot's camera (closes the loop through slam_node)
  None,    ///< no perception output
};
/// "oracle" | "camera" | "none"; throws motionslam::Error for anything else.
PerceptionMode parse_perception_mode(const std::string& s);

struct MbotSimNodeOptions {
  control::MbotSimOptions sim;
  double sim_rate_hz = 200;        ///< simulation steps per simulated second (MBot.SimRateHz)
  double odometry_rate_hz = 50;    ///< ODOMETRY + MBOT_ENCODERS per simulated second
  double perception_rate_hz = 15;  ///< perception outputs per simulated second
  PerceptionMode perception = PerceptionMode::Oracle;
  double speed = 1.0;  ///< simulated seconds per second of the clock
  void validate() const;
  static MbotSimNodeOptions from_settings(const Settings& s);
};

class MbotSimNode : public Node {
 public:
  /// Called at the perception rate in Camera mode (and in Oracle mode instead of the oracle when
  /// set): gets the node (to publish) and the world at the current simulated time.
  using PerceptionHook = std::function<void(MbotSimNode&, const control::MbotSim&)>;

  MbotSimNode(std::shared_ptr<::lcm::LCM> lcm, const MbotSimNodeOptions& o,
              Clock clock = steady_utime, Clock stamp = wall_utime);

  /// Steps the simulation up to the clock's time (at most 1 simulated second per call) and
  /// publishes what is due.
  void tick(int64_t now_utime) override;
  /// Advances simulated time by `sim_seconds` in steps of 1 / sim_rate_hz, publishing what is
  /// due; does not look at the clock (deterministic, for tests).
  void advance(double sim_seconds);
  /// Runs until `stop`, or until `duration_s` (> 0) of simulated time has passed (simulated,
  /// not the clock's: a loaded machine that cannot render in real time still runs them all).
  void run(const std::atomic<bool>& stop, double duration_s = 0);

  void set_perception_hook(PerceptionHook hook) { hook_ = std::move(hook); }
  /// Publishes any message on the node's connection (for perception hooks).
  template <class Msg>
  bool publish_message(const std::string& channel, const Msg& m) {
    return publish(channel, m);
  }

  /// The stamp of something captured now in the simulation (a rendered camera frame): the stamp
  /// clock at the first tick (or at this call, before one) plus simulated time / speed. Equals
  /// the stamp clock while the simulation keeps up with it; on a machine too loaded to render in
  /// real time it falls behind, but frame timestamps stay true to the world's motion (SLAM's and
  /// the mobile-object tracker's constant-velocity predictions use them).
  int64_t sim_stamp();

  const control::MbotSim& sim() const { return sim_; }
  const MbotSimNodeOptions& options() const { return o_; }
  /// Motor commands obeyed.
  uint64_t commands_received() const { return commands_; }
  /// Mean distance robot-target over the last 10 simulated seconds (m; NaN without samples).
  double recent_target_distance() const;
  /// One line: simulated time, pose, commands, wall contacts, clearance, target distance.
  std::string summary() const;

 private:
  void step_once();
  void publish_perception();

  MbotSimNodeOptions o_;
  control::MbotSim sim_;
  PerceptionHook hook_;
  double dt_;
  double next_odometry_ = 0, next_perception_ = 0;
  int64_t last_left_ = 0, last_right_ = 0;
  int64_t clock_start_ = 0;
  double end_sim_ = std::numeric_limits<double>::infinity();  // run(): simulated end time
  const std::atomic<bool>* external_stop_ = nullptr;          // run(): the caller's stop flag
  std::atomic<bool>* done_ = nullptr;                         // run(): ends Node::run
  bool started_ = false;
  int64_t stamp_epoch_ = 0;  // stamp clock at simulated time 0 (sim_stamp)
  bool stamp_epoch_set_ = false;
  uint64_t commands_ = 0;
  std::deque<std::pair<double, double>> distances_;  // (sim time, target distance)
};

}  // namespace lcmio
}  // namespace motionslam

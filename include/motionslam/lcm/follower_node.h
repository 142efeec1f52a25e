// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The follow controller over LCM (program mbot_follower): FOLLOW_TARGET and MBOT_ENCODERS (or
/// ODOMETRY) in, MBOT_MOTOR_COMMAND out at a fixed rate. The watchdog runs on the node's clock
/// at receive time (not on the senders' utime), so clocks of other machines do not matter.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "motionslam/control/diff_drive.h"
#include "motionslam/control/follow_controller.h"
#include "motionslam/lcm/node.h"

namespace motionslam {
class Settings;

namespace lcmio {

struct FollowerNodeOptions {
  control::FollowControllerOptions controller;
  control::DiffDriveParams drive;      ///< for integrating MBOT_ENCODERS
  bool odometry_from_encoders = true;  ///< Control.OdometrySource: encoders (else ODOMETRY)
  static FollowerNodeOptions from_settings(const Settings& s);
};

class FollowerNode : public Node {
 public:
  FollowerNode(std::shared_ptr<::lcm::LCM> lcm, const FollowerNodeOptions& o,
               Clock clock = steady_utime, Clock stamp = wall_utime);
  /// One controller step at `now_utime`; publishes MBOT_MOTOR_COMMAND.
  void tick(int64_t now_utime) override;
  /// Runs at Control.RateHz until `stop` (or `duration_s` > 0); publishes a zero command on the
  /// way out, so the robot does not coast on its last command.
  void run(const std::atomic<bool>& stop, double duration_s = 0);
  /// Publishes a zero motor command now.
  void stop_motors();

  const control::FollowController& controller() const { return ctl_; }
  const FollowerNodeOptions& options() const { return o_; }
  /// Encoder readings whose step was implausible (wrap or corruption): not integrated.
  uint64_t encoder_jumps() const { return encoder_jumps_; }
  /// Times the watchdog stopped the motors (steps where it began to, not every stopped step).
  uint64_t watchdog_trips() const { return watchdog_trips_; }
  /// Called at each watchdog trip with the stamp clock's time (wall clock, us).
  void on_watchdog_trip(std::function<void(int64_t stamp_utime)> fn) { on_trip_ = std::move(fn); }

 private:
  FollowerNodeOptions o_;
  control::FollowController ctl_;
  control::EncoderOdometry odo_;
  uint64_t encoder_jumps_ = 0;
  uint64_t watchdog_trips_ = 0;
  bool watchdog_was_stopped_ = false;
  std::function<void(int64_t)> on_trip_;
};

}  // namespace lcmio
}  // namespace motionslam

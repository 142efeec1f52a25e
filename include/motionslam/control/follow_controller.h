// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The MBot follow controller (Algorithm 2 of the second source report): a state machine
///  - Idle: stationary until the first FOLLOW_TARGET message;
///  - Explore (message without target): forward at a fixed open-loop speed while the way is
///    clear, turn right on the spot while obstacle_ahead is raised;
///  - Follow (message with target): heading and distance setpoints from the target, two
///    closed-loop PD controllers; between messages the robot's motion comes from odometry, and
///    each new message recomputes the setpoints and re-zeroes the odometry;
///  - Search (ours, not the report's): a target lost for longer than the hold is first looked
///    for where it went: the robot turns on the spot towards the side of its last predicted
///    bearing for Control.SearchS, then explores (Control.SearchS = 0: Algorithm 2 as
///    published, Follow falls back to Explore directly);
/// with speed and acceleration limits and a watchdog that stops the motors at once when the
/// inputs go stale. Pure logic: time is passed in (seconds on any monotonic clock), no I/O.
/// Robot frame: x forward, y left; angles CCW positive (rad); metres, m/s, rad/s.

#include <string>

#include "motionslam/control/diff_drive.h"

namespace motionslam {
class Settings;

namespace control {

/// What to follow (FOLLOW_TARGET), in the robot frame at the time of the message.
struct FollowTarget {
  bool has_target = false;
  int target_id = -1;
  double x = 0, y = 0;          ///< target position (m)
  double angle = 0;             ///< bearing atan2(y, x) (rad)
  double vx = 0, vy = 0;        ///< target's velocity over the ground, in robot-frame axes (m/s)
  bool obstacle_ahead = false;  ///< something blocks the corridor ahead of the robot
  /// The obstacle information is out of date (no recent planes): nothing is known to be clear.
  bool obstacle_stale = false;
  /// Forward motion is not known to be safe: an obstacle ahead, or no recent information.
  bool blocked() const { return obstacle_ahead || obstacle_stale; }

  /// Every number finite (a message that is not is refused).
  bool is_finite() const;
};

enum class FollowState { Idle, Explore, Follow, Search };
enum class ExploreSubstate { Forward, TurnRight };
const char* to_string(FollowState s);
const char* to_string(ExploreSubstate s);

/// Controller settings (Control.* keys; defaults as in the schema).
struct FollowControllerOptions {
  double rate_hz = 50;                         ///< step rate the node runs at (Control.RateHz)
  double watchdog_s = 0.5;                     ///< inputs older than this stop the motors
  bool require_odometry = true;                ///< stale or missing odometry trips the watchdog too
  double follow_distance_m = 0.8;              ///< distance to keep to the target
  double max_linear_speed = 0.5;               ///< |v| limit (m/s)
  double max_angular_speed = 2.0;              ///< |w| limit (rad/s)
  double max_linear_accel = 1.0;               ///< |dv/dt| limit (m/s^2)
  double max_angular_accel = 6.0;              ///< |dw/dt| limit (rad/s^2)
  bool allow_reverse = true;                   ///< back off when the target is too close
  double explore_speed = 0.2;                  ///< Explore forward speed (m/s)
  double explore_turn_rate = 1.0;              ///< Explore right-turn rate (rad/s, positive number)
  double heading_kp = 2.5, heading_kd = 0.05;  ///< heading PD (w from heading error)
  double distance_kp = 1.2, distance_kd = 0.05;  ///< distance PD (v from distance error)
  double derivative_filter = 0.3;                ///< weight of a new derivative sample, (0, 1]
  double heading_epsilon_rad = 0.02;             ///< heading loop rests below this error
  double distance_epsilon_m = 0.02;              ///< distance loop rests below this error
  bool use_target_velocity = true;  ///< predict the target between messages; speed feed-forward
  /// Follow keeps the last target (predicted with its velocity) this long without one: from a
  /// moving robot the person is found in some frames only.
  double target_lost_hold_s = 2.0;
  bool follow_stops_at_obstacle = true;  ///< no forward motion in Follow while obstacle_ahead
  /// Search: how long to turn towards the lost target's side before exploring (s; 0: no
  /// Search). Explore drives straight on and turns right at walls, away from a person who
  /// turned left round a corner.
  double search_s = 6.0;
  double search_turn_rate = 0.6;  ///< Search turn rate (rad/s, positive number)

  /// Throws motionslam::Error naming the Control.* key and its allowed range.
  void validate() const;
  static FollowControllerOptions from_settings(const Settings& s);
};

/// One step's diagnostics.
struct FollowStatus {
  FollowState state = FollowState::Idle;
  ExploreSubstate explore = ExploreSubstate::Forward;
  bool watchdog_stopped = false;  ///< the last step stopped the motors for stale inputs
  double heading_error_rad = 0;   ///< Follow: bearing of the (predicted) target
  double distance_error_m = 0;    ///< Follow: range minus follow distance
  Twist2 command;                 ///< the last command
};

class FollowController {
 public:
  explicit FollowController(const FollowControllerOptions& o);

  /// A FOLLOW_TARGET message received at `now_s`. Recomputes the setpoints and re-zeroes the
  /// odometry (the current odometry pose becomes the origin the target is expressed in).
  /// Returns false (and changes nothing) for a message with non-finite numbers.
  bool on_target(const FollowTarget& t, double now_s);
  /// The robot's pose in its odometry frame (any fixed origin), at `now_s`. Returns false for a
  /// non-finite pose.
  bool on_odometry(const Pose2& pose_odom, double now_s);
  /// The motor command for time `now_s` (call at rate_hz).
  Twist2 step(double now_s);

  const FollowStatus& status() const { return status_; }
  FollowState state() const { return status_.state; }
  const FollowControllerOptions& options() const { return o_; }
  /// True when the inputs are stale at `now_s` (what makes step() stop the motors).
  bool inputs_stale(double now_s) const;
  /// The robot's pose relative to where it was at the last target message (from odometry).
  Pose2 motion_since_target() const;

 private:
  Twist2 follow_command(double now_s, double dt);
  /// The timeouts at `now_s`: Follow without a target for longer than the hold -> Search (or
  /// Explore when Control.SearchS is 0); Search for longer than Control.SearchS -> Explore.
  void expire(double now_s);
  Twist2 limit(const Twist2& want, double dt) const;

  FollowControllerOptions o_;
  FollowStatus status_;
  FollowTarget target_;    // last message
  FollowTarget follow_;    // last message with a target
  double t_target_ = 0;    // receive time of the last message
  double t_follow_ = 0;    // receive time of the last message with a target
  double t_search_ = 0;    // start of the current Search
  double search_dir_ = 1;  // +1: turn left (CCW), -1: right
  double t_odom_ = 0;
  bool have_target_msg_ = false, have_odom_ = false;
  Pose2 odom_, origin_;  // current odometry pose; odometry pose at the last target
  double t_step_ = 0;
  bool stepped_ = false;
  double prev_eh_ = 0, prev_ed_ = 0, deh_ = 0, ded_ = 0;
  bool have_prev_error_ = false;
};

}  // namespace control
}  // namespace motionslam

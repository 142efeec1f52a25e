// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Differential-drive kinematics and encoder odometry of an MBot-like robot.
/// Robot frame: x forward, y left, z up; angles counter-clockwise (CCW) positive, radians.
/// Linear speeds in m/s, turn rates in rad/s, distances in metres.

#include <cstdint>

namespace motionslam {
class Settings;

namespace control {

/// A planar pose: position (m) and heading theta (rad, CCW from the frame's x axis).
struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

/// Wraps an angle to (-pi, pi].
double wrap_angle(double a);
/// `b` expressed in the frame of `a` (a^-1 * b).
Pose2 relative_pose(const Pose2& a, const Pose2& b);
/// `a` composed with the relative pose `d` (a * d).
Pose2 compose(const Pose2& a, const Pose2& d);

/// Body velocity: forward speed v (m/s) and turn rate w (rad/s, CCW).
struct Twist2 {
  double v = 0, w = 0;
};

/// Speeds of the two wheels' contact points (m/s, forward positive).
struct WheelSpeeds {
  double left = 0, right = 0;
};

/// The robot's drive geometry (MBot.WheelBaseM, MBot.WheelRadiusM, MBot.EncoderTicksPerRev).
struct DiffDriveParams {
  double wheel_base_m = 0.16;     ///< distance between the wheels' contact points
  double wheel_radius_m = 0.042;  ///< wheel radius
  double ticks_per_rev = 1440;    ///< encoder ticks per wheel revolution

  /// Metres travelled by a wheel per encoder tick.
  double metres_per_tick() const;
  /// Throws motionslam::Error naming the MBot.* key that is out of range.
  void validate() const;
  static DiffDriveParams from_settings(const Settings& s);
};

/// Wheel speeds that realise a body velocity.
WheelSpeeds to_wheel_speeds(const Twist2& t, const DiffDriveParams& p);
/// Body velocity of given wheel speeds.
Twist2 to_twist(const WheelSpeeds& w, const DiffDriveParams& p);
/// Moves `pose` by travelling the wheel distances dl, dr (m) on a circular arc (exact for
/// constant wheel speeds over the interval).
Pose2 integrate_arc(const Pose2& pose, double dl_m, double dr_m, double wheel_base_m);

/// Integrates cumulative encoder counts into a pose in the odometry frame (where the robot was
/// at the first reading or the last reset()). Differences of cumulative counts are used, so a
/// lost message loses no motion.
class EncoderOdometry {
 public:
  explicit EncoderOdometry(const DiffDriveParams& p);
  /// Cumulative tick counts of both wheels. The first call (and the first after reset()) only
  /// sets the baseline. A step of more than `max_step_ticks` on either wheel (encoder wrap or a
  /// corrupted message) moves the baseline without moving the pose and returns false.
  bool update(int64_t left_ticks, int64_t right_ticks);
  /// Pose in the odometry frame.
  const Pose2& pose() const { return pose_; }
  /// Zeroes the pose; the next update() sets a new baseline.
  void reset();
  /// The largest plausible tick step between two readings (default: 100 revolutions).
  void set_max_step_ticks(int64_t t) { max_step_ticks_ = t; }
  bool has_baseline() const { return has_baseline_; }

 private:
  DiffDriveParams p_;
  Pose2 pose_;
  int64_t left_ = 0, right_ = 0;
  bool has_baseline_ = false;
  int64_t max_step_ticks_;
};

}  // namespace control
}  // namespace motionslam

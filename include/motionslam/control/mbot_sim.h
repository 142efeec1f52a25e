// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A simulated MBot in a rectangular room: differential drive with first-order motor lag and a
/// wheel speed limit, cumulative wheel encoders, walls (contact is detected, counted and the
/// robot held back), a target that walks a path at a constant speed, and oracle perception that
/// reports the target and obstacle_ahead as a perfect (or noisy) SLAM would.
/// World frame: x, y in the floor plane, room centred at the origin, theta CCW from x (rad).
/// Robot frame: x forward, y left. Pure logic: the caller advances simulated time with step().

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "motionslam/control/diff_drive.h"
#include "motionslam/control/follow_controller.h"

namespace motionslam {
class Settings;

namespace control {

/// MBot.* keys (defaults as in the schema).
struct MbotSimOptions {
  DiffDriveParams drive;
  double motor_lag_s = 0.1;           ///< wheel speed time constant (0: none)
  double max_wheel_speed = 1.0;       ///< |wheel speed| limit (m/s)
  double command_timeout_s = 0.5;     ///< the robot stops when its command is older than this
  double robot_radius_m = 0.1;        ///< circular footprint
  double room_x_m = 6, room_y_m = 5;  ///< room size; walls at x = +-room_x/2, y = +-room_y/2
  Pose2 start;                        ///< robot start pose (world)
  /// Target waypoints (world, m); empty: no target.
  std::vector<std::array<double, 2>> target_path{{2, -1.5}, {2, 1.5}, {-2, 1.5}, {-2, -1.5}};
  double target_speed = 0.3;            ///< m/s
  double target_start_s = 1.0;          ///< the target waits at its first waypoint until then
  bool target_loop = true;              ///< closed path (last waypoint back to the first), repeated
  double perception_range_m = 4;        ///< oracle: target seen up to this range
  double perception_fov_rad = 1.5;      ///< oracle: full horizontal field of view
  double perception_noise_m = 0;        ///< oracle: sigma of the target position noise
  double corridor_length_m = 0.35;      ///< obstacle_ahead: corridor length beyond the footprint
  double corridor_half_width_m = 0.13;  ///< obstacle_ahead: corridor half width
  uint64_t seed = 1;                    ///< perception noise seed

  /// Throws motionslam::Error naming the MBot.* key and its allowed range.
  void validate() const;
  static MbotSimOptions from_settings(const Settings& s);
};

/// The target's true state (world frame).
struct TargetTruth {
  double x = 0, y = 0;    ///< m
  double vx = 0, vy = 0;  ///< m/s
};

class MbotSim {
 public:
  explicit MbotSim(const MbotSimOptions& o);
  ~MbotSim();
  MbotSim(MbotSim&&) noexcept;
  MbotSim& operator=(MbotSim&&) noexcept;

  /// The motor command (forward m/s, turn rate rad/s CCW), applied from the current sim time.
  /// Non-finite values are refused (returns false, the robot keeps its previous command).
  bool set_command(const Twist2& cmd);
  /// Advances simulated time by dt (s); dt > 0.
  void step(double dt_s);

  double time() const;               ///< simulated seconds since the start
  const Pose2& pose() const;         ///< true robot pose (world)
  Twist2 velocity() const;           ///< true body velocity
  WheelSpeeds wheel_speeds() const;  ///< true wheel speeds (after the motor lag)
  int64_t left_ticks() const;        ///< cumulative encoder ticks
  int64_t right_ticks() const;
  /// Pose from the robot's own encoder odometry (the MBot's ODOMETRY): starts at 0, own frame.
  const Pose2& odometry() const;

  bool has_target() const;
  TargetTruth target_at(double t) const;  ///< the target's true state at time t
  TargetTruth target() const;             ///< ... at the current time
  /// Distance from the robot's centre to the target's (m); infinity without target.
  double target_distance() const;
  /// What a perfect perception would report now (robot frame; the configured noise added).
  FollowTarget perceive();
  /// A wall cuts the corridor ahead of the footprint.
  bool obstacle_ahead() const;

  /// Distance from the footprint to the nearest wall now (m; 0 = touching).
  double wall_clearance() const;
  /// Smallest wall_clearance() seen so far.
  double min_wall_clearance() const;
  /// Steps that ended with the footprint on a wall.
  int64_t wall_contact_steps() const;
  /// Times the footprint hit a wall (transitions from free to contact).
  int64_t wall_contacts() const;
  const MbotSimOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace control
}  // namespace motionslam

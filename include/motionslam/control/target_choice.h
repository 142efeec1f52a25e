// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Which mobile object the robot follows, and where it is from the robot: the target rule of
/// slam_node's FOLLOW_TARGET, without LCM.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "motionslam/control/follow_controller.h"
#include "motionslam/core/se3.h"

namespace motionslam::control {

/// A mobile object as the choice sees it (SLAM world frame).
struct TargetCandidate {
  int32_t id = -1;
  Vec3 position_w = Vec3::Zero();  ///< median of its points (m)
  Vec3 velocity_w = Vec3::Zero();  ///< m/s
  int n_points = 0;
};

/// The current target while it is still reported (even when it stands still), else, of those
/// moving at `min_speed_mps` or faster, the one with the most points (ties: the nearer to the
/// camera). A person to follow walks; slow objects are mostly noise on static structure (in the
/// camera loop, objects found on a wall 0.8 m ahead at 0-0.1 m/s, which the robot then
/// "followed" standing still).
class TargetChooser {
 public:
  explicit TargetChooser(double min_speed_mps = 0) : min_speed_mps_(min_speed_mps) {}
  /// An index into `objects`, -1 when none qualifies; `camera_w`: the camera centre (world).
  int choose(const std::vector<TargetCandidate>& objects, const Vec3& camera_w);
  int32_t current() const { return current_; }
  /// Forgets the current target (a new map numbers its objects anew).
  void reset() { current_ = -1; }

 private:
  double min_speed_mps_;
  int32_t current_ = -1;
};

/// `c` as the follower's target: position, bearing and velocity in the robot frame (`T_rw`:
/// world to robot, e.g. the inverse of robot_pose_from_camera), computed in single precision as
/// FOLLOW_TARGET carries them; has_target set, no obstacle information.
FollowTarget target_in_robot_frame(const TargetCandidate& c, const Eigen::Isometry3f& T_rw);

}  // namespace motionslam::control

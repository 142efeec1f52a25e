// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Conversions between the library's types and the LCM message types (lcmtypes/*.lcm).
/// Robot frame: x forward, y left, angles CCW (rad); utime in microseconds.

#include <cstdint>

#include "motionslam/control/diff_drive.h"
#include "motionslam/control/follow_controller.h"
#include "motionslam_lcm/follow_target_t.hpp"
#include "motionslam_lcm/mbot_encoder_t.hpp"
#include "motionslam_lcm/mbot_motor_command_t.hpp"
#include "motionslam_lcm/odometry_t.hpp"

namespace motionslam::lcmio {

motionslam_lcm::follow_target_t to_lcm(const control::FollowTarget& t, int64_t utime);
control::FollowTarget from_lcm(const motionslam_lcm::follow_target_t& m);

/// trans_v (m/s), angular_v (rad/s, CCW).
motionslam_lcm::mbot_motor_command_t to_lcm(const control::Twist2& cmd, int64_t utime);
control::Twist2 from_lcm(const motionslam_lcm::mbot_motor_command_t& m);

motionslam_lcm::odometry_t to_lcm(const control::Pose2& pose, int64_t utime);
control::Pose2 from_lcm(const motionslam_lcm::odometry_t& m);

/// Cumulative ticks and the ticks since the previous message.
motionslam_lcm::mbot_encoder_t make_encoders(int64_t left_ticks, int64_t right_ticks,
                                             int64_t left_delta, int64_t right_delta,
                                             int64_t utime);

}  // namespace motionslam::lcmio

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// LCM channel names (DESIGN.md, "LCM").

namespace motionslam::lcmio::channels {
inline constexpr const char* kRgbdFrame = "RGBD_FRAME";             ///< rgbd_frame_t
inline constexpr const char* kSlamPose = "SLAM_POSE";               ///< slam_pose_t
inline constexpr const char* kSlamMapPoints = "SLAM_MAP_POINTS";    ///< map_points_t
inline constexpr const char* kSlamPlanes = "SLAM_PLANES";           ///< planes_t
inline constexpr const char* kMobileObjects = "MOBILE_OBJECTS";     ///< mobile_objects_t
inline constexpr const char* kFollowTarget = "FOLLOW_TARGET";       ///< follow_target_t
inline constexpr const char* kMotorCommand = "MBOT_MOTOR_COMMAND";  ///< mbot_motor_command_t
inline constexpr const char* kOdometry = "ODOMETRY";                ///< odometry_t
inline constexpr const char* kEncoders = "MBOT_ENCODERS";           ///< mbot_encoder_t
}  // namespace motionslam::lcmio::channels

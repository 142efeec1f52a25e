// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motionslam::lcmio {

namespace {
int32_t clamp_i32(int64_t v) {
  return static_cast<int32_t>(std::clamp<int64_t>(v, std::numeric_limits<int32_t>::min(),
                                                  std::numeric_limits<int32_t>::max()));
}
}  // namespace

motionslam_lcm::follow_target_t to_lcm(const control::FollowTarget& t, int64_t utime) {
  motionslam_lcm::follow_target_t m{};
  m.utime = utime;
  m.has_target = t.has_target;
  m.target_id = t.has_target ? t.target_id : -1;
  m.x = static_cast<float>(t.x);
  m.y = static_cast<float>(t.y);
  m.angle = static_cast<float>(t.angle);
  m.vx = static_cast<float>(t.vx);
  m.vy = static_cast<float>(t.vy);
  m.obstacle_ahead = t.obstacle_ahead;
  m.obstacle_stale = t.obstacle_stale;
  return m;
}

control::FollowTarget from_lcm(const motionslam_lcm::follow_target_t& m) {
  control::FollowTarget t;
  t.has_target = m.has_target;
  t.target_id = m.target_id;
  t.x = m.x;
  t.y = m.y;
  t.angle = m.angle;
  t.vx = m.vx;
  t.vy = m.vy;
  t.obstacle_ahead = m.obstacle_ahead;
  t.obstacle_stale = m.obstacle_stale;
  return t;
}

motionslam_lcm::mbot_motor_command_t to_lcm(const control::Twist2& cmd, int64_t utime) {
  motionslam_lcm::mbot_motor_command_t m{};
  m.utime = utime;
  m.trans_v = static_cast<float>(cmd.v);
  m.angular_v = static_cast<float>(cmd.w);
  return m;
}

control::Twist2 from_lcm(const motionslam_lcm::mbot_motor_command_t& m) {
  return {m.trans_v, m.angular_v};
}

motionslam_lcm::odometry_t to_lcm(const control::Pose2& pose, int64_t utime) {
  motionslam_lcm::odometry_t m{};
  m.utime = utime;
  m.x = static_cast<float>(pose.x);
  m.y = static_cast<float>(pose.y);
  m.theta = static_cast<float>(pose.theta);
  return m;
}

control::Pose2 from_lcm(const motionslam_lcm::odometry_t& m) {
  return {m.x, m.y, m.theta};
}

motionslam_lcm::mbot_encoder_t make_encoders(int64_t left_ticks, int64_t right_ticks,
                                             int64_t left_delta, int64_t right_delta,
                                             int64_t utime) {
  motionslam_lcm::mbot_encoder_t m{};
  m.utime = utime;
  m.leftticks = left_ticks;
  m.rightticks = right_ticks;
  m.left_delta = clamp_i32(left_delta);
  m.right_delta = clamp_i32(right_delta);
  return m;
}

}  // namespace motionslam::lcmio

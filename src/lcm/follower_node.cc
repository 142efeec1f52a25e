// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/follower_node.h"

#include "motionslam/core/settings.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/conversions.h"

namespace motionslam::lcmio {

FollowerNodeOptions FollowerNodeOptions::from_settings(const Settings& s) {
  FollowerNodeOptions o;
  o.controller = control::FollowControllerOptions::from_settings(s);
  o.drive = control::DiffDriveParams::from_settings(s);
  o.odometry_from_encoders = s.get_string("Control.OdometrySource") == "encoders";
  return o;
}

FollowerNode::FollowerNode(std::shared_ptr<::lcm::LCM> lcm, const FollowerNodeOptions& o,
                           Clock clock, Clock stamp)
    : Node(std::move(lcm), std::move(clock), std::move(stamp)),
      o_(o),
      ctl_(o.controller),
      odo_(o.drive) {
  const double us = 1e-6;
  subscribe<motionslam_lcm::follow_target_t>(
      channels::kFollowTarget, [this, us](const motionslam_lcm::follow_target_t& m, int64_t t) {
        return ctl_.on_target(from_lcm(m), t * us);
      });
  if (o_.odometry_from_encoders) {
    subscribe<motionslam_lcm::mbot_encoder_t>(
        channels::kEncoders, [this, us](const motionslam_lcm::mbot_encoder_t& m, int64_t t) {
          if (!odo_.update(m.leftticks, m.rightticks)) {
            ++encoder_jumps_;
            return false;
          }
          return ctl_.on_odometry(odo_.pose(), t * us);
        });
  } else {
    subscribe<motionslam_lcm::odometry_t>(
        channels::kOdometry, [this, us](const motionslam_lcm::odometry_t& m, int64_t t) {
          return ctl_.on_odometry(from_lcm(m), t * us);
        });
  }
}

void FollowerNode::tick(int64_t now_utime) {
  const control::Twist2 cmd = ctl_.step(now_utime * 1e-6);
  const int64_t t = stamp();
  const bool stopped = ctl_.status().watchdog_stopped;
  if (stopped && !watchdog_was_stopped_) {
    ++watchdog_trips_;
    if (on_trip_) on_trip_(t);
  }
  watchdog_was_stopped_ = stopped;
  publish(channels::kMotorCommand, to_lcm(cmd, t));
}

void FollowerNode::stop_motors() {
  publish(channels::kMotorCommand, to_lcm(control::Twist2{}, stamp()));
}

void FollowerNode::run(const std::atomic<bool>& stop, double duration_s) {
  try {
    Node::run(stop, o_.controller.rate_hz, duration_s);
  } catch (...) {
    stop_motors();
    throw;
  }
  stop_motors();
}

}  // namespace motionslam::lcmio

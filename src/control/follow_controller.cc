// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/control/follow_controller.h"

#include <algorithm>
#include <cmath>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"

namespace motionslam::control {

bool FollowTarget::is_finite() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(angle) && std::isfinite(vx) &&
         std::isfinite(vy);
}

const char* to_string(FollowState s) {
  switch (s) {
    case FollowState::Idle:
      return "idle";
    case FollowState::Explore:
      return "explore";
    case FollowState::Follow:
      return "follow";
    case FollowState::Search:
      return "search";
  }
  return "?";
}

const char* to_string(ExploreSubstate s) {
  return s == ExploreSubstate::Forward ? "forward" : "turn_right";
}

namespace {
void check(const char* key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) throw Error(cat(key, " = ", v, " is outside [", lo, ", ", hi, "]"));
}
double clamp_abs(double v, double m) {
  return std::clamp(v, -m, m);
}
}  // namespace

void FollowControllerOptions::validate() const {
  check("Control.RateHz", rate_hz, 1, 1000);
  check("Control.WatchdogS", watchdog_s, 0.01, 60);
  check("Control.FollowDistanceM", follow_distance_m, 0.05, 10);
  check("Control.MaxLinearSpeed", max_linear_speed, 0.01, 10);
  check("Control.MaxAngularSpeed", max_angular_speed, 0.01, 50);
  check("Control.MaxLinearAccel", max_linear_accel, 0.01, 100);
  check("Control.MaxAngularAccel", max_angular_accel, 0.01, 1000);
  check("Control.ExploreSpeed", explore_speed, 0, max_linear_speed);
  check("Control.ExploreTurnRate", explore_turn_rate, 0.01, max_angular_speed);
  check("Control.HeadingKp", heading_kp, 0, 1000);
  check("Control.HeadingKd", heading_kd, 0, 1000);
  check("Control.DistanceKp", distance_kp, 0, 1000);
  check("Control.DistanceKd", distance_kd, 0, 1000);
  check("Control.DerivativeFilter", derivative_filter, 1e-6, 1);
  check("Control.HeadingEpsilonRad", heading_epsilon_rad, 0, 3.2);
  check("Control.DistanceEpsilonM", distance_epsilon_m, 0, 10);
  check("Control.TargetLostHoldS", target_lost_hold_s, 0, 60);
  check("Control.SearchS", search_s, 0, 600);
  check("Control.SearchTurnRate", search_turn_rate, 1e-3, 100);
}

FollowControllerOptions FollowControllerOptions::from_settings(const Settings& s) {
  FollowControllerOptions o;
  o.rate_hz = s.get_real("Control.RateHz");
  o.watchdog_s = s.get_real("Control.WatchdogS");
  o.require_odometry = s.get_bool("Control.RequireOdometry");
  o.follow_distance_m = s.get_real("Control.FollowDistanceM");
  o.max_linear_speed = s.get_real("Control.MaxLinearSpeed");
  o.max_angular_speed = s.get_real("Control.MaxAngularSpeed");
  o.max_linear_accel = s.get_real("Control.MaxLinearAccel");
  o.max_angular_accel = s.get_real("Control.MaxAngularAccel");
  o.allow_reverse = s.get_bool("Control.AllowReverse");
  o.explore_speed = s.get_real("Control.ExploreSpeed");
  o.explore_turn_rate = s.get_real("Control.ExploreTurnRate");
  o.heading_kp = s.get_real("Control.HeadingKp");
  o.heading_kd = s.get_real("Control.HeadingKd");
  o.distance_kp = s.get_real("Control.DistanceKp");
  o.distance_kd = s.get_real("Control.DistanceKd");
  o.derivative_filter = s.get_real("Control.DerivativeFilter");
  o.heading_epsilon_rad = s.get_real("Control.HeadingEpsilonRad");
  o.distance_epsilon_m = s.get_real("Control.DistanceEpsilonM");
  o.use_target_velocity = s.get_bool("Control.UseTargetVelocity");
  o.target_lost_hold_s = s.get_real("Control.TargetLostHoldS");
  o.follow_stops_at_obstacle = s.get_bool("Control.FollowStopsAtObstacle");
  o.search_s = s.get_real("Control.SearchS");
  o.search_turn_rate = s.get_real("Control.SearchTurnRate");
  o.validate();
  return o;
}

FollowController::FollowController(const FollowControllerOptions& o) : o_(o) {
  o_.validate();
}

bool FollowController::on_target(const FollowTarget& t, double now_s) {
  if (!t.is_finite() || !std::isfinite(now_s)) return false;
  target_ = t;
  t_target_ = now_s;
  have_target_msg_ = true;
  if (t.has_target) {
    follow_ = t;
    t_follow_ = now_s;
    origin_ = odom_;  // re-zero: the target is relative to where the robot is now
    status_.state = FollowState::Follow;
  } else {
    if (status_.state == FollowState::Idle) {
      have_prev_error_ = false;
      status_.state = FollowState::Explore;
    }
    expire(now_s);
  }
  return true;
}

void FollowController::expire(double now_s) {
  if (status_.state == FollowState::Follow && !target_.has_target &&
      now_s - t_follow_ > o_.target_lost_hold_s) {
    have_prev_error_ = false;
    if (o_.search_s > 0) {
      // The side of the target's last predicted bearing (follow_command's heading error).
      search_dir_ = status_.heading_error_rad >= 0 ? 1.0 : -1.0;
      t_search_ = now_s;
      status_.state = FollowState::Search;
    } else {
      status_.state = FollowState::Explore;
    }
  }
  if (status_.state == FollowState::Search && now_s - t_search_ > o_.search_s) {
    have_prev_error_ = false;
    status_.state = FollowState::Explore;
  }
}

bool FollowController::on_odometry(const Pose2& pose_odom, double now_s) {
  if (!std::isfinite(pose_odom.x) || !std::isfinite(pose_odom.y) ||
      !std::isfinite(pose_odom.theta) || !std::isfinite(now_s))
    return false;
  if (!have_odom_) origin_ = pose_odom;
  odom_ = pose_odom;
  t_odom_ = now_s;
  have_odom_ = true;
  return true;
}

bool FollowController::inputs_stale(double now_s) const {
  if (!have_target_msg_ || now_s - t_target_ > o_.watchdog_s) return true;
  if (o_.require_odometry && (!have_odom_ || now_s - t_odom_ > o_.watchdog_s)) return true;
  return false;
}

Pose2 FollowController::motion_since_target() const {
  return relative_pose(origin_, odom_);
}

Twist2 FollowController::limit(const Twist2& want, double dt) const {
  Twist2 out{clamp_abs(want.v, o_.max_linear_speed), clamp_abs(want.w, o_.max_angular_speed)};
  const Twist2& last = status_.command;
  out.v = last.v + clamp_abs(out.v - last.v, o_.max_linear_accel * dt);
  out.w = last.w + clamp_abs(out.w - last.w, o_.max_angular_accel * dt);
  return out;
}

Twist2 FollowController::follow_command(double now_s, double dt) {
  // Where the target is now, in the frame of the robot at the last target message.
  const double tau = std::clamp(now_s - t_follow_, 0.0, o_.watchdog_s + o_.target_lost_hold_s);
  double tx = follow_.x, ty = follow_.y;
  if (o_.use_target_velocity) {
    tx += follow_.vx * tau;
    ty += follow_.vy * tau;
  }
  const Pose2 me = motion_since_target();
  const double dx = tx - me.x, dy = ty - me.y;
  const double range = std::hypot(dx, dy);
  const double eh = range > 1e-6 ? wrap_angle(std::atan2(dy, dx) - me.theta) : 0.0;
  const double ed = range - o_.follow_distance_m;
  status_.heading_error_rad = eh;
  status_.distance_error_m = ed;

  if (have_prev_error_ && dt > 0) {
    const double a = o_.derivative_filter;
    deh_ = (1 - a) * deh_ + a * wrap_angle(eh - prev_eh_) / dt;
    ded_ = (1 - a) * ded_ + a * (ed - prev_ed_) / dt;
  } else {
    deh_ = ded_ = 0;
  }
  prev_eh_ = eh;
  prev_ed_ = ed;
  have_prev_error_ = true;

  Twist2 want;
  if (std::abs(eh) > o_.heading_epsilon_rad) want.w = o_.heading_kp * eh + o_.heading_kd * deh_;
  // Feed-forward: the target's speed along the line of sight (0 when it comes towards us).
  double v_ff = 0;
  if (o_.use_target_velocity && range > 1e-6) {
    // Target velocity rotated into the current robot frame's line of sight.
    const double c = std::cos(me.theta), s = std::sin(me.theta);
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;  // line of sight, robot frame now
    const double vtx = c * follow_.vx + s * follow_.vy, vty = -s * follow_.vx + c * follow_.vy;
    v_ff = (lx * vtx + ly * vty) / range;
  }
  want.v = v_ff;
  if (std::abs(ed) > o_.distance_epsilon_m) want.v += o_.distance_kp * ed + o_.distance_kd * ded_;
  // Face the target before driving at it: no forward motion when it is beside or behind us.
  want.v *= std::max(0.0, std::cos(eh));
  if (!o_.allow_reverse) want.v = std::max(want.v, 0.0);
  if (o_.follow_stops_at_obstacle && target_.blocked()) want.v = std::min(want.v, 0.0);
  return want;
}

Twist2 FollowController::step(double now_s) {
  const double dt = stepped_ ? std::clamp(now_s - t_step_, 0.0, 1.0) : 1.0 / o_.rate_hz;
  t_step_ = now_s;
  stepped_ = true;
  status_.watchdog_stopped = false;

  if (status_.state == FollowState::Idle) {
    status_.command = Twist2{};
    return status_.command;
  }
  if (inputs_stale(now_s)) {
    // Stop at once (no acceleration limit: this is the safety stop).
    status_.watchdog_stopped = true;
    status_.command = Twist2{};
    have_prev_error_ = false;
    return status_.command;
  }
  // A lost target held for too long (no new message to switch us): Search, then Explore.
  expire(now_s);

  Twist2 want;
  if (status_.state == FollowState::Search) {
    want = {0.0, search_dir_ * o_.search_turn_rate};
  } else if (status_.state == FollowState::Explore) {
    status_.explore = target_.blocked() ? ExploreSubstate::TurnRight : ExploreSubstate::Forward;
    if (status_.explore == ExploreSubstate::Forward)
      want = {o_.explore_speed, 0.0};
    else
      want = {0.0, -o_.explore_turn_rate};
  } else {
    want = follow_command(now_s, dt);
  }
  status_.command = limit(want, dt);
  return status_.command;
}

}  // namespace motionslam::control

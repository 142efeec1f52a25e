// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/control/diff_drive.h"

#include <cmath>
#include <cstdlib>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"

namespace motionslam::control {

double wrap_angle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;
}

Pose2 relative_pose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(b.theta - a.theta)};
}

Pose2 compose(const Pose2& a, const Pose2& d) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * d.x - s * d.y, a.y + s * d.x + c * d.y, wrap_angle(a.theta + d.theta)};
}

double DiffDriveParams::metres_per_tick() const {
  return 2 * M_PI * wheel_radius_m / ticks_per_rev;
}

void DiffDriveParams::validate() const {
  if (!(wheel_base_m >= 0.01 && wheel_base_m <= 10))
    throw Error(cat("MBot.WheelBaseM = ", wheel_base_m, " is outside [0.01, 10] m"));
  if (!(wheel_radius_m >= 0.001 && wheel_radius_m <= 2))
    throw Error(cat("MBot.WheelRadiusM = ", wheel_radius_m, " is outside [0.001, 2] m"));
  if (!(ticks_per_rev >= 1 && ticks_per_rev <= 1e7))
    throw Error(cat("MBot.EncoderTicksPerRev = ", ticks_per_rev, " is outside [1, 1e7]"));
}

DiffDriveParams DiffDriveParams::from_settings(const Settings& s) {
  DiffDriveParams p;
  p.wheel_base_m = s.get_real("MBot.WheelBaseM");
  p.wheel_radius_m = s.get_real("MBot.WheelRadiusM");
  p.ticks_per_rev = s.get_real("MBot.EncoderTicksPerRev");
  p.validate();
  return p;
}

WheelSpeeds to_wheel_speeds(const Twist2& t, const DiffDriveParams& p) {
  const double half = 0.5 * p.wheel_base_m * t.w;
  return {t.v - half, t.v + half};
}

Twist2 to_twist(const WheelSpeeds& w, const DiffDriveParams& p) {
  return {0.5 * (w.left + w.right), (w.right - w.left) / p.wheel_base_m};
}

Pose2 integrate_arc(const Pose2& pose, double dl_m, double dr_m, double wheel_base_m) {
  const double ds = 0.5 * (dl_m + dr_m), dth = (dr_m - dl_m) / wheel_base_m;
  // Chord of the arc: length ds * sinc(dth / 2), direction theta + dth / 2.
  const double half = 0.5 * dth;
  const double chord = std::abs(half) < 1e-9 ? ds : ds * std::sin(half) / half;
  const double dir = pose.theta + half;
  return {pose.x + chord * std::cos(dir), pose.y + chord * std::sin(dir),
          wrap_angle(pose.theta + dth)};
}

EncoderOdometry::EncoderOdometry(const DiffDriveParams& p)
    : p_(p), max_step_ticks_(static_cast<int64_t>(100 * p.ticks_per_rev)) {
  p_.validate();
}

bool EncoderOdometry::update(int64_t left_ticks, int64_t right_ticks) {
  if (!has_baseline_) {
    left_ = left_ticks;
    right_ = right_ticks;
    has_baseline_ = true;
    return true;
  }
  // Differences in unsigned arithmetic: no overflow UB for any pair of counts.
  const auto diff = [](int64_t a, int64_t b) {
    return static_cast<int64_t>(static_cast<uint64_t>(a) - static_cast<uint64_t>(b));
  };
  const int64_t dl = diff(left_ticks, left_), dr = diff(right_ticks, right_);
  left_ = left_ticks;
  right_ = right_ticks;
  if (dl > max_step_ticks_ || dl < -max_step_ticks_ || dr > max_step_ticks_ ||
      dr < -max_step_ticks_)
    return false;
  const double m = p_.metres_per_tick();
  pose_ = integrate_arc(pose_, m * static_cast<double>(dl), m * static_cast<double>(dr),
                        p_.wheel_base_m);
  return true;
}

void EncoderOdometry::reset() {
  pose_ = Pose2{};
  has_baseline_ = false;
}

}  // namespace motionslam::control

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/control/mbot_sim.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"

namespace motionslam::control {

namespace {
void check(const char* key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) throw Error(cat(key, " = ", v, " is outside [", lo, ", ", hi, "]"));
}
}  // namespace

void MbotSimOptions::validate() const {
  drive.validate();
  check("MBot.MotorLagS", motor_lag_s, 0, 10);
  check("MBot.MaxWheelSpeed", max_wheel_speed, 0.01, 20);
  check("MBot.CommandTimeoutS", command_timeout_s, 0.01, 60);
  check("MBot.RobotRadiusM", robot_radius_m, 0.01, 5);
  check("MBot.RoomSizeM (x)", room_x_m, 2 * robot_radius_m + 1e-3, 1000);
  check("MBot.RoomSizeM (y)", room_y_m, 2 * robot_radius_m + 1e-3, 1000);
  const double hx = room_x_m / 2 - robot_radius_m, hy = room_y_m / 2 - robot_radius_m;
  if (!(std::abs(start.x) <= hx && std::abs(start.y) <= hy && std::isfinite(start.theta)))
    throw Error(cat("MBot.StartPose = ", start.x, ",", start.y, ",", start.theta,
                    ": the robot's footprint must lie inside the room (|x| <= ", hx,
                    ", |y| <= ", hy, ")"));
  for (size_t i = 0; i < target_path.size(); ++i) {
    const auto& p = target_path[i];
    if (!(std::abs(p[0]) <= room_x_m / 2 && std::abs(p[1]) <= room_y_m / 2))
      throw Error(
          cat("MBot.TargetPath: waypoint ", i, " (", p[0], ", ", p[1], ") is outside the room"));
  }
  check("MBot.TargetSpeed", target_speed, 0, 10);
  check("MBot.TargetStartS", target_start_s, 0, 1e6);
  check("MBot.PerceptionRangeM", perception_range_m, 0.1, 1000);
  check("MBot.PerceptionFovRad", perception_fov_rad, 0.01, 2 * M_PI);
  check("MBot.PerceptionNoiseM", perception_noise_m, 0, 10);
  check("MBot.CorridorLengthM", corridor_length_m, 0.01, 100);
  check("MBot.CorridorHalfWidthM", corridor_half_width_m, 0.01, 100);
}

MbotSimOptions MbotSimOptions::from_settings(const Settings& s) {
  MbotSimOptions o;
  o.drive = DiffDriveParams::from_settings(s);
  o.motor_lag_s = s.get_real("MBot.MotorLagS");
  o.max_wheel_speed = s.get_real("MBot.MaxWheelSpeed");
  o.command_timeout_s = s.get_real("MBot.CommandTimeoutS");
  o.robot_radius_m = s.get_real("MBot.RobotRadiusM");
  const auto room = s.get_reals("MBot.RoomSizeM");
  if (room.size() != 2)
    throw Error(cat("MBot.RoomSizeM: expected 2 numbers (x, y), got ", room.size()));
  o.room_x_m = room[0];
  o.room_y_m = room[1];
  const auto st = s.get_reals("MBot.StartPose");
  if (st.size() != 3)
    throw Error(cat("MBot.StartPose: expected 3 numbers (x, y, theta), got ", st.size()));
  o.start = {st[0], st[1], st[2]};
  const auto path = s.get_reals("MBot.TargetPath");
  if (path.size() % 2 != 0)
    throw Error(cat("MBot.TargetPath: expected pairs x,y, got ", path.size(), " numbers"));
  o.target_path.clear();
  for (size_t i = 0; i + 1 < path.size(); i += 2) o.target_path.push_back({path[i], path[i + 1]});
  o.target_speed = s.get_real("MBot.TargetSpeed");
  o.target_start_s = s.get_real("MBot.TargetStartS");
  o.target_loop = s.get_bool("MBot.TargetLoop");
  o.perception_range_m = s.get_real("MBot.PerceptionRangeM");
  o.perception_fov_rad = s.get_real("MBot.PerceptionFovRad");
  o.perception_noise_m = s.get_real("MBot.PerceptionNoiseM");
  o.corridor_length_m = s.get_real("MBot.CorridorLengthM");
  o.corridor_half_width_m = s.get_real("MBot.CorridorHalfWidthM");
  o.seed = static_cast<uint64_t>(s.get_int("MBot.Seed"));
  o.validate();
  return o;
}

struct MbotSim::Impl {
  MbotSimOptions o;
  double t = 0;
  Pose2 pose;
  WheelSpeeds wheels;
  Twist2 cmd;
  double t_cmd = -1e300;
  double dist_l = 0, dist_r = 0;  // wheel distances travelled (m)
  int64_t ticks_l = 0, ticks_r = 0;
  EncoderOdometry odo;
  double min_clearance = std::numeric_limits<double>::infinity();
  int64_t contact_steps = 0, contacts = 0;
  bool in_contact = false;
  std::vector<double> cum;  // path length at each waypoint (closed: one more entry)
  std::mt19937_64 rng;

  explicit Impl(const MbotSimOptions& opt)
      : o(opt), pose(opt.start), odo(opt.drive), rng(opt.seed) {
    o.validate();
    odo.update(0, 0);
    const auto& p = o.target_path;
    cum.push_back(0);
    const size_t n = p.size();
    const size_t segs = n < 2 ? 0 : (o.target_loop ? n : n - 1);
    for (size_t i = 0; i < segs; ++i) {
      const auto& a = p[i];
      const auto& b = p[(i + 1) % n];
      cum.push_back(cum.back() + std::hypot(b[0] - a[0], b[1] - a[1]));
    }
    min_clearance = clearance();
  }

  double clearance() const {
    return std::min(o.room_x_m / 2 - std::abs(pose.x), o.room_y_m / 2 - std::abs(pose.y)) -
           o.robot_radius_m;
  }

  TargetTruth target_at(double time) const {
    TargetTruth tt;
    const auto& p = o.target_path;
    if (p.empty()) return tt;
    tt.x = p[0][0];
    tt.y = p[0][1];
    const double total = cum.back();
    if (p.size() < 2 || total <= 0 || o.target_speed <= 0 || time <= o.target_start_s) return tt;
    double s = (time - o.target_start_s) * o.target_speed;
    if (o.target_loop) {
      s = std::fmod(s, total);
    } else if (s >= total) {
      tt.x = p.back()[0];
      tt.y = p.back()[1];
      return tt;
    }
    const size_t seg = std::min<size_t>(
        std::upper_bound(cum.begin(), cum.end(), s) - cum.begin() - 1, cum.size() - 2);
    const auto& a = p[seg];
    const auto& b = p[(seg + 1) % p.size()];
    const double len = cum[seg + 1] - cum[seg];
    const double f = len > 0 ? (s - cum[seg]) / len : 0;
    tt.x = a[0] + f * (b[0] - a[0]);
    tt.y = a[1] + f * (b[1] - a[1]);
    if (len > 0) {
      tt.vx = o.target_speed * (b[0] - a[0]) / len;
      tt.vy = o.target_speed * (b[1] - a[1]) / len;
    }
    return tt;
  }
};

MbotSim::MbotSim(const MbotSimOptions& o) : impl_(std::make_unique<Impl>(o)) {}
MbotSim::~MbotSim() = default;
MbotSim::MbotSim(MbotSim&&) noexcept = default;
MbotSim& MbotSim::operator=(MbotSim&&) noexcept = default;

bool MbotSim::set_command(const Twist2& cmd) {
  if (!std::isfinite(cmd.v) || !std::isfinite(cmd.w)) return false;
  impl_->cmd = cmd;
  impl_->t_cmd = impl_->t;
  return true;
}

void MbotSim::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw Error(cat("MbotSim::step: dt = ", dt, " must be > 0"));
  Impl& m = *impl_;
  const auto& o = m.o;
  Twist2 cmd = m.cmd;
  if (m.t - m.t_cmd > o.command_timeout_s) cmd = Twist2{};
  WheelSpeeds want = to_wheel_speeds(cmd, o.drive);
  want.left = std::clamp(want.left, -o.max_wheel_speed, o.max_wheel_speed);
  want.right = std::clamp(want.right, -o.max_wheel_speed, o.max_wheel_speed);
  const WheelSpeeds before = m.wheels;
  const double a = o.motor_lag_s > 0 ? 1 - std::exp(-dt / o.motor_lag_s) : 1.0;
  m.wheels.left += a * (want.left - m.wheels.left);
  m.wheels.right += a * (want.right - m.wheels.right);
  // Trapezoid of the wheel speeds over the step.
  const double dl = 0.5 * (before.left + m.wheels.left) * dt;
  const double dr = 0.5 * (before.right + m.wheels.right) * dt;
  m.pose = integrate_arc(m.pose, dl, dr, o.drive.wheel_base_m);
  m.dist_l += dl;
  m.dist_r += dr;
  const double mpt = o.drive.metres_per_tick();
  m.ticks_l = static_cast<int64_t>(std::floor(m.dist_l / mpt));
  m.ticks_r = static_cast<int64_t>(std::floor(m.dist_r / mpt));
  m.odo.update(m.ticks_l, m.ticks_r);
  m.t += dt;

  // Walls: the footprint is held inside the room (the wheels slip along the wall).
  const double c = m.clearance();
  m.min_clearance = std::min(m.min_clearance, c);
  const bool contact = c <= 0;
  if (contact) {
    ++m.contact_steps;
    if (!m.in_contact) ++m.contacts;
    const double hx = o.room_x_m / 2 - o.robot_radius_m, hy = o.room_y_m / 2 - o.robot_radius_m;
    m.pose.x = std::clamp(m.pose.x, -hx, hx);
    m.pose.y = std::clamp(m.pose.y, -hy, hy);
  }
  m.in_contact = contact;
}

double MbotSim::time() const {
  return impl_->t;
}
const Pose2& MbotSim::pose() const {
  return impl_->pose;
}
Twist2 MbotSim::velocity() const {
  return to_twist(impl_->wheels, impl_->o.drive);
}
WheelSpeeds MbotSim::wheel_speeds() const {
  return impl_->wheels;
}
int64_t MbotSim::left_ticks() const {
  return impl_->ticks_l;
}
int64_t MbotSim::right_ticks() const {
  return impl_->ticks_r;
}
const Pose2& MbotSim::odometry() const {
  return impl_->odo.pose();
}
bool MbotSim::has_target() const {
  return !impl_->o.target_path.empty();
}
TargetTruth MbotSim::target_at(double t) const {
  return impl_->target_at(t);
}
TargetTruth MbotSim::target() const {
  return impl_->target_at(impl_->t);
}

double MbotSim::target_distance() const {
  if (!has_target()) return std::numeric_limits<double>::infinity();
  const TargetTruth tt = target();
  return std::hypot(tt.x - impl_->pose.x, tt.y - impl_->pose.y);
}

bool MbotSim::obstacle_ahead() const {
  const Impl& m = *impl_;
  const double len = m.o.robot_radius_m + m.o.corridor_length_m, hw = m.o.corridor_half_width_m;
  const double c = std::cos(m.pose.theta), s = std::sin(m.pose.theta);
  // The room is convex: the corridor rectangle is free iff its four corners are inside.
  for (const double fx : {0.0, len})
    for (const double fy : {-hw, hw}) {
      const double wx = m.pose.x + c * fx - s * fy, wy = m.pose.y + s * fx + c * fy;
      if (std::abs(wx) >= m.o.room_x_m / 2 || std::abs(wy) >= m.o.room_y_m / 2) return true;
    }
  return false;
}

FollowTarget MbotSim::perceive() {
  Impl& m = *impl_;
  FollowTarget ft;
  ft.obstacle_ahead = obstacle_ahead();
  if (!has_target()) return ft;
  const TargetTruth tt = target();
  const double c = std::cos(m.pose.theta), s = std::sin(m.pose.theta);
  const double dx = tt.x - m.pose.x, dy = tt.y - m.pose.y;
  double x = c * dx + s * dy, y = -s * dx + c * dy;
  if (m.o.perception_noise_m > 0) {
    std::normal_distribution<double> n(0.0, m.o.perception_noise_m);
    x += n(m.rng);
    y += n(m.rng);
  }
  const double range = std::hypot(x, y), bearing = std::atan2(y, x);
  if (range > m.o.perception_range_m || std::abs(bearing) > m.o.perception_fov_rad / 2) return ft;
  ft.has_target = true;
  ft.target_id = 1;
  ft.x = x;
  ft.y = y;
  ft.angle = bearing;
  ft.vx = c * tt.vx + s * tt.vy;
  ft.vy = -s * tt.vx + c * tt.vy;
  return ft;
}

double MbotSim::wall_clearance() const {
  return impl_->clearance();
}
double MbotSim::min_wall_clearance() const {
  return impl_->min_clearance;
}
int64_t MbotSim::wall_contact_steps() const {
  return impl_->contact_steps;
}
int64_t MbotSim::wall_contacts() const {
  return impl_->contacts;
}
const MbotSimOptions& MbotSim::options() const {
  return impl_->o;
}

}  // namespace motionslam::control

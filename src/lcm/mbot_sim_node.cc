// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/mbot_sim_node.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/conversions.h"

namespace motionslam::lcmio {

PerceptionMode parse_perception_mode(const std::string& s) {
  if (s == "oracle") return PerceptionMode::Oracle;
  if (s == "camera") return PerceptionMode::Camera;
  if (s == "none") return PerceptionMode::None;
  throw Error(cat("perception mode '", s, "': expected oracle, camera or none"));
}

void MbotSimNodeOptions::validate() const {
  sim.validate();
  const auto check = [](const char* key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) throw Error(cat(key, " = ", v, " is outside [", lo, ", ", hi, "]"));
  };
  check("MBot.SimRateHz", sim_rate_hz, 10, 100000);
  check("MBot.OdometryRateHz", odometry_rate_hz, 0.1, 10000);
  check("MBot.PerceptionRateHz", perception_rate_hz, 0.1, 1000);
  check("speed", speed, 1e-3, 1000);
}

MbotSimNodeOptions MbotSimNodeOptions::from_settings(const Settings& s) {
  MbotSimNodeOptions o;
  o.sim = control::MbotSimOptions::from_settings(s);
  o.sim_rate_hz = s.get_real("MBot.SimRateHz");
  o.odometry_rate_hz = s.get_real("MBot.OdometryRateHz");
  o.perception_rate_hz = s.get_real("MBot.PerceptionRateHz");
  o.validate();
  return o;
}

MbotSimNode::MbotSimNode(std::shared_ptr<::lcm::LCM> lcm, const MbotSimNodeOptions& o, Clock clock,
                         Clock stamp)
    : Node(std::move(lcm), std::move(clock), std::move(stamp)),
      o_(o),
      sim_(o.sim),
      dt_(1.0 / o.sim_rate_hz) {
  o_.validate();
  subscribe<motionslam_lcm::mbot_motor_command_t>(
      channels::kMotorCommand, [this](const motionslam_lcm::mbot_motor_command_t& m, int64_t) {
        if (!sim_.set_command(from_lcm(m))) return false;
        ++commands_;
        return true;
      });
}

void MbotSimNode::publish_perception() {
  const double d = sim_.target_distance();
  if (std::isfinite(d)) {
    distances_.emplace_back(sim_.time(), d);
    while (!distances_.empty() && distances_.front().first < sim_.time() - 10.0)
      distances_.pop_front();
  }
  if (hook_) {
    hook_(*this, sim_);
  } else if (o_.perception == PerceptionMode::Oracle) {
    publish(channels::kFollowTarget, to_lcm(sim_.perceive(), stamp()));
  }
}

void MbotSimNode::step_once() {
  const double t = sim_.time();
  if (t + 1e-9 >= next_odometry_) {
    next_odometry_ += 1.0 / o_.odometry_rate_hz;
    const int64_t l = sim_.left_ticks(), r = sim_.right_ticks();
    const int64_t now = stamp();
    publish(channels::kOdometry, to_lcm(sim_.odometry(), now));
    publish(channels::kEncoders, make_encoders(l, r, l - last_left_, r - last_right_, now));
    last_left_ = l;
    last_right_ = r;
  }
  if (t + 1e-9 >= next_perception_) {
    next_perception_ += 1.0 / o_.perception_rate_hz;
    publish_perception();
  }
  sim_.step(dt_);
}

void MbotSimNode::advance(double sim_seconds) {
  const double end = sim_.time() + sim_seconds;
  while (sim_.time() + 0.5 * dt_ < end) step_once();
}

int64_t MbotSimNode::sim_stamp() {
  if (!stamp_epoch_set_) {
    stamp_epoch_ = stamp() - static_cast<int64_t>(std::llround(sim_.time() / o_.speed * 1e6));
    stamp_epoch_set_ = true;
  }
  return stamp_epoch_ + static_cast<int64_t>(std::llround(sim_.time() / o_.speed * 1e6));
}

void MbotSimNode::tick(int64_t now_utime) {
  if (!started_) {
    clock_start_ = now_utime;
    started_ = true;
    sim_stamp();  // the epoch: now, at the simulated time the clock starts from
  }
  const double want = (now_utime - clock_start_) * 1e-6 * o_.speed;
  // At most one simulated second per tick: a stalled process does not run away afterwards.
  const double end = std::min({want, sim_.time() + 1.0, end_sim_});
  while (sim_.time() + 0.5 * dt_ < end) step_once();
  if (want > end) clock_start_ += static_cast<int64_t>((want - end) / o_.speed * 1e6);
  if (done_ && ((external_stop_ && external_stop_->load()) || sim_.time() + 0.5 * dt_ >= end_sim_))
    done_->store(true);
}

void MbotSimNode::run(const std::atomic<bool>& stop, double duration_s) {
  // Ticks at up to 200 Hz of the clock; each tick steps the simulation up to the clock.
  const double tick_hz = std::min(200.0, o_.sim_rate_hz * o_.speed);
  std::atomic<bool> done{stop.load()};
  end_sim_ = duration_s > 0 ? sim_.time() + duration_s : std::numeric_limits<double>::infinity();
  external_stop_ = &stop;
  done_ = &done;
  try {
    Node::run(done, tick_hz, 0);
  } catch (...) {
    external_stop_ = nullptr, done_ = nullptr;
    end_sim_ = std::numeric_limits<double>::infinity();
    throw;
  }
  external_stop_ = nullptr, done_ = nullptr;
  end_sim_ = std::numeric_limits<double>::infinity();
}

double MbotSimNode::recent_target_distance() const {
  if (distances_.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (const auto& [t, d] : distances_) s += d;
  return s / static_cast<double>(distances_.size());
}

std::string MbotSimNode::summary() const {
  const auto& p = sim_.pose();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "t %.2f s, pose (%.3f, %.3f, %.3f), commands %llu, wall contacts %lld, "
                "min wall clearance %.4f m, target distance %.3f m (mean of last 10 s %.3f m)",
                sim_.time(), p.x, p.y, p.theta, static_cast<unsigned long long>(commands_),
                static_cast<long long>(sim_.wall_contacts()), sim_.min_wall_clearance(),
                sim_.target_distance(), recent_target_distance());
  return buf;
}

}  // namespace motionslam::lcmio

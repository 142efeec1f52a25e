// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "polyline.h"

#include <algorithm>
#include <cmath>

#include "motionslam/core/error.h"

namespace motionslam::sim::detail {

double lerp_angle(double a, double b, double w) {
  double d = std::remainder(b - a, 2 * M_PI);
  if (d <= -M_PI) d += 2 * M_PI;
  return a + w * d;
}

Polyline::Repeat Polyline::repeat_of(const std::string& name) {
  if (name == "none") return Repeat::None;
  if (name == "loop") return Repeat::Loop;
  if (name == "pingpong") return Repeat::PingPong;
  throw Error(cat("internal: unknown repeat mode '", name, "'"));
}

Polyline::Polyline(const std::vector<Eigen::Vector2d>& points, Repeat repeat) : repeat_(repeat) {
  if (points.size() < 2) throw Error("internal: a path needs at least two points");
  std::vector<Eigen::Vector2d> seq = points;
  if (repeat == Repeat::Loop) seq.push_back(points.front());
  if (repeat == Repeat::PingPong)
    for (size_t i = points.size() - 1; i-- > 0;) seq.push_back(points[i]);
  double s = 0;
  for (size_t i = 0; i + 1 < seq.size(); ++i) {
    const Eigen::Vector2d d = seq[i + 1] - seq[i];
    const double len = d.norm();
    if (len < 1e-9) continue;
    segs_.push_back({seq[i], d / len, len, s, std::atan2(d.y(), d.x())});
    s += len;
  }
  if (segs_.empty()) throw Error("internal: a path of zero length");
  period_ = s;
}

double Polyline::wrap(double s) const {
  s = std::max(0.0, s);
  if (!periodic()) return std::min(s, period_);
  return std::fmod(s, period_);
}

size_t Polyline::segment_at(double u) const {
  auto it = std::upper_bound(segs_.begin(), segs_.end(), u,
                             [](double v, const Segment& sg) { return v < sg.s0; });
  return it == segs_.begin() ? 0 : static_cast<size_t>(it - segs_.begin()) - 1;
}

Eigen::Vector2d Polyline::position(double s) const {
  const double u = wrap(s);
  const Segment& sg = segs_[segment_at(u)];
  return sg.start + sg.dir * std::min(u - sg.s0, sg.length);
}

Eigen::Vector2d Polyline::direction(double s) const {
  return segs_[segment_at(wrap(s))].dir;
}

double Polyline::heading(double s, double blend_m) const {
  const double u = wrap(s);
  const size_t k = segment_at(u);
  const Segment& sg = segs_[k];
  const size_t n = segs_.size();
  const bool has_prev = k > 0 || periodic();
  const bool has_next = k + 1 < n || periodic();
  const double d_start = u - sg.s0, d_end = sg.length - d_start;
  if (has_prev) {
    const Segment& pv = segs_[(k + n - 1) % n];
    const double b = std::min({blend_m, pv.length / 2, sg.length / 2});
    if (d_start < b) return lerp_angle(pv.heading, sg.heading, 0.5 + 0.5 * d_start / b);
  }
  if (has_next) {
    const Segment& nx = segs_[(k + 1) % n];
    const double b = std::min({blend_m, nx.length / 2, sg.length / 2});
    if (d_end < b) return lerp_angle(sg.heading, nx.heading, 0.5 - 0.5 * d_end / b);
  }
  return sg.heading;
}

}  // namespace motionslam::sim::detail

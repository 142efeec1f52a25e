// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// A path on the floor through waypoints, walked at constant speed (internal to sim). The
// travelled distance s >= 0 maps to a position; `repeat` says what happens after the last
// waypoint: stop (none), go on to the first one (loop) or walk back (pingpong).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace motionslam::sim::detail {

class Polyline {
 public:
  enum class Repeat { None, Loop, PingPong };
  static Repeat repeat_of(const std::string& name);

  Polyline() = default;
  Polyline(const std::vector<Eigen::Vector2d>& points, Repeat repeat);

  /// Length of the travel sequence: one pass (none), the closed loop, or there and back.
  double period() const { return period_; }
  bool periodic() const { return repeat_ != Repeat::None; }
  /// Position after travelling s metres.
  Eigen::Vector2d position(double s) const;
  /// Unit direction of travel at s (of the segment s lies on).
  Eigen::Vector2d direction(double s) const;
  /// Heading (rad, atan2 of the direction), blended across each corner over up to
  /// `blend_m` metres on either side so that it turns smoothly.
  double heading(double s, double blend_m = 0.3) const;
  /// True while s is before the end of a non-repeating path.
  bool moving_at(double s) const { return periodic() || s < period_; }

 private:
  struct Segment {
    Eigen::Vector2d start, dir;
    double length, s0, heading;
  };
  size_t segment_at(double u) const;
  double wrap(double s) const;

  Repeat repeat_ = Repeat::None;
  std::vector<Segment> segs_;
  double period_ = 0;
};

/// Angle a + w * (b - a) along the shorter way round (rad).
double lerp_angle(double a, double b, double w);

}  // namespace motionslam::sim::detail

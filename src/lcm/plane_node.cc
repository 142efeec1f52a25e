// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/plane_node.h"

#include <chrono>
#include <optional>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/channels.h"

namespace motionslam::lcmio {

void PlaneNodeOptions::validate() const {
  planes.validate();
  if (max_points < 1) throw Error(cat("Lcm.Planes.MaxPoints ", max_points, " must be >= 1"));
}

PlaneNodeOptions PlaneNodeOptions::from_settings(const Settings& s) {
  PlaneNodeOptions o;
  o.planes = PlaneOptions::from_settings(s);
  o.max_points = s.get_int("Lcm.Planes.MaxPoints");
  o.validate();
  return o;
}

motionslam_lcm::planes_t to_lcm(const PlaneSegmentation& seg, int64_t seq, double time_ms,
                                int64_t utime) {
  motionslam_lcm::planes_t m{};
  m.utime = utime;
  m.seq = seq;
  m.time_ms = static_cast<float>(time_ms);
  m.n_planes = static_cast<int32_t>(seg.planes.size());
  m.planes.reserve(seg.planes.size());
  for (const Plane& p : seg.planes) {
    motionslam_lcm::plane_t q{};
    for (int k = 0; k < 3; ++k) {
      q.normal[k] = p.normal[k];
      q.centroid[k] = p.centroid[k];
      q.extent[k] = 2.0f * p.box.half_size[k];
    }
    q.d = p.d;
    switch (p.label) {
      case PlaneLabel::Ground:
        q.label = motionslam_lcm::plane_t::LABEL_GROUND;
        break;
      case PlaneLabel::Wall:
        q.label = motionslam_lcm::plane_t::LABEL_WALL;
        break;
      case PlaneLabel::Horizontal:
        q.label = motionslam_lcm::plane_t::LABEL_HORIZONTAL;
        break;
      default:
        q.label = motionslam_lcm::plane_t::LABEL_UNLABELLED;
    }
    q.n_inliers = static_cast<int32_t>(p.inliers.size());
    q.inlier_indices = p.inliers;
    m.planes.push_back(std::move(q));
  }
  return m;
}

PlaneNode::PlaneNode(std::shared_ptr<::lcm::LCM> lcm, const PlaneNodeOptions& o, Clock clock,
                     Clock stamp)
    : Node(std::move(lcm), std::move(clock), std::move(stamp)), o_(o), segmenter_(o.planes) {
  o_.validate();
  subscribe<motionslam_lcm::map_points_t>(channels::kSlamMapPoints,
                                          [this](const motionslam_lcm::map_points_t& m, int64_t) {
                                            if (m.n < 0 || m.n > o_.max_points || m.seq < 0)
                                              return false;
                                            ++received_;
                                            newest_seq_ = m.seq;
                                            requests_.put(m);
                                            return true;
                                          });
}

PlaneNode::~PlaneNode() {
  stop_worker();
}

bool PlaneNode::process_next(int timeout_ms) {
  std::optional<motionslam_lcm::map_points_t> m =
      requests_.wait_take(std::chrono::milliseconds(std::max(0, timeout_ms)));
  if (!m) return false;
  const int64_t seq = m->seq;
  std::vector<Eigen::Vector3f> points;
  points.reserve(m->xyz.size());
  for (const auto& p : m->xyz) points.emplace_back(p[0], p[1], p[2]);
  m.reset();  // the request's memory goes before the segmentation's comes
  const auto t0 = std::chrono::steady_clock::now();
  const PlaneSegmentation seg = segmenter_.segment(points);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const motionslam_lcm::planes_t answer = to_lcm(seg, seq, ms, stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  if (publish(channels::kSlamPlanes, answer)) {
    ++answered_;
    last_seq_ = seq;
    last_ms_ = ms;
  }
  return true;
}

void PlaneNode::start_worker() {
  workers_.start({[this] { process_next(100); }});
}

void PlaneNode::stop_worker() {
  workers_.stop();
}

void PlaneNode::run(const std::atomic<bool>& stop, double duration_s) {
  start_worker();
  const PollingThreads::StopAtExit stop_worker_at_exit(workers_);
  Node::run(stop, 10.0, duration_s);
}

PlaneNodeStats PlaneNode::stats() const {
  PlaneNodeStats s;
  s.requests = received_;
  s.dropped = requests_.dropped();
  s.newest_seq = newest_seq_;
  std::lock_guard<std::mutex> lock(mutex_);
  s.answered = answered_;
  s.last_seq = last_seq_;
  s.last_ms = last_ms_;
  return s;
}

std::string PlaneNode::summary() const {
  const PlaneNodeStats s = stats();
  std::lock_guard<std::mutex> lock(mutex_);
  return cat("requests ", s.requests, ", answered ", s.answered, ", dropped ", s.dropped,
             ", last seq ", s.last_seq, " (", s.last_ms, " ms), newest seq ", s.newest_seq, "; ",
             stats_line());
}

}  // namespace motionslam::lcmio

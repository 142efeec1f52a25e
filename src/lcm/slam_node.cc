// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/slam_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/system/system.h"
#include "motionslam_lcm/follow_target_t.hpp"
#include "motionslam_lcm/map_points_t.hpp"
#include "motionslam_lcm/slam_pose_t.hpp"

namespace motionslam::lcmio {

using motionslam_lcm::slam_pose_t;

// ---- System backend ----

namespace {
int8_t state_code(TrackingState s) {
  switch (s) {
    case TrackingState::Ok:
      return slam_pose_t::STATE_OK;
    case TrackingState::Lost:
      return slam_pose_t::STATE_LOST;
    case TrackingState::Relocalized:
      return slam_pose_t::STATE_RELOCALISED;
    default:
      return slam_pose_t::STATE_NOT_INITIALISED;
  }
}

class SystemBackend : public SlamBackend {
 public:
  explicit SystemBackend(const Settings& s) : settings_(s) {}
  ~SystemBackend() override { shutdown(); }

  SlamFrame track(const DecodedRgbd& im, const PinholeRgbd& cam, double t_s) override {
    check_camera(cam);
    return result(system_->track_rgbd(im.color, im.depth, t_s));
  }
  SlamFrame track_deferred(const cv::Mat& color, const std::function<cv::Mat()>& depth,
                           const PinholeRgbd& cam, double t_s) override {
    check_camera(cam);
    return result(system_->track_rgbd_deferred(color, depth, t_s));
  }
  std::vector<Eigen::Vector3f> map_points() override {
    std::vector<Eigen::Vector3f> out;
    if (!system_) return out;
    const std::vector<Vec3> p = system_->map_points();
    out.reserve(p.size());
    for (const Vec3& v : p) out.push_back(v.cast<float>());
    return out;
  }
  bool needs_color() const override { return color_needed_.load(); }
  bool new_map() override {
    if (!system_) return false;
    system_->shutdown();
    system_.reset();  // the next frame builds a new System (check_camera)
    ++map_id_;
    return true;
  }
  void shutdown() override {
    if (system_) system_->shutdown();
  }

 private:
  void check_camera(const PinholeRgbd& cam) {
    if (!system_) start(cam);
    const PinholeRgbd& c = system_->camera();
    if (cam.width != c.width || cam.height != c.height || std::fabs(cam.fx - c.fx) > 1e-6 ||
        std::fabs(cam.fy - c.fy) > 1e-6 || std::fabs(cam.cx - c.cx) > 1e-6 ||
        std::fabs(cam.cy - c.cy) > 1e-6 || std::fabs(cam.depth_factor - c.depth_factor) > 1e-9)
      throw Error(cat("frame of ", cam.width, "x", cam.height, " fx ", cam.fx,
                      " differs from the camera SLAM started with (", c.width, "x", c.height,
                      " fx ", c.fx, ")"));
  }
  SlamFrame result(const TrackResult& r) {
    SlamFrame f;
    f.has_pose = r.has_pose;
    f.T_wc = r.T_wc;
    f.state = state_code(r.state);
    f.inliers = r.matches;
    f.map_changed = r.new_keyframe;
    f.tracking_ms = r.timings.tracking_ms;
    f.map_id = map_id_;
    last_ = r;
    f.full = &last_;
    return f;
  }
  void start(const PinholeRgbd& cam) {
    Settings s = settings_;
    const double fx0 = s.has("Camera.fx") ? s.get_real("Camera.fx") : 0;
    const double bf0 = s.has("Camera.bf") ? s.get_real("Camera.bf") : 0;
    s.set("Camera.fx", format_number(cam.fx));
    s.set("Camera.fy", format_number(cam.fy));
    s.set("Camera.cx", format_number(cam.cx));
    s.set("Camera.cy", format_number(cam.cy));
    s.set("Camera.width", format_number(cam.width));
    s.set("Camera.height", format_number(cam.height));
    s.set("DepthMapFactor", format_number(cam.depth_factor));
    // Keep the baseline (bf / fx) of the settings; without one, a 8 cm virtual baseline.
    s.set("Camera.bf", format_number(fx0 > 0 && bf0 > 0 ? bf0 / fx0 * cam.fx : 0.08 * cam.fx));
    s.set("Camera.RGB", "0");  // the decoded colour is BGR
    system_ = std::make_unique<System>(s);
    color_needed_.store(system_->needs_color());
  }
  Settings settings_;
  std::unique_ptr<System> system_;
  std::atomic<bool> color_needed_{true};  // read by the node's decoder thread
  int32_t map_id_ = 0;
  TrackResult last_;
};
}  // namespace

std::vector<control::TargetCandidate> target_candidates(
    const std::vector<motionslam_lcm::mobile_object_t>& objects) {
  std::vector<control::TargetCandidate> c(objects.size());
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    c[i].id = o.id;
    c[i].position_w = Vec3(o.position[0], o.position[1], o.position[2]);
    c[i].velocity_w = Vec3(o.velocity[0], o.velocity[1], o.velocity[2]);
    c[i].n_points = o.n_points;
  }
  return c;
}

MobileObjectHook make_system_mobile_hook(double min_speed_mps) {
  auto chooser = std::make_shared<control::TargetChooser>(min_speed_mps);
  auto map_id = std::make_shared<int32_t>(0);
  return [chooser, map_id](const SlamFrame& f, int64_t) {
    MobileObjects mo;
    if (f.map_id != *map_id) chooser->reset();  // a new map numbers its objects anew
    *map_id = f.map_id;
    if (!f.full) return mo;
    auto clamp16 = [](float v) {
      return static_cast<int16_t>(std::max(-32768.0f, std::min(32767.0f, std::round(v))));
    };
    for (const MobileObject& o : f.full->mobile_objects) {
      motionslam_lcm::mobile_object_t m{};
      m.id = static_cast<int32_t>(std::min<uint64_t>(o.id, INT32_MAX));
      for (int k = 0; k < 3; ++k) {
        m.position[k] = o.position_w[k];
        m.velocity[k] = o.velocity_w[k];
      }
      m.n_points = o.n_points;
      m.box[0] = clamp16(o.box.x);
      m.box[1] = clamp16(o.box.y);
      m.box[2] = clamp16(o.box.x + o.box.width);
      m.box[3] = clamp16(o.box.y + o.box.height);
      mo.objects.push_back(m);
    }
    mo.follow = chooser->choose(target_candidates(mo.objects), f.T_wc.translation());
    return mo;
  };
}

std::unique_ptr<SlamBackend> make_system_backend(const Settings& settings) {
  return std::make_unique<SystemBackend>(settings);
}

// ---- options ----

void SlamNodeOptions::validate() const {
  if (!(map_request_timeout_s > 0))
    throw Error(cat("Lcm.Slam.MapRequestTimeoutS ", map_request_timeout_s, " must be > 0"));
  if (!(map_min_interval_s >= 0))
    throw Error(cat("Lcm.Slam.MapPointsMinIntervalS ", map_min_interval_s, " must be >= 0"));
  if (!(camera_height_m >= 0))
    throw Error(cat("Lcm.Slam.CameraHeightM ", camera_height_m, " must be >= 0"));
  if (seq_base < -1) throw Error(cat("slam node: seq base ", seq_base, " < -1"));
  if (!(input_stale_s > 0))
    throw Error(cat("Lcm.Slam.InputStaleS ", input_stale_s, " must be > 0"));
  if (!(obstacle_max_age_s > 0))
    throw Error(cat("Lcm.Slam.ObstacleMaxAgeS ", obstacle_max_age_s, " must be > 0"));
  if (!(target_min_speed_mps >= 0))
    throw Error(cat("Lcm.Slam.TargetMinSpeed ", target_min_speed_mps, " must be >= 0"));
  if (!(mobile_clearance_m >= 0))
    throw Error(cat("Lcm.Slam.MobileClearanceM ", mobile_clearance_m, " must be >= 0"));
  if (!(obstacle_depth_min_m >= 0))
    throw Error(cat("Lcm.Slam.ObstacleDepthMinM ", obstacle_depth_min_m, " must be >= 0"));
  if (!(new_map_after_lost_s >= 0))
    throw Error(cat("Lcm.Slam.NewMapAfterLostS ", new_map_after_lost_s, " must be >= 0"));
  obstacle.validate();
}

SlamNodeOptions SlamNodeOptions::from_settings(const Settings& s) {
  SlamNodeOptions o;
  o.map_request_timeout_s = s.get_real("Lcm.Slam.MapRequestTimeoutS");
  o.map_min_interval_s = s.get_real("Lcm.Slam.MapPointsMinIntervalS");
  o.camera_height_m = s.get_real("Lcm.Slam.CameraHeightM");
  o.obstacle_max_age_s = s.get_real("Lcm.Slam.ObstacleMaxAgeS");
  o.input_stale_s = s.get_real("Lcm.Slam.InputStaleS");
  o.mobile_clearance_m = s.get_real("Lcm.Slam.MobileClearanceM");
  o.target_min_speed_mps = s.get_real("Lcm.Slam.TargetMinSpeed");
  o.new_map_after_lost_s = s.get_real("Lcm.Slam.NewMapAfterLostS");
  o.obstacle_depth_min_m = s.get_real("Lcm.Slam.ObstacleDepthMinM");
  o.obstacle = ObstacleOptions::from_settings(s);
  o.validate();
  return o;
}

// ---- node ----

SlamNode::SlamNode(std::shared_ptr<::lcm::LCM> lcm, const SlamNodeOptions& o,
                   std::unique_ptr<SlamBackend> backend, Clock clock, Clock stamp)
    : Node(std::move(lcm), std::move(clock), std::move(stamp)),
      o_(o),
      backend_(std::move(backend)) {
  o_.validate();
  if (!backend_) throw Error("slam node: no SLAM backend");
  obstacle_options_.corridor = o_.obstacle;
  obstacle_options_.camera_height_m = o_.camera_height_m;
  obstacle_options_.mobile_clearance_m = o_.mobile_clearance_m;
  obstacle_options_.depth_min_m = o_.obstacle_depth_min_m;
  seq_ = o_.seq_base >= 0 ? o_.seq_base : std::max<int64_t>(0, this->stamp());
  subscribe<motionslam_lcm::rgbd_frame_t>(
      channels::kRgbdFrame,
      [this](const motionslam_lcm::rgbd_frame_t& m, int64_t t) { return on_frame(m, t); });
  subscribe<motionslam_lcm::planes_t>(
      channels::kSlamPlanes,
      [this](const motionslam_lcm::planes_t& m, int64_t t) { return on_planes(m, t); });
}

SlamNode::~SlamNode() {
  stop_worker();
  try {
    backend_->shutdown();
  } catch (...) {
  }
}

bool SlamNode::on_frame(const motionslam_lcm::rgbd_frame_t& m, int64_t t) {
  // Header checks only (sizes, encodings, the JPEG's and PNG's own headers); the decoder
  // thread decodes.
  if (!(std::isfinite(m.fx) && m.fx > 0 && std::isfinite(m.fy) && m.fy > 0 && std::isfinite(m.cx) &&
        std::isfinite(m.cy) && std::isfinite(m.depth_factor) && m.depth_factor > 0))
    return false;
  if (!check_images(m, nullptr)) return false;
  ++received_;
  last_frame_utime_ = m.utime;
  last_frame_recv_utime_ = t;
  raw_.put(RawFrame{m, t});
  return true;
}

bool SlamNode::on_planes(const motionslam_lcm::planes_t& m, int64_t t) {
  std::lock_guard<std::mutex> lock(map_mutex_);
  if (outstanding_ < 0 || m.seq != outstanding_) {
    ++stale_answers_;
    return true;  // well formed, just not the answer we wait for
  }
  const size_t n = pending_points_ ? pending_points_->size() : 0;
  auto a = std::make_shared<PlanesAnswer>();
  a->points = pending_points_;
  a->recv_utime = t;
  for (const auto& p : m.planes) {
    Plane q;
    q.normal = Eigen::Vector3f(p.normal[0], p.normal[1], p.normal[2]);
    q.d = p.d;
    if (!q.normal.allFinite() || !std::isfinite(q.d)) return false;
    switch (p.label) {
      case motionslam_lcm::plane_t::LABEL_GROUND:
        q.label = PlaneLabel::Ground;
        break;
      case motionslam_lcm::plane_t::LABEL_WALL:
        q.label = PlaneLabel::Wall;
        break;
      case motionslam_lcm::plane_t::LABEL_HORIZONTAL:
        q.label = PlaneLabel::Horizontal;
        break;
      default:
        q.label = PlaneLabel::Unlabelled;
    }
    for (int32_t i : p.inlier_indices)
      if (i < 0 || size_t(i) >= n) return false;  // not an answer to what we sent
    q.inliers = p.inlier_indices;
    q.centroid = Eigen::Vector3f(p.centroid[0], p.centroid[1], p.centroid[2]);
    if (q.label == PlaneLabel::Ground && a->segmentation.ground < 0)
      a->segmentation.ground = static_cast<int>(a->segmentation.planes.size());
    a->segmentation.planes.push_back(std::move(q));
  }
  answer_ = std::move(a);
  outstanding_ = -1;
  pending_points_.reset();
  ++map_answers_;
  return true;
}

template <class Msg>
void SlamNode::publish_locked(const std::string& channel, const Msg& m) {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  publish(channel, m);
}

void SlamNode::maybe_request_map(int64_t t) {
  std::unique_lock<std::mutex> lock(map_mutex_);
  if (outstanding_ >= 0 && t - sent_utime_ > static_cast<int64_t>(o_.map_request_timeout_s * 1e6)) {
    ++map_timeouts_;  // a late answer will count as stale
    outstanding_ = -1;
    pending_points_.reset();
  }
  if (!map_dirty_ || outstanding_ >= 0) return;
  if (sent_any_ && t - last_sent_utime_ < static_cast<int64_t>(o_.map_min_interval_s * 1e6)) return;
  lock.unlock();  // reading the map may take a while; only this thread sends requests
  auto points = std::make_shared<const std::vector<Eigen::Vector3f>>(backend_->map_points());
  motionslam_lcm::map_points_t m{};
  m.utime = stamp();
  m.n = static_cast<int32_t>(points->size());
  m.xyz.resize(points->size());
  for (size_t i = 0; i < points->size(); ++i)
    m.xyz[i] = {(*points)[i].x(), (*points)[i].y(), (*points)[i].z()};
  lock.lock();
  m.seq = ++seq_;
  outstanding_ = m.seq;
  sent_utime_ = last_sent_utime_ = t;
  sent_any_ = true;
  map_dirty_ = false;
  pending_points_ = std::move(points);
  lock.unlock();
  publish_locked(channels::kSlamMapPoints, m);  // the answer may come before this returns
  ++map_requests_;
}

std::shared_ptr<const SlamNode::PlanesAnswer> SlamNode::fresh_answer(int64_t t) const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  if (!answer_ || t - answer_->recv_utime > static_cast<int64_t>(o_.obstacle_max_age_s * 1e6))
    return nullptr;
  return answer_;
}

bool SlamNode::obstacle_ahead(const SlamFrame& f, const std::shared_ptr<const PlanesAnswer>& a,
                              const std::vector<motionslam_lcm::mobile_object_t>& mobile,
                              const PendingFrame& frame, const cv::Mat& depth, double target_x_m) {
  if (!a || !a->points || !f.has_pose) return false;
  ObstacleAheadInput in;
  in.points = a->points.get();
  in.segmentation = &a->segmentation;
  in.T_wc = f.T_wc;
  for (const auto& o : mobile)
    in.mobile_w.emplace_back(o.position[0], o.position[1], o.position[2]);
  in.depth = depth;
  in.camera = frame.camera;
  in.target_x_m = target_x_m;
  return motionslam::obstacle_ahead(in, obstacle_options_);
}

namespace {
struct UndecodableDepth {};  // thrown through the backend by the depth callback
}  // namespace

void SlamNode::process(const PendingFrame& m) {
  using Ms = std::chrono::duration<double, std::milli>;
  const int64_t t_start = now();
  const auto c1 = std::chrono::steady_clock::now();
  double depth_wait_ms = 0;
  const auto depth = [&]() -> cv::Mat {
    const auto w0 = std::chrono::steady_clock::now();
    const DecodedDepth& d = m.depth.get();
    depth_wait_ms = Ms(std::chrono::steady_clock::now() - w0).count();
    if (d.depth.empty()) throw UndecodableDepth{};
    return d.depth;
  };
  SlamFrame f;
  try {
    f = backend_->track_deferred(m.color, depth, m.camera, m.utime * 1e-6);
  } catch (const UndecodableDepth&) {
    ++undecodable_;
    return;
  } catch (const std::exception& e) {
    ++refused_;
    std::lock_guard<std::mutex> lock(timing_mutex_);
    last_refusal_ = e.what();
    return;
  }
  const auto c2 = std::chrono::steady_clock::now();
  const DecodedDepth& decoded = m.depth.get();  // ready: the backend took it
  {
    std::lock_guard<std::mutex> lock(timing_mutex_);
    wait_ms_sum_ += std::max(0.0, (t_start - m.recv_utime) * 1e-3 - m.color_ms);
    decode_ms_sum_ += std::max(m.color_ms, decoded.ms);
    track_ms_sum_ += Ms(c2 - c1).count();
    depth_wait_ms_sum_ += depth_wait_ms;
  }
  ++processed_;
  slam_pose_t p{};
  p.utime = m.utime;
  p.frame_seq = m.seq;
  p.state = f.state;
  if (f.has_pose) {
    const Vec3& c = f.T_wc.translation();
    const Eigen::Quaterniond& q = f.T_wc.rotation();
    p.position[0] = c.x(), p.position[1] = c.y(), p.position[2] = c.z();
    p.orientation[0] = q.w(), p.orientation[1] = q.x(), p.orientation[2] = q.y(),
    p.orientation[3] = q.z();
  } else {
    p.orientation[0] = 1;
  }
  p.tracking_ms = static_cast<float>(f.tracking_ms);
  p.n_inliers = f.inliers;
  p.frames_dropped =
      static_cast<int32_t>(std::min<uint64_t>(raw_.dropped() + frames_.dropped(), INT32_MAX));
  p.map_id = f.map_id;
  last_seq_ = m.seq;
  last_map_id_ = f.map_id;
  publish_locked(channels::kSlamPose, p);

  const int64_t t = now();
  if (f.has_pose) {
    // Without a pose neither the target nor the obstacle test can be placed: no FOLLOW_TARGET,
    // so the follower's watchdog stops the robot.
    motionslam_lcm::follow_target_t ft{};
    ft.utime = m.utime;
    ft.target_id = -1;
    MobileObjects mo;
    if (hook_) {
      mo = hook_(f, m.utime);
      motionslam_lcm::mobile_objects_t out{};
      out.utime = m.utime;
      out.n = static_cast<int32_t>(mo.objects.size());
      out.objects = mo.objects;
      publish_locked(channels::kMobileObjects, out);
      if (!mo.objects.empty()) ++mobile_frames_;
      if (mo.follow >= 0 && size_t(mo.follow) < mo.objects.size()) {
        const Eigen::Isometry3f T_rw = robot_pose_from_camera(f.T_wc, o_.camera_height_m).inverse();
        const control::FollowTarget target = control::target_in_robot_frame(
            target_candidates({mo.objects[size_t(mo.follow)]}).front(), T_rw);
        ft.has_target = true;
        ft.target_id = target.target_id;
        ft.x = float(target.x), ft.y = float(target.y), ft.angle = float(target.angle);
        ft.vx = float(target.vx), ft.vy = float(target.vy);
        ++target_frames_;
      }
    }
    const std::shared_ptr<const PlanesAnswer> answer = fresh_answer(t);
    ft.obstacle_ahead =
        obstacle_ahead(f, answer, mo.objects, m, decoded.depth,
                       ft.has_target ? double(ft.x) : std::numeric_limits<double>::infinity());
    if (ft.obstacle_ahead) ++obstacle_frames_;
    // Without a planes answer recent enough, "no obstacle" would be a guess: say so (never a
    // false clear when plane_node is down or behind).
    ft.obstacle_stale = !answer;
    if (ft.obstacle_stale) ++obstacle_stale_frames_;
    publish_locked(channels::kFollowTarget, ft);
  }
  if (f.map_changed) {
    std::lock_guard<std::mutex> lock(map_mutex_);
    map_dirty_ = true;
  }
  watch_lost(f, m.utime);
  maybe_request_map(t);
}

void SlamNode::watch_lost(const SlamFrame& f, int64_t utime) {
  if (f.state != motionslam_lcm::slam_pose_t::STATE_LOST) {
    lost_since_utime_ = -1;
    return;
  }
  if (lost_since_utime_ < 0) lost_since_utime_ = utime;
  if (o_.new_map_after_lost_s <= 0 ||
      utime - lost_since_utime_ < static_cast<int64_t>(std::llround(o_.new_map_after_lost_s * 1e6)))
    return;
  if (!backend_->new_map()) return;
  ++new_maps_;
  lost_since_utime_ = -1;
  // The old map's planes and its outstanding request belong to a world frame that is gone: a late
  // answer is counted stale, and obstacle_ahead waits for the new map's planes.
  std::lock_guard<std::mutex> lock(map_mutex_);
  answer_.reset();
  outstanding_ = -1;
  pending_points_.reset();
  map_dirty_ = false;
}

bool SlamNode::decode_next(int timeout_ms) {
  std::optional<RawFrame> r = raw_.wait_take(std::chrono::milliseconds(std::max(0, timeout_ms)));
  if (!r) return false;
  auto raw = std::make_shared<const RawFrame>(std::move(*r));
  const motionslam_lcm::rgbd_frame_t& m = raw->msg;  // checked by on_frame (check_images)
  using Ms = std::chrono::duration<double, std::milli>;
  const auto c0 = std::chrono::steady_clock::now();
  const auto decode_depth_job = [raw, c0] {
    DecodedDepth d;
    if (!decode_depth(raw->msg, d.depth, &d.why)) d.depth = cv::Mat();
    d.ms = Ms(std::chrono::steady_clock::now() - c0).count();
    return d;
  };
  PendingFrame f;
  // A PNG inflates on a thread of its own while the colour decodes here and the worker extracts
  // features from it; raw depth is only a copy.
  if (m.depth_encoding == motionslam_lcm::rgbd_frame_t::DEPTH_PNG16) {
    f.depth = std::async(std::launch::async, decode_depth_job).share();
  } else {
    std::promise<DecodedDepth> p;
    p.set_value(decode_depth_job());
    f.depth = p.get_future().share();
  }
  // Grey when tracking reads no colour: a JPEG's luma alone is about half the decoding work.
  if (!decode_color(m, f.color, nullptr, !backend_->needs_color())) {
    ++undecodable_;
    f.depth.wait();
    return true;
  }
  f.color_ms = Ms(std::chrono::steady_clock::now() - c0).count();
  f.utime = m.utime;
  f.seq = m.seq;
  f.recv_utime = raw->recv_utime;
  f.camera.fx = m.fx;
  f.camera.fy = m.fy;
  f.camera.cx = m.cx;
  f.camera.cy = m.cy;
  f.camera.width = m.width;
  f.camera.height = m.height;
  f.camera.depth_factor = m.depth_factor;
  std::shared_future<DecodedDepth> depth = f.depth;
  frames_.put(std::move(f));
  depth.wait();  // one depth decode at a time: the next frame's starts after this one's
  return true;
}

bool SlamNode::process_next(int timeout_ms) {
  std::optional<PendingFrame> m;
  bool took = false;
  if (workers_.running()) {  // the decoder thread fills frames_
    m = frames_.wait_take(std::chrono::milliseconds(std::max(0, timeout_ms)));
  } else {
    m = frames_.take();
    if (!m) {
      took = decode_next(timeout_ms);
      m = frames_.take();
    }
  }
  if (!m) {
    maybe_request_map(now());  // a timed-out request is released even without frames
    report_input_stale(now());
    return took;  // an undecodable frame was taken (and counted)
  }
  process(*m);
  return true;
}

void SlamNode::report_input_stale(int64_t t) {
  const int64_t last = last_frame_recv_utime_.load();
  if (last < 0 || t - last < static_cast<int64_t>(o_.input_stale_s * 1e6)) return;
  if (last_stale_report_utime_ > last && t - last_stale_report_utime_ < 500000) return;
  last_stale_report_utime_ = t;
  motionslam_lcm::slam_pose_t p{};
  // In the camera's clock, like every other SLAM_POSE: the last frame's utime plus the time
  // since it arrived here (this node's clock may be far from the camera computer's).
  p.utime = last_frame_utime_.load() + (t - last);
  p.frame_seq = last_seq_.load();
  p.state = motionslam_lcm::slam_pose_t::STATE_INPUT_STALE;
  p.orientation[0] = 1;
  p.map_id = static_cast<int32_t>(last_map_id_.load());
  ++input_stale_reports_;
  publish_locked(channels::kSlamPose, p);
}

void SlamNode::start_worker() {
  workers_.start({[this] { decode_next(100); }, [this] { process_next(100); }});
}

void SlamNode::stop_worker() {
  workers_.stop();
}

void SlamNode::run(const std::atomic<bool>& stop, double duration_s) {
  start_worker();
  const PollingThreads::StopAtExit stop_worker_at_exit(workers_);
  Node::run(stop, 10.0, duration_s);
  stop_worker();
  backend_->shutdown();
}

SlamNodeStats SlamNode::stats() const {
  SlamNodeStats s;
  s.frames_received = received_;
  s.frames_dropped = raw_.dropped() + frames_.dropped();
  s.frames_processed = processed_;
  s.frames_undecodable = undecodable_;
  s.frames_refused = refused_;
  s.map_requests = map_requests_;
  s.map_answers = map_answers_;
  s.map_timeouts = map_timeouts_;
  s.stale_answers = stale_answers_;
  s.obstacle_frames = obstacle_frames_;
  s.obstacle_stale_frames = obstacle_stale_frames_;
  s.input_stale_reports = input_stale_reports_;
  s.mobile_frames = mobile_frames_;
  s.target_frames = target_frames_;
  s.new_maps = new_maps_;
  std::lock_guard<std::mutex> lock(timing_mutex_);
  const double n = s.frames_processed > 0 ? double(s.frames_processed) : 1.0;
  s.wait_ms_mean = wait_ms_sum_ / n;
  s.decode_ms_mean = decode_ms_sum_ / n;
  s.track_ms_mean = track_ms_sum_ / n;
  s.depth_wait_ms_mean = depth_wait_ms_sum_ / n;
  s.last_refusal = last_refusal_;
  return s;
}

int64_t SlamNode::outstanding_request() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return outstanding_;
}

int64_t SlamNode::last_request_seq() const {
  std::lock_guard<std::mutex> lock(map_mutex_);
  return seq_;
}

std::string SlamNode::summary() const {
  const SlamNodeStats s = stats();
  std::string line;
  {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    line = stats_line();
  }
  return cat("frames ", s.frames_received, " in, ", s.frames_processed, " processed, ",
             s.frames_dropped, " dropped, ", s.frames_undecodable, " undecodable, ",
             s.frames_refused, " refused; map requests ", s.map_requests, ", answered ",
             s.map_answers, ", timed out ", s.map_timeouts, ", stale answers ", s.stale_answers,
             "; obstacle frames ", s.obstacle_frames, " (stale ", s.obstacle_stale_frames, ")",
             ", with mobile objects ", s.mobile_frames, ", with a target ", s.target_frames,
             ", new maps ", s.new_maps, "; per frame: wait ",
             format_number(std::round(s.wait_ms_mean * 100) / 100), " ms, decode ",
             format_number(std::round(s.decode_ms_mean * 100) / 100), " ms, track ",
             format_number(std::round(s.track_ms_mean * 100) / 100),
             " ms (of which waiting for the depth ",
             format_number(std::round(s.depth_wait_ms_mean * 100) / 100), " ms); ", line,
             s.last_refusal.empty() ? "" : "; last refusal: " + s.last_refusal);
}

}  // namespace motionslam::lcmio

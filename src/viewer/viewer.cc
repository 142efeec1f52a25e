// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/viewer/viewer.h"

#include <pthread.h>

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/plane/map_planes.h"
#include "motionslam/viewer/server.h"
#include "recorder.h"
#include "status.h"

namespace motionslam {
namespace viewer {
namespace {

KeypointKind kind_of(KeypointVerdict v) {
  switch (v) {
    case KeypointVerdict::Matched:
      return KeypointKind::TrackedStatic;
    case KeypointVerdict::RotationOutlier:
      return KeypointKind::RotationOutlier;
    case KeypointVerdict::PositionOutlier:
      return KeypointKind::PositionOutlier;
    case KeypointVerdict::Dynamic:
      return KeypointKind::Dynamic;
    case KeypointVerdict::Unmatched:
      break;
  }
  return KeypointKind::Unmatched;
}

// What frame() copies on the tracking thread: the viewer thread does the rest.
struct Packet {
  size_t index = 0;
  cv::Mat color;  // shared with the caller's image (not written after tracking)
  double timestamp = 0;
  TrackingState state = TrackingState::NotInitialized;
  bool has_pose = false;
  SE3 T_wc;
  int matches = 0;
  std::vector<OverlayKeypoint> keypoints;
  std::vector<ViewObject> objects;
};

// What the status line says of a frame (kept after the frame's data moved into the scene).
struct FrameInfo {
  size_t index = 0;
  TrackingState state = TrackingState::NotInitialized;
  int matches = 0;
  size_t objects = 0;
  double timestamp = 0;
};

}  // namespace

void ViewerOptions::validate() const {
  if (!(map_interval_s >= 0.01 && map_interval_s <= 60))
    throw Error(cat("Viz.Browser.MapIntervalS ", map_interval_s, " is outside [0.01, 60]"));
  if (!(image_scale > 0.05 - 1e-12 && image_scale <= 1))
    throw Error(cat("Viz.Browser.ImageScale ", image_scale, " is outside [0.05, 1]"));
  if (jpeg_quality < 1 || jpeg_quality > 100)
    throw Error(cat("Viz.Browser.JpegQuality ", jpeg_quality, " is outside [1, 100]"));
  if (!(max_rate_hz > 0)) throw Error(cat("Viz.Browser.MaxRateHz ", max_rate_hz, " must be > 0"));
  if (port > 65535) throw Error(cat("viewer port ", port, " is outside [0, 65535]"));
}

void ViewerOptions::load(const Settings& s) {
  map_interval_s = s.get_real("Viz.Browser.MapIntervalS");
  image_scale = s.get_real("Viz.Browser.ImageScale");
  jpeg_quality = s.get_int("Viz.Browser.JpegQuality");
  max_rate_hz = s.get_real("Viz.Browser.MaxRateHz");
}

std::string ViewerStats::json() const {
  return cat("{\"frames_offered\": ", frames_offered, ", \"frames_built\": ", frames_built,
             ", \"frames_replaced\": ", frames_replaced, ", \"map_snapshots\": ", map_snapshots,
             ", \"offer_ms\": ", to_json(offer_ms), ", \"build_ms\": ", to_json(build_ms),
             ", \"snapshot_ms\": ", to_json(snapshot_ms),
             ", \"clients_connected\": ", clients_connected, ", \"updates_sent\": ", updates_sent,
             ", \"bytes_sent\": ", bytes_sent, ", \"bytes_per_built_frame_sent\": ",
             frames_built ? static_cast<double>(bytes_sent) / frames_built : 0.0,
             ", \"recorded_updates\": ", recorded_updates, ", \"recorded_bytes\": ", recorded_bytes,
             "}");
}

struct SystemViewer::Impl {
  const System& slam;
  ViewerOptions o;
  size_t frames;
  Trajectory ground_truth;
  Scene scene;
  std::unique_ptr<Server> server;
  std::unique_ptr<Recorder> recorder;
  uint64_t recorded_since = 0;
  std::string record_error;  ///< why the recording stopped (viewer thread, then finish())
  std::vector<std::string> filter_names;

  std::mutex mutex;
  std::condition_variable wake, idle_cv;
  std::optional<Packet> pending;
  bool busy = false, stop = false;
  ViewerStats stats;              // under mutex
  std::set<uint64_t> object_ids;  // under mutex: every frame's, also those not built
  std::thread worker;

  // Viewer thread only.
  std::chrono::steady_clock::time_point last_snapshot{};
  bool gt_aligned = false;
  SceneCounts map_counts;
  size_t loops = 0;
  FpsMeter fps;
  FrameInfo last_info;               ///< of the newest built frame
  double trajectory_until = -1e300;  ///< timestamp of the newest frame of the last map copy

  Impl(const System& s, const ViewerOptions& opt, size_t n, const Trajectory& gt)
      : slam(s), o(opt), frames(n), ground_truth(gt) {}

  // The map's part of the scene (viewer thread, or finish()).
  void snapshot_map(double* snapshot_ms) {
    const auto t0 = std::chrono::steady_clock::now();
    MapSnapshot m = slam.map_snapshot();
    const Trajectory traj = slam.camera_trajectory();
    const LoopStats ls = slam.loop_stats();
    *snapshot_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    MapView v;
    v.keyframe_ids = std::move(m.keyframe_ids);
    v.keyframe_T_wc = std::move(m.keyframe_T_wc);
    v.point_ids = std::move(m.point_ids);
    v.point_xyz = std::move(m.point_xyz);
    std::vector<ViewPlane> planes;
    if (const std::shared_ptr<const MapPlanes> p = slam.planes()) {
      v.point_rgb = map_point_colours(*p, v.point_ids);
      for (const MapPlane& mp : p->planes) {
        ViewPlane vp;
        vp.label = static_cast<uint8_t>(mp.label);
        vp.normal = mp.coefficients.head<3>();
        vp.centre = mp.box.center;
        vp.axes = mp.box.axes;
        vp.half_size = mp.box.half_size;
        planes.push_back(vp);
      }
    }
    scene.set_map(v);
    std::vector<Eigen::Vector3f> positions;
    positions.reserve(traj.size());
    for (const SE3& T : traj.poses) positions.push_back(T.translation().cast<float>());
    scene.set_trajectory(positions);
    // Frames tracked after this copy come as packets later; those it already holds do not.
    trajectory_until = traj.empty() ? -1e300 : traj.stamps.back();
    scene.set_planes(planes);
    std::vector<std::pair<uint64_t, uint64_t>> pairs;
    for (const LoopEvent& e : ls.loops) pairs.emplace_back(e.kf_id, e.loop_kf_id);
    scene.set_loops(pairs);
    loops = pairs.size();
    map_counts = scene.counts();
  }

  // Ground truth drawn in the map's frame: aligned by the first tracked frame.
  void align_ground_truth(const Packet& p) {
    if (gt_aligned || ground_truth.empty() || !p.has_pose) return;
    gt_aligned = true;
    size_t best = 0;
    for (size_t i = 1; i < ground_truth.size(); ++i)
      if (std::abs(ground_truth.stamps[i] - p.timestamp) <
          std::abs(ground_truth.stamps[best] - p.timestamp))
        best = i;
    const SE3 T_align = p.T_wc * ground_truth.poses[best].inverse();
    std::vector<Eigen::Vector3f> xyz;
    for (const SE3& T : ground_truth.poses)
      xyz.push_back((T_align * T).translation().cast<float>());
    scene.set_ground_truth(xyz);
  }

  std::string status(const FrameInfo& p, bool final) {
    StatusLine s;
    s.state = to_string(p.state);
    s.frame = p.index;
    s.frames = frames;
    s.fps = fps.fps();
    s.tracked = p.matches;
    s.keyframes = map_counts.keyframes;
    s.points = map_counts.points;
    s.loops = loops;
    s.objects = p.objects;
    s.final = final;
    s.timestamp = p.timestamp;
    {
      std::lock_guard<std::mutex> lk(mutex);
      s.replaced = stats.frames_replaced;
      s.object_ids = object_ids.size();
    }
    s.filters = filter_names;
    return s.json();
  }

  void build(Packet p, bool final) {
    const auto t0 = std::chrono::steady_clock::now();
    last_info = {p.index, p.state, p.matches, p.objects.size(), p.timestamp};
    fps.tick(t0);
    double snapshot_ms = -1;
    if (final || t0 - last_snapshot >= std::chrono::duration<double>(o.map_interval_s)) {
      snapshot_map(&snapshot_ms);
      last_snapshot = t0;
    } else if (p.has_pose && p.timestamp > trajectory_until) {
      scene.append_trajectory(p.T_wc.translation().cast<float>());
    }
    align_ground_truth(p);
    FrameView f;
    f.index = p.index;
    f.timestamp = p.timestamp;
    f.has_pose = p.has_pose;
    f.T_wc = p.T_wc;
    if (!p.color.empty()) {
      cv::Mat small;
      if (o.image_scale < 1)
        cv::resize(p.color, small, cv::Size(), o.image_scale, o.image_scale, cv::INTER_AREA);
      else
        small = p.color;
      std::vector<uchar> buf;
      cv::imencode(".jpg", small, buf, {cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality});
      f.jpeg.assign(buf.begin(), buf.end());
      f.jpeg_width = small.cols;
      f.jpeg_height = small.rows;
      f.full_width = p.color.cols;
    }
    f.keypoints = std::move(p.keypoints);
    f.objects = std::move(p.objects);
    f.status_json = status(last_info, final);
    scene.set_frame(std::move(f));
    publish(t0, snapshot_ms, true);
  }

  // The final state when no frame is pending: the newest frame stays, map and status are new.
  void finish_without_frame() {
    const auto t0 = std::chrono::steady_clock::now();
    double snapshot_ms = -1;
    snapshot_map(&snapshot_ms);
    scene.set_status(status(last_info, true));
    publish(t0, snapshot_ms, false);
  }

  // After a scene change: recorded, browsers told, counted.
  void publish(std::chrono::steady_clock::time_point t0, double snapshot_ms, bool frame_built) {
    size_t recorded = 0;
    if (recorder) {
      const std::string u = scene.encode_since(recorded_since);
      try {
        if (!u.empty()) recorder->append(u);
        recorded = u.size();
      } catch (const Error& e) {  // e.g. a full disk: recording stops, finish() reports it
        record_error = e.what();
        recorder.reset();  // removes the unfinished folder
      }
    }
    if (server) server->notify();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lk(mutex);
    if (frame_built) {
      ++stats.frames_built;
      stats.build_ms.add(ms);
    }
    if (snapshot_ms >= 0) {
      ++stats.map_snapshots;
      stats.snapshot_ms.add(snapshot_ms);
    }
    if (recorded) {
      ++stats.recorded_updates;
      stats.recorded_bytes += recorded;
    }
  }

  void run() {
    pthread_setname_np(pthread_self(), "ms-viewer");
    for (;;) {
      Packet p;
      {
        std::unique_lock<std::mutex> lk(mutex);
        wake.wait(lk, [&] { return stop || pending; });
        if (!pending) return;  // stop with nothing pending
        p = std::move(*pending);
        pending.reset();
        busy = true;
      }
      build(std::move(p), false);
      {
        std::lock_guard<std::mutex> lk(mutex);
        busy = false;
      }
      idle_cv.notify_all();
    }
  }
};

SystemViewer::SystemViewer(const System& slam, const ViewerOptions& options, size_t frames,
                           const Trajectory& ground_truth)
    : impl_(std::make_unique<Impl>(slam, options, frames, ground_truth)) {
  options.validate();
  Impl& d = *impl_;
  for (int id = 0; id <= static_cast<int>(FilterId::Oracle); ++id)
    d.filter_names.push_back(to_string(static_cast<FilterId>(id)));
  const std::string page = options.page_dir.empty() ? default_page_dir() : options.page_dir;
  if (options.port >= 0) {
    ServerOptions so;
    so.bind = options.bind;
    so.port = options.port;
    so.document_root = page;
    so.max_rate_hz = options.max_rate_hz;
    d.server = std::make_unique<Server>(d.scene, so);
  }
  if (!options.record_dir.empty())
    d.recorder = std::make_unique<Recorder>(options.record_dir, page);
  d.worker = std::thread([&d] { d.run(); });
}

SystemViewer::~SystemViewer() {
  {
    std::lock_guard<std::mutex> lk(impl_->mutex);
    impl_->stop = true;
    impl_->pending.reset();
  }
  impl_->wake.notify_all();
  if (impl_->worker.joinable()) impl_->worker.join();
}

void SystemViewer::frame(size_t index, const RgbdImage& image, const TrackResult& r) {
  const auto t0 = std::chrono::steady_clock::now();
  Packet p;
  p.index = index;
  p.color = image.color;
  p.timestamp = r.timestamp;
  p.state = r.state;
  p.has_pose = r.has_pose;
  p.T_wc = r.T_wc;
  p.matches = r.matches;
  p.keypoints.reserve(r.keypoints.size());
  for (size_t i = 0; i < r.keypoints.size(); ++i) {
    OverlayKeypoint k;
    k.u = r.keypoints[i].pt.x;
    k.v = r.keypoints[i].pt.y;
    k.kind = i < r.verdicts.size() ? kind_of(r.verdicts[i]) : KeypointKind::Unmatched;
    if (k.kind == KeypointKind::Dynamic && i < r.dynamic_source.size())
      k.filter = static_cast<uint8_t>(r.dynamic_source[i]);
    p.keypoints.push_back(k);
  }
  // Mobile objects with their points; the points seen now join the overlay.
  if (!r.mobile_objects.empty()) {
    std::map<int64_t, size_t> at;
    for (const MobileObject& m : r.mobile_objects) {
      ViewObject o;
      o.id = m.id;
      o.position = m.position_w.cast<float>();
      o.velocity = m.velocity_w.cast<float>();
      o.box_min = o.box_max = o.position;
      at[static_cast<int64_t>(m.id)] = p.objects.size();
      p.objects.push_back(o);
    }
    for (const MobilePointInfo& mp : impl_->slam.mobile_points()) {
      // Points of a reported object seen in this frame (candidates are not yet object points).
      if (mp.valid && mp.seen_now && !mp.trail.empty() && at.count(mp.object)) {
        OverlayKeypoint k;
        k.u = mp.trail.back().x;
        k.v = mp.trail.back().y;
        k.kind = KeypointKind::MobilePoint;
        p.keypoints.push_back(k);
      }
      auto it = at.find(mp.object);
      if (!mp.valid || it == at.end()) continue;
      ViewObject& o = p.objects[it->second];
      const Eigen::Vector3f x = mp.position_w.cast<float>();
      o.points.push_back(x);
      o.box_min = o.box_min.cwiseMin(x);
      o.box_max = o.box_max.cwiseMax(x);
    }
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  {
    std::lock_guard<std::mutex> lk(impl_->mutex);
    if (impl_->pending) ++impl_->stats.frames_replaced;
    impl_->pending = std::move(p);
    for (const MobileObject& m : r.mobile_objects) impl_->object_ids.insert(m.id);
    for (const MobileObject& m : r.mobile_ended) impl_->object_ids.insert(m.id);
    ++impl_->stats.frames_offered;
    impl_->stats.offer_ms.add(ms);
  }
  impl_->wake.notify_one();
}

void SystemViewer::finish() {
  Impl& d = *impl_;
  std::optional<Packet> last;
  {
    std::unique_lock<std::mutex> lk(d.mutex);
    d.idle_cv.wait(lk, [&] { return !d.busy; });
    last = std::move(d.pending);
    d.pending.reset();
    d.stop = true;
  }
  d.wake.notify_all();
  if (d.worker.joinable()) d.worker.join();
  // The final state: the newest frame over the final map.
  if (last)
    d.build(std::move(*last), true);
  else
    d.finish_without_frame();
  if (!d.record_error.empty()) throw Error(cat("viewer recording stopped: ", d.record_error));
  if (d.recorder) d.recorder->finish();
}

std::string SystemViewer::url() const {
  return impl_->server ? impl_->server->url() : "";
}

ViewerStats SystemViewer::stats() const {
  ViewerStats s;
  {
    std::lock_guard<std::mutex> lk(impl_->mutex);
    s = impl_->stats;
  }
  if (impl_->server) {
    const ServerStats ss = impl_->server->stats();
    s.clients_connected = ss.clients_connected;
    s.updates_sent = ss.updates_sent;
    s.bytes_sent = ss.bytes_sent;
  }
  return s;
}

const Scene& SystemViewer::scene() const {
  return impl_->scene;
}

}  // namespace viewer
}  // namespace motionslam

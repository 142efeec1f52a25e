// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/system/system.h"

#include <cmath>
#include <filesystem>
#include <mutex>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/filter/filter_stage.h"
#include "motionslam/io/ply.h"
#include "motionslam/loop/loop_closer.h"
#include "motionslam/loop/vocabulary.h"
#include "motionslam/map/frame.h"
#include "motionslam/map/map.h"
#include "motionslam/map/map_file.h"
#include "motionslam/mapping/local_mapper.h"
#include "motionslam/plane/map_planes.h"

namespace motionslam {
namespace {

// Loop.Vocabulary: relative paths from the settings file's folder; empty: orb_vocabulary.msv next
// to the settings file, else the one in the source tree's or the installed config/.
std::string vocabulary_path(const Settings& s) {
  namespace fs = std::filesystem;
  const std::string given = s.get_string("Loop.Vocabulary");
  const fs::path dir = s.source() == "<defaults>" ? fs::path() : fs::path(s.source()).parent_path();
  if (!given.empty()) {
    const fs::path p(given);
    return (p.is_absolute() || dir.empty() ? p : dir / p).string();
  }
  std::vector<fs::path> tries;
  if (!dir.empty()) tries.push_back(dir / "orb_vocabulary.msv");
  tries.push_back(fs::path(MOTIONSLAM_SOURCE_CONFIG_DIR) / "orb_vocabulary.msv");
  tries.push_back(fs::path(MOTIONSLAM_INSTALL_CONFIG_DIR) / "orb_vocabulary.msv");
  std::error_code ec;
  for (const auto& t : tries)
    if (fs::is_regular_file(t, ec)) return t.string();
  throw Error(cat("no ORB vocabulary found (looked for ", tries.front().string(),
                  " and the shipped config/orb_vocabulary.msv); set Loop.Vocabulary"));
}

// Planes.*: the map frame is the first camera frame, so with neither Planes.Up nor Planes.UpHint
// given, up is estimated near -y of that frame (a roughly level camera: x right, y down).
MapPlaneOptions map_plane_options(const Settings& s) {
  MapPlaneOptions o = MapPlaneOptions::from_settings(s);
  if (o.plane.up.isZero() && o.plane.up_hint.isZero()) o.plane.up_hint = Eigen::Vector3f(0, -1, 0);
  return o;
}

Vocabulary load_vocabulary(const Settings& s) {
  try {
    return Vocabulary::load(vocabulary_path(s));
  } catch (const Error& e) {
    throw Error(cat(e.what(), " (Loop.Vocabulary)"));
  }
}

}  // namespace

struct System::Impl {
  explicit Impl(const Settings& s)
      : settings(s),
        cam(PinholeRgbd::from_settings(s)),
        orb(OrbOptions::from_settings(s)),
        deterministic(s.get_bool("System.Deterministic")),
        modelled_mapping(deterministic && s.get_bool("Mapping.ModelledTime")),
        filters(s),
        tracker(map, cam, orb.scales(), TrackerOptions::from_settings(s)),
        mapper(map, LocalMapperOptions::from_settings(s)),
        voc(load_vocabulary(s)),
        loop(map, voc, LoopOptions::from_settings(s)) {
    mapper.set_on_processed([this](const KeyFramePtr& kf) { loop.insert(kf); });
    if (modelled_mapping) {
      // Loop correction waits for mapping to be idle: on the modelled clock it is finished now.
      mapper.use_modelled_clock();
      loop.set_mapper_idle([this] {
        mapper.process_all();
        return true;
      });
    } else {
      loop.set_mapper_idle([this] { return mapper.idle() && mapper.queued() == 0; });
    }
    tracker.set_relocalization_candidates(
        [this](const Frame& f) { return loop.relocalization_candidates(f); });
    if (!deterministic) {
      mapper.start();
      loop.start();
    }
  }

  // One record per tracked frame: its pose relative to its reference keyframe, so that the
  // trajectory follows later corrections of that keyframe.
  struct Record {
    double stamp;
    KeyFramePtr reference;
    SE3 T_c_ref;
  };

  Settings settings;
  PinholeRgbd cam;
  OrbExtractor orb;
  bool deterministic;
  bool modelled_mapping;  // deterministic, mapping on the cost model's clock
  FilterStage filters;    // keypoint filters and their perception (opened first)
  Map map;
  Tracker tracker;
  LocalMapper mapper;
  MobileObjectTracker mobile{MobileObjectOptions::from_settings(settings)};
  Vocabulary voc;
  LoopCloser loop;
  SE3 mobile_last_T_wc, mobile_prev_T_wc;  // the last two poses (mobile-object prediction)
  int mobile_poses = 0;                    // poses in a row (0 after a lost frame)
  uint64_t next_frame_id = 0;
  bool localize_only = false;  // track against the map, change nothing in it
  double last_stamp = -std::numeric_limits<double>::infinity();
  std::vector<Record> records;
  bool shut_down = false;
  // Planes of the map (Planes.*) and the static structure the mobile-object tracker gets.
  MapPlaneWorker planes{map_plane_options(settings), [this] { return snapshot_points(); },
                        !deterministic};
  std::shared_ptr<const MapPlanes> planes_applied;  // the result the tracker has
  bool static_dirty = false;                        // set_static_structure() since
  StaticStructure user_static, applied_static;      // given; given + planes
  mutable std::mutex static_mutex;                  // applied_static

  // The map points in id order (the order of save_map_ply), under the map lock.
  MapPointSnapshot snapshot_points() const {
    MapPointSnapshot s;
    std::lock_guard<std::mutex> lk(map.mutex());
    s.ids.reserve(map.n_points());
    s.xyz.reserve(map.n_points());
    for (const auto& [id, p] : map.points()) {
      if (p->is_bad()) continue;
      s.ids.push_back(id);
      s.xyz.push_back(p->position().cast<float>());
    }
    return s;
  }

  // Hands the newest planes to the mobile-object tracker (calling thread, before its update).
  void apply_planes() {
    std::shared_ptr<const MapPlanes> p = planes.latest();
    if (p == planes_applied && !static_dirty) return;
    planes_applied = p;
    static_dirty = false;
    StaticStructure s = user_static;
    const PlaneExclusion ex = planes.options().exclusion;
    if (p && ex != PlaneExclusion::None) {
      if (ex == PlaneExclusion::Planes)
        for (const MapPlane& pl : p->planes)
          if (pl.is_static) s.planes.push_back(pl.coefficients.cast<double>());
      s.point_ids.insert(p->static_point_ids.begin(), p->static_point_ids.end());
    }
    mobile.set_static_structure(s);
    std::lock_guard<std::mutex> lk(static_mutex);
    applied_static = std::move(s);
  }

  SE3 corrected_T_cw(const Record& r) const {
    SE3 T = r.T_c_ref;
    const KeyFrame* kf = r.reference.get();
    while (kf->is_bad() && kf->parent()) {
      T = T * kf->T_c_parent();
      kf = kf->parent();
    }
    return T * kf->T_cw();
  }
};

System::System(const Settings& settings) : impl_(std::make_unique<Impl>(settings)) {}

System::~System() {
  shutdown();
}

void System::shutdown() {
  if (impl_->shut_down) return;
  impl_->shut_down = true;
  if (impl_->deterministic) {
    impl_->mapper.process_all();
    impl_->loop.process_all();
  } else {
    impl_->mapper.stop();
    impl_->loop.stop();
  }
  impl_->planes.stop();
}

const PinholeRgbd& System::camera() const {
  return impl_->cam;
}
const Settings& System::settings() const {
  return impl_->settings;
}
bool System::needs_color() const {
  return impl_->filters.needs_color();
}

namespace {
// Checks the colour of a frame handed over through the API and reorders it to BGR (Camera.RGB).
cv::Mat api_color_to_bgr(const cv::Mat& color, const PinholeRgbd& cam, double timestamp) {
  if (color.empty())
    throw Error(cat("frame at t=", format_number(timestamp), ": empty colour image"));
  if (color.depth() != CV_8U || (color.channels() != 3 && color.channels() != 1))
    throw Error(cat("frame at t=", format_number(timestamp),
                    ": colour must be 8-bit with 1 or 3 channels"));
  if (color.channels() != 3 || !cam.rgb) return color;
  cv::Mat bgr;
  cv::cvtColor(color, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// Checks the depth of a frame handed over through the API and converts it to float metres.
cv::Mat api_depth_to_metres(const cv::Mat& depth, const PinholeRgbd& cam, double timestamp) {
  if (depth.empty())
    throw Error(cat("frame at t=", format_number(timestamp), ": empty depth image"));
  if (depth.channels() != 1 || (depth.depth() != CV_16U && depth.depth() != CV_32F))
    throw Error(cat("frame at t=", format_number(timestamp),
                    ": depth must be 16-bit raw or 32-bit float metres (got ",
                    depth.depth() == CV_8U ? "8-bit" : "another type", ", ", depth.channels(),
                    " channel(s))"));
  if (depth.depth() != CV_16U) return depth;
  cv::Mat m;
  depth.convertTo(m, CV_32F, 1.0 / cam.depth_factor);
  return m;
}
}  // namespace

TrackResult System::track_rgbd(const cv::Mat& color, const cv::Mat& depth, double timestamp) {
  const PinholeRgbd& cam = impl_->cam;
  // Both checked before anything is done (the depth's errors first when both are bad).
  if (color.empty())
    throw Error(cat("frame at t=", format_number(timestamp), ": empty colour image"));
  RgbdImage img;
  img.timestamp = timestamp;
  img.depth_m = api_depth_to_metres(depth, cam, timestamp);
  img.color = api_color_to_bgr(color, cam, timestamp);
  return track(img);
}

TrackResult System::track_rgbd_deferred(const cv::Mat& color, const DepthSource& depth,
                                        double timestamp) {
  const PinholeRgbd& cam = impl_->cam;
  const cv::Mat bgr = api_color_to_bgr(color, cam, timestamp);
  if (!depth) throw Error(cat("frame at t=", format_number(timestamp), ": no depth source"));
  double wait_ms = 0;
  TrackResult r = track_frame(bgr, timestamp, [&] {
    Stopwatch w;
    cv::Mat m = api_depth_to_metres(depth(), cam, timestamp);
    wait_ms = w.elapsed_ms();
    return m;
  });
  r.timings.depth_wait_ms = wait_ms;
  r.timings.orb_extraction_ms -= wait_ms;
  r.timings.tracking_ms -= wait_ms;
  return r;
}

TrackResult System::track(const RgbdImage& image) {
  return track_frame(image.color, image.timestamp, [&image] { return image.depth_m; });
}

TrackResult System::track_frame(const cv::Mat& bgr, double timestamp, const DepthSource& depth_m) {
  Impl& d = *impl_;
  const PinholeRgbd& cam = d.cam;
  if (d.shut_down) throw Error("track: the system was shut down");
  if (!std::isfinite(timestamp)) throw Error("track: the timestamp is not a finite number");
  if (timestamp <= d.last_stamp)
    throw Error(cat("track: timestamp ", format_number(timestamp),
                    " does not follow the previous frame's ", format_number(d.last_stamp),
                    " (timestamps must increase)"));
  if (bgr.cols != cam.width || bgr.rows != cam.height)
    throw Error(cat("frame at t=", format_number(timestamp), ": colour is ", bgr.cols, "x",
                    bgr.rows, " but the settings say ", cam.width, "x", cam.height,
                    " (Camera.width, Camera.height)"));

  TrackResult res;
  // Modelled mapping: the work that has finished by this frame's time lands in the map first
  // (on this thread, not part of the tracking time).
  if (d.modelled_mapping) {
    Stopwatch ms;
    d.mapper.advance(timestamp);
    d.loop.process_all();
    res.timings.mapping_ms += ms.elapsed_ms();
  }
  Stopwatch total;
  res.frame_id = d.next_frame_id;
  res.timestamp = timestamp;
  Stopwatch sw;
  cv::Mat depth_image;  // kept for a refill (Filters.Refill)
  const DepthSource keep_depth = [&] { return depth_image = depth_m(); };
  OrbScratch orb_scratch;  // kept for a refill: its pyramid and FAST candidates
  const bool may_refill = d.filters.enabled() && d.filters.refill_options().min_fraction > 0;
  auto frame = std::make_shared<Frame>(bgr, timestamp, keep_depth, cam, d.orb, d.next_frame_id,
                                       may_refill ? &orb_scratch : nullptr);
  res.timings.orb_extraction_ms = sw.elapsed_ms();
  // Keypoint filters between extraction and tracking: they mark, the tracker skips.
  FilterStageResult filtered;
  if (d.filters.enabled()) {
    filtered = d.filters.run(bgr, frame->gray(), frame->keypoints(), frame->undistorted(),
                             frame->depths(), cam, timestamp);
    // A large mover took much of the feature budget: extract again outside it and filter the
    // new keypoints (the dynamic ones are kept, with their verdicts, for the mobile objects).
    if (d.filters.refill_options().wanted(filtered.removed, frame->size())) {
      std::vector<size_t> dynamic;
      for (size_t i = 0; i < frame->size(); ++i)
        if (!filtered.verdicts.is_static[i]) dynamic.push_back(i);
      Stopwatch rs;
      const std::vector<size_t> kept =
          frame->refill(d.orb, dynamic, static_cast<float>(d.filters.refill_options().radius_px),
                        depth_image, &orb_scratch);
      res.timings.refill_ms = rs.elapsed_ms();
      d.filters.refilter(filtered, frame->keypoints(), frame->undistorted(), frame->depths(), cam,
                         dynamic, kept);
    }
    frame->is_static() = filtered.verdicts.is_static;
    res.timings.filter_ms = filtered.filter_ms;
    res.timings.inference_ms = filtered.inference_ms;
    res.timings.flow_ms = filtered.flow_ms;
    res.timings.inference_worker_ms = filtered.inference_worker_ms;
    res.timings.inference_age_ms = filtered.inference_age_ms;
    res.timings.filter_removed = filtered.removed;
    res.timings.filter_restored = filtered.restored;
  }
  d.last_stamp = timestamp;
  ++d.next_frame_id;

  // Keypoints of the mobile objects (predicted from the last poses) take no part in the pose:
  // a moving object is not the world (MobileObjects.MarkDynamic).
  if (d.mobile.options().enabled && d.mobile.options().mark_dynamic && d.mobile_poses > 0) {
    const SE3 T_pred = d.mobile_poses > 1 ? d.mobile_last_T_wc *
                                                (d.mobile_prev_T_wc.inverse() * d.mobile_last_T_wc)
                                          : d.mobile_last_T_wc;
    MobileFrameScratch scratch;
    const std::vector<OutlierMatch> none;
    MobileFrameInput in = mobile_input_from_frame(*frame, none, none, scratch);
    in.timestamp = timestamp;
    in.T_wc = T_pred;
    d.mobile.mark_dynamic(in, frame->is_static());
  }
  TrackOutput out;
  {
    Stopwatch wait;
    std::lock_guard<std::mutex> lk(d.map.mutex());
    res.timings.map_wait_ms = wait.elapsed_ms();
    MapperStatus ms;
    ms.idle = d.mapper.idle();
    ms.queued = d.mapper.queued();
    ms.accepting = !d.loop.correcting() && !d.localize_only;  // correcting: set under this lock
    out = d.tracker.track(frame, ms);
    if (out.has_pose)
      d.records.push_back({timestamp, out.reference, out.T_cw * out.reference->T_wc()});
    // Queued under the lock, so that a loop correction that starts later sees it.
    if (out.new_keyframe) d.mapper.insert(out.new_keyframe);
  }
  d.filters.set_pose(out.has_pose, out.T_cw);
  res.timings.tracking_ms = total.elapsed_ms();
  res.timings.local_map_ms = out.local_map_ms;
  res.timings.initial_pose_ms = out.initial_pose_ms;
  res.timings.keyframe_ms = out.keyframe_ms;
  if (d.deterministic && out.new_keyframe) {
    Stopwatch ms;
    if (d.modelled_mapping) {
      d.mapper.advance(timestamp);  // starts it when mapping is idle
    } else {
      d.mapper.process_all();
      d.loop.process_all();
    }
    res.timings.mapping_ms += ms.elapsed_ms();
  }
  // Planes after map updates (keyframes processed): in order here in deterministic mode, else
  // posted to the planes thread, which snapshots the map itself (newest map wins).
  if (d.planes.options().enabled && !d.localize_only) {
    Stopwatch pw;
    if (d.planes.map_updated(d.mapper.stats().keyframes, timestamp) && d.deterministic)
      res.timings.plane_ms = pw.elapsed_ms();
  }

  res.state = out.state;
  res.has_pose = out.has_pose;
  if (out.has_pose) res.T_wc = out.T_cw.inverse();
  res.matches = out.matches;
  res.new_keyframe = static_cast<bool>(out.new_keyframe);
  res.moving_cluster = out.moving_cluster;
  res.init_points = out.init_points;
  res.init_needed = out.init_needed;
  res.moving_matches = out.moving_matches;
  res.keypoints = frame->keypoints();
  res.verdicts.assign(frame->size(), KeypointVerdict::Unmatched);
  for (size_t i = 0; i < frame->size(); ++i) {
    if (!frame->is_static()[i])
      res.verdicts[i] = KeypointVerdict::Dynamic;
    else if (frame->map_points()[i])
      res.verdicts[i] = KeypointVerdict::Matched;
  }
  for (const auto& o : out.rotation_outliers)
    res.verdicts[o.keypoint] = KeypointVerdict::RotationOutlier;
  for (const auto& o : out.position_outliers)
    res.verdicts[o.keypoint] = KeypointVerdict::PositionOutlier;
  res.dynamic_source.assign(frame->size(), FilterId::None);
  if (!filtered.verdicts.source.empty()) res.dynamic_source = std::move(filtered.verdicts.source);
  res.rotation_outliers = std::move(out.rotation_outliers);
  res.position_outliers = std::move(out.position_outliers);
  if (d.mobile.options().enabled) {
    Stopwatch mw;
    d.apply_planes();
    if (out.has_pose) {
      MobileFrameScratch scratch;
      res.mobile_objects = d.mobile.update(
          mobile_input_from_frame(*frame, res.rotation_outliers, res.position_outliers, scratch));
      res.mobile_ended = d.mobile.ended();
      d.mobile_prev_T_wc = d.mobile_last_T_wc;
      d.mobile_last_T_wc = res.T_wc;
      ++d.mobile_poses;
    } else {
      d.mobile.skip_frame(timestamp);
      d.mobile_poses = 0;
    }
    res.timings.mobile_ms = mw.elapsed_ms();
  }
  return res;
}

Trajectory System::camera_trajectory() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.map.mutex());
  Trajectory t;
  for (const auto& r : d.records) {
    t.stamps.push_back(r.stamp);
    t.poses.push_back(d.corrected_T_cw(r).inverse());
  }
  return t;
}

Trajectory System::keyframe_trajectory() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.map.mutex());
  Trajectory t;
  for (const auto& [id, kf] : d.map.keyframes()) {
    if (kf->is_bad()) continue;
    t.stamps.push_back(kf->timestamp());
    t.poses.push_back(kf->T_wc());
  }
  return t;
}

void System::save_camera_trajectory(const std::string& path) const {
  write_tum_trajectory(path, camera_trajectory());
}

void System::save_keyframe_trajectory(const std::string& path) const {
  write_tum_trajectory(path, keyframe_trajectory());
}

std::vector<Vec3> System::map_points() const {
  std::lock_guard<std::mutex> lk(impl_->map.mutex());
  std::vector<Vec3> out;
  for (const auto& [id, p] : impl_->map.points())
    if (!p->is_bad()) out.push_back(p->position());
  return out;
}

void System::save_map_ply(const std::string& path) const {
  PointCloud cloud;
  std::vector<uint64_t> ids;
  {
    std::lock_guard<std::mutex> lk(impl_->map.mutex());
    for (const auto& [id, p] : impl_->map.points()) {
      if (p->is_bad()) continue;
      cloud.xyz.push_back(p->position().cast<float>());
      cloud.label.push_back(p->n_observations());
      ids.push_back(id);
    }
  }
  std::string comment = "motionslam map points (world frame, metres); label = observations";
  if (const std::shared_ptr<const MapPlanes> planes = impl_->planes.latest()) {
    cloud.rgb = map_point_colours(*planes, ids);
    comment += "; colour = plane label (" + std::string(plane_colour_legend()) + ")";
  }
  write_ply(path, cloud, comment);
}

MapSnapshot System::map_snapshot() const {
  MapSnapshot s;
  std::lock_guard<std::mutex> lk(impl_->map.mutex());
  for (const auto& [id, kf] : impl_->map.keyframes()) {
    if (kf->is_bad()) continue;
    s.keyframe_ids.push_back(id);
    s.keyframe_T_wc.push_back(kf->T_wc());
  }
  s.point_ids.reserve(impl_->map.points().size());
  s.point_xyz.reserve(impl_->map.points().size());
  for (const auto& [id, p] : impl_->map.points()) {
    if (p->is_bad()) continue;
    s.point_ids.push_back(id);
    s.point_xyz.push_back(p->position().cast<float>());
  }
  return s;
}

MapSummary System::map_summary() const {
  MapSummary s;
  {
    std::lock_guard<std::mutex> lk(impl_->map.mutex());
    s.keyframes = impl_->map.n_keyframes();
    s.points = impl_->map.n_points();
  }
  const LocalMapperStats st = impl_->mapper.stats();
  s.keyframes_culled = st.keyframes_culled;
  s.points_fused = st.points_fused;
  return s;
}

void System::save_map(const std::string& path) const {
  const LoopEdges edges = impl_->loop.loop_edges();
  std::lock_guard<std::mutex> lk(impl_->map.mutex());
  save_map_file(path, impl_->map, impl_->cam, edges);
}

void System::load_map(const std::string& path) {
  Impl& d = *impl_;
  if (d.next_frame_id > 0)
    throw Error(cat(path, ": a map can only be loaded before the first frame"));
  LoopEdges edges;
  {
    std::lock_guard<std::mutex> lk(d.map.mutex());
    load_map_file(path, d.map, d.cam, edges);
    d.tracker.relocalize_in_map();
  }
  // The database is derived data: rebuilt from the keyframes' descriptors.
  for (const auto& [id, kf] : d.map.keyframes())
    d.loop.database().add(kf, keyframe_bow(d.voc, *kf));
  d.loop.set_loop_edges(edges);
}

void System::set_localize_only(bool on) {
  std::lock_guard<std::mutex> lk(impl_->map.mutex());
  impl_->localize_only = on;
}

LoopStats System::loop_stats() const {
  return impl_->loop.stats();
}

std::vector<MobilePointInfo> System::mobile_points() const {
  return impl_->mobile.points();
}

void System::set_static_structure(StaticStructure s) {
  impl_->mobile.set_static_structure(s);  // validates
  impl_->user_static = std::move(s);
  impl_->static_dirty = true;  // planes are added back before the next update
}

std::shared_ptr<const MapPlanes> System::planes() const {
  return impl_->planes.latest();
}

std::shared_ptr<const MapPlanes> System::segment_planes() {
  return impl_->planes.segment_now(impl_->mapper.stats().keyframes, impl_->last_stamp);
}

std::vector<uint64_t> System::static_plane_point_ids() const {
  const std::shared_ptr<const MapPlanes> p = impl_->planes.latest();
  return p ? p->static_point_ids : std::vector<uint64_t>{};
}

StaticStructure System::static_structure() const {
  std::lock_guard<std::mutex> lk(impl_->static_mutex);
  return impl_->applied_static;
}

TimingStats System::plane_timings() const {
  return impl_->planes.timings();
}

MapPlaneWorkerStats System::plane_stats() const {
  return impl_->planes.stats();
}

TimingStats System::mapping_timings() const {
  return impl_->mapper.timings();
}

std::vector<MappingStep> System::mapping_steps() const {
  return impl_->mapper.steps();
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/plane/map_planes.h"

#include <pthread.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <string>
#include <unordered_map>
#include <utility>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"

namespace motionslam {

unsigned label_bit(PlaneLabel label) {
  switch (label) {
    case PlaneLabel::Ground:
      return kLabelGround;
    case PlaneLabel::Wall:
      return kLabelWall;
    case PlaneLabel::Horizontal:
      return kLabelHorizontal;
    case PlaneLabel::Unlabelled:
      break;
  }
  return kLabelUnlabelled;
}

unsigned parse_plane_labels(const std::string& text) {
  unsigned bits = 0;
  std::string word;
  auto flush = [&]() {
    if (word.empty()) return;
    if (word == "ground")
      bits |= kLabelGround;
    else if (word == "wall")
      bits |= kLabelWall;
    else if (word == "horizontal")
      bits |= kLabelHorizontal;
    else if (word == "unlabelled")
      bits |= kLabelUnlabelled;
    else if (word != "none")
      throw Error(cat("Planes.StaticLabels: unknown label '", word,
                      "' (use ground, wall, horizontal, unlabelled or none)"));
    word.clear();
  };
  for (char c : text) {
    if (c == ',' || std::isspace(static_cast<unsigned char>(c)))
      flush();
    else
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  flush();
  return bits;
}

void MapPlaneOptions::validate() const {
  if (every_keyframes < 1 || every_keyframes > 1000000)
    throw Error(cat("plane options: Planes.EveryKeyFrames = ", every_keyframes,
                    " is outside [1, 1000000]"));
  if (!(min_interval_s >= 0 && min_interval_s <= 1e6))
    throw Error(cat("plane options: Planes.MinInterval = ", format_number(min_interval_s),
                    " is outside [0, 1e6] s"));
  if (static_labels > 15) throw Error("plane options: Planes.StaticLabels has unknown bits");
  plane.validate();
}

MapPlaneOptions MapPlaneOptions::from_settings(const Settings& s) {
  MapPlaneOptions o;
  o.enabled = s.get_bool("Planes.Enabled");
  o.every_keyframes = s.get_int("Planes.EveryKeyFrames");
  o.min_interval_s = s.get_real("Planes.MinInterval");
  o.static_labels = parse_plane_labels(s.get_string("Planes.StaticLabels"));
  const std::string ex = s.get_string("Planes.MobileExclusion");
  o.exclusion = ex == "none"     ? PlaneExclusion::None
                : ex == "planes" ? PlaneExclusion::Planes
                                 : PlaneExclusion::Ids;
  o.plane = PlaneOptions::from_settings(s);
  o.validate();
  return o;
}

MapPlanes make_map_planes(MapPointSnapshot snapshot, PlaneSegmentation segmentation,
                          unsigned static_labels) {
  MapPlanes m;
  m.n_points = snapshot.ids.size();
  for (const Plane& p : segmentation.planes) {
    MapPlane mp;
    mp.coefficients << p.normal, p.d;
    mp.label = p.label;
    mp.is_static = (label_bit(p.label) & static_labels) != 0;
    mp.point_ids.reserve(p.inliers.size());
    mp.xyz.reserve(p.inliers.size());
    for (int i : p.inliers) {
      mp.point_ids.push_back(snapshot.ids[static_cast<size_t>(i)]);
      mp.xyz.push_back(snapshot.xyz[static_cast<size_t>(i)]);
    }
    mp.centroid = p.centroid;
    mp.box = p.box;
    mp.rms_m = p.rms_m;
    if (mp.is_static)
      m.static_point_ids.insert(m.static_point_ids.end(), mp.point_ids.begin(), mp.point_ids.end());
    m.planes.push_back(std::move(mp));
  }
  std::sort(m.static_point_ids.begin(), m.static_point_ids.end());
  m.static_point_ids.erase(std::unique(m.static_point_ids.begin(), m.static_point_ids.end()),
                           m.static_point_ids.end());
  m.snapshot = std::move(snapshot);
  m.segmentation = std::move(segmentation);
  return m;
}

Eigen::Matrix<uint8_t, 3, 1> plane_label_rgb(PlaneLabel label) {
  using C = Eigen::Matrix<uint8_t, 3, 1>;
  switch (label) {
    case PlaneLabel::Ground:
      return C(60, 180, 75);
    case PlaneLabel::Wall:
      return C(0, 130, 200);
    case PlaneLabel::Horizontal:
      return C(245, 130, 48);
    case PlaneLabel::Unlabelled:
      break;
  }
  return C(240, 50, 230);
}

Eigen::Matrix<uint8_t, 3, 1> non_planar_rgb() {
  return Eigen::Matrix<uint8_t, 3, 1>(128, 128, 128);
}

const char* plane_colour_legend() {
  return "ground green 60,180,75; wall blue 0,130,200; other horizontal orange 245,130,48; "
         "unlabelled plane magenta 240,50,230; non-planar grey 128,128,128";
}

std::vector<Eigen::Matrix<uint8_t, 3, 1>> map_point_colours(const MapPlanes& planes,
                                                            const std::vector<uint64_t>& ids) {
  std::unordered_map<uint64_t, PlaneLabel> label;
  for (const MapPlane& p : planes.planes)
    for (uint64_t id : p.point_ids) label.emplace(id, p.label);
  std::vector<Eigen::Matrix<uint8_t, 3, 1>> out;
  out.reserve(ids.size());
  for (uint64_t id : ids) {
    const auto it = label.find(id);
    out.push_back(it == label.end() ? non_planar_rgb() : plane_label_rgb(it->second));
  }
  return out;
}

MapPlaneWorker::MapPlaneWorker(const MapPlaneOptions& options, SnapshotFn snapshot, bool threaded)
    : options_(options),
      segmenter_(options.plane),
      snapshot_(std::move(snapshot)),
      threaded_(threaded) {
  options_.validate();
  if (!snapshot_) throw Error("MapPlaneWorker: no snapshot function");
  if (threaded_ && options_.enabled) thread_ = std::thread([this] { loop(); });
}

MapPlaneWorker::~MapPlaneWorker() {
  stop();
}

void MapPlaneWorker::stop() {
  {
    std::lock_guard<std::mutex> lk(mutex_);
    stop_ = true;
    pending_ = false;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool MapPlaneWorker::map_updated(uint64_t version, double timestamp) {
  if (!options_.enabled) return false;
  if (have_last_ && (version < last_.version + static_cast<uint64_t>(options_.every_keyframes) ||
                     timestamp - last_.timestamp < options_.min_interval_s))
    return false;
  have_last_ = true;
  last_ = {version, timestamp};
  if (!threaded_) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      ++stats_.requested;
    }
    run(last_);
    return true;
  }
  {
    std::lock_guard<std::mutex> lk(mutex_);
    if (stop_) return false;
    ++stats_.requested;
    if (pending_) ++stats_.replaced;
    pending_ = true;
    next_ = last_;
  }
  cv_.notify_one();
  return true;
}

std::shared_ptr<const MapPlanes> MapPlaneWorker::segment_now(uint64_t version, double timestamp) {
  return run({version, timestamp});
}

std::shared_ptr<const MapPlanes> MapPlaneWorker::run(const Request& r) {
  std::lock_guard<std::mutex> one(run_mutex_);
  MapPointSnapshot snap = snapshot_();
  if (snap.ids.size() != snap.xyz.size())
    throw Error("MapPlaneWorker: the snapshot has different numbers of ids and points");
  Stopwatch sw;
  PlaneSegmentation seg = segmenter_.segment(snap.xyz);
  const double ms = sw.elapsed_ms();
  auto out = std::make_shared<MapPlanes>(
      make_map_planes(std::move(snap), std::move(seg), options_.static_labels));
  out->request = r.version;
  out->timestamp = r.timestamp;
  out->time_ms = ms;
  std::lock_guard<std::mutex> lk(mutex_);
  latest_ = out;
  ++stats_.done;
  timings_.add(ms);
  return out;
}

void MapPlaneWorker::loop() {
  pthread_setname_np(pthread_self(), "ms-planes");
  for (;;) {
    Request r;
    {
      std::unique_lock<std::mutex> lk(mutex_);
      cv_.wait(lk, [this] { return stop_ || pending_; });
      if (stop_) return;
      r = next_;
      pending_ = false;
    }
    try {
      run(r);  // segment() does not throw for any points
    } catch (const std::exception&) {
      // A snapshot that cannot be segmented leaves the previous result in place.
    }
  }
}

std::shared_ptr<const MapPlanes> MapPlaneWorker::latest() const {
  std::lock_guard<std::mutex> lk(mutex_);
  return latest_;
}

TimingStats MapPlaneWorker::timings() const {
  std::lock_guard<std::mutex> lk(mutex_);
  return timings_;
}

MapPlaneWorkerStats MapPlaneWorker::stats() const {
  std::lock_guard<std::mutex> lk(mutex_);
  return stats_;
}

}  // namespace motionslam

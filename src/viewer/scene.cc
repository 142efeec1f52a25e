// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/viewer/scene.h"

#include <cstring>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam {
namespace viewer {
namespace {

constexpr uint32_t kMagic = 0x3156534D;  // "MSV1"

// Appends little-endian values (the machines we build for are little-endian; checked below).
class Writer {
 public:
  Writer() {
    put_u32(kMagic);
    put_u32(0);  // section count, patched by finish()
  }
  void begin(SectionType type) {
    put_u32(static_cast<uint32_t>(type));
    length_at_ = out_.size();
    put_u32(0);
    ++sections_;
  }
  void end() {
    const uint32_t length = static_cast<uint32_t>(out_.size() - length_at_ - 4);
    std::memcpy(&out_[length_at_], &length, 4);
    while (out_.size() % 4) out_.push_back('\0');
  }
  void put_u32(uint32_t v) { put(&v, 4); }
  void put_f32(float v) { put(&v, 4); }
  void put_f64(double v) { put(&v, 8); }
  void put_u8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void put_vec3(const Eigen::Vector3f& v) { put(v.data(), 12); }
  void put_pose(const SE3& T) {
    const Eigen::Matrix4f M = T.matrix().cast<float>();  // column-major, as three.js reads it
    put(M.data(), 64);
  }
  void put_bytes(const std::string& s) { out_.append(s); }
  std::string finish() {
    if (sections_ == 0) return {};
    std::memcpy(&out_[4], &sections_, 4);
    return std::move(out_);
  }

 private:
  void put(const void* p, size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
  size_t length_at_ = 0;
  uint32_t sections_ = 0;
};

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE floats expected");

uint32_t id32(uint64_t id) {
  return static_cast<uint32_t>(id);
}

}  // namespace

void Scene::reset() {
  std::lock_guard<std::mutex> lk(mutex_);
  reset_version_ = bump();
  keyframes_.clear();
  points_.clear();
  removed_keyframes_.clear();
  removed_points_.clear();
  trajectory_.clear();
  trajectory_version_.clear();
  trajectory_cuts_.clear();
  planes_.clear();
  planes_version_ = reset_version_;
  loops_.clear();
  loops_version_ = reset_version_;
}

void Scene::set_map(const MapView& map) {
  std::lock_guard<std::mutex> lk(mutex_);
  const uint64_t v = bump();
  // Keyframes: upsert those that are new or moved, remove those that are gone.
  std::map<uint64_t, Keyframe> kfs;
  for (size_t i = 0; i < map.keyframe_ids.size(); ++i) {
    const uint64_t id = map.keyframe_ids[i];
    auto old = keyframes_.find(id);
    Keyframe k{map.keyframe_T_wc[i], v};
    if (old != keyframes_.end() &&
        old->second.T_wc.matrix().cast<float>() == k.T_wc.matrix().cast<float>())
      k.version = old->second.version;
    kfs.emplace(id, k);
    removed_keyframes_.erase(id);
  }
  for (const auto& [id, k] : keyframes_)
    if (!kfs.count(id)) removed_keyframes_[id] = v;
  keyframes_ = std::move(kfs);

  std::unordered_map<uint64_t, Point> pts;
  pts.reserve(map.point_ids.size());
  const Eigen::Matrix<uint8_t, 3, 1> grey(128, 128, 128);
  for (size_t i = 0; i < map.point_ids.size(); ++i) {
    const uint64_t id = map.point_ids[i];
    Point p{map.point_xyz[i], map.point_rgb.empty() ? grey : map.point_rgb[i], v};
    auto old = points_.find(id);
    if (old != points_.end() && old->second.xyz == p.xyz && old->second.rgb == p.rgb)
      p.version = old->second.version;
    pts.emplace(id, p);
    removed_points_.erase(id);
  }
  for (const auto& [id, p] : points_)
    if (!pts.count(id)) removed_points_[id] = v;
  points_ = std::move(pts);
}

void Scene::set_trajectory(const std::vector<Eigen::Vector3f>& positions) {
  std::lock_guard<std::mutex> lk(mutex_);
  const uint64_t v = bump();
  if (positions.size() < trajectory_.size()) trajectory_cuts_.emplace_back(v, positions.size());
  trajectory_.resize(std::min(trajectory_.size(), positions.size()));
  trajectory_version_.resize(trajectory_.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    if (i < trajectory_.size()) {
      if (trajectory_[i] != positions[i]) {
        trajectory_[i] = positions[i];
        trajectory_version_[i] = v;
      }
    } else {
      trajectory_.push_back(positions[i]);
      trajectory_version_.push_back(v);
    }
  }
}

void Scene::append_trajectory(const Eigen::Vector3f& position) {
  std::lock_guard<std::mutex> lk(mutex_);
  trajectory_.push_back(position);
  trajectory_version_.push_back(bump());
}

void Scene::set_ground_truth(const std::vector<Eigen::Vector3f>& positions) {
  std::lock_guard<std::mutex> lk(mutex_);
  ground_truth_ = positions;
  ground_truth_version_ = bump();
}

void Scene::set_planes(const std::vector<ViewPlane>& planes) {
  std::lock_guard<std::mutex> lk(mutex_);
  planes_ = planes;
  planes_version_ = bump();
}

void Scene::set_loops(const std::vector<std::pair<uint64_t, uint64_t>>& loops) {
  std::lock_guard<std::mutex> lk(mutex_);
  if (loops == loops_) return;
  loops_ = loops;
  loops_version_ = bump();
}

void Scene::set_frame(FrameView frame) {
  std::lock_guard<std::mutex> lk(mutex_);
  frame_ = std::move(frame);
  frame_version_ = bump();
  status_version_ = frame_version_;
}

void Scene::set_status(const std::string& status_json) {
  std::lock_guard<std::mutex> lk(mutex_);
  frame_.status_json = status_json;
  status_version_ = bump();
}

uint64_t Scene::version() const {
  std::lock_guard<std::mutex> lk(mutex_);
  return version_;
}

SceneCounts Scene::counts() const {
  std::lock_guard<std::mutex> lk(mutex_);
  return {keyframes_.size(), points_.size(), trajectory_.size()};
}

std::string Scene::encode_since(uint64_t& since) const {
  std::lock_guard<std::mutex> lk(mutex_);
  if (since >= version_) return {};
  // A client that last saw something before the newest reset starts again from nothing.
  const bool full = since < reset_version_ || since == 0;
  const uint64_t after = full ? 0 : since;
  Writer w;
  if (full) {
    w.begin(SectionType::Reset);
    w.end();
  }
  if (frame_version_ > after || status_version_ > after) {
    w.begin(SectionType::Status);
    w.put_bytes(frame_.status_json.empty() ? "{}" : frame_.status_json);
    w.end();
  }
  if (frame_version_ > after) {
    w.begin(SectionType::Pose);
    w.put_u32(static_cast<uint32_t>(frame_.index));
    w.put_u32(frame_.has_pose ? 1 : 0);
    w.put_f64(frame_.timestamp);
    w.put_pose(frame_.T_wc);
    w.end();
    if (!frame_.jpeg.empty()) {
      w.begin(SectionType::Image);
      w.put_u32(static_cast<uint32_t>(frame_.jpeg_width));
      w.put_u32(static_cast<uint32_t>(frame_.jpeg_height));
      w.put_u32(static_cast<uint32_t>(frame_.full_width));
      w.put_u32(static_cast<uint32_t>(frame_.jpeg.size()));
      w.put_bytes(frame_.jpeg);
      w.end();
    }
    w.begin(SectionType::Keypoints);
    w.put_u32(static_cast<uint32_t>(frame_.keypoints.size()));
    for (const auto& k : frame_.keypoints) {
      w.put_f32(k.u);
      w.put_f32(k.v);
    }
    for (const auto& k : frame_.keypoints) w.put_u8(static_cast<uint8_t>(k.kind));
    for (const auto& k : frame_.keypoints) w.put_u8(k.filter);
    w.end();
    w.begin(SectionType::Objects);
    w.put_u32(static_cast<uint32_t>(frame_.objects.size()));
    for (const auto& o : frame_.objects) w.put_u32(id32(o.id));
    for (const auto& o : frame_.objects) {
      w.put_vec3(o.position);
      w.put_vec3(o.velocity);
      w.put_vec3(o.box_min);
      w.put_vec3(o.box_max);
    }
    for (const auto& o : frame_.objects) w.put_u32(static_cast<uint32_t>(o.points.size()));
    for (const auto& o : frame_.objects)
      for (const auto& p : o.points) w.put_vec3(p);
    w.end();
  }
  // Keyframes and points that changed, then those removed (a client that starts from a Reset
  // has none to remove).
  std::vector<const std::pair<const uint64_t, Keyframe>*> kfs;
  for (const auto& e : keyframes_)
    if (e.second.version > after) kfs.push_back(&e);
  if (!kfs.empty()) {
    w.begin(SectionType::KeyframesUpsert);
    w.put_u32(static_cast<uint32_t>(kfs.size()));
    for (const auto* e : kfs) w.put_u32(id32(e->first));
    for (const auto* e : kfs) w.put_pose(e->second.T_wc);
    w.end();
  }
  auto removals = [&](SectionType type, const std::unordered_map<uint64_t, uint64_t>& removed) {
    if (full) return;
    std::vector<uint32_t> ids;
    for (const auto& [id, v] : removed)
      if (v > after) ids.push_back(id32(id));
    if (ids.empty()) return;
    w.begin(type);
    w.put_u32(static_cast<uint32_t>(ids.size()));
    for (uint32_t id : ids) w.put_u32(id);
    w.end();
  };
  removals(SectionType::KeyframesRemove, removed_keyframes_);
  std::vector<const std::pair<const uint64_t, Point>*> pts;
  for (const auto& e : points_)
    if (e.second.version > after) pts.push_back(&e);
  if (!pts.empty()) {
    w.begin(SectionType::PointsUpsert);
    w.put_u32(static_cast<uint32_t>(pts.size()));
    for (const auto* e : pts) w.put_u32(id32(e->first));
    for (const auto* e : pts) w.put_vec3(e->second.xyz);
    for (const auto* e : pts)
      for (int c = 0; c < 3; ++c) w.put_u8(e->second.rgb[c]);
    w.end();
  }
  removals(SectionType::PointsRemove, removed_points_);
  size_t first = trajectory_.size();
  for (size_t i = 0; i < trajectory_.size(); ++i)
    if (trajectory_version_[i] > after) {
      first = i;
      break;
    }
  bool cut = false;  // the trajectory got shorter since: the client must drop its tail
  for (const auto& [v, at] : trajectory_cuts_)
    if (v > after && !full) {
      first = std::min(first, at);
      cut = true;
    }
  if (first < trajectory_.size() || cut) {
    w.begin(SectionType::Trajectory);
    w.put_u32(static_cast<uint32_t>(first));
    w.put_u32(static_cast<uint32_t>(trajectory_.size() - first));
    for (size_t i = first; i < trajectory_.size(); ++i) w.put_vec3(trajectory_[i]);
    w.end();
  }
  if (ground_truth_version_ > after && !ground_truth_.empty()) {
    w.begin(SectionType::GroundTruth);
    w.put_u32(static_cast<uint32_t>(ground_truth_.size()));
    for (const auto& p : ground_truth_) w.put_vec3(p);
    w.end();
  }
  if (planes_version_ > after && !(full && planes_.empty())) {
    w.begin(SectionType::Planes);
    w.put_u32(static_cast<uint32_t>(planes_.size()));
    for (const auto& p : planes_) w.put_u8(p.label);
    for (size_t i = planes_.size(); i % 4; ++i) w.put_u8(0);
    for (const auto& p : planes_) {
      w.put_vec3(p.normal);
      w.put_vec3(p.centre);
      for (int c = 0; c < 3; ++c) w.put_vec3(p.axes.col(c));
      w.put_vec3(p.half_size);
    }
    w.end();
  }
  if (loops_version_ > after && !(full && loops_.empty())) {
    w.begin(SectionType::Loops);
    w.put_u32(static_cast<uint32_t>(loops_.size()));
    for (const auto& [a, b] : loops_) {
      w.put_u32(id32(a));
      w.put_u32(id32(b));
    }
    w.end();
  }
  since = version_;
  return w.finish();
}

std::vector<std::pair<SectionType, std::string>> decode_sections(const std::string& update) {
  auto u32_at = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, update.data() + at, 4);
    return v;
  };
  if (update.size() < 8 || u32_at(0) != kMagic)
    throw Error(cat("viewer update: no MSV1 header (", update.size(), " bytes)"));
  const uint32_t n = u32_at(4);
  std::vector<std::pair<SectionType, std::string>> out;
  size_t at = 8;
  for (uint32_t i = 0; i < n; ++i) {
    if (at + 8 > update.size())
      throw Error(cat("viewer update: section ", i, " of ", n, " starts past the end"));
    const uint32_t type = u32_at(at), length = u32_at(at + 4);
    at += 8;
    if (length > update.size() - at)
      throw Error(cat("viewer update: section ", i, " declares ", length, " bytes, ",
                      update.size() - at, " left"));
    out.emplace_back(static_cast<SectionType>(type), update.substr(at, length));
    at += (length + 3) / 4 * 4;
  }
  return out;
}

}  // namespace viewer
}  // namespace motionslam

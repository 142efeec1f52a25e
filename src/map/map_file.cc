// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/map/map_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"
#include "motionslam/core/file_limits.h"

namespace motionslam {
namespace {

constexpr char kMagic[8] = {'M', 'S', 'M', 'A', 'P', '\0', '\0', '\0'};
constexpr uint32_t kVersion = 1;
constexpr uint64_t kNone = UINT64_MAX;
constexpr size_t kHeader = 8 + 4 + 8;
/// The largest map file read (a 1000-keyframe map is ~100 MB).
constexpr uint64_t kMaxMapFileBytes = uint64_t(8) << 30;

constexpr uint64_t kFnvBasis = 1469598103934665603ull;

uint64_t fnv1a(const char* p, size_t n, uint64_t h = kFnvBasis) {
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<uint8_t>(p[i]);
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  std::string bytes;
  template <typename T>
  void put(T v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes.append(b, sizeof(T));
  }
  void raw(const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); }
};

// The payload, read from the file in blocks as it is parsed (never all of it in memory), with
// its FNV-1a hash kept as it goes. Every count is checked against the bytes left before
// anything is allocated for it.
class Reader {
 public:
  Reader(const std::string& path, std::istream& in, uint64_t n)
      : path_(path), in_(in), n_(n), buf_(std::min<uint64_t>(n, 1 << 20)) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(cat(path_, ": map file ", what, " (at payload byte ", pos_, ")"));
  }
  template <typename T>
  T get() {
    T v;
    raw(&v, sizeof(T));
    return v;
  }
  double real() {
    const double v = get<double>();
    if (!std::isfinite(v)) fail("has a non-finite number");
    return v;
  }
  float realf() {
    const float v = get<float>();
    if (!std::isfinite(v)) fail("has a non-finite number");
    return v;
  }
  void raw(void* out, size_t n) {
    if (n_ - pos_ < n) fail("ends too early (truncated)");
    char* o = static_cast<char*>(out);
    while (n > 0) {
      if (at_ == have_) refill();
      const size_t k = std::min(n, have_ - at_);
      std::memcpy(o, buf_.data() + at_, k);
      at_ += k, pos_ += k, o += k, n -= k;
    }
  }
  /// A count of records of at least `min_bytes` each that must fit in what is left.
  uint32_t count(size_t min_bytes, const char* what) {
    const uint32_t c = get<uint32_t>();
    if (static_cast<uint64_t>(c) * min_bytes > n_ - pos_)
      fail(cat("claims ", c, " ", what, ", more than the file holds (corrupt)"));
    return c;
  }
  bool done() const { return pos_ == n_; }
  /// The hash of the payload read so far.
  uint64_t hash() const { return hash_; }

 private:
  void refill() {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(buf_.size(), n_ - pos_));
    if (!in_.read(buf_.data(), static_cast<std::streamsize>(want)))
      fail("cannot be read (truncated while reading)");
    hash_ = fnv1a(buf_.data(), want, hash_);
    at_ = 0, have_ = want;
  }
  std::string path_;
  std::istream& in_;
  uint64_t n_;
  uint64_t pos_ = 0;
  std::vector<char> buf_;
  size_t at_ = 0, have_ = 0;
  uint64_t hash_ = kFnvBasis;
};

void put_pose(Writer& w, const SE3& T) {
  const auto& q = T.rotation();
  w.put(q.w()), w.put(q.x()), w.put(q.y()), w.put(q.z());
  w.put(T.translation().x()), w.put(T.translation().y()), w.put(T.translation().z());
}

SE3 get_pose(Reader& r) {
  const double qw = r.real(), qx = r.real(), qy = r.real(), qz = r.real();
  const double n = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  if (!(n > 0.5 && n < 1.5)) r.fail("has a pose whose rotation is not a unit quaternion");
  const double tx = r.real(), ty = r.real(), tz = r.real();
  return SE3(Eigen::Quaterniond(qw, qx, qy, qz), Vec3(tx, ty, tz));
}

void put_camera(Writer& w, const PinholeRgbd& c) {
  for (double v : {c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3, c.bf}) w.put(v);
  w.put(static_cast<int32_t>(c.width)), w.put(static_cast<int32_t>(c.height));
}

// Raw records as read, linked into objects only once everything is known to be consistent.
struct KfRecord {
  uint64_t id, frame_id;
  double timestamp;
  float th_depth;
  std::vector<double> scales;
  std::vector<cv::KeyPoint> kps;
  std::vector<cv::Point2f> und;
  cv::Mat desc;
  std::vector<float> depth, u_right;
  std::vector<uint8_t> is_static;
  std::vector<uint64_t> point_ids;
  float bounds[4];
  SE3 T_cw;
  std::vector<std::pair<uint64_t, int32_t>> connections;
  uint64_t parent;
  uint8_t root, not_erase, first_connection;
};

struct PointRecord {
  uint64_t id, first_kf, first_frame;
  Vec3 p, normal;
  bool has_desc;
  uint8_t desc[32];
  std::vector<std::pair<uint64_t, uint32_t>> obs;
  uint64_t reference;
  float min_d, max_d;
  int32_t visible, found;
};

}  // namespace

struct MapFileAccess {
  static std::string payload(const Map& map, const PinholeRgbd& cam, const LoopEdges& loops) {
    Writer w;
    put_camera(w, cam);
    w.put(map.next_kf_id_), w.put(map.next_point_id_), w.put(map.origin_id_);
    std::vector<const KeyFrame*> kfs;
    for (const auto& [id, kf] : map.keyframes_)
      if (!kf->is_bad()) kfs.push_back(kf.get());
    std::vector<const MapPoint*> pts;
    for (const auto& [id, p] : map.points_)
      if (!p->is_bad()) pts.push_back(p.get());
    std::set<uint64_t> saved_points;
    for (const MapPoint* p : pts) saved_points.insert(p->id());
    std::set<uint64_t> saved_kfs;
    for (const KeyFrame* k : kfs) saved_kfs.insert(k->id());
    w.put(static_cast<uint32_t>(kfs.size()));
    for (const KeyFrame* k : kfs) {
      w.put(k->id_), w.put(k->frame_id_), w.put(k->timestamp_), w.put(k->th_depth_m_);
      w.put(static_cast<uint32_t>(k->scales_.size()));
      for (double s : k->scales_) w.put(s);
      w.put(static_cast<uint32_t>(k->keypoints_.size()));
      for (size_t i = 0; i < k->keypoints_.size(); ++i) {
        const cv::KeyPoint& kp = k->keypoints_[i];
        w.put(kp.pt.x), w.put(kp.pt.y), w.put(kp.size), w.put(kp.angle), w.put(kp.response);
        w.put(static_cast<int32_t>(kp.octave));
        w.put(k->undistorted_[i].x), w.put(k->undistorted_[i].y);
        w.put(k->depth_[i]), w.put(k->u_right_[i]), w.put(k->is_static_[i]);
        w.raw(k->descriptors_.ptr<uint8_t>(static_cast<int>(i)), 32);
        const MapPointPtr& p = k->points_[i];
        w.put(p && !p->is_bad() && saved_points.count(p->id()) ? p->id() : kNone);
      }
      w.put(k->min_x_), w.put(k->min_y_), w.put(k->max_x_), w.put(k->max_y_);
      put_pose(w, k->T_cw_);
      uint32_t n_conn = 0;
      for (const auto& [id, c] : k->connections_) n_conn += saved_kfs.count(id) ? 1 : 0;
      w.put(n_conn);
      for (const auto& [id, c] : k->connections_)
        if (saved_kfs.count(id)) w.put(id), w.put(static_cast<int32_t>(c.second));
      const KeyFrame* parent = k->parent_.get();
      w.put(parent && saved_kfs.count(parent->id()) ? parent->id() : kNone);
      w.put(static_cast<uint8_t>(k->root_)), w.put(static_cast<uint8_t>(k->not_erase));
      w.put(static_cast<uint8_t>(k->first_connection_));
    }
    w.put(static_cast<uint32_t>(pts.size()));
    for (const MapPoint* p : pts) {
      w.put(p->id_), w.put(p->first_kf_id_), w.put(p->first_frame_id_);
      for (int a = 0; a < 3; ++a) w.put(p->p_w_[a]);
      for (int a = 0; a < 3; ++a) w.put(p->normal_[a]);
      const bool has_desc = p->descriptor_.total() == 32;
      w.put(static_cast<uint8_t>(has_desc));
      uint8_t d[32] = {};
      if (has_desc) std::memcpy(d, p->descriptor_.ptr<uint8_t>(), 32);
      w.raw(d, 32);
      uint32_t n_obs = 0;
      for (const auto& [id, o] : p->obs_) n_obs += saved_kfs.count(id) ? 1 : 0;
      w.put(n_obs);
      for (const auto& [id, o] : p->obs_)
        if (saved_kfs.count(id)) w.put(id), w.put(static_cast<uint32_t>(o.second));
      w.put(p->reference_ && saved_kfs.count(p->reference_->id()) ? p->reference_->id() : kNone);
      w.put(p->min_distance_), w.put(p->max_distance_);
      w.put(static_cast<int32_t>(p->visible_)), w.put(static_cast<int32_t>(p->found_));
    }
    w.put(static_cast<uint32_t>(loops.size()));
    for (const auto& [a, b] : loops) w.put(a), w.put(b);
    return std::move(w.bytes);
  }

  static void load(Reader& r, uint64_t expected_hash, const std::string& path, Map& map,
                   const PinholeRgbd& cam, LoopEdges& loops_out) {
    // Camera.
    double c[10];
    for (double& v : c) v = r.real();
    const int32_t width = r.get<int32_t>(), height = r.get<int32_t>();
    const double mine[10] = {cam.fx, cam.fy, cam.cx, cam.cy, cam.k1,
                             cam.k2, cam.p1, cam.p2, cam.k3, cam.bf};
    for (int i = 0; i < 10; ++i)
      if (std::abs(c[i] - mine[i]) > 1e-9 * std::max(1.0, std::abs(mine[i])))
        throw Error(cat(path, ": the map was made with another camera (fx ", c[0], " fy ", c[1],
                        " cx ", c[2], " cy ", c[3], " bf ", c[9], "; the settings say fx ", cam.fx,
                        " fy ", cam.fy, " cx ", cam.cx, " cy ", cam.cy, " bf ", cam.bf, ")"));
    if (width != cam.width || height != cam.height)
      throw Error(cat(path, ": the map was made for ", width, "x", height,
                      " images; the settings say ", cam.width, "x", cam.height));
    // Every keyframe's search grid spans the camera's undistorted image: bounds in the file are
    // checked against it (a crafted file could size the grid without limit).
    float bx0, bx1, by0, by1;
    undistorted_image_bounds(cam, bx0, bx1, by0, by1);
    const float expected_bounds[4] = {bx0, by0, bx1, by1};
    const uint64_t next_kf = r.get<uint64_t>(), next_pt = r.get<uint64_t>();
    const uint64_t origin = r.get<uint64_t>();

    // Keyframes.
    std::vector<KfRecord> kfs(r.count(8 + 8 + 8 + 4 + 4 + 4 + 16 + 56 + 4 + 8 + 3, "keyframes"));
    std::set<uint64_t> kf_ids;
    for (KfRecord& k : kfs) {
      k.id = r.get<uint64_t>(), k.frame_id = r.get<uint64_t>();
      k.timestamp = r.real(), k.th_depth = r.realf();
      if (k.id >= next_kf || !kf_ids.insert(k.id).second)
        r.fail(cat("has keyframe id ", k.id, " twice or beyond the id counter"));
      k.scales.resize(r.count(8, "pyramid levels"));
      if (k.scales.empty() || k.scales.size() > 64) r.fail("has a keyframe without pyramid levels");
      for (double& s : k.scales) {
        s = r.real();
        if (!(s > 0)) r.fail("has a pyramid scale <= 0");
      }
      const uint32_t n = r.count(4 * 5 + 4 + 8 + 8 + 1 + 32 + 8, "keypoints");
      k.kps.resize(n), k.und.resize(n), k.depth.resize(n), k.u_right.resize(n);
      k.is_static.resize(n), k.point_ids.resize(n);
      k.desc = cv::Mat(static_cast<int>(n), 32, CV_8U);
      for (uint32_t i = 0; i < n; ++i) {
        cv::KeyPoint& kp = k.kps[i];
        kp.pt.x = r.realf(), kp.pt.y = r.realf(), kp.size = r.realf(), kp.angle = r.realf();
        kp.response = r.realf();
        kp.octave = r.get<int32_t>();
        if (kp.octave < 0 || kp.octave >= static_cast<int>(k.scales.size()))
          r.fail(cat("has a keypoint on pyramid level ", kp.octave, " of ", k.scales.size()));
        k.und[i].x = r.realf(), k.und[i].y = r.realf();
        k.depth[i] = r.realf(), k.u_right[i] = r.realf();
        k.is_static[i] = r.get<uint8_t>();
        r.raw(k.desc.ptr<uint8_t>(static_cast<int>(i)), 32);
        k.point_ids[i] = r.get<uint64_t>();
      }
      for (float& b : k.bounds) b = r.realf();
      for (int b = 0; b < 4; ++b)
        if (!(std::abs(k.bounds[b] - expected_bounds[b]) <= 1e-2f))
          r.fail(cat("has keyframe image bounds (", k.bounds[0], ", ", k.bounds[1], ") - (",
                     k.bounds[2], ", ", k.bounds[3], ") that are not the camera's (", bx0, ", ",
                     by0, ") - (", bx1, ", ", by1, ")"));
      // An undistorted keypoint lies in the image, give or take its distortion: one image
      // size beyond the bounds is a corrupt file, not a lens.
      const float mx = bx1 - bx0, my = by1 - by0;
      for (const cv::Point2f& u : k.und)
        if (!(u.x >= bx0 - mx && u.x <= bx1 + mx && u.y >= by0 - my && u.y <= by1 + my))
          r.fail(cat("has keyframe ", k.id, " with a keypoint at (", u.x, ", ", u.y,
                     "), far outside the image"));
      k.T_cw = get_pose(r);
      k.connections.resize(r.count(12, "covisibility edges"));
      for (auto& [id, wgt] : k.connections) {
        id = r.get<uint64_t>(), wgt = r.get<int32_t>();
        if (wgt <= 0) r.fail("has a covisibility weight <= 0");
      }
      k.parent = r.get<uint64_t>();
      k.root = r.get<uint8_t>(), k.not_erase = r.get<uint8_t>(),
      k.first_connection = r.get<uint8_t>();
    }
    // Points.
    std::vector<PointRecord> pts(r.count(8 * 3 + 48 + 1 + 32 + 4 + 8 + 8 + 8, "map points"));
    std::map<uint64_t, size_t> pt_index;
    for (size_t j = 0; j < pts.size(); ++j) {
      PointRecord& p = pts[j];
      p.id = r.get<uint64_t>(), p.first_kf = r.get<uint64_t>(), p.first_frame = r.get<uint64_t>();
      if (p.id >= next_pt || !pt_index.emplace(p.id, j).second)
        r.fail(cat("has map point id ", p.id, " twice or beyond the id counter"));
      for (int a = 0; a < 3; ++a) p.p[a] = r.real();
      for (int a = 0; a < 3; ++a) p.normal[a] = r.real();
      p.has_desc = r.get<uint8_t>() != 0;
      r.raw(p.desc, 32);
      p.obs.resize(r.count(12, "observations"));
      for (auto& [id, kp] : p.obs) id = r.get<uint64_t>(), kp = r.get<uint32_t>();
      p.reference = r.get<uint64_t>();
      p.min_d = r.realf(), p.max_d = r.realf();
      p.visible = r.get<int32_t>(), p.found = r.get<int32_t>();
    }
    LoopEdges loops(r.count(16, "loop edges"));
    for (auto& [a, b] : loops) {
      a = r.get<uint64_t>(), b = r.get<uint64_t>();
      if (!kf_ids.count(a) || !kf_ids.count(b)) r.fail("has a loop edge to a missing keyframe");
    }
    if (!r.done()) r.fail("has bytes after the last section (corrupt)");
    if (r.hash() != expected_hash) throw Error(cat(path, ": map file checksum mismatch (corrupt)"));

    // References.
    std::map<uint64_t, size_t> kf_index;
    for (size_t i = 0; i < kfs.size(); ++i) kf_index[kfs[i].id] = i;
    if (!kfs.empty() && !kf_index.count(origin)) r.fail("names a first keyframe that is missing");
    for (const KfRecord& k : kfs) {
      for (uint64_t pid : k.point_ids)
        if (pid != kNone && !pt_index.count(pid))
          r.fail(cat("keyframe ", k.id, " sees map point ", pid, ", which is missing"));
      for (const auto& [id, wgt] : k.connections)
        if (!kf_index.count(id) || id == k.id)
          r.fail(cat("keyframe ", k.id, " has an edge to missing keyframe ", id));
      if (k.parent != kNone && (!kf_index.count(k.parent) || k.parent == k.id))
        r.fail(cat("keyframe ", k.id, " has a missing parent ", k.parent));
    }
    // The spanning tree has no cycles.
    for (const KfRecord& k : kfs) {
      uint64_t at = k.parent;
      for (size_t steps = 0; at != kNone; ++steps) {
        if (steps > kfs.size()) r.fail(cat("keyframe ", k.id, "'s parents form a cycle"));
        at = kfs[kf_index[at]].parent;
      }
    }
    for (const PointRecord& p : pts) {
      for (const auto& [id, kp] : p.obs) {
        auto it = kf_index.find(id);
        if (it == kf_index.end() || kp >= kfs[it->second].point_ids.size() ||
            kfs[it->second].point_ids[kp] != p.id)
          r.fail(cat("map point ", p.id, " has an observation that its keyframe does not have"));
      }
      if (p.reference != kNone && !kf_index.count(p.reference))
        r.fail(cat("map point ", p.id, " has a missing reference keyframe"));
    }
    for (const KfRecord& k : kfs)
      for (size_t i = 0; i < k.point_ids.size(); ++i) {
        if (k.point_ids[i] == kNone) continue;
        const PointRecord& p = pts[pt_index[k.point_ids[i]]];
        bool found = false;
        for (const auto& [id, kp] : p.obs) found |= id == k.id && kp == i;
        if (!found)
          r.fail(cat("keyframe ", k.id, " sees map point ", p.id, " that lacks the observation"));
      }

    // Everything is consistent: build the objects.
    std::vector<KeyFramePtr> kf_objs;
    for (const KfRecord& k : kfs) {
      KeyFramePtr o(new KeyFrame());
      o->id_ = k.id, o->frame_id_ = k.frame_id, o->timestamp_ = k.timestamp;
      o->cam_ = cam, o->th_depth_m_ = k.th_depth;
      o->keypoints_ = k.kps, o->undistorted_ = k.und, o->descriptors_ = k.desc;
      o->depth_ = k.depth, o->u_right_ = k.u_right, o->is_static_ = k.is_static;
      o->scales_ = k.scales;
      o->min_x_ = k.bounds[0], o->min_y_ = k.bounds[1], o->max_x_ = k.bounds[2];
      o->max_y_ = k.bounds[3];
      std::vector<int> levels(k.kps.size());
      for (size_t i = 0; i < k.kps.size(); ++i) levels[i] = k.kps[i].octave;
      o->grid_ = KeypointGrid(o->undistorted_, levels, o->min_x_, o->min_y_, o->max_x_, o->max_y_);
      o->set_pose(k.T_cw);
      o->points_.assign(k.kps.size(), nullptr);
      o->root_ = k.root != 0, o->not_erase = k.not_erase != 0;
      o->first_connection_ = k.first_connection != 0;
      kf_objs.push_back(o);
    }
    std::vector<MapPointPtr> pt_objs;
    for (const PointRecord& p : pts) {
      auto o = std::make_shared<MapPoint>(p.id, p.p, p.first_kf, p.first_frame);
      o->normal_ = p.normal;
      if (p.has_desc) {
        o->descriptor_ = cv::Mat(1, 32, CV_8U);
        std::memcpy(o->descriptor_.ptr<uint8_t>(), p.desc, 32);
      }
      for (const auto& [id, kp] : p.obs)
        o->obs_[id] = {kf_objs[kf_index[id]].get(), static_cast<int>(kp)};
      o->reference_ = p.reference == kNone ? nullptr : kf_objs[kf_index[p.reference]].get();
      if (!o->reference_ && !o->obs_.empty()) o->reference_ = o->obs_.begin()->second.first;
      o->reference_index_ = o->reference_ ? o->index_in(o->reference_) : -1;
      o->min_distance_ = p.min_d, o->max_distance_ = p.max_d;
      o->visible_ = p.visible, o->found_ = p.found;
      if (!p.has_desc || o->obs_.empty()) o->bad_ = true;
      pt_objs.push_back(o);
    }
    for (size_t i = 0; i < kfs.size(); ++i) {
      KeyFrame& o = *kf_objs[i];
      for (size_t k = 0; k < kfs[i].point_ids.size(); ++k)
        if (kfs[i].point_ids[k] != kNone) {
          const MapPointPtr& p = pt_objs[pt_index[kfs[i].point_ids[k]]];
          if (!p->is_bad()) o.points_[k] = p;
        }
      for (const auto& [id, wgt] : kfs[i].connections)
        o.connections_[id] = {kf_objs[kf_index[id]].get(), wgt};
      o.sort_connections();
      if (kfs[i].parent != kNone) o.change_parent(kf_objs[kf_index[kfs[i].parent]]);
    }
    for (const auto& k : kf_objs) map.keyframes_[k->id()] = k;
    for (const auto& p : pt_objs)
      if (!p->is_bad()) map.points_[p->id()] = p;
    map.next_kf_id_ = next_kf, map.next_point_id_ = next_pt;
    map.origin_id_ = kfs.empty() ? kNone : origin;
    loops_out = std::move(loops);
  }
};

void save_map_file(const std::string& path, const Map& map, const PinholeRgbd& cam,
                   const LoopEdges& loop_edges) {
  const std::string payload = MapFileAccess::payload(map, cam, loop_edges);
  Writer w;
  w.raw(kMagic, 8);
  w.put(kVersion);
  w.put(static_cast<uint64_t>(payload.size()));
  w.bytes += payload;
  w.put(fnv1a(payload.data(), payload.size()));
  write_text_atomically(path, w.bytes);
}

void load_map_file(const std::string& path, Map& map, const PinholeRgbd& cam,
                   LoopEdges& loop_edges) {
  if (!map.keyframes().empty() || !map.points().empty())
    throw Error(cat(path, ": a map file loads only into an empty map"));
  const uint64_t file_size = checked_file_size(path, kMaxMapFileBytes, "map file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(cat(path, ": cannot open the map file"));
  char head[kHeader];
  in.read(head, std::streamsize(std::min<uint64_t>(file_size, kHeader)));
  if (file_size < 8 || std::memcmp(head, kMagic, 8) != 0)
    throw Error(cat(path, ": not a motionslam map file (wrong magic)"));
  if (file_size < kHeader + 8)
    throw Error(cat(path, ": map file ends too early (", file_size, " bytes; truncated)"));
  uint32_t version;
  std::memcpy(&version, head + 8, 4);
  if (version != kVersion)
    throw Error(cat(path, ": map file version ", version, "; this build reads version ", kVersion));
  uint64_t size;
  std::memcpy(&size, head + 12, 8);
  if (size != file_size - kHeader - 8)
    throw Error(cat(path, ": map file is ", file_size, " bytes but its header says ",
                    size + kHeader + 8, " (truncated or corrupt)"));
  // First pass: the checksum, so that a corrupt file says so before its content is parsed.
  uint64_t hash = kFnvBasis;
  {
    std::vector<char> block(static_cast<size_t>(std::min<uint64_t>(size, 1 << 20)));
    for (uint64_t left = size; left > 0;) {
      const size_t k = static_cast<size_t>(std::min<uint64_t>(left, block.size()));
      if (!in.read(block.data(), std::streamsize(k)))
        throw Error(cat(path, ": map file cannot be read"));
      hash = fnv1a(block.data(), k, hash);
      left -= k;
    }
  }
  uint64_t stored;
  if (!in.read(reinterpret_cast<char*>(&stored), 8))
    throw Error(cat(path, ": map file cannot be read"));
  if (stored != hash) throw Error(cat(path, ": map file checksum mismatch (corrupt)"));
  // Second pass: parse as it streams in (the file may have changed in between: hashed again).
  in.clear();
  in.seekg(std::streamoff(kHeader));
  Reader r(path, in, size);
  MapFileAccess::load(r, stored, path, map, cam, loop_edges);
}

}  // namespace motionslam

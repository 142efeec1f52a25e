// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/motion/mobile_tracker.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numeric>
#include <unordered_map>

#include <Eigen/Dense>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/stats.h"
#include "motionslam/core/text.h"
#include "motionslam/feature/matcher.h"
#include "motionslam/map/frame.h"

namespace motionslam {

using Mat3f = Eigen::Matrix3f;

// ---------------------------------------------------------------------------------------------
// Options

unsigned parse_candidate_sources(const std::string& text) {
  std::string t;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) t += static_cast<char>(std::tolower(c));
  if (t == "rot_pos" || t == "rot+pos") return kSourceRotation | kSourcePosition;
  if (t == "pos" || t == "pos_only") return kSourcePosition;
  if (t == "all") return kSourceRotation | kSourcePosition | kSourceDynamic | kSourceUnmatched;
  unsigned s = 0;
  size_t start = 0;
  while (start <= t.size()) {
    size_t end = t.find_first_of(",+", start);
    if (end == std::string::npos) end = t.size();
    const std::string w = t.substr(start, end - start);
    if (w == "rotation")
      s |= kSourceRotation;
    else if (w == "position")
      s |= kSourcePosition;
    else if (w == "dynamic")
      s |= kSourceDynamic;
    else if (w == "unmatched")
      s |= kSourceUnmatched;
    else
      throw Error(cat("MobileObjects.Sources: unknown source '", w, "' in '", text,
                      "' (allowed: rotation, position, dynamic, unmatched, comma-separated; or "
                      "rot_pos, pos, all)"));
    start = end + 1;
  }
  if (s == 0) throw Error(cat("MobileObjects.Sources: no source in '", text, "'"));
  return s;
}

std::string candidate_sources_name(unsigned s) {
  std::string out;
  auto add = [&](unsigned bit, const char* name) {
    if (!(s & bit)) return;
    if (!out.empty()) out += ",";
    out += name;
  };
  add(kSourceRotation, "rotation");
  add(kSourcePosition, "position");
  add(kSourceDynamic, "dynamic");
  add(kSourceUnmatched, "unmatched");
  return out;
}

MobileObjectOptions MobileObjectOptions::from_settings(const Settings& s) {
  MobileObjectOptions o;
  o.enabled = s.get_bool("MobileObjects.Enabled");
  o.sources = parse_candidate_sources(s.get_string("MobileObjects.Sources"));
  o.descriptor_threshold = s.get_int("MobileObjects.DescriptorThreshold");
  o.ratio = static_cast<float>(s.get_real("MobileObjects.Ratio"));
  o.search_radius_px = static_cast<float>(s.get_real("MobileObjects.SearchRadius"));
  o.initial_radius_px = static_cast<float>(s.get_real("MobileObjects.InitialRadius"));
  o.seen_window = s.get_int("MobileObjects.SeenWindow");
  o.min_seen = s.get_int("MobileObjects.MinSeen");
  o.max_misses = s.get_int("MobileObjects.MaxMisses");
  o.velocity_window_s = s.get_real("MobileObjects.VelocityWindow");
  o.max_history = s.get_int("MobileObjects.MaxHistory");
  const std::vector<double> ds = s.get_reals("MobileObjects.DepthSigma");
  if (ds.size() != 3)
    throw Error("MobileObjects.DepthSigma: needs three values a,b,c of sigma = a + b (z - c)^2");
  o.depth_sigma_a = ds[0];
  o.depth_sigma_b = ds[1];
  o.depth_sigma_c = ds[2];
  o.pixel_sigma = s.get_real("MobileObjects.PixelSigma");
  o.position_sigma_floor = s.get_real("MobileObjects.PositionSigmaFloor");
  o.speed_sigmas = s.get_real("MobileObjects.SpeedSigmas");
  o.min_speed_mps = s.get_real("MobileObjects.MinSpeed");
  o.max_speed_mps = s.get_real("MobileObjects.MaxSpeed");
  o.consistency_sigmas = s.get_real("MobileObjects.ConsistencySigmas");
  o.max_angle_deg = s.get_real("MobileObjects.MaxAngleDeg");
  o.max_residual_sigmas = s.get_real("MobileObjects.MaxResidualSigmas");
  o.group_radius_m = s.get_real("MobileObjects.GroupRadius");
  o.group_velocity_mps = s.get_real("MobileObjects.GroupVelocity");
  o.group_velocity_rel = s.get_real("MobileObjects.GroupVelocityRel");
  o.min_object_points = s.get_int("MobileObjects.MinObjectPoints");
  o.min_object_frames = s.get_int("MobileObjects.MinObjectFrames");
  o.report_sigmas = s.get_real("MobileObjects.ReportSigmas");
  o.retire_after_s = s.get_real("MobileObjects.RetireAfter");
  o.max_controls = s.get_int("MobileObjects.MaxControls");
  o.association_radius_m = s.get_real("MobileObjects.AssociationRadius");
  o.drop_after_s = s.get_real("MobileObjects.DropAfter");
  o.max_candidates = s.get_int("MobileObjects.MaxCandidates");
  o.max_new_per_frame = s.get_int("MobileObjects.MaxNewPerFrame");
  o.static_plane_tolerance_m = s.get_real("MobileObjects.StaticPlaneTolerance");
  o.edge_gap_rel = s.get_real("MobileObjects.EdgeGap");
  o.mark_dynamic = s.get_bool("MobileObjects.MarkDynamic");
  o.box_margin_px = static_cast<float>(s.get_real("MobileObjects.BoxMargin"));
  o.box_depth_margin_m = s.get_real("MobileObjects.BoxDepthMargin");
  o.validate();
  return o;
}

void MobileObjectOptions::validate() const {
  auto need = [](bool ok, const char* key, const std::string& what) {
    if (!ok) throw Error(cat("MobileObjects.", key, ": ", what));
  };
  need(sources != 0 && sources <= 15, "Sources", "at least one known source");
  need(descriptor_threshold >= 0 && descriptor_threshold <= 256, "DescriptorThreshold",
       "must be in [0, 256]");
  need(ratio > 0 && ratio <= 1, "Ratio", "must be in (0, 1]");
  need(search_radius_px > 0 && initial_radius_px > 0, "SearchRadius",
       "search radii must be > 0 (SearchRadius, InitialRadius)");
  need(seen_window >= 2 && seen_window <= 32, "SeenWindow", "must be in [2, 32]");
  need(min_seen >= 2 && min_seen <= seen_window, "MinSeen", "must be in [2, SeenWindow]");
  need(max_misses >= 1, "MaxMisses", "must be >= 1");
  need(velocity_window_s > 0, "VelocityWindow", "must be > 0 s");
  need(max_history >= min_seen, "MaxHistory", "must be >= MinSeen");
  need(depth_sigma_a >= 0 && depth_sigma_b >= 0 && depth_sigma_a + depth_sigma_b > 0, "DepthSigma",
       "a, b must be >= 0 and not both 0");
  need(pixel_sigma > 0, "PixelSigma", "must be > 0");
  need(position_sigma_floor >= 0, "PositionSigmaFloor", "must be >= 0");
  need(speed_sigmas >= 0, "SpeedSigmas", "must be >= 0");
  need(min_speed_mps >= 0 && max_speed_mps > min_speed_mps, "MaxSpeed",
       "MinSpeed >= 0 and MaxSpeed > MinSpeed");
  need(consistency_sigmas > 0, "ConsistencySigmas", "must be > 0");
  need(max_angle_deg > 0 && max_angle_deg <= 180, "MaxAngleDeg", "must be in (0, 180]");
  need(max_residual_sigmas > 0, "MaxResidualSigmas", "must be > 0");
  need(group_radius_m > 0, "GroupRadius", "must be > 0 m");
  need(group_velocity_mps >= 0 && group_velocity_rel >= 0, "GroupVelocity", "must be >= 0");
  need(min_object_points >= 1, "MinObjectPoints", "must be >= 1");
  need(min_object_frames >= 1, "MinObjectFrames", "must be >= 1");
  need(report_sigmas >= 0, "ReportSigmas", "must be >= 0");
  need(retire_after_s >= 0, "RetireAfter", "must be >= 0 s");
  need(max_controls >= 0, "MaxControls", "must be >= 0");
  need(association_radius_m > 0, "AssociationRadius", "must be > 0 m");
  need(drop_after_s >= 0, "DropAfter", "must be >= 0 s");
  need(max_candidates >= 1, "MaxCandidates", "must be >= 1");
  need(max_new_per_frame >= 0, "MaxNewPerFrame", "must be >= 0");
  need(static_plane_tolerance_m >= 0, "StaticPlaneTolerance", "must be >= 0 m");
  need(edge_gap_rel >= 0 && edge_gap_rel < 1, "EdgeGap", "must be in [0, 1)");
  need(box_margin_px >= 0, "BoxMargin", "must be >= 0 px");
  need(box_depth_margin_m >= 0, "BoxDepthMargin", "must be >= 0 m");
}

const char* mobile_object_state_name(MobileObjectState s) {
  switch (s) {
    case MobileObjectState::kReported:
      return "reported";
    case MobileObjectState::kRetired:
      return "retired";
    case MobileObjectState::kLost:
      return "lost";
  }
  return "?";
}

double mobile_depth_sigma(const MobileObjectOptions& o, double z) {
  const double d = z - o.depth_sigma_c;
  return o.depth_sigma_a + o.depth_sigma_b * d * d;
}

MobileFrameInput mobile_input_from_frame(const Frame& f, const std::vector<OutlierMatch>& rot,
                                         const std::vector<OutlierMatch>& pos,
                                         MobileFrameScratch& scratch) {
  scratch.depth.resize(f.size());
  scratch.near_depth.resize(f.size());
  scratch.has_map_point.assign(f.size(), 0);
  scratch.map_point_ids.assign(f.size(), 0);
  for (size_t i = 0; i < f.size(); ++i) {
    scratch.depth[i] = f.depth(i);
    scratch.near_depth[i] = f.near_depth(i);
    const bool inlier = f.map_points()[i] && !f.outlier()[i];
    scratch.has_map_point[i] = inlier ? 1 : 0;
    if (inlier) scratch.map_point_ids[i] = f.map_points()[i]->id();
  }
  MobileFrameInput in;
  in.timestamp = f.timestamp();
  in.T_wc = f.T_cw().inverse();
  in.camera = &f.camera();
  in.keypoints = &f.keypoints();
  in.undistorted = &f.undistorted();
  in.descriptors = &f.descriptors();
  in.depth_m = &scratch.depth;
  in.near_depth_m = &scratch.near_depth;
  in.grid = &f.grid();
  in.scales = &f.scales();
  in.rotation_outliers = &rot;
  in.position_outliers = &pos;
  in.is_static = &f.is_static();
  in.has_map_point = &scratch.has_map_point;
  in.map_point_ids = &scratch.map_point_ids;
  return in;
}

// ---------------------------------------------------------------------------------------------
// Tracker

namespace {

// Distance between two axis-aligned boxes [lo, hi] (0 when they overlap).
double box_gap(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b) {
  return (lo_b - hi_a).cwiseMax(lo_a - hi_b).cwiseMax(Vec3::Zero()).norm();
}

// Median (the mean of the two middle values for an even count); reorders x.
double median_of(std::vector<double>& x) {
  return median_mean(x);
}

int hamming32(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int k = 0; k < 32; k += 8) {
    uint64_t x, y;
    std::memcpy(&x, a + k, 8);
    std::memcpy(&y, b + k, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

struct Obs {
  double t;
  Vec3 p;          // world (m)
  Mat3f cov;       // world covariance (m^2)
  cv::Point2f px;  // as detected (image px)
};

struct Fit {
  bool ok = false;
  int n = 0;
  double t_mean = 0;
  Vec3 p_mean = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Mat3 cov_v = Mat3::Zero();
  double chi2_mean = 0;  // mean normalised squared residual per axis (n >= 3)
  Vec3 at(double t) const { return p_mean + v * (t - t_mean); }
};

// Least-squares line p(t) = p_mean + v (t - t_mean) over obs[b, e); slope covariance from the
// mean observation covariance.
Fit fit_line(const std::vector<Obs>& obs, size_t b, size_t e) {
  Fit f;
  f.n = static_cast<int>(e - b);
  if (f.n < 2) return f;
  for (size_t i = b; i < e; ++i) {
    f.t_mean += obs[i].t;
    f.p_mean += obs[i].p;
  }
  f.t_mean /= f.n;
  f.p_mean /= f.n;
  double stt = 0;
  Vec3 stp = Vec3::Zero();
  Mat3 cov = Mat3::Zero();
  for (size_t i = b; i < e; ++i) {
    const double dt = obs[i].t - f.t_mean;
    stt += dt * dt;
    stp += dt * (obs[i].p - f.p_mean);
    cov += obs[i].cov.cast<double>();
  }
  if (stt <= 1e-12) return f;
  cov /= f.n;
  f.v = stp / stt;
  f.cov_v = cov / stt;
  f.ok = true;
  if (f.n >= 3) {
    double chi2 = 0;
    for (size_t i = b; i < e; ++i) {
      const Vec3 r = obs[i].p - f.at(obs[i].t);
      chi2 += r.dot(obs[i].cov.cast<double>().ldlt().solve(r));
    }
    f.chi2_mean = chi2 / (3.0 * f.n - 6.0);
  }
  return f;
}

double mahalanobis2(const Vec3& x, const Mat3& cov) {
  return x.dot(cov.ldlt().solve(x));
}

struct Candidate {
  uint64_t id = 0;
  std::array<uint8_t, 32> desc{};
  int level = 0;
  std::vector<Obs> hist;
  uint32_t seen_bits = 1;  // bit 0: latest frame
  int misses = 0;          // in a row
  bool valid = false;
  bool seen_now = true;
  Fit fit;
  int64_t object = -1;
  int64_t last_object = -1;  // the latest object it belonged to (kept when it leaves it)
  Vec3 position_now = Vec3::Zero();
  cv::Point2f px_now;
};

struct Track {
  uint64_t id = 0;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
  Vec3 extent = Vec3::Zero();  // half-size of its points' bounding box (m)
  double last_seen = 0, first_seen = 0;
  int frames_seen = 0;
  bool reported = false;
  int significant_run = 0;  // significant observations in a row
  double last_significant = -std::numeric_limits<double>::infinity();
  std::vector<std::array<uint8_t, 32>> appearance;  // descriptors of its latest points
  MobileObject last;                                // its latest report (for ended())
};

// A static map point followed to measure the apparent velocity of static points.
struct Control {
  std::vector<Obs> hist;
  double last_seen = 0;
};

// The apparent velocity of static points, v(p) = omega x p + tau (world), fitted to controls.
struct Field {
  bool ok = false;
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();  // omega, tau
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  double excess_var = 0;  // per-axis velocity variance of static points beyond their model
  static Eigen::Matrix<double, 3, 6> jacobian(const Vec3& p) {
    Eigen::Matrix<double, 3, 6> J;
    J.block<3, 3>(0, 0) << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;  // -[p]x
    J.block<3, 3>(0, 3).setIdentity();
    return J;
  }
  Vec3 at(const Vec3& p) const { return ok ? Vec3(jacobian(p) * x) : Vec3::Zero(); }
  Mat3 cov_at(const Vec3& p) const {
    if (!ok) return Mat3::Zero();
    const Eigen::Matrix<double, 3, 6> J = jacobian(p);
    return J * cov * J.transpose();
  }
};

struct CellKey {
  int64_t operator()(int x, int y, int z) const {
    return (static_cast<int64_t>(x) * 73856093) ^ (static_cast<int64_t>(y) * 19349663) ^
           (static_cast<int64_t>(z) * 83492791);
  }
};

}  // namespace

struct MobileObjectTracker::Impl {
  MobileObjectOptions opt;
  StaticStructure static_structure;
  std::vector<Candidate> cands;
  std::vector<Track> tracks;
  std::vector<MobileObject> objects, ended;
  std::map<uint64_t, Control> controls;
  bool control_input = false;  // the latest frame came with map point ids
  MobileTrackerStats stats;
  uint64_t next_cand_id = 1, next_track_id = 1;
  double last_t = -std::numeric_limits<double>::infinity();
  // scratch
  std::vector<int> area;
  std::vector<int> claim_cand;
  std::vector<int> claim_dist;

  Mat3f obs_cov(const PinholeRgbd& cam, const Mat3& R_wc, const Vec3& p_c, int level,
                const std::vector<double>& scales) const {
    const double z = p_c.z();
    const double sz = mobile_depth_sigma(opt, z);
    const double scale = level >= 0 && level < static_cast<int>(scales.size()) ? scales[level] : 1;
    const double sl = opt.pixel_sigma * scale * z / cam.fx;
    const Vec3 d(p_c.x() / z, p_c.y() / z, 1.0);
    Mat3 c = sz * sz * d * d.transpose();
    c(0, 0) += sl * sl;
    c(1, 1) += sl * sl;
    const double f2 = opt.position_sigma_floor * opt.position_sigma_floor;
    c += f2 * Mat3::Identity();
    return (R_wc * c * R_wc.transpose()).cast<float>();
  }

  // Observations inside the velocity window, [b, hist.size()).
  size_t window_begin(const Candidate& c, double t) const {
    size_t b = 0;
    while (b < c.hist.size() && c.hist[b].t < t - opt.velocity_window_s - 1e-9) ++b;
    return b;
  }

  void refit(Candidate& c, double t) const {
    c.fit = fit_line(c.hist, window_begin(c, t), c.hist.size());
  }

  Vec3 predict(const Candidate& c, double t) const {
    if (c.fit.ok) return c.fit.at(t);
    return c.hist.back().p;
  }

  bool interview(const Candidate& c, double t) const {
    if (__builtin_popcount(c.seen_bits & ((1u << opt.seen_window) - 1)) < opt.min_seen)
      return false;
    const Fit& f = c.fit;
    if (!f.ok || f.n < opt.min_seen) return false;
    const double speed = f.v.norm();
    if (speed < opt.min_speed_mps || speed > opt.max_speed_mps) return false;
    if (mahalanobis2(f.v, f.cov_v) < opt.speed_sigmas * opt.speed_sigmas) return false;
    if (f.chi2_mean > opt.max_residual_sigmas * opt.max_residual_sigmas) return false;
    // The two halves of the history move alike.
    const size_t b = window_begin(c, t), e = c.hist.size(), m = b + (e - b) / 2;
    const Fit a = fit_line(c.hist, b, m), z = fit_line(c.hist, m, e);
    if (!a.ok || !z.ok || a.n < 3 || z.n < 3) return false;
    const Vec3 dv = a.v - z.v;
    if (mahalanobis2(dv, a.cov_v + z.cov_v) > opt.consistency_sigmas * opt.consistency_sigmas)
      return false;
    if (mahalanobis2(a.v, a.cov_v) > 9 && mahalanobis2(z.v, z.cov_v) > 9) {
      const double cosang = a.v.dot(z.v) / (a.v.norm() * z.v.norm());
      if (cosang < std::cos(opt.max_angle_deg * M_PI / 180.0)) return false;
    }
    return true;
  }

  // Keypoint k lies on the far side of a depth edge (MobileObjectOptions::edge_gap_rel).
  bool beyond_depth_edge(const MobileFrameInput& in, int k) const {
    if (!in.near_depth_m || opt.edge_gap_rel <= 0) return false;
    const double z = (*in.depth_m)[k], zn = (*in.near_depth_m)[k];
    if (!(z > 0) || !(zn > 0)) return false;
    return z - zn > opt.edge_gap_rel * z + 3.0 * std::sqrt(2.0) * mobile_depth_sigma(opt, z);
  }

  bool on_static_structure(const Vec3& p_w, uint64_t point_id) const {
    if (point_id != 0 && static_structure.point_ids.count(point_id)) return true;
    for (const auto& pl : static_structure.planes)
      if (std::abs(pl.head<3>().dot(p_w) + pl[3]) <= opt.static_plane_tolerance_m) return true;
    return false;
  }

  void check(const MobileFrameInput& in) const {
    if (!in.camera || !in.keypoints || !in.undistorted || !in.descriptors || !in.depth_m ||
        !in.grid || !in.scales)
      throw Error(
          "mobile objects: incomplete frame input (camera, keypoints, descriptors, depth, "
          "grid and scales are needed)");
    const size_t n = in.keypoints->size();
    if (in.undistorted->size() != n || in.depth_m->size() != n ||
        static_cast<size_t>(in.descriptors->rows) != n ||
        (in.is_static && in.is_static->size() != n) ||
        (in.near_depth_m && in.near_depth_m->size() != n) ||
        (in.has_map_point && in.has_map_point->size() != n))
      throw Error(cat("mobile objects: frame input sizes disagree (", n, " keypoints)"));
    if (n > 0 && (in.descriptors->type() != CV_8U || in.descriptors->cols != 32))
      throw Error("mobile objects: descriptors must be CV_8U with 32 columns");
    if (!std::isfinite(in.timestamp) || in.timestamp <= last_t)
      throw Error(cat("mobile objects: timestamp ", format_number(in.timestamp),
                      " does not follow ", format_number(last_t)));
    for (const auto* v : {in.rotation_outliers, in.position_outliers})
      if (v)
        for (const auto& o : *v)
          if (o.keypoint < 0 || static_cast<size_t>(o.keypoint) >= n)
            throw Error(
                cat("mobile objects: outlier keypoint ", o.keypoint, " not in [0, ", n, ")"));
  }

  void follow(const MobileFrameInput& in) {
    const PinholeRgbd& cam = *in.camera;
    const SE3 T_cw = in.T_wc.inverse();
    const size_t n = in.keypoints->size();
    const double t = in.timestamp;
    const double dt = std::isfinite(last_t) ? t - last_t : 1.0 / cam.fps;
    claim_cand.assign(n, -1);
    claim_dist.assign(n, 257);
    const int levels = static_cast<int>(in.scales->size());
    std::vector<int> match(cands.size(), -1);
    std::vector<Vec3> centre(cands.size());  // the hypothesis each match was found around
    for (size_t ci = 0; ci < cands.size(); ++ci) {
      Candidate& c = cands[ci];
      c.seen_bits <<= 1;
      c.seen_now = false;
      const float scale = static_cast<float>((*in.scales)[std::min(c.level, levels - 1)]);
      int best = 257, second = 257, best_k = -1;
      // Around the constant-velocity prediction, then (a point that stopped) around its last
      // observation.
      for (int hypothesis = 0; hypothesis < 2 && best_k < 0; ++hypothesis) {
        if (hypothesis == 1 && !c.fit.ok) break;
        centre[ci] = hypothesis == 0 ? predict(c, t) : c.hist.back().p;
        const Vec3 p_c = T_cw * centre[ci];
        if (p_c.z() < 0.05) continue;
        const Eigen::Vector2d uv = cam.project(p_c);
        const float r = (c.fit.ok ? opt.search_radius_px : opt.initial_radius_px) *
                        (1.0f + 0.5f * c.misses) * scale;
        in.grid->in_area(static_cast<float>(uv.x()), static_cast<float>(uv.y()), r,
                         std::max(0, c.level - 1), c.level + 1, area);
        best = second = 257;
        for (int k : area) {
          const int d = hamming32(c.desc.data(), in.descriptors->ptr<uint8_t>(k));
          if (d < best) {
            second = best;
            best = d;
            best_k = k;
          } else if (d < second) {
            second = d;
          }
        }
        if (best > opt.descriptor_threshold) best_k = -1;
      }
      if (best_k < 0 || best > opt.descriptor_threshold) continue;
      if (second <= 256 && static_cast<float>(best) >= opt.ratio * static_cast<float>(second))
        continue;
      if (claim_dist[best_k] <= best) continue;
      if (claim_cand[best_k] >= 0) match[claim_cand[best_k]] = -1;
      claim_cand[best_k] = static_cast<int>(ci);
      claim_dist[best_k] = best;
      match[ci] = best_k;
    }
    const Mat3 R_wc = in.T_wc.rotation_matrix();
    for (size_t ci = 0; ci < cands.size(); ++ci) {
      Candidate& c = cands[ci];
      const int k = match[ci];
      bool ok = false;
      if (k >= 0 && beyond_depth_edge(in, k)) {
        ++stats.skipped_edge;
        claim_cand[k] = -1;
      } else if (k >= 0 && (*in.depth_m)[k] > 0) {
        const cv::Point2f& u = (*in.undistorted)[k];
        const Vec3 p_c = cam.unproject(u.x, u.y, (*in.depth_m)[k]);
        const Vec3 p_w = in.T_wc * p_c;
        // Gate: a depth jump (e.g. to the background at an edge) is not this point.
        const double sz = mobile_depth_sigma(opt, p_c.z());
        const double gate = c.fit.ok ? 0.05 + 6 * sz : opt.max_speed_mps * dt + 6 * sz;
        if ((p_w - centre[ci]).norm() <= gate) {
          const int level = (*in.keypoints)[k].octave;
          c.hist.push_back(
              {t, p_w, obs_cov(cam, R_wc, p_c, level, *in.scales), (*in.keypoints)[k].pt});
          if (static_cast<int>(c.hist.size()) > opt.max_history) c.hist.erase(c.hist.begin());
          std::memcpy(c.desc.data(), in.descriptors->ptr<uint8_t>(k), 32);
          c.level = level;
          ok = true;
        } else {
          claim_cand[k] = -1;
        }
      } else if (k >= 0) {
        claim_cand[k] = -1;
      }
      if (ok) {
        c.seen_bits |= 1u;
        c.seen_now = true;
        c.misses = 0;
        ++stats.matched;
      } else {
        ++c.misses;
      }
      refit(c, t);
    }
  }

  void interview_all(double t) {
    std::vector<Candidate> kept;
    kept.reserve(cands.size());
    for (Candidate& c : cands) {
      if (c.misses >= opt.max_misses) continue;
      c.valid = interview(c, t);
      // Proven static: a full velocity window without significant motion.
      if (!c.valid && c.fit.ok &&
          (c.hist.front().t <= t - opt.velocity_window_s + 0.5 / 30.0 ||
           static_cast<int>(c.hist.size()) >= opt.max_history) &&
          mahalanobis2(c.fit.v, c.fit.cov_v) < opt.speed_sigmas * opt.speed_sigmas)
        continue;
      c.position_now = c.seen_now ? c.hist.back().p : predict(c, t);
      if (c.seen_now) c.px_now = c.hist.back().px;
      kept.push_back(std::move(c));
    }
    cands.swap(kept);
  }

  void start_candidates(const MobileFrameInput& in) {
    const size_t n = in.keypoints->size();
    const PinholeRgbd& cam = *in.camera;
    const Mat3 R_wc = in.T_wc.rotation_matrix();
    std::vector<uint8_t> seeded(n, 0);
    int budget =
        std::min<int>(opt.max_new_per_frame, opt.max_candidates - static_cast<int>(cands.size()));
    auto seed = [&](int k, uint64_t point_id) {
      if (budget <= 0 || seeded[k] || claim_cand[k] >= 0) return;
      seeded[k] = 1;
      const float z = (*in.depth_m)[k];
      if (!(z > 0)) return;
      if (beyond_depth_edge(in, k)) {
        ++stats.skipped_edge;
        return;
      }
      const cv::Point2f& u = (*in.undistorted)[k];
      const Vec3 p_c = cam.unproject(u.x, u.y, z);
      const Vec3 p_w = in.T_wc * p_c;
      if (on_static_structure(p_w, point_id)) {
        ++stats.skipped_static;
        return;
      }
      Candidate c;
      c.id = next_cand_id++;
      std::memcpy(c.desc.data(), in.descriptors->ptr<uint8_t>(k), 32);
      c.level = (*in.keypoints)[k].octave;
      c.hist.push_back(
          {in.timestamp, p_w, obs_cov(cam, R_wc, p_c, c.level, *in.scales), (*in.keypoints)[k].pt});
      c.position_now = p_w;
      c.px_now = (*in.keypoints)[k].pt;
      cands.push_back(std::move(c));
      --budget;
      ++stats.started;
    };
    if ((opt.sources & kSourceRotation) && in.rotation_outliers)
      for (const auto& o : *in.rotation_outliers) seed(o.keypoint, o.point_id);
    if ((opt.sources & kSourcePosition) && in.position_outliers)
      for (const auto& o : *in.position_outliers) seed(o.keypoint, o.point_id);
    if ((opt.sources & kSourceDynamic) && in.is_static)
      for (size_t k = 0; k < n; ++k)
        if (!(*in.is_static)[k]) seed(static_cast<int>(k), 0);
    if ((opt.sources & kSourceUnmatched) && in.has_map_point)
      for (size_t k = 0; k < n; ++k)
        if (!(*in.has_map_point)[k] && (!in.is_static || (*in.is_static)[k]))
          seed(static_cast<int>(k), 0);
  }

  // Static map points (tracking inliers) extend their histories of measured positions.
  void update_controls(const MobileFrameInput& in) {
    const double t = in.timestamp;
    for (auto it = controls.begin(); it != controls.end();)
      it = t - it->second.last_seen > opt.velocity_window_s ? controls.erase(it) : std::next(it);
    control_input = in.map_point_ids != nullptr && opt.max_controls > 0;
    if (!control_input) return;
    const PinholeRgbd& cam = *in.camera;
    const Mat3 R_wc = in.T_wc.rotation_matrix();
    for (size_t k = 0; k < in.map_point_ids->size(); ++k) {
      const uint64_t id = (*in.map_point_ids)[k];
      const float z = (*in.depth_m)[k];
      if (id == 0 || !(z > 0) || beyond_depth_edge(in, static_cast<int>(k))) continue;
      auto it = controls.find(id);
      if (it == controls.end()) {
        if (static_cast<int>(controls.size()) >= opt.max_controls) continue;
        it = controls.emplace(id, Control{}).first;
      }
      const cv::Point2f& u = (*in.undistorted)[k];
      const Vec3 p_c = cam.unproject(u.x, u.y, z);
      Control& c = it->second;
      c.hist.push_back({t, in.T_wc * p_c,
                        obs_cov(cam, R_wc, p_c, (*in.keypoints)[k].octave, *in.scales),
                        (*in.keypoints)[k].pt});
      size_t drop = 0;
      while (drop < c.hist.size() && c.hist[drop].t < t - opt.velocity_window_s - 1e-9) ++drop;
      if (static_cast<int>(c.hist.size() - drop) > opt.max_history)
        drop = c.hist.size() - opt.max_history;
      c.hist.erase(c.hist.begin(), c.hist.begin() + static_cast<long>(drop));
      c.last_seen = t;
    }
  }

  // Fits the rigid apparent-velocity field of static points to the controls' velocities over
  // [t_begin, t] (least squares, then again without residuals over 3x their median). The window
  // is that of the object it is compared with: a pose error that came as a step gives a line fit
  // a slope that depends on where the step falls in the window.
  Field fit_field(double t, double t_begin) const {
    Field field;
    struct Row {
      Vec3 p, v;
      double model_var;
    };
    std::vector<Row> rows;
    for (const auto& [id, c] : controls) {
      if (c.last_seen < t - 1e-9) continue;
      size_t b = 0;
      while (b < c.hist.size() && c.hist[b].t < t_begin - 1e-9) ++b;
      if (static_cast<int>(c.hist.size() - b) < opt.min_seen) continue;
      const Fit f = fit_line(c.hist, b, c.hist.size());
      if (!f.ok) continue;
      rows.push_back({f.at(t), f.v, f.cov_v.trace() / 3.0});
    }
    if (rows.size() < 12) return field;
    std::vector<uint8_t> use(rows.size(), 1);
    Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 6> H;
    for (int pass = 0; pass < 2; ++pass) {
      H.setZero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      for (size_t i = 0; i < rows.size(); ++i) {
        if (!use[i]) continue;
        const Eigen::Matrix<double, 3, 6> J = Field::jacobian(rows[i].p);
        H += J.transpose() * J;
        g += J.transpose() * rows[i].v;
      }
      const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H);
      if (ldlt.info() != Eigen::Success) return field;
      x = ldlt.solve(g);
      if (pass == 1) break;
      std::vector<double> r(rows.size());
      for (size_t i = 0; i < rows.size(); ++i)
        r[i] = (rows[i].v - Field::jacobian(rows[i].p) * x).norm();
      std::vector<double> sorted = r;
      const double med = median_of(sorted);
      for (size_t i = 0; i < rows.size(); ++i) use[i] = r[i] <= 3.0 * med;
    }
    double ss = 0, model = 0;
    int n = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (!use[i]) continue;
      ss += (rows[i].v - Field::jacobian(rows[i].p) * x).squaredNorm();
      model += rows[i].model_var;
      ++n;
    }
    if (n < 12) return field;
    const double var = ss / (3.0 * n - 6.0);  // per axis
    const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(H);
    if (!lu.isInvertible()) return field;
    field.ok = true;
    field.x = x;
    field.cov = var * lu.inverse();
    field.excess_var = std::max(0.0, var - model / n);
    return field;
  }

  // sqrt(v_rel^T S^-1 v_rel) of a group of valid points (MobileObjectOptions::report_sigmas).
  // Without a field (fewer than 12 static points followed) no motion is significant: nothing
  // tells the object's motion from the camera's.
  double significance(const std::vector<int>& members, const Vec3& p, const Vec3& v,
                      double t) const {
    const int n = static_cast<int>(members.size());
    std::vector<double> begins;
    for (int k : members) {
      const Candidate& c = cands[k];
      begins.push_back(c.hist[std::min(window_begin(c, t), c.hist.size() - 1)].t);
    }
    const Field field = fit_field(t, median_of(begins));
    if (!field.ok && control_input) return 0;
    Mat3 model = Mat3::Zero(), scatter = Mat3::Zero();
    for (int k : members) model += cands[k].fit.cov_v;
    model /= n;
    model += field.excess_var * Mat3::Identity();
    for (int k : members) {
      const Vec3 d = cands[k].fit.v - v;
      scatter += d * d.transpose();
    }
    if (n > 1) scatter /= n - 1;
    // The median of n: pi/2 times the variance of the mean.
    const Mat3 point = scatter.trace() > model.trace() ? scatter : model;
    const Mat3 S = field.cov_at(p) + point * (M_PI / 2.0 / n);
    const Vec3 rel = v - field.at(p);
    // As for its points, a relative speed under MinSpeed is no motion however many points
    // average it (their errors share the depth bias and the pose of each frame).
    if (rel.norm() < opt.min_speed_mps) return 0;
    return std::sqrt(std::max(0.0, mahalanobis2(rel, S)));
  }

  // Velocities that belong to one object: they differ by at most GroupVelocity plus
  // GroupVelocityRel times the faster one's speed.
  bool velocity_close(const Vec3& a, const Vec3& b) const {
    return (a - b).norm() <=
           opt.group_velocity_mps + opt.group_velocity_rel * std::max(a.norm(), b.norm());
  }
  bool velocity_close(const Candidate& a, const Candidate& b) const {
    return velocity_close(a.fit.v, b.fit.v);
  }

  // Median position and velocity (per axis) and the bounding box of a group of valid points.
  void summarise(const std::vector<int>& members, Vec3& pos, Vec3& vel, Vec3& lo, Vec3& hi) const {
    lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (int k : members) {
      lo = lo.cwiseMin(cands[k].position_now);
      hi = hi.cwiseMax(cands[k].position_now);
    }
    std::vector<double> p, v;
    for (int axis = 0; axis < 3; ++axis) {
      p.clear();
      v.clear();
      for (int k : members) {
        p.push_back(cands[k].position_now[axis]);
        v.push_back(cands[k].fit.v[axis]);
      }
      pos[axis] = median_of(p);
      vel[axis] = median_of(v);
    }
  }

  // Groups whose bounding boxes lie within GroupRadius of each other and whose median
  // velocities agree are one object (the point-to-point chain of group() can break on a
  // sparsely seen object); so are groups up to twice that apart whose velocities are equal within
  // their standard errors (moving together: the two textured ends of a box 2.5 m away).
  void merge_clusters(std::vector<std::vector<int>>& clusters) {
    const size_t n = clusters.size();
    if (n < 2) return;
    std::vector<Vec3> pos(n), vel(n), lo(n), hi(n);
    std::vector<Mat3> cov(n);  // of the median velocity
    for (size_t i = 0; i < n; ++i) {
      summarise(clusters[i], pos[i], vel[i], lo[i], hi[i]);
      cov[i].setZero();
      for (int k : clusters[i]) cov[i] += cands[k].fit.cov_v;
      cov[i] *= M_PI / 2.0 / (static_cast<double>(clusters[i].size()) * clusters[i].size());
    }
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        const double gap = box_gap(lo[i], hi[i], lo[j], hi[j]);
        if (gap > 2.0 * opt.group_radius_m) continue;
        // Within GroupRadius: the grouping tolerance; up to twice that: velocities equal within
        // their standard errors (3 sigma), i.e. moving together.
        const bool together =
            velocity_close(vel[i], vel[j]) &&
            (gap <= opt.group_radius_m || mahalanobis2(vel[i] - vel[j], cov[i] + cov[j]) <= 9.0);
        if (!together) continue;
        parent[find(static_cast<int>(j))] = find(static_cast<int>(i));
      }
    std::vector<std::vector<int>> merged;
    std::vector<int> index(n, -1);
    for (size_t i = 0; i < n; ++i) {
      const int r = find(static_cast<int>(i));
      if (index[r] < 0) {
        index[r] = static_cast<int>(merged.size());
        merged.emplace_back();
      } else {
        ++stats.merged;
      }
      auto& m = merged[index[r]];
      m.insert(m.end(), clusters[i].begin(), clusters[i].end());
    }
    clusters.swap(merged);
  }

  // Fraction of a group's points whose descriptor matches one of the track's latest points.
  double appearance_score(const Track& tr, const std::vector<int>& members) const {
    if (tr.appearance.empty() || members.empty()) return 0;
    int hits = 0;
    for (int k : members)
      for (const auto& a : tr.appearance)
        if (hamming32(cands[k].desc.data(), a.data()) <= opt.descriptor_threshold) {
          ++hits;
          break;
        }
    return static_cast<double>(hits) / members.size();
  }

  void group(const MobileFrameInput& in) {
    const double t = in.timestamp;
    std::vector<int> valid;
    for (size_t i = 0; i < cands.size(); ++i)
      if (cands[i].valid) valid.push_back(static_cast<int>(i));
    stats.valid = valid.size();
    // Union-find over valid points, neighbours from a spatial hash of cell = GroupRadius.
    std::vector<int> parent(valid.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    const double cell = opt.group_radius_m;
    auto cell_of = [&](const Vec3& p) {
      return std::array<int, 3>{static_cast<int>(std::floor(p.x() / cell)),
                                static_cast<int>(std::floor(p.y() / cell)),
                                static_cast<int>(std::floor(p.z() / cell))};
    };
    std::unordered_map<int64_t, std::vector<int>> hash;
    hash.reserve(valid.size() * 2);
    CellKey key;
    for (size_t j = 0; j < valid.size(); ++j) {
      const auto c = cell_of(cands[valid[j]].position_now);
      hash[key(c[0], c[1], c[2])].push_back(static_cast<int>(j));
    }
    const double r2 = opt.group_radius_m * opt.group_radius_m;
    for (size_t j = 0; j < valid.size(); ++j) {
      const Candidate& a = cands[valid[j]];
      const auto c = cell_of(a.position_now);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = hash.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
            if (it == hash.end()) continue;
            for (int jj : it->second) {
              if (jj <= static_cast<int>(j)) continue;
              const Candidate& b = cands[valid[jj]];
              if ((a.position_now - b.position_now).squaredNorm() > r2) continue;
              if (!velocity_close(a, b)) continue;
              parent[find(jj)] = find(static_cast<int>(j));
            }
          }
    }
    std::vector<std::vector<int>> clusters;
    {
      std::vector<int> root_index(valid.size(), -1);
      for (size_t j = 0; j < valid.size(); ++j) {
        const int r = find(static_cast<int>(j));
        if (root_index[r] < 0) {
          root_index[r] = static_cast<int>(clusters.size());
          clusters.emplace_back();
        }
        clusters[root_index[r]].push_back(valid[j]);
      }
    }
    merge_clusters(clusters);
    clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                  [&](const std::vector<int>& c) {
                                    return static_cast<int>(c.size()) < opt.min_object_points;
                                  }),
                   clusters.end());
    std::vector<Vec3> pos(clusters.size()), vel(clusters.size()), lo(clusters.size()),
        hi(clusters.size());
    for (size_t ci = 0; ci < clusters.size(); ++ci)
      summarise(clusters[ci], pos[ci], vel[ci], lo[ci], hi[ci]);

    // Association with the tracks: shared members first, then predicted position (within the
    // association radius plus the track's extent), appearance breaking ties.
    std::vector<int> cluster_track(clusters.size(), -1);
    std::vector<uint8_t> track_taken(tracks.size(), 0);
    struct Vote {
      int count, cluster, track;
    };
    std::vector<Vote> votes;
    for (size_t ci = 0; ci < clusters.size(); ++ci) {
      std::vector<int> counts(tracks.size(), 0);
      for (int k : clusters[ci])
        for (size_t ti = 0; ti < tracks.size(); ++ti)
          if (cands[k].object == static_cast<int64_t>(tracks[ti].id)) ++counts[ti];
      for (size_t ti = 0; ti < tracks.size(); ++ti)
        if (counts[ti] > 0)
          votes.push_back({counts[ti], static_cast<int>(ci), static_cast<int>(ti)});
    }
    std::stable_sort(votes.begin(), votes.end(),
                     [](const Vote& a, const Vote& b) { return a.count > b.count; });
    // A track observed within the last MaxMisses frames moves on as it moved: a group that moves
    // differently is another object (two people crossing each other's path). After a longer gap
    // the object may have turned or stopped, and position and appearance decide.
    const double recent_s = opt.max_misses / std::max(1.0, in.camera->fps);
    auto moves_like = [&](const Track& tr, const Vec3& v) {
      return tr.frames_seen == 0 || t - tr.last_seen > recent_s + 1e-6 ||
             velocity_close(tr.velocity, v);
    };
    for (const Vote& v : votes)
      if (cluster_track[v.cluster] < 0 && !track_taken[v.track] &&
          moves_like(tracks[v.track], vel[v.cluster])) {
        cluster_track[v.cluster] = v.track;
        track_taken[v.track] = 1;
      }
    for (size_t ci = 0; ci < clusters.size(); ++ci) {
      if (cluster_track[ci] >= 0) continue;
      int best = -1;
      double best_cost = std::numeric_limits<double>::infinity();
      for (size_t ti = 0; ti < tracks.size(); ++ti) {
        if (track_taken[ti]) continue;
        const Track& tr = tracks[ti];
        const Vec3 pred = tr.position + tr.velocity * (t - tr.last_seen);
        // Beyond AssociationRadius (up to the track's half-extent more) only a group that
        // looks like the track: a fifth of its points match the track's latest descriptors.
        const double gate = opt.association_radius_m + tr.extent.norm();
        const double d = (pred - pos[ci]).norm();
        if (d > gate) continue;
        // Nor one that moves differently (two people crossing each other's path).
        if (!moves_like(tr, vel[ci])) continue;
        const double appearance = appearance_score(tr, clusters[ci]);
        if (d > opt.association_radius_m && appearance < 0.2) continue;
        const double cost = d / gate - appearance;
        if (cost < best_cost) {
          best_cost = cost;
          best = static_cast<int>(ti);
        }
      }
      if (best >= 0) {
        cluster_track[ci] = best;
        track_taken[best] = 1;
      }
    }
    for (size_t ci = 0; ci < clusters.size(); ++ci) {
      if (cluster_track[ci] < 0) {
        Track tr;
        tr.id = next_track_id++;
        tr.first_seen = tr.last_seen = t;
        cluster_track[ci] = static_cast<int>(tracks.size());
        tracks.push_back(tr);
      }
    }
    for (Candidate& c : cands) c.object = -1;
    objects.clear();
    ended.clear();
    for (size_t ci = 0; ci < clusters.size(); ++ci) {
      Track& tr = tracks[cluster_track[ci]];
      // Observed in this frame only when enough of its points were matched now; otherwise its
      // points keep the id (for the next frames) and the track coasts.
      int seen = 0;
      for (int k : clusters[ci]) seen += cands[k].seen_now;
      for (int k : clusters[ci])
        cands[k].object = cands[k].last_object = static_cast<int64_t>(tr.id);
      if (seen < opt.min_object_points) continue;
      tr.position = pos[ci];
      tr.velocity = vel[ci];
      tr.extent = 0.5 * (hi[ci] - lo[ci]);
      tr.last_seen = t;
      ++tr.frames_seen;
      tr.appearance.clear();
      for (int k : clusters[ci]) {
        if (!cands[k].seen_now) continue;
        if (tr.appearance.size() >= 32) break;
        tr.appearance.push_back(cands[k].desc);
      }
      float u0 = 1e9f, v0 = 1e9f, u1 = -1e9f, v1 = -1e9f;
      for (int k : clusters[ci]) {
        cv::Point2f px = cands[k].px_now;
        if (!cands[k].seen_now) {
          const Vec3 p_c = in.T_wc.inverse() * cands[k].position_now;
          if (p_c.z() <= 0.05) continue;
          const Eigen::Vector2d uv = in.camera->project(p_c);
          px = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
        }
        u0 = std::min(u0, px.x);
        v0 = std::min(v0, px.y);
        u1 = std::max(u1, px.x);
        v1 = std::max(v1, px.y);
      }
      MobileObject o;
      o.id = tr.id;
      o.position_w = tr.position;
      o.velocity_w = tr.velocity;
      o.n_points = static_cast<int>(clusters[ci].size());
      if (u1 >= u0) o.box = cv::Rect2f(u0, v0, u1 - u0, v1 - v0);
      o.first_seen = tr.first_seen;
      o.frames_seen = tr.frames_seen;
      o.sigmas = significance(clusters[ci], pos[ci], vel[ci], t);
      // A fragment (no more points, its box within GroupRadius of a reported object's group) is
      // that object splitting: the object goes on as the larger part, the fragment is not
      // reported while it stays attached.
      bool fragment = false;
      if (!tr.reported)
        for (size_t cj = 0; cj < clusters.size() && !fragment; ++cj) {
          if (cj == ci || clusters[cj].size() < clusters[ci].size() || cluster_track[cj] < 0 ||
              !tracks[cluster_track[cj]].reported)
            continue;
          fragment = box_gap(lo[ci], hi[ci], lo[cj], hi[cj]) <= opt.group_radius_m;
        }
      // Reporting starts after MinObjectFrames significant observations in a row.
      const bool significant = o.sigmas >= opt.report_sigmas && !fragment;
      tr.significant_run = significant ? tr.significant_run + 1 : 0;
      if (significant) tr.last_significant = t;
      if (tr.significant_run >= opt.min_object_frames) {
        tr.reported = true;
      } else if (tr.reported && t - tr.last_significant > opt.retire_after_s) {
        tr.reported = false;
        o.state = MobileObjectState::kRetired;
        ended.push_back(o);
      }
      tr.last = o;
      if (tr.reported) objects.push_back(o);
    }
    std::sort(objects.begin(), objects.end(),
              [](const MobileObject& a, const MobileObject& b) { return a.id < b.id; });
    // A reported object whose points are still followed but no longer move (so they left the
    // valid points and no group holds them) has stopped: retired once RetireAfter has passed.
    for (Track& tr : tracks) {
      if (!tr.reported || tr.last_seen == t || t - tr.last_significant <= opt.retire_after_s)
        continue;
      int followed = 0;
      for (const Candidate& c : cands)
        followed += c.seen_now && c.last_object == static_cast<int64_t>(tr.id);
      if (followed < opt.min_object_points) continue;
      tr.reported = false;
      MobileObject o = tr.last;
      o.state = MobileObjectState::kRetired;
      ended.push_back(o);
    }
    for (const Track& tr : tracks)
      if (t - tr.last_seen > opt.drop_after_s && tr.reported) {
        MobileObject o = tr.last;
        o.state = MobileObjectState::kLost;
        ended.push_back(o);
      }
    std::sort(ended.begin(), ended.end(),
              [](const MobileObject& a, const MobileObject& b) { return a.id < b.id; });
    tracks.erase(
        std::remove_if(tracks.begin(), tracks.end(),
                       [&](const Track& tr) { return t - tr.last_seen > opt.drop_after_s; }),
        tracks.end());
    stats.objects = objects.size();
  }
};

MobileObjectTracker::MobileObjectTracker(const MobileObjectOptions& opt)
    : impl_(std::make_unique<Impl>()) {
  opt.validate();
  impl_->opt = opt;
}
MobileObjectTracker::~MobileObjectTracker() = default;
MobileObjectTracker::MobileObjectTracker(MobileObjectTracker&&) noexcept = default;
MobileObjectTracker& MobileObjectTracker::operator=(MobileObjectTracker&&) noexcept = default;

const std::vector<MobileObject>& MobileObjectTracker::update(const MobileFrameInput& in) {
  Impl& d = *impl_;
  d.check(in);
  d.stats = MobileTrackerStats{};
  d.follow(in);
  d.interview_all(in.timestamp);
  d.start_candidates(in);
  d.update_controls(in);
  d.group(in);
  d.stats.controls = d.controls.size();
  d.stats.candidates = d.cands.size();
  d.last_t = in.timestamp;
  return d.objects;
}

void MobileObjectTracker::skip_frame(double timestamp) {
  Impl& d = *impl_;
  if (!std::isfinite(timestamp) || timestamp <= d.last_t)
    throw Error(cat("mobile objects: timestamp ", format_number(timestamp), " does not follow ",
                    format_number(d.last_t)));
  d.stats = MobileTrackerStats{};
  for (Candidate& c : d.cands) {
    c.seen_bits <<= 1;
    c.seen_now = false;
    ++c.misses;
  }
  d.cands.erase(std::remove_if(d.cands.begin(), d.cands.end(),
                               [&](const Candidate& c) { return c.misses >= d.opt.max_misses; }),
                d.cands.end());
  d.objects.clear();
  d.ended.clear();
  d.stats.candidates = d.cands.size();
  d.last_t = timestamp;
}

size_t MobileObjectTracker::mark_dynamic(const MobileFrameInput& in,
                                         std::vector<uint8_t>& is_static) const {
  const Impl& d = *impl_;
  if (!in.camera || !in.keypoints || !in.undistorted || !in.descriptors || !in.depth_m ||
      !in.grid || !in.scales)
    throw Error("mobile objects: incomplete frame input for mark_dynamic");
  const size_t n = in.keypoints->size();
  if (is_static.size() != n || in.undistorted->size() != n || in.depth_m->size() != n ||
      static_cast<size_t>(in.descriptors->rows) != n)
    throw Error(cat("mobile objects: mark_dynamic input sizes disagree (", n, " keypoints)"));
  if (d.objects.empty()) return 0;
  const PinholeRgbd& cam = *in.camera;
  const SE3 T_cw = in.T_wc.inverse();
  const double t = in.timestamp;
  const int levels = static_cast<int>(in.scales->size());
  size_t marked = 0;
  auto mark = [&](int k) {
    if (is_static[k]) {
      is_static[k] = 0;
      ++marked;
    }
  };
  struct Box {
    float u0 = 1e9f, v0 = 1e9f, u1 = -1e9f, v1 = -1e9f;
    double z0 = 1e9, z1 = -1e9;
  };
  std::vector<Box> boxes(d.objects.size());
  std::vector<int> area;
  for (const Candidate& c : d.cands) {
    int obj = -1;
    for (size_t i = 0; i < d.objects.size(); ++i)
      if (c.object == static_cast<int64_t>(d.objects[i].id)) obj = static_cast<int>(i);
    if (!c.valid && obj < 0) continue;
    const Vec3 p_c = T_cw * d.predict(c, t);
    if (p_c.z() < 0.05) continue;
    const Eigen::Vector2d uv = cam.project(p_c);
    if (obj >= 0) {
      Box& b = boxes[obj];
      b.u0 = std::min(b.u0, static_cast<float>(uv.x()));
      b.v0 = std::min(b.v0, static_cast<float>(uv.y()));
      b.u1 = std::max(b.u1, static_cast<float>(uv.x()));
      b.v1 = std::max(b.v1, static_cast<float>(uv.y()));
      b.z0 = std::min(b.z0, p_c.z());
      b.z1 = std::max(b.z1, p_c.z());
    }
    if (!c.valid) continue;
    const float scale = static_cast<float>((*in.scales)[std::min(c.level, levels - 1)]);
    const float r = 1.5f * d.opt.search_radius_px * (1.0f + 0.5f * c.misses) * scale;
    in.grid->in_area(static_cast<float>(uv.x()), static_cast<float>(uv.y()), r,
                     std::max(0, c.level - 1), c.level + 1, area);
    int best = 257, best_k = -1;
    for (int k : area) {
      const int dist = hamming32(c.desc.data(), in.descriptors->ptr<uint8_t>(k));
      if (dist < best) {
        best = dist;
        best_k = k;
      }
    }
    if (best_k >= 0 && best <= d.opt.descriptor_threshold) mark(best_k);
  }
  for (const Box& b : boxes) {
    if (b.u1 < b.u0) continue;
    const float m = d.opt.box_margin_px;
    const float cu = 0.5f * (b.u0 + b.u1), cv = 0.5f * (b.v0 + b.v1);
    const float half = 0.5f * std::max(b.u1 - b.u0, b.v1 - b.v0) + m;
    in.grid->in_area(cu, cv, half, 0, -1, area);
    for (int k : area) {
      const cv::Point2f& u = (*in.undistorted)[k];
      const float z = (*in.depth_m)[k];
      if (u.x < b.u0 - m || u.x > b.u1 + m || u.y < b.v0 - m || u.y > b.v1 + m) continue;
      if (!(z > 0) || z < b.z0 - d.opt.box_depth_margin_m || z > b.z1 + d.opt.box_depth_margin_m)
        continue;
      mark(k);
    }
  }
  return marked;
}

void MobileObjectTracker::set_static_structure(StaticStructure s) {
  for (const auto& p : s.planes) {
    const double n = p.head<3>().norm();
    if (!(std::abs(n - 1.0) < 1e-3) || !std::isfinite(p[3]))
      throw Error("mobile objects: a static plane needs a unit normal and a finite offset");
  }
  impl_->static_structure = std::move(s);
}

const std::vector<MobileObject>& MobileObjectTracker::objects() const {
  return impl_->objects;
}
const std::vector<MobileObject>& MobileObjectTracker::ended() const {
  return impl_->ended;
}

std::vector<MobilePointInfo> MobileObjectTracker::points() const {
  std::vector<MobilePointInfo> out;
  out.reserve(impl_->cands.size());
  for (const Candidate& c : impl_->cands) {
    MobilePointInfo p;
    p.id = c.id;
    p.valid = c.valid;
    p.seen_now = c.seen_now;
    p.object = c.object;
    p.position_w = c.position_now;
    p.velocity_w = c.fit.v;
    const size_t first = c.hist.size() > 8 ? c.hist.size() - 8 : 0;
    for (size_t i = first; i < c.hist.size(); ++i) p.trail.push_back(c.hist[i].px);
    out.push_back(std::move(p));
  }
  return out;
}

const MobileTrackerStats& MobileObjectTracker::stats() const {
  return impl_->stats;
}
const MobileObjectOptions& MobileObjectTracker::options() const {
  return impl_->opt;
}

void MobileObjectTracker::reset() {
  const MobileObjectOptions o = impl_->opt;
  StaticStructure s = impl_->static_structure;
  impl_ = std::make_unique<Impl>();
  impl_->opt = o;
  impl_->static_structure = std::move(s);
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/eval/trajectory_eval.h"

#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <sstream>

#include "motionslam/core/error.h"
#include "motionslam/io/tum_sequence.h"

namespace motionslam {
namespace {
constexpr double kRadToDeg = 180.0 / M_PI;

// Nearest neighbour of each `short_stamps` entry among sorted `long_stamps`, evo's rule: the upper
// neighbour wins only when strictly closer; both must be within max_diff (inclusive).
std::vector<std::pair<size_t, size_t>> nearest_pairs(const std::vector<double>& short_stamps,
                                                     const std::vector<double>& long_stamps,
                                                     double max_diff) {
  std::vector<std::pair<size_t, size_t>> out;
  if (long_stamps.empty()) return out;
  for (size_t i = 0; i < short_stamps.size(); ++i) {
    const double t = short_stamps[i];
    if (t < long_stamps.front() - max_diff || t > long_stamps.back() + max_diff) continue;
    size_t j = std::upper_bound(long_stamps.begin(), long_stamps.end(), t) - long_stamps.begin();
    if (j >= long_stamps.size()) j = long_stamps.size() - 1;
    const double diff_ub = long_stamps[j] - t;
    const double diff_lb = j > 0 ? t - long_stamps[j - 1] : std::numeric_limits<double>::infinity();
    if (diff_ub <= max_diff && diff_ub < diff_lb) {
      out.emplace_back(i, j);
    } else if (diff_lb <= max_diff && diff_lb <= diff_ub) {
      out.emplace_back(i, j - 1);
    }
  }
  return out;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string stats_json(const ErrorStats& s) {
  return cat("{\"rmse\": ", num(s.rmse), ", \"mean\": ", num(s.mean),
             ", \"median\": ", num(s.median), ", \"std\": ", num(s.std), ", \"min\": ", num(s.min),
             ", \"max\": ", num(s.max), ", \"sse\": ", num(s.sse), ", \"count\": ", s.count, "}");
}

double rotation_angle_deg(const Mat3& R) {
  // The angle of the log map (evo: so3_log_angle), computed through the quaternion.
  return so3_log(R).norm() * kRadToDeg;
}
}  // namespace

const char* to_string(AssociationMethod m) {
  return m == AssociationMethod::Nearest ? "nearest" : "unique";
}
const char* to_string(Alignment a) {
  switch (a) {
    case Alignment::None:
      return "none";
    case Alignment::SE3:
      return "se3";
    case Alignment::Sim3:
      return "sim3";
  }
  return "?";
}
const char* to_string(DeltaUnit u) {
  return u == DeltaUnit::Seconds ? "s" : "frames";
}

PosePairs associate_trajectories(const std::vector<double>& gt_stamps,
                                 const std::vector<double>& est_stamps, double max_diff,
                                 AssociationMethod method) {
  // associate.py pairs (first, second) = (gt, est) one-to-one with |dt| < max_diff.
  if (method == AssociationMethod::Unique) return associate_unique(gt_stamps, est_stamps, max_diff);
  // evo: start from the trajectory with fewer poses (the estimate on a tie).
  const bool est_longer = est_stamps.size() > gt_stamps.size();
  if (est_longer) return nearest_pairs(gt_stamps, est_stamps, max_diff);
  PosePairs pairs;
  for (const auto& [e, g] : nearest_pairs(est_stamps, gt_stamps, max_diff))
    pairs.emplace_back(g, e);
  return pairs;
}

SE3 Similarity::apply(const SE3& T) const {
  return SE3(Mat3(R * T.rotation_matrix()), s * (R * T.translation()) + t);
}

Similarity umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale) {
  if (src.size() != dst.size()) throw Error("alignment: point sets differ in size");
  const size_t n = src.size();
  if (n < 3) throw Error(cat("alignment needs at least 3 associated poses, got ", n));
  Vec3 mu_s = Vec3::Zero(), mu_d = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) mu_s += src[i], mu_d += dst[i];
  mu_s /= double(n);
  mu_d /= double(n);
  Mat3 cov = Mat3::Zero();
  double var_s = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = src[i] - mu_s, b = dst[i] - mu_d;
    cov += b * a.transpose();
    var_s += a.squaredNorm();
  }
  cov /= double(n);
  var_s /= double(n);
  Eigen::JacobiSVD<Mat3> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  Similarity out;
  out.R = svd.matrixU() * S * svd.matrixV().transpose();
  if (with_scale) {
    if (!(var_s > 0)) throw Error("sim3 alignment: the estimated positions are all equal");
    out.s = (svd.singularValues().asDiagonal() * S).trace() / var_s;
  }
  out.t = mu_d - out.s * out.R * mu_s;
  if (!out.R.allFinite() || !out.t.allFinite() || !std::isfinite(out.s))
    throw Error("alignment failed (degenerate positions)");
  return out;
}

ErrorStats ErrorStats::of(std::vector<double> e) {
  ErrorStats s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum = 0, sse = 0;
  for (double v : e) sum += v, sse += v * v;
  s.sse = sse;
  s.mean = sum / e.size();
  s.rmse = std::sqrt(sse / e.size());
  double var = 0;
  for (double v : e) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / e.size());
  std::sort(e.begin(), e.end());
  s.min = e.front();
  s.max = e.back();
  const size_t m = e.size() / 2;
  s.median = e.size() % 2 ? e[m] : 0.5 * (e[m - 1] + e[m]);
  return s;
}

void TrajectoryEvalOptions::validate() const {
  if (!(max_diff > 0 && std::isfinite(max_diff)))
    throw Error(cat("--max-diff must be > 0 s, got ", max_diff));
  if (!(delta > 0 && std::isfinite(delta))) throw Error(cat("--delta must be > 0, got ", delta));
  if (delta_unit == DeltaUnit::Frames && delta != std::floor(delta))
    throw Error(cat("--delta in frames must be a whole number, got ", delta));
}

RpeResult relative_pose_error(const std::vector<double>& stamps, const std::vector<SE3>& gt,
                              const std::vector<SE3>& est, const TrajectoryEvalOptions& opt) {
  std::vector<std::pair<size_t, size_t>> ids;
  const size_t n = stamps.size();
  if (opt.delta_unit == DeltaUnit::Frames) {
    const size_t d = static_cast<size_t>(opt.delta);
    if (opt.all_pairs) {
      for (size_t i = 0; i + d < n; ++i) ids.emplace_back(i, i + d);
    } else {
      for (size_t i = 0; i + d < n; i += d) ids.emplace_back(i, i + d);
    }
  } else {
    // TUM's fixed delta: j is the pose closest in time to t_i + delta. Unlike evaluate_rpe.py,
    // pairs whose closest pose is further than max_diff from t_i + delta (trajectory end, gaps)
    // are skipped instead of being compared over a shorter step.
    for (size_t i = 0; i < n; ++i) {
      const double target = stamps[i] + opt.delta;
      size_t j = std::lower_bound(stamps.begin(), stamps.end(), target) - stamps.begin();
      if (j > 0 && (j == n || std::abs(stamps[j - 1] - target) <= std::abs(stamps[j] - target)))
        --j;
      if (j < n && j > i && std::abs(stamps[j] - target) <= opt.max_diff) ids.emplace_back(i, j);
    }
  }
  std::vector<double> et, er;
  for (const auto& [i, j] : ids) {
    const SE3 rel_gt = gt[i].inverse() * gt[j];
    const SE3 rel_est = est[i].inverse() * est[j];
    const SE3 E = rel_gt.inverse() * rel_est;
    et.push_back(E.translation().norm());
    er.push_back(rotation_angle_deg(E.rotation_matrix()));
  }
  RpeResult r;
  r.pairs = ids.size();
  r.trans = ErrorStats::of(et);
  r.rot_deg = ErrorStats::of(er);
  return r;
}

TrajectoryEvaluation evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                                         const TrajectoryEvalOptions& opt) {
  opt.validate();
  TrajectoryEvaluation ev;
  ev.options = opt;
  ev.gt_poses = gt.size();
  ev.est_poses = est.size();
  ev.pairs = associate_trajectories(gt.stamps, est.stamps, opt.max_diff, opt.association);
  if (ev.pairs.size() < 3)
    throw Error(cat("only ", ev.pairs.size(),
                    " poses of the estimate have a ground-truth pose within ", opt.max_diff,
                    " s; check the timestamps (same clock?) or --max-diff"));
  std::vector<Vec3> p_est, p_gt;
  std::vector<SE3> T_gt, T_est;
  std::vector<double> stamps;
  for (const auto& [g, e] : ev.pairs) {
    p_gt.push_back(gt.poses[g].translation());
    p_est.push_back(est.poses[e].translation());
    T_gt.push_back(gt.poses[g]);
    stamps.push_back(est.stamps[e]);
  }
  if (opt.alignment != Alignment::None)
    ev.alignment = umeyama(p_est, p_gt, opt.alignment == Alignment::Sim3);
  std::vector<double> et, er;
  for (size_t k = 0; k < ev.pairs.size(); ++k) {
    const SE3 aligned = ev.alignment.apply(est.poses[ev.pairs[k].second]);
    T_est.push_back(aligned);
    et.push_back((T_gt[k].translation() - aligned.translation()).norm());
    er.push_back(
        rotation_angle_deg(T_gt[k].rotation_matrix().transpose() * aligned.rotation_matrix()));
  }
  ev.ate.errors = et;
  ev.ate.trans = ErrorStats::of(et);
  ev.ate.rot_deg = ErrorStats::of(er);
  ev.rpe = relative_pose_error(stamps, T_gt, T_est, opt);
  return ev;
}

std::string to_json(const TrajectoryEvaluation& e) {
  std::ostringstream os;
  const auto& a = e.alignment;
  os << "{\n  \"ate\": " << stats_json(e.ate.trans)
     << ",\n  \"ate_rot\": " << stats_json(e.ate.rot_deg)
     << ",\n  \"rpe\": {\"delta\": " << num(e.options.delta) << ", \"delta_unit\": \""
     << to_string(e.options.delta_unit) << "\", \"all_pairs\": "
     << (e.options.delta_unit == DeltaUnit::Seconds || e.options.all_pairs ? "true" : "false")
     << ", \"pairs\": " << e.rpe.pairs << ",\n          \"trans\": " << stats_json(e.rpe.trans)
     << ",\n          \"rot\": " << stats_json(e.rpe.rot_deg)
     << "},\n  \"alignment\": {\"type\": \"" << to_string(e.options.alignment)
     << "\", \"scale\": " << num(a.s) << ", \"rotation\": [";
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) os << (r || c ? ", " : "") << num(a.R(r, c));
  os << "], \"translation\": [" << num(a.t.x()) << ", " << num(a.t.y()) << ", " << num(a.t.z())
     << "]},\n  \"association\": {\"method\": \"" << to_string(e.options.association)
     << "\", \"max_diff\": " << num(e.options.max_diff) << ", \"matched\": " << e.pairs.size()
     << ", \"gt_poses\": " << e.gt_poses << ", \"est_poses\": " << e.est_poses
     << "},\n  \"units\": {\"ate\": \"m\", \"ate_rot\": \"deg\", \"rpe.trans\": \"m per delta\", "
        "\"rpe.rot\": \"deg per delta\"}\n}\n";
  return os.str();
}

}  // namespace motionslam

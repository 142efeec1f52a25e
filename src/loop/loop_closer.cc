// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/loop/loop_closer.h"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/stats.h"
#include "motionslam/core/text.h"
#include "motionslam/feature/matcher.h"
#include "motionslam/map/point_projection.h"
#include "motionslam/optim/bundle_adjuster.h"
#include "motionslam/optim/pose_graph.h"
#include "motionslam/optim/pose_optimizer.h"

namespace motionslam {

std::string loops_json(const LoopStats& s) {
  std::string o = cat("{\n  \"keyframes\": ", s.keyframes, ",\n  \"candidates\": ", s.candidates,
                      ",\n  \"rejected\": ", s.rejected, ",\n  \"unconfirmed\": ", s.unconfirmed,
                      ",\n  \"loops\": [");
  for (size_t i = 0; i < s.loops.size(); ++i) {
    const LoopEvent& e = s.loops[i];
    o += cat(
        i ? "," : "", "\n    {\"frame\": ", e.kf_frame_id, ", \"keyframe\": ", e.kf_id,
        ", \"loop_frame\": ", e.loop_frame_id, ", \"loop_keyframe\": ", e.loop_kf_id,
        ", \"timestamp\": ", format_number(e.timestamp), ", \"ransac_inliers\": ", e.ransac_inliers,
        ", \"matches\": ", e.matches, ", \"correction_m\": ", format_number(e.correction_m),
        ", \"correction_deg\": ", format_number(e.correction_deg), ", \"pose_graph_cost\": [",
        format_number(e.pose_graph_initial_cost), ", ", format_number(e.pose_graph_final_cost),
        "], \"global_ba\": ", e.global_ba ? "true" : "false",
        ", \"global_ba_aborted\": ", e.global_ba_aborted ? "true" : "false",
        ", \"global_ba_keyframes\": ", e.global_ba_keyframes,
        ", \"global_ba_points\": ", e.global_ba_points, ", \"global_ba_rmse_px\": [",
        format_number(e.global_ba_rmse_px[0]), ", ", format_number(e.global_ba_rmse_px[1]), "]}");
  }
  return o + (s.loops.empty() ? "]\n}\n" : "\n  ]\n}\n");
}

LoopOptions LoopOptions::from_settings(const Settings& s) {
  LoopOptions o;
  o.enabled = s.get_bool("System.LoopClosing");
  o.consistency = s.get_int("Loop.Consistency");
  o.min_keyframes = s.get_int("Loop.MinKeyFrames");
  o.ransac_iterations = s.get_int("Loop.RansacIterations");
  o.min_inliers = s.get_int("Loop.MinInliers");
  o.min_matches = s.get_int("Loop.MinMatches");
  o.confirm_keyframes = s.get_int("Loop.ConfirmKeyFrames");
  o.covisibility_edges = s.get_int("Loop.CovisibilityEdges");
  o.database = parse_place_index(s.get_string("Loop.Database"));
  if (o.database == PlaceIndex::Lsh && s.get_bool("System.Deterministic"))
    throw Error(
        "Loop.Database: lsh cannot run with System.Deterministic: 1 (FLANN 1.9.2 seeds its LSH "
        "hash tables from std::random_device); use bow");
  o.global_ba = s.get_bool("Loop.GlobalBA");
  o.global_ba_iterations = s.get_int("Loop.GlobalBAIterations");
  o.seed = static_cast<uint32_t>(s.get_real("System.Seed"));  // [0, 2^32 - 1]
  o.validate();
  return o;
}

void LoopOptions::validate() const {
  if (consistency < 1) throw Error("Loop.Consistency must be >= 1");
  if (min_keyframes < 1) throw Error("Loop.MinKeyFrames must be >= 1");
  if (ransac_iterations < 1) throw Error("Loop.RansacIterations must be >= 1");
  if (min_inliers < 3) throw Error("Loop.MinInliers must be >= 3");
  if (min_matches < min_inliers) throw Error("Loop.MinMatches must be >= Loop.MinInliers");
  if (covisibility_edges < 1) throw Error("Loop.CovisibilityEdges must be >= 1");
  if (confirm_keyframes < 1) throw Error("Loop.ConfirmKeyFrames must be >= 1");
  if (pose_graph_iterations < 1) throw Error("loop: pose_graph_iterations must be >= 1");
  if (global_ba_iterations < 1) throw Error("Loop.GlobalBAIterations must be >= 1");
}

namespace {

constexpr double kChi2Reproj = 9.21;  // 2 dof, 99 %

bool good_point(const MapPointPtr& p) {
  return p && !p->is_bad() && p->n_observations() > 0;
}

// Matches of a keyframe's keypoints to loop points, as pose observations.
struct LoopObservations {
  std::vector<PoseObservation> obs;
  std::vector<int> keypoint;
  std::vector<MapPointPtr> point;
  void add(const KeyFrame& kf, int i, const MapPointPtr& p, const Vec3& p_w) {
    PoseObservation o;
    o.p_w = p_w;
    o.uv = Eigen::Vector2d(kf.undistorted()[i].x, kf.undistorted()[i].y);
    o.u_right = kf.u_right(i);
    o.inv_sigma2 = kf.inv_sigma2(i);
    obs.push_back(o);
    keypoint.push_back(i);
    point.push_back(p);
  }
};

// The loop's points: the candidate's and its 10 best covisible keyframes' (under the map's lock).
std::vector<MapPointView> loop_points_of(const KeyFrame& cand) {
  std::vector<const KeyFrame*> group = {&cand};
  for (KeyFrame* g : cand.best_covisibles(10)) group.push_back(g);
  std::vector<MapPointView> out;
  std::set<const MapPoint*> seen;
  for (const KeyFrame* g : group)
    for (const auto& p : g->map_points())
      if (good_point(p) && seen.insert(p.get()).second) out.emplace_back(p);
  return out;
}

// The loop points projected into kf from pose T_cw and matched to its static keypoints (those
// of lo's matches that `inlier` marks are kept and their points not searched again), then kf's
// pose optimised against all its matches: m.points (per keypoint), m.matches (inliers), m.T_cw
// and m.loop_points. False when the optimisation fails.
bool join_loop_points(const KeyFrame& kf, const SE3& T_cw, const std::vector<MapPointView>& loop,
                      const std::vector<uint8_t>& inlier, LoopObservations& lo,
                      LoopCloser::Match& m, std::vector<Vec3>& loop_positions) {
  std::set<const MapPoint*> have;
  std::vector<uint8_t> usable(kf.size(), 0);
  for (size_t i = 0; i < kf.size(); ++i) usable[i] = kf.is_static(i);
  for (size_t j = 0; j < inlier.size(); ++j)
    if (inlier[j]) usable[lo.keypoint[j]] = 0, have.insert(lo.point[j].get());
  m.loop_points.clear();
  for (const MapPointView& p : loop) m.loop_points.push_back(p.point);
  const int n_levels = static_cast<int>(kf.scales().size());
  const double log_scale = n_levels > 1 ? std::log(kf.scales()[1]) : std::log(1.2);
  std::vector<ProjectionQuery> q;
  std::vector<const MapPointView*> qp;
  const Vec3 center = T_cw.inverse().translation();
  PointInView v;
  for (const MapPointView& p : loop) {
    if (have.count(p.point.get()) || p.descriptor.empty()) continue;
    ViewLimits lim;
    lim.min_distance = p.min_distance;
    lim.max_distance = p.max_distance;
    if (!project_for_search(kf, kf.camera(), T_cw, center, p.p_w, lim, v)) continue;
    ProjectionQuery pq;
    pq.uv = cv::Point2f(static_cast<float>(v.uv.x()), static_cast<float>(v.uv.y()));
    pq.level = p.predict_level(v.distance, log_scale, n_levels);
    pq.descriptor = p.descriptor.ptr<uint8_t>();
    pq.radius_scale = 10.0f / 7.0f;
    q.push_back(pq);
    qp.push_back(&p);
  }
  ProjectionMatchOptions po;
  po.max_distance = kOrbThLow;
  po.ratio = 0.75f;
  const ProjectionMatchResult pm =
      match_by_projection(q, kf.grid(), kf.keypoints(), kf.descriptors(), kf.scales(), po, &usable);
  for (size_t j = 0; j < qp.size(); ++j)
    if (pm.keypoint[j] >= 0) lo.add(kf, pm.keypoint[j], qp[j]->point, qp[j]->p_w);
  if (lo.obs.size() < 3) return false;
  const PoseOptimizationResult pr = optimize_pose(T_cw, lo.obs, kf.camera());
  if (!pr.converged || !pr.T_cw.is_finite()) return false;
  m.points.assign(kf.size(), nullptr);
  loop_positions.assign(kf.size(), Vec3::Zero());
  m.matches = 0;
  for (size_t j = 0; j < lo.obs.size(); ++j)
    if (pr.inlier[j]) {
      m.points[lo.keypoint[j]] = lo.point[j];
      loop_positions[lo.keypoint[j]] = lo.obs[j].p_w;
      ++m.matches;
    }
  m.T_cw = pr.T_cw;
  return true;
}

// Squared pixel error of camera point pc at keypoint i of kf, whitened by its level.
double reproj_chi2(const KeyFrame& kf, int i, const Vec3& pc) {
  if (pc.z() <= 0) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d uv = kf.camera().project(pc);
  const double du = uv.x() - kf.undistorted()[i].x, dv = uv.y() - kf.undistorted()[i].y;
  return (du * du + dv * dv) * kf.inv_sigma2(i);
}

// Rigid transform (no scale) mapping b onto a, least squares (Horn / Umeyama).
bool fit_rigid(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const std::vector<int>& idx,
               SE3& T) {
  if (idx.size() < 3) return false;
  Eigen::Matrix3Xd A(3, idx.size()), B(3, idx.size());
  for (size_t k = 0; k < idx.size(); ++k) A.col(k) = a[idx[k]], B.col(k) = b[idx[k]];
  const Eigen::Matrix4d M = Eigen::umeyama(B, A, false);
  if (!M.allFinite()) return false;
  T = SE3::from_matrix(M);
  return T.is_finite();
}

// The loop's correction seen two ways: from the keyframe's pose against the loop's points
// (S_pose = T_new^-1 T_old, the current map's world into the loop's) and from the 3-D pairs of
// the keyframe's own points and the loop points matched at the same keypoints (S_pts, a rigid
// fit). Both move the matched points alike; but where the matches constrain the pose weakly (a
// far, narrow, noisy view: depth says little at 3 m) the pose can put the camera far from where
// the point pairs, seen from all sides, put it, and that camera is what the pose graph then
// moves the map by. Consistent: the two agree at the keyframe's centre within three times the
// pairs' residual RMS after the fit (at least 1 % of their median depth, the depth sensor's
// scale). Fewer than 10 pairs cannot tell and count as inconsistent.
bool correction_consistent(const SE3& T_old, const SE3& T_new, const std::vector<Vec3>& own,
                           const std::vector<uint8_t>& has_own,
                           const std::vector<Vec3>& loop_positions, const LoopCloser::Match& m) {
  std::vector<Vec3> a, b;  // loop (target) and own (source) of each pair
  std::vector<double> depth;
  for (size_t i = 0; i < m.points.size(); ++i) {
    if (!m.points[i] || !has_own[i]) continue;
    a.push_back(loop_positions[i]);
    b.push_back(own[i]);
    depth.push_back((T_old * own[i]).z());
  }
  if (a.size() < 10) return false;
  std::vector<int> all(a.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  SE3 S_pts;
  if (!fit_rigid(a, b, all, S_pts)) return false;
  double ss = 0;
  for (size_t k = 0; k < a.size(); ++k) ss += (S_pts * b[k] - a[k]).squaredNorm();
  const double rms = std::sqrt(ss / static_cast<double>(a.size()));
  const double tolerance = std::max(3 * rms, 0.01 * median_upper(depth));
  const Vec3 centre = T_old.inverse().translation();
  const SE3 S_pose = T_new.inverse() * T_old;
  return (S_pose * centre - S_pts * centre).norm() <= tolerance;
}

// Angle of a rotation (deg).
double angle_deg(const SE3& T) {
  return T.angle() * 180.0 / M_PI;
}

}  // namespace

LoopCloser::LoopCloser(Map& map, const Vocabulary& voc, const LoopOptions& opt)
    : map_(map), voc_(voc), opt_(opt), db_(voc, opt.database) {
  opt_.validate();
  if (voc_.empty()) throw Error("loop closing: the vocabulary is empty");
}

LoopCloser::~LoopCloser() {
  stop();
}

void LoopCloser::insert(const KeyFramePtr& kf) {
  queue_.push(kf);
}

bool LoopCloser::idle() const {
  return queue_.idle();
}

void LoopCloser::process_all() {
  queue_.drain();
}

void LoopCloser::start() {
  if (queue_.running()) return;
  threaded_ = true;
  queue_.start("ms-loop");
}

void LoopCloser::stop() {
  queue_.stop();
  stop_global_ba(false);  // a running adjustment finishes and is merged
}

void LoopCloser::stop_global_ba(bool abort) {
  if (!gba_thread_.joinable()) return;
  if (abort) abort_gba_ = true;
  gba_thread_.join();
  abort_gba_ = false;
}

void LoopCloser::wait_mapper_idle() const {
  while (mapper_idle_ && !mapper_idle_()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

LoopStats LoopCloser::stats() const {
  std::lock_guard<std::mutex> lk(stats_mutex_);
  return stats_;
}

std::vector<std::pair<uint64_t, uint64_t>> LoopCloser::loop_edges() const {
  std::lock_guard<std::mutex> lk(stats_mutex_);
  return loop_edges_;
}

void LoopCloser::set_loop_edges(const std::vector<std::pair<uint64_t, uint64_t>>& e) {
  std::lock_guard<std::mutex> lk(stats_mutex_);
  loop_edges_ = e;
}

std::vector<KeyFramePtr> LoopCloser::relocalization_candidates(const Frame& f, size_t max) const {
  BowVector bow;
  if (db_.kind() == PlaceIndex::Bow) bow = voc_.transform(f.descriptors(), &f.is_static());
  return db_.relocalization_candidates(PlaceQuery{&f.descriptors(), &f.is_static(), &bow}, max);
}

// ---------------------------------------------------------------------------------------------

void LoopCloser::process(const KeyFramePtr& kf) {
  // The keyframe's descriptors and static flags never change: its vector needs no lock.
  const BowVector bow = keyframe_bow(voc_, *kf);
  std::vector<KeyFramePtr> cands;
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    {
      std::lock_guard<std::mutex> slk(stats_mutex_);
      ++stats_.keyframes;
    }
    if (kf->is_bad()) return;
    if (opt_.enabled) cands = detect(kf, bow);
    db_.add(kf, bow);
    db_.purge_bad();  // under the map's lock: culling writes the flags it reads
  }
  // A loop verified by an earlier keyframe: this one confirms it, or it is dropped.
  if (pending_) {
    Match m;
    const bool confirmed = confirm(kf, *pending_, m);
    {
      std::lock_guard<std::mutex> slk(stats_mutex_);
      if (!confirmed) ++stats_.unconfirmed;
    }
    if (confirmed) {
      if (++pending_->confirmations >= opt_.confirm_keyframes) {
        pending_.reset();
        correct(kf, m);
        groups_.clear();
      } else {
        pending_->correction = kf_pose_now(kf).inverse() * m.T_cw;
      }
      return;
    }
    pending_.reset();
  }
  for (const KeyFramePtr& cand : cands) {
    // The points and poses are copied under the map's lock; the verification (matching, RANSAC,
    // pose optimisation, projection search) runs without it.
    Match m;
    bool ok = false;
    VerifyInput in;
    {
      std::lock_guard<std::mutex> lk(map_.mutex());
      ok = !kf->is_bad() && !cand->is_bad();
      if (ok) in = verify_input(kf, cand);
    }
    ok = ok && verify(in, m);
    {
      std::lock_guard<std::mutex> slk(stats_mutex_);
      ++stats_.candidates;
      if (!ok) ++stats_.rejected;
    }
    if (!ok) continue;
    if (opt_.confirm_keyframes <= 1) {
      correct(kf, m);
      groups_.clear();
    } else {
      pending_ = std::make_unique<PendingLoop>(
          PendingLoop{m.loop_kf, in.kf_T_cw.inverse() * m.T_cw, m.ransac_inliers, 1});
    }
    break;
  }
}

SE3 LoopCloser::kf_pose_now(const KeyFramePtr& kf) const {
  std::lock_guard<std::mutex> lk(map_.mutex());
  return kf->T_cw();
}

// Candidates whose covisibility group agrees with those of the previous keyframes.
std::vector<KeyFramePtr> LoopCloser::detect(const KeyFramePtr& kf, const BowVector& bow) {
  if (static_cast<int>(map_.n_keyframes()) < opt_.min_keyframes ||
      (any_loop_ && kf->id() < last_loop_kf_id_ + static_cast<uint64_t>(opt_.min_keyframes))) {
    groups_.clear();
    return {};
  }
  // Places scoring at least as well as the weakest covisible neighbour.
  const std::vector<KeyFramePtr> cands = db_.loop_candidates(*kf, bow);
  std::vector<Group> next;
  std::vector<KeyFramePtr> accepted;
  std::vector<uint8_t> prev_used(groups_.size(), 0);
  for (const KeyFramePtr& c : cands) {
    Group g;
    g.ids.push_back(c->id());
    for (KeyFrame* n : c->best_covisibles(-1)) g.ids.push_back(n->id());
    std::sort(g.ids.begin(), g.ids.end());
    bool consistent_any = false, enough = false;
    for (size_t i = 0; i < groups_.size(); ++i) {
      const auto& pg = groups_[i].ids;
      bool shared = false;
      for (uint64_t id : g.ids)
        if (std::binary_search(pg.begin(), pg.end(), id)) {
          shared = true;
          break;
        }
      if (!shared) continue;
      consistent_any = true;
      const int count = groups_[i].count + 1;
      if (!prev_used[i]) {
        next.push_back({g.ids, count});
        prev_used[i] = 1;
      }
      if (count >= opt_.consistency && !enough) {
        accepted.push_back(c);
        enough = true;
      }
    }
    if (!consistent_any) {
      next.push_back({g.ids, 1});
      if (opt_.consistency <= 1) accepted.push_back(c);
    }
  }
  groups_ = std::move(next);
  return accepted;
}

// ---------------------------------------------------------------------------------------------

LoopCloser::VerifyInput LoopCloser::verify_input(const KeyFramePtr& kf,
                                                 const KeyFramePtr& cand) const {
  VerifyInput in;
  in.kf = kf;
  in.cand = cand;
  in.kf_T_cw = kf->T_cw();
  in.cand_T_cw = cand->T_cw();
  const auto points_of = [](const KeyFrame& k) {
    std::vector<MapPointPtr> pts(k.size());
    for (size_t i = 0; i < k.size(); ++i)
      if (good_point(k.map_point(i))) pts[i] = k.map_point(i);
    return pts;
  };
  in.kf_points = points_of(*kf);
  in.cand_points = points_of(*cand);
  for (const MapPointPtr& p : in.kf_points) in.kf_positions.push_back(p ? p->position() : Vec3());
  for (const MapPointPtr& p : in.cand_points)
    in.cand_positions.push_back(p ? p->position() : Vec3());
  in.loop_points = loop_points_of(*cand);
  return in;
}

bool LoopCloser::verify(const KeyFramePtr& kf, const KeyFramePtr& cand, Match& m) const {
  return verify(verify_input(kf, cand), m);
}

// Works on the copy verify_input() took: the keyframes' features never change.
bool LoopCloser::verify(const VerifyInput& in, Match& m) const {
  const KeyFramePtr& kf = in.kf;
  const KeyFramePtr& cand = in.cand;
  // Descriptor matches between the keyframe's and the candidate's map points.
  std::vector<uint8_t> qmask(kf->size()), tmask(cand->size());
  for (size_t i = 0; i < kf->size(); ++i) qmask[i] = kf->is_static(i) && in.kf_points[i];
  for (size_t i = 0; i < cand->size(); ++i) tmask[i] = in.cand_points[i] != nullptr;
  DescriptorMatchOptions mo;
  mo.ratio = 0.75f;
  const ProjectionMatchResult r =
      match_descriptors(kf->descriptors(), kf->keypoints(), &qmask, cand->descriptors(),
                        cand->keypoints(), &tmask, mo);
  std::vector<int> qi, ti;
  std::vector<Vec3> pa, pb;  // the same point in the keyframe's and the candidate's camera
  for (size_t i = 0; i < kf->size(); ++i) {
    if (r.keypoint[i] < 0) continue;
    if (in.kf_points[i] == in.cand_points[r.keypoint[i]]) continue;
    qi.push_back(static_cast<int>(i));
    ti.push_back(r.keypoint[i]);
    pa.push_back(in.kf_T_cw * in.kf_positions[i]);
    pb.push_back(in.cand_T_cw * in.cand_positions[r.keypoint[i]]);
  }
  const int n = static_cast<int>(qi.size());
  if (n < opt_.min_inliers) return false;

  // RANSAC: T_kc maps candidate-camera points into the keyframe's camera.
  Rng rng = Rng::for_stream(opt_.seed, kf->id() * 1000003ull + cand->id());
  auto inliers_of = [&](const SE3& T, std::vector<int>& inl) {
    inl.clear();
    const SE3 Ti = T.inverse();
    for (int k = 0; k < n; ++k)
      if (reproj_chi2(*kf, qi[k], T * pb[k]) < kChi2Reproj &&
          reproj_chi2(*cand, ti[k], Ti * pa[k]) < kChi2Reproj)
        inl.push_back(k);
  };
  std::vector<int> best, inl;
  SE3 best_T;
  for (int it = 0; it < opt_.ransac_iterations; ++it) {
    std::vector<int> s;
    draw_distinct(rng, n, 3, s);
    SE3 T;
    if (!fit_rigid(pa, pb, s, T)) continue;
    inliers_of(T, inl);
    if (inl.size() > best.size()) best = inl, best_T = T;
    if (static_cast<int>(best.size()) > 0.8 * n) break;
  }
  if (static_cast<int>(best.size()) < opt_.min_inliers) return false;
  SE3 T;
  if (fit_rigid(pa, pb, best, T)) {
    inliers_of(T, inl);
    if (inl.size() >= best.size()) best = inl, best_T = T;
  }
  if (static_cast<int>(best.size()) < opt_.min_inliers) return false;
  m.ransac_inliers = static_cast<int>(best.size());

  // The keyframe's pose against the candidate's points.
  LoopObservations lo;
  for (int k : best) lo.add(*kf, qi[k], in.cand_points[ti[k]], in.cand_positions[ti[k]]);
  const PoseOptimizationResult pr = optimize_pose(best_T * in.cand_T_cw, lo.obs, kf->camera());
  if (!pr.converged || pr.n_inliers < opt_.min_inliers || !pr.T_cw.is_finite()) return false;
  std::vector<Vec3> loop_positions;
  if (!join_loop_points(*kf, pr.T_cw, in.loop_points, pr.inlier, lo, m, loop_positions))
    return false;
  std::vector<uint8_t> has_own(kf->size());
  for (size_t i = 0; i < kf->size(); ++i) has_own[i] = in.kf_points[i] != nullptr;
  if (!correction_consistent(in.kf_T_cw, m.T_cw, in.kf_positions, has_own, loop_positions, m))
    return false;
  if (m.matches < opt_.min_matches) return false;
  m.loop_kf = cand;
  return true;
}

// A loop verified by one keyframe is accepted once the next keyframes find the loop's points
// where the same correction puts them (Loop.ConfirmKeyFrames): their pose, corrected as the
// verifying keyframe's was, is the start of a projection search of the loop's points and a pose
// optimisation that must keep Loop.MinMatches inliers. A transform that fits one keyframe's
// matches by chance (repeated texture, a weak candidate) does not carry to the next keyframe.
bool LoopCloser::confirm(const KeyFramePtr& kf, const PendingLoop& pending, Match& m) const {
  SE3 T_cw;
  std::vector<MapPointView> loop_points;
  std::vector<Vec3> own(kf->size(), Vec3::Zero());
  std::vector<uint8_t> has_own(kf->size(), 0);
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    if (kf->is_bad() || pending.loop_kf->is_bad()) return false;
    T_cw = kf->T_cw();
    loop_points = loop_points_of(*pending.loop_kf);
    for (size_t i = 0; i < kf->size(); ++i)
      if (good_point(kf->map_point(i))) own[i] = kf->map_point(i)->position(), has_own[i] = 1;
  }
  LoopObservations lo;
  std::vector<Vec3> loop_positions;
  if (!join_loop_points(*kf, T_cw * pending.correction, loop_points, {}, lo, m, loop_positions))
    return false;
  if (m.matches < opt_.min_matches) return false;
  if (!correction_consistent(T_cw, m.T_cw, own, has_own, loop_positions, m)) return false;
  m.loop_kf = pending.loop_kf;
  m.ransac_inliers = pending.ransac_inliers;
  return true;
}

// ---------------------------------------------------------------------------------------------

void LoopCloser::correct(const KeyFramePtr& kf, Match& m) {
  stop_global_ba(true);  // the last loop's adjustment is outdated by this one
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    correcting_ = true;  // under the lock: no keyframe is created after this
  }
  // Local mapping finishes what it has (nothing new arrives) and stays idle.
  wait_mapper_idle();

  PoseGraph graph;
  std::vector<KeyFramePtr> nodes;
  LoopEvent ev;
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    if (kf->is_bad() || m.loop_kf->is_bad()) {
      correcting_ = false;
      return;
    }
    kf->update_connections();
    std::vector<KeyFrame*> connected = kf->best_covisibles(-1);
    connected.insert(connected.begin(), kf.get());
    std::set<const KeyFrame*> in_connected(connected.begin(), connected.end());
    std::map<uint64_t, SE3> before;  // uncorrected poses of the connected keyframes
    std::map<uint64_t, std::set<uint64_t>> old_neighbours;
    for (KeyFrame* c : connected) {
      before[c->id()] = c->T_cw();
      for (KeyFrame* n : c->best_covisibles(-1)) old_neighbours[c->id()].insert(n->id());
    }
    const SE3 T_kf_wc_old = kf->T_wc();
    ev.correction_m = (m.T_cw.inverse().translation() - kf->center()).norm();
    ev.correction_deg = angle_deg(m.T_cw * T_kf_wc_old);
    // Move the connected keyframes and their points with the keyframe's correction.
    std::set<const MapPoint*> moved;
    for (KeyFrame* c : connected) {
      const SE3 T_new = c->T_cw() * T_kf_wc_old * m.T_cw;
      const SE3 T_old = c->T_cw();
      for (const auto& p : c->map_points()) {
        if (!good_point(p) || !moved.insert(p.get()).second) continue;
        p->set_position(T_new.inverse() * (T_old * p->position()));
      }
      c->set_pose(T_new);
    }
    // Fuse: the loop's points replace the keyframe's own at the matched keypoints.
    std::set<MapPoint*> touched;
    for (size_t i = 0; i < m.points.size(); ++i) {
      const MapPointPtr& L = m.points[i];
      if (!L || L->is_bad()) continue;
      const MapPointPtr P = kf->map_point(i);
      if (P == L) continue;
      if (P && !P->is_bad()) {
        P->replace_with(L);
      } else if (!L->observed_by(kf.get())) {
        kf->set_map_point(i, L);
        L->add_observation(kf.get(), static_cast<int>(i));
      }
      touched.insert(L.get());
    }
    // ... and in the neighbours, found by projection from their corrected poses.
    const int n_levels = static_cast<int>(kf->scales().size());
    const double log_scale = n_levels > 1 ? std::log(kf->scales()[1]) : std::log(1.2);
    for (KeyFrame* c : connected) {
      if (c == kf.get() || c->is_bad()) continue;
      std::vector<ProjectionQuery> q;
      std::vector<MapPointPtr> qp;
      const SE3 T_cw = c->T_cw();
      const Vec3 center = T_cw.inverse().translation();
      PointInView v;
      for (const auto& p : m.loop_points) {
        if (!good_point(p) || p->observed_by(c)) continue;
        ViewLimits lim;
        lim.min_distance = p->min_distance();
        lim.max_distance = p->max_distance();
        if (!project_for_search(*c, c->camera(), T_cw, center, p->position(), lim, v)) continue;
        ProjectionQuery pq;
        pq.uv = cv::Point2f(static_cast<float>(v.uv.x()), static_cast<float>(v.uv.y()));
        pq.level = p->predict_level(v.distance, log_scale, n_levels);
        pq.descriptor = p->descriptor().ptr<uint8_t>();
        pq.radius_scale = 4.0f / 7.0f;
        q.push_back(pq);
        qp.push_back(p);
      }
      std::vector<uint8_t> usable(c->size());
      for (size_t i = 0; i < c->size(); ++i) usable[i] = c->is_static(i);
      ProjectionMatchOptions po;
      po.max_distance = kOrbThLow;
      po.ratio = 0.8f;
      po.check_orientation = false;
      const ProjectionMatchResult pm = match_by_projection(
          q, c->grid(), c->keypoints(), c->descriptors(), c->scales(), po, &usable);
      for (size_t j = 0; j < qp.size(); ++j) {
        const int k = pm.keypoint[j];
        if (k < 0) continue;
        const MapPointPtr& L = qp[j];
        if (L->is_bad() || L->observed_by(c)) continue;
        const MapPointPtr P = c->map_point(k);
        if (P == L) continue;
        if (P && !P->is_bad()) {
          P->replace_with(L);
        } else {
          c->set_map_point(k, L);
          L->add_observation(c, k);
        }
        touched.insert(L.get());
      }
    }
    for (const auto& p : m.loop_points)
      if (touched.count(p.get()) && !p->is_bad()) {
        p->compute_distinctive_descriptor();
        p->update_normal_and_depth();
      }
    map_.purge_bad_points();
    // New links between the corrected area and the loop.
    std::vector<std::pair<KeyFrame*, KeyFrame*>> new_links;
    for (KeyFrame* c : connected) {
      if (c->is_bad()) continue;
      c->update_connections();
      for (KeyFrame* n : c->best_covisibles(-1))
        if (!in_connected.count(n) && !old_neighbours[c->id()].count(n->id()))
          new_links.push_back({c, n});
    }
    new_links.push_back({kf.get(), m.loop_kf.get()});
    {
      std::lock_guard<std::mutex> slk(stats_mutex_);
      loop_edges_.push_back({kf->id(), m.loop_kf->id()});
    }

    // The essential graph.
    std::map<uint64_t, int> index;
    for (const auto& [id, k] : map_.keyframes()) {
      if (k->is_bad()) continue;
      index[id] = static_cast<int>(nodes.size());
      nodes.push_back(k);
      graph.nodes.push_back({k->T_cw(), k.get() == m.loop_kf.get()});
    }
    auto measured = [&](const KeyFrame* k) {
      auto it = before.find(k->id());
      return it != before.end() ? it->second : k->T_cw();
    };
    std::set<std::pair<int, int>> have;
    auto add_edge = [&](int i, int j, const SE3& T_ij) {
      if (i == j || !have.insert({std::min(i, j), std::max(i, j)}).second) return;
      graph.edges.push_back({i, j, T_ij, 1.0});
    };
    for (const auto& [a, b] : new_links) {
      auto ia = index.find(a->id()), ib = index.find(b->id());
      if (ia == index.end() || ib == index.end()) continue;
      add_edge(ia->second, ib->second, a->T_cw() * b->T_wc());  // corrected poses
    }
    std::vector<std::pair<uint64_t, uint64_t>> loops;
    {
      std::lock_guard<std::mutex> slk(stats_mutex_);
      loops = loop_edges_;
    }
    for (const auto& [a, b] : loops) {
      auto ia = index.find(a), ib = index.find(b);
      if (ia == index.end() || ib == index.end()) continue;
      add_edge(ia->second, ib->second, nodes[ia->second]->T_cw() * nodes[ib->second]->T_wc());
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      KeyFrame* k = nodes[i].get();
      const SE3 Ti = measured(k);
      if (KeyFrame* p = k->parent()) {
        auto ip = index.find(p->id());
        if (ip != index.end())
          add_edge(static_cast<int>(i), ip->second, Ti * measured(p).inverse());
      }
      for (KeyFrame* n : k->covisibles_with_weight(opt_.covisibility_edges)) {
        auto in = index.find(n->id());
        if (in == index.end() || n->id() > k->id()) continue;
        add_edge(static_cast<int>(i), in->second, Ti * measured(n).inverse());
      }
    }
    ev.kf_id = kf->id();
    ev.kf_frame_id = kf->frame_id();
    ev.loop_kf_id = m.loop_kf->id();
    ev.loop_frame_id = m.loop_kf->frame_id();
    ev.timestamp = kf->timestamp();
    ev.ransac_inliers = m.ransac_inliers;
    ev.matches = m.matches;
  }

  // Solved without the map's lock: tracking goes on against the map as it is.
  std::vector<SE3> initial;
  for (const auto& n : graph.nodes) initial.push_back(n.T_cw);
  PoseGraphOptions go;
  go.max_iterations = opt_.pose_graph_iterations;
  const PoseGraphResult gr = optimize_pose_graph(graph, go);
  ev.pose_graph_initial_cost = gr.initial_cost;
  ev.pose_graph_final_cost = gr.final_cost;

  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    if (gr.usable) {
      std::map<const KeyFrame*, size_t> idx;
      for (size_t i = 0; i < nodes.size(); ++i) idx[nodes[i].get()] = i;
      // Points follow their reference keyframe's correction.
      for (const auto& [id, p] : map_.points()) {
        if (!good_point(p)) continue;
        auto it = idx.find(p->reference());
        if (it == idx.end()) continue;
        const size_t i = it->second;
        p->set_position(graph.nodes[i].T_cw.inverse() * (initial[i] * p->position()));
      }
      for (size_t i = 0; i < nodes.size(); ++i)
        if (!nodes[i]->is_bad()) nodes[i]->set_pose(graph.nodes[i].T_cw);
      for (const auto& [id, p] : map_.points())
        if (good_point(p)) p->update_normal_and_depth();
    }
    last_loop_kf_id_ = kf->id();
    any_loop_ = true;
    correcting_ = false;
  }
  size_t loop_index;
  {
    std::lock_guard<std::mutex> slk(stats_mutex_);
    loop_index = stats_.loops.size();
    stats_.loops.push_back(ev);
  }
  if (!opt_.global_ba || !gr.usable) return;
  if (threaded_) {
    gba_thread_ = std::thread([this, loop_index] {
      pthread_setname_np(pthread_self(), "ms-gba");
      global_bundle_adjustment(loop_index);
    });
  } else {
    global_bundle_adjustment(loop_index);
  }
}

// ---------------------------------------------------------------------------------------------

void LoopCloser::global_bundle_adjustment(size_t loop_index) {
  BundleProblem prob;
  std::vector<KeyFramePtr> kfs;
  std::vector<MapPointPtr> pts;
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    std::map<uint64_t, int> pose_index;
    for (const auto& [id, k] : map_.keyframes()) {
      if (k->is_bad()) continue;
      if (kfs.empty()) prob.camera = k->camera();
      pose_index[id] = static_cast<int>(kfs.size());
      // The first keyframe holds the gauge (the map's origin), as the root does.
      prob.poses.push_back({k->T_cw(), kfs.empty() || k->is_root()});
      kfs.push_back(k);
    }
    for (const auto& [id, p] : map_.points()) {
      if (!good_point(p)) continue;
      const int j = static_cast<int>(pts.size());
      bool any = false;
      for (const auto& [kid, o] : p->observations()) {
        auto it = pose_index.find(kid);
        if (it == pose_index.end()) continue;
        const KeyFrame* k = o.first;
        BundleProblem::Observation ob;
        ob.pose = it->second;
        ob.point = j;
        ob.uv = Eigen::Vector2d(k->undistorted()[o.second].x, k->undistorted()[o.second].y);
        ob.u_right = k->u_right(o.second);
        ob.inv_sigma2 = k->inv_sigma2(o.second);
        prob.observations.push_back(ob);
        any = true;
      }
      if (!any) continue;
      pts.push_back(p);
      prob.points.push_back(p->position());
    }
  }
  if (std::none_of(prob.poses.begin(), prob.poses.end(), [](const auto& p) { return !p.fixed; }))
    return;
  BundleOptions bo;
  bo.robust_iterations = opt_.global_ba_iterations;
  bo.refine_iterations = opt_.global_ba_iterations;
  bo.abort = &abort_gba_;
  // Solved without the map's lock: tracking and local mapping go on.
  const BundleResult r = bundle_adjust(prob, bo);
  if (!r.aborted) {
    // Merged with keyframe insertion stopped and local mapping idle, so that no local
    // adjustment started from the old state writes over it.
    {
      std::lock_guard<std::mutex> lk(map_.mutex());
      correcting_ = true;
    }
    wait_mapper_idle();
    std::lock_guard<std::mutex> lk(map_.mutex());
    // Keyframe -> (pose now, adjusted pose); keyframes created meanwhile follow their parent.
    std::map<KeyFrame*, std::pair<SE3, SE3>> moved;
    for (size_t k = 0; k < kfs.size(); ++k)
      if (!kfs[k]->is_bad()) moved[kfs[k].get()] = {kfs[k]->T_cw(), prob.poses[k].T_cw};
    for (bool progress = true; progress;) {
      progress = false;
      for (const auto& [id, k] : map_.keyframes()) {
        if (k->is_bad() || moved.count(k.get())) continue;
        KeyFrame* parent = k->parent();
        auto it = parent ? moved.find(parent) : moved.end();
        if (it == moved.end()) continue;
        const SE3 T_c_p = k->T_cw() * it->second.first.inverse();
        moved[k.get()] = {k->T_cw(), T_c_p * it->second.second};
        progress = true;
      }
    }
    std::set<const MapPoint*> adjusted;
    for (size_t j = 0; j < pts.size(); ++j)
      if (!pts[j]->is_bad()) {
        pts[j]->set_position(prob.points[j]);
        adjusted.insert(pts[j].get());
      }
    for (const auto& [id, p] : map_.points()) {
      if (!good_point(p) || adjusted.count(p.get())) continue;
      auto it = moved.find(p->reference());
      if (it == moved.end()) continue;
      p->set_position(it->second.second.inverse() * (it->second.first * p->position()));
    }
    for (const auto& [k, poses] : moved) k->set_pose(poses.second);
    for (const auto& [id, p] : map_.points())
      if (good_point(p)) p->update_normal_and_depth();
    correcting_ = false;
  }
  std::lock_guard<std::mutex> slk(stats_mutex_);
  if (loop_index >= stats_.loops.size()) return;
  LoopEvent& e = stats_.loops[loop_index];
  e.global_ba = !r.aborted;
  e.global_ba_aborted = r.aborted;
  e.global_ba_keyframes = kfs.size();
  e.global_ba_points = pts.size();
  e.global_ba_rmse_px[0] = r.initial_rmse_px;
  e.global_ba_rmse_px[1] = r.final_rmse_px;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/mapping/local_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include <Eigen/SVD>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/feature/matcher.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/map/point_projection.h"
#include "motionslam/optim/pose_optimizer.h"

namespace motionslam {

LocalMapperOptions LocalMapperOptions::from_settings(const Settings& s) {
  LocalMapperOptions o;
  o.covisible_keyframes = s.get_int("Mapping.CovisibleKeyFrames");
  o.local_ba = s.get_bool("Mapping.LocalBundleAdjustment");
  o.keyframe_culling = s.get_bool("Mapping.KeyFrameCulling");
  o.redundant_ratio = s.get_real("Mapping.RedundantRatio");
  o.cost.speed = s.get_real("Mapping.ModelSpeed");
  o.validate();
  return o;
}

void LocalMapperOptions::validate() const {
  if (covisible_keyframes < 1) throw Error("Mapping.CovisibleKeyFrames must be >= 1");
  if (!(redundant_ratio > 0 && redundant_ratio <= 1))
    throw Error("Mapping.RedundantRatio must be in (0, 1]");
  ba.validate();
  cost.validate();
}

void MappingCostModel::validate() const {
  if (!(speed > 0) || !std::isfinite(speed)) throw Error("Mapping.ModelSpeed must be > 0");
  if (!(base_ms >= 0 && triangulation_ns_per_pair >= 0 && fusion_us_per_point >= 0 &&
        ba_us_per_observation >= 0))
    throw Error("mapping cost model: every price must be >= 0");
}

namespace {

constexpr double kChi2Mono = 5.991, kChi2Stereo = 7.815;

// Whitened squared reprojection error of world point p at keypoint i of kf at pose T_cw (optim's
// measure).
double reprojection_chi2(const KeyFrame& kf, const SE3& T_cw, size_t i, const Vec3& p_w) {
  PoseObservation o;
  o.p_w = p_w;
  o.uv = Eigen::Vector2d(kf.undistorted()[i].x, kf.undistorted()[i].y);
  o.u_right = kf.u_right(i);
  o.inv_sigma2 = kf.inv_sigma2(i);
  return observation_chi2(T_cw, o, kf.camera());
}

double chi2_threshold(const KeyFrame& kf, size_t i) {
  return kf.u_right(i) >= 0 ? kChi2Stereo : kChi2Mono;
}

// Linear (DLT) triangulation of normalised image rays x1, x2 (z = 1) under T1, T2 (T_cw).
bool triangulate_rays(const Vec3& x1, const Vec3& x2, const SE3& T1, const SE3& T2, Vec3& out) {
  const Eigen::Matrix<double, 3, 4> P1 = T1.matrix().topRows<3>(), P2 = T2.matrix().topRows<3>();
  Eigen::Matrix4d A;
  A.row(0) = x1.x() * P1.row(2) - P1.row(0);
  A.row(1) = x1.y() * P1.row(2) - P1.row(1);
  A.row(2) = x2.x() * P2.row(2) - P2.row(0);
  A.row(3) = x2.y() * P2.row(2) - P2.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X(3)) < 1e-12) return false;
  out = X.head<3>() / X(3);
  return out.allFinite();
}

}  // namespace

LocalMapper::LocalMapper(Map& map, const LocalMapperOptions& opt) : map_(map), opt_(opt) {
  opt_.validate();
}

LocalMapper::~LocalMapper() {
  stop();
}

void LocalMapper::insert(const KeyFramePtr& kf) {
  if (modelled_) {
    arrivals_.push_back({kf, kf->timestamp()});
    idle_ = false;
    return;
  }
  queue_.push(kf);
  abort_ba_ = true;
}

void LocalMapper::use_modelled_clock() {
  if (queue_.running())
    throw Error("local mapping: the modelled clock is for runs without a thread");
  modelled_ = true;
}

size_t LocalMapper::queued() const {
  return modelled_ ? arrivals_.size() : queue_.size();
}

LocalMapperStats LocalMapper::stats() const {
  std::lock_guard<std::mutex> lk(stats_mutex_);
  return stats_;
}

TimingStats LocalMapper::timings() const {
  std::lock_guard<std::mutex> lk(stats_mutex_);
  return timings_;
}

std::vector<MappingStep> LocalMapper::steps() const {
  std::lock_guard<std::mutex> lk(stats_mutex_);
  return steps_;
}

// The modelled clock: the next arrival becomes the job under way, starting when mapping is free
// and the keyframe has arrived; false when nothing has arrived or it would start after
// `latest_start_s`.
bool LocalMapper::start_next_arrival(double latest_start_s) {
  if (arrivals_.empty()) return false;
  const double start = std::max(free_at_s_, arrivals_.front().second);
  if (start > latest_start_s) return false;
  const KeyFramePtr kf = arrivals_.front().first;
  const double arrival = arrivals_.front().second;
  arrivals_.pop_front();
  current_ = std::make_unique<Job>(begin(kf));
  current_->step.arrival_s = arrival;
  current_->step.start_s = start;
  return true;
}

void LocalMapper::process_all() {
  if (modelled_) {
    // Now, whatever the clock: the one under way as its arrivals so far decide, then the rest.
    for (;;) {
      if (!current_ && !start_next_arrival(std::numeric_limits<double>::infinity())) break;
      const Schedule sch = schedule(*current_);
      finish(*current_, &sch);
      free_at_s_ = sch.end_s;
      current_.reset();
    }
    idle_ = true;
    return;
  }
  queue_.drain();
}

void LocalMapper::start() {
  queue_.start("ms-mapping");
}

void LocalMapper::stop() {
  queue_.stop();
}

// Every step that reads much of the map copies what it needs under the map's lock, works without
// it, and takes the lock again only to write its result (re-checking what may have changed), so
// that tracking never waits for triangulation, fusion or bundle adjustment; the keyframes'
// features (keypoints, descriptors, depths, static flags) never change and need no lock.
void LocalMapper::process(const KeyFramePtr& kf) {
  Job job = begin(kf);
  finish(job, nullptr);
}

LocalMapper::Job LocalMapper::begin(const KeyFramePtr& kf) {
  Job job;
  job.kf = kf;
  job.step.kf_id = kf->id();
  job.step.frame_id = kf->frame_id();
  std::lock_guard<std::mutex> lk(map_.mutex());
  process_new_keyframe(kf);
  cull_recent_points(kf);
  job.tri = triangulation_job(kf);
  MappingWork& w = job.step.work;
  for (const auto& n : job.tri.neighbours)
    w.triangulation_pairs += job.tri.first.free.size() * n.free.size();
  w.fusion_points = count_fusion_points(kf);
  w.ba_observations = opt_.local_ba ? count_ba_observations(kf) : 0;
  job.step.neighbours = job.tri.neighbours.size();
  const MappingCostModel& c = opt_.cost;
  job.base_ms = c.base_ms / c.speed;
  job.tri_ms =
      1e-6 * c.triangulation_ns_per_pair * static_cast<double>(w.triangulation_pairs) / c.speed;
  job.fuse_ms = 1e-3 * c.fusion_us_per_point * static_cast<double>(w.fusion_points) / c.speed;
  job.ba_ms = 1e-3 * c.ba_us_per_observation * static_cast<double>(w.ba_observations) / c.speed;
  return job;
}

// Modelled clock: whether the next keyframe has arrived by frame time t.
bool LocalMapper::arrived_by(double t) const {
  return !arrivals_.empty() && arrivals_.front().second <= t;
}

// Modelled clock: what a threaded mapper would do with this keyframe given the arrivals known so
// far, and when it would be done. It checks for a waiting keyframe before each neighbour of the
// triangulation (stopping once it has points), before fusion and before BA (skipping them), and
// its BA stops after the iteration in which one arrives.
LocalMapper::Schedule LocalMapper::schedule(const Job& job) const {
  Schedule sch;
  const double ms = 1e-3;
  double t = job.step.start_s + job.base_ms * ms;
  const size_t n = job.tri.neighbours.size();
  sch.neighbours = n;
  for (size_t k = 1; k < n; ++k)
    if (arrived_by(t + job.tri_ms * ms * static_cast<double>(k) / static_cast<double>(n))) {
      sch.neighbours = k;
      break;
    }
  t += n > 0 ? job.tri_ms * ms * static_cast<double>(sch.neighbours) / static_cast<double>(n) : 0;
  sch.end_s = t;
  if (arrived_by(t)) return sch;
  sch.fuse = true;
  t += job.fuse_ms * ms;
  sch.end_s = t;
  if (!opt_.local_ba || arrived_by(t) || job.step.work.ba_observations == 0) return sch;
  sch.ba = true;
  const int iterations = opt_.ba.robust_iterations + opt_.ba.refine_iterations;
  const double per_iteration = job.ba_ms * ms / iterations;
  for (int k = 1; k < iterations; ++k)
    if (arrived_by(t + per_iteration * k)) {
      sch.ba_iterations = k;
      break;
    }
  sch.end_s = t + per_iteration * (sch.ba_iterations < 0 ? iterations : sch.ba_iterations);
  return sch;
}

void LocalMapper::finish(Job& job, const Schedule* modelled) {
  Stopwatch total;
  const KeyFramePtr& kf = job.kf;
  MappingStep& st = job.step;
  // Threaded (and in-order) runs ask the queue; the modelled clock its schedule.
  const auto waiting = [&] { return queued() > 0; };
  Stopwatch sw;
  const std::vector<NewPoint> fresh = triangulate(job.tri, [&](size_t done, bool found) {
    return modelled ? done < modelled->neighbours : !(waiting() && found);
  });
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    add_new_points(job.tri, fresh);
  }
  st.triangulation_ms = sw.elapsed_ms();
  st.neighbours_triangulated = modelled ? modelled->neighbours : st.neighbours;
  if (modelled ? modelled->fuse : !waiting()) {
    st.fused = true;
    sw.restart();
    FusionJob fj;
    {
      std::lock_guard<std::mutex> lk(map_.mutex());
      fj = fusion_job(kf);
    }
    const FusionPlan plan = plan_fusion(fj);
    {
      std::lock_guard<std::mutex> lk(map_.mutex());
      apply_fusion(kf, fj, plan);
    }
    st.fusion_ms = sw.elapsed_ms();
    if (modelled ? modelled->ba : opt_.local_ba && !waiting()) {
      sw.restart();
      st.ba_iterations =
          local_bundle_adjustment(kf, modelled ? modelled->ba_iterations : -1, &st.ba_aborted);
      st.adjusted = st.ba_iterations > 0;
      st.ba_ms = sw.elapsed_ms();
    }
    if (opt_.keyframe_culling) {
      std::lock_guard<std::mutex> lk(map_.mutex());
      cull_keyframes(kf);
    }
  }
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    map_.purge_bad_points();
  }
  st.total_ms = total.elapsed_ms();
  if (modelled) {
    // The priced steps, not the measured ones.
    const double n = static_cast<double>(std::max<size_t>(st.neighbours, 1));
    st.triangulation_ms = job.tri_ms * static_cast<double>(modelled->neighbours) / n;
    st.fusion_ms = modelled->fuse ? job.fuse_ms : 0;
    st.ba_ms = 0;
    if (modelled->ba) {
      const int iterations = opt_.ba.robust_iterations + opt_.ba.refine_iterations;
      st.ba_ms = job.ba_ms *
                 (modelled->ba_iterations < 0 ? 1.0 : double(modelled->ba_iterations) / iterations);
    }
    st.total_ms = 1e3 * (modelled->end_s - st.start_s);
    st.end_s = modelled->end_s;
  }
  {
    std::lock_guard<std::mutex> lk(stats_mutex_);
    ++stats_.keyframes;
    timings_.add(st.total_ms);
    steps_.push_back(st);
  }
  if (on_processed_) on_processed_(kf);
}

void LocalMapper::advance(double t) {
  if (!modelled_) return;
  for (;;) {
    if (!current_ && !start_next_arrival(t)) break;
    const Schedule sch = schedule(*current_);
    if (sch.end_s > t) break;  // still working at t
    finish(*current_, &sch);
    free_at_s_ = sch.end_s;
    current_.reset();
  }
  idle_ = !current_ && arrivals_.empty() && free_at_s_ <= t;
}

// The tracker handed over the keyframe with its matches: they become observations (points it
// created itself already have theirs, and are watched as young points).
void LocalMapper::process_new_keyframe(const KeyFramePtr& kf) {
  for (size_t i = 0; i < kf->size(); ++i) {
    const MapPointPtr p = kf->map_point(i);
    if (!p) continue;
    if (p->is_bad()) {
      kf->erase_map_point(i);
      continue;
    }
    if (!p->observed_by(kf.get())) {
      if (p->n_observations() == 0) {  // a point culled meanwhile and left with nothing
        kf->erase_map_point(i);
        continue;
      }
      p->add_observation(kf.get(), static_cast<int>(i));
      p->update_normal_and_depth();
      p->compute_distinctive_descriptor();
    } else if (p->first_kf_id() == kf->id()) {
      recent_.push_back(p);
    }
  }
  kf->update_connections();
  if (!map_.keyframe(kf->id())) map_.add_keyframe(kf);
}

void LocalMapper::cull_recent_points(const KeyFramePtr& kf) {
  size_t culled = 0;
  std::vector<MapPointPtr> keep;
  for (const auto& p : recent_) {
    if (p->is_bad()) continue;
    const uint64_t age = kf->id() - p->first_kf_id();
    if (p->found_ratio() < 0.25f || (age >= 2 && p->weighted_observations() <= 3)) {
      p->set_bad();
      ++culled;
    } else if (age < 3) {
      keep.push_back(p);
    }
  }
  recent_.swap(keep);
  std::lock_guard<std::mutex> lk(stats_mutex_);
  stats_.points_culled += culled;
}

// New points from keypoints of kf and of each covisible keyframe that no point explains yet:
// descriptor matches that satisfy the epipolar constraint, triangulated (or taken from depth
// when depth gives more parallax), checked for positive depth, reprojection error and scale.
// triangulation_job() copies the poses and free keypoints under the map's lock, triangulate()
// works on the copy without it, add_new_points() makes the points under the lock again.
LocalMapper::TriangulationJob LocalMapper::triangulation_job(const KeyFramePtr& kf) const {
  const auto free_of = [](const KeyFrame& k) {
    std::vector<int> f;
    for (size_t i = 0; i < k.size(); ++i)
      if (!k.map_point(i) && k.is_static(i)) f.push_back(static_cast<int>(i));
    return f;
  };
  TriangulationJob job;
  job.first = {kf, kf->T_cw(), free_of(*kf)};
  for (KeyFrame* n : kf->best_covisibles(opt_.covisible_keyframes))
    if (!n->is_bad()) job.neighbours.push_back({n->shared_from_this(), n->T_cw(), free_of(*n)});
  return job;
}

std::vector<LocalMapper::NewPoint> LocalMapper::triangulate(
    const TriangulationJob& job, const std::function<bool(size_t, bool)>& more) const {
  const KeyFrame& kf = *job.first.kf;
  const SE3& T1 = job.first.T_cw;
  const SE3 T1_wc = T1.inverse();
  const PinholeRgbd& cam = kf.camera();
  const Vec3 c1 = T1_wc.translation();
  const auto& scales = kf.scales();
  const double ratio_factor = 1.5 * (scales.size() > 1 ? scales[1] : 1.2);
  Mat3 K;
  K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
  const Mat3 Kinv = K.inverse();
  const auto unproject_world = [&](const KeyFrame& k, const SE3& T_wc, size_t i) {
    return T_wc * cam.unproject(k.undistorted()[i].x, k.undistorted()[i].y, k.depth(i));
  };
  std::vector<NewPoint> out;
  std::vector<uint8_t> taken1(kf.size(), 0);  // keypoints of kf given a point already
  for (size_t nb = 0; nb < job.neighbours.size(); ++nb) {
    if (!more(nb, !out.empty())) break;  // keep up with the tracker
    const KeyFrame& kf2 = *job.neighbours[nb].kf;
    const SE3& T2 = job.neighbours[nb].T_cw;
    const SE3 T2_wc = T2.inverse();
    const Vec3 c2 = T2_wc.translation();
    if ((c2 - c1).norm() < cam.baseline_m()) continue;
    // Fundamental matrix F12 (x1^T F12 x2 = 0) from the relative pose.
    const SE3 T12 = T1 * T2_wc;
    const Mat3 E = skew(T12.translation()) * T12.rotation_matrix();
    const Mat3 F = K.transpose().inverse() * E * Kinv;

    std::vector<int> free1;
    for (int i : job.first.free)
      if (!taken1[i]) free1.push_back(i);
    const std::vector<int>& free2 = job.neighbours[nb].free;
    // Best epipolar-consistent match of each free keypoint of kf; a kf2 keypoint is taken once.
    std::map<int, std::pair<int, int>> taken2;  // j -> (i, distance)
    std::vector<int> match1(kf.size(), -1);
    for (int i : free1) {
      const uint8_t* d1 = kf.descriptors().ptr<uint8_t>(i);
      const Vec3 x1(kf.undistorted()[i].x, kf.undistorted()[i].y, 1.0);
      const Eigen::RowVector3d l = x1.transpose() * F;  // line in image 2: l . x2 = 0
      const double ln = l.head<2>().squaredNorm();
      if (ln <= 0) continue;
      int best = kOrbThLow + 1, best_j = -1;
      for (int j : free2) {
        const int d = OrbExtractor::distance(d1, kf2.descriptors().ptr<uint8_t>(j));
        if (d >= best) continue;
        const Vec3 x2(kf2.undistorted()[j].x, kf2.undistorted()[j].y, 1.0);
        const double dist2 = std::pow(l.dot(x2), 2) / ln;
        const double s = scales[kf2.keypoints()[j].octave];
        if (dist2 >= 3.84 * s * s) continue;
        best = d, best_j = j;
      }
      if (best_j < 0) continue;
      auto it = taken2.find(best_j);
      if (it != taken2.end()) {
        if (it->second.second <= best) continue;
        match1[it->second.first] = -1;
      }
      taken2[best_j] = {i, best};
      match1[i] = best_j;
    }
    // Rotation consistency of the pairs.
    std::vector<std::vector<int>> hist(30);
    for (int i : free1)
      if (match1[i] >= 0)
        hist[rotation_bin(kf.keypoints()[i].angle, kf2.keypoints()[match1[i]].angle, 30)].push_back(
            i);
    const auto top = dominant_rotation_bins(hist);
    for (int b = 0; b < 30; ++b)
      if (b != top[0] && b != top[1] && b != top[2])
        for (int i : hist[b]) match1[i] = -1;

    for (int i : free1) {
      const int j = match1[i];
      if (j < 0) continue;
      const cv::Point2f u1 = kf.undistorted()[i], u2 = kf2.undistorted()[j];
      const Vec3 xn1 = Kinv * Vec3(u1.x, u1.y, 1), xn2 = Kinv * Vec3(u2.x, u2.y, 1);
      const Vec3 ray1 = T1_wc.rotation_matrix() * xn1;
      const Vec3 ray2 = T2_wc.rotation_matrix() * xn2;
      const double cos_rays = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
      const bool depth1 = kf.depth(i) > 0, depth2 = kf2.depth(j) > 0;
      const double b = cam.baseline_m();
      const double cos_st1 = depth1 ? std::cos(2 * std::atan2(b / 2, kf.depth(i))) : 2.0;
      const double cos_st2 = depth2 ? std::cos(2 * std::atan2(b / 2, kf2.depth(j))) : 2.0;
      const double cos_st = std::min(cos_st1, cos_st2);
      Vec3 p;
      if (cos_rays < cos_st && cos_rays > 0 && (depth1 || depth2 || cos_rays < 0.9998)) {
        if (!triangulate_rays(xn1, xn2, T1, T2, p)) continue;
      } else if (depth1 && cos_st1 < cos_st2) {
        p = unproject_world(kf, T1_wc, i);
      } else if (depth2 && cos_st2 < cos_st1) {
        p = unproject_world(kf2, T2_wc, j);
      } else {
        continue;
      }
      if ((T1 * p).z() <= 0 || (T2 * p).z() <= 0) continue;
      if (reprojection_chi2(kf, T1, i, p) > chi2_threshold(kf, i)) continue;
      if (reprojection_chi2(kf2, T2, j, p) > chi2_threshold(kf2, j)) continue;
      const double dist1 = (p - c1).norm(), dist2 = (p - c2).norm();
      if (dist1 == 0 || dist2 == 0) continue;
      const double ratio_dist = dist2 / dist1;
      const double ratio_octave =
          scales[kf.keypoints()[i].octave] / scales[kf2.keypoints()[j].octave];
      if (ratio_dist * ratio_factor < ratio_octave || ratio_dist > ratio_octave * ratio_factor)
        continue;
      out.push_back({nb, i, j, p});
      taken1[i] = 1;
    }
  }
  return out;
}

void LocalMapper::add_new_points(const TriangulationJob& job, const std::vector<NewPoint>& fresh) {
  const KeyFramePtr& kf = job.first.kf;
  size_t created = 0;
  for (const NewPoint& np : fresh) {
    KeyFrame* kf2 = job.neighbours[np.neighbour].kf.get();
    // Tracking and loop closing never give these keyframes points meanwhile; culling may drop one.
    if (kf->is_bad() || kf2->is_bad() || kf->map_point(np.i) || kf2->map_point(np.j)) continue;
    auto mp = std::make_shared<MapPoint>(map_.new_point_id(), np.p_w, kf->id(), kf->frame_id());
    mp->add_observation(kf.get(), np.i);
    mp->add_observation(kf2, np.j);
    kf->set_map_point(np.i, mp);
    kf2->set_map_point(np.j, mp);
    mp->compute_distinctive_descriptor();
    mp->update_normal_and_depth();
    map_.add_point(mp);
    recent_.push_back(mp);
    ++created;
  }
  std::lock_guard<std::mutex> lk(stats_mutex_);
  stats_.points_created += created;
}

// Fusion: the keyframe's points are projected into its neighbours (and their best neighbours),
// and their points into it; a point is merged with the keypoint it matches there: a point
// already at that keypoint is fused (the one with fewer observations gives way), otherwise the
// point gains an observation. fusion_job() copies the poses and points under the map's lock,
// plan_fusion() searches without it, apply_fusion() merges under the lock again (skipping
// whatever changed meanwhile).
// The keyframes fusion works with: its best covisible keyframes, then theirs (five each).
std::vector<KeyFrame*> LocalMapper::fusion_targets(const KeyFramePtr& kf) const {
  std::vector<KeyFrame*> targets;
  const auto add = [&](KeyFrame* k) {
    if (k->is_bad() || k == kf.get() ||
        std::find(targets.begin(), targets.end(), k) != targets.end())
      return;
    targets.push_back(k);
  };
  for (KeyFrame* n : kf->best_covisibles(opt_.covisible_keyframes)) add(n);
  const size_t first_ring = targets.size();
  for (size_t t = 0; t < first_ring; ++t)
    for (KeyFrame* n2 : targets[t]->best_covisibles(5)) add(n2);
  return targets;
}

size_t LocalMapper::count_fusion_points(const KeyFramePtr& kf) const {
  const auto count = [](const KeyFrame& k) {
    size_t n = 0;
    for (const auto& p : k.map_points()) n += p && !p->is_bad();
    return n;
  };
  const std::vector<KeyFrame*> targets = fusion_targets(kf);
  size_t n = count(*kf) * targets.size();
  for (KeyFrame* t : targets) n += count(*t);
  return n;
}

// Observations of the points of the local BA window (the keyframe and its covisible ones).
size_t LocalMapper::count_ba_observations(const KeyFramePtr& kf) const {
  std::vector<KeyFrame*> window = kf->best_covisibles(-1);
  window.push_back(kf.get());
  std::vector<const MapPoint*> pts;
  for (KeyFrame* k : window)
    if (!k->is_bad())
      for (const auto& p : k->map_points())
        if (p && !p->is_bad()) pts.push_back(p.get());
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  size_t n = 0;
  for (const MapPoint* p : pts) n += static_cast<size_t>(p->n_observations());
  return n;
}

LocalMapper::FusionJob LocalMapper::fusion_job(const KeyFramePtr& kf) const {
  FusionJob job;
  const uint64_t tag = kf->id();
  const std::vector<KeyFrame*> targets = fusion_targets(kf);
  job.kf = kf;
  job.T_cw = kf->T_cw();
  for (KeyFrame* t : targets) job.targets.push_back({t->shared_from_this(), t->T_cw(), {}});
  for (const auto& p : kf->map_points()) {
    if (!p || p->is_bad() || p->descriptor().empty()) continue;
    const size_t k = job.own.size();
    job.own.emplace_back(p);
    for (FusionJob::Target& t : job.targets)
      if (!p->observed_by(t.kf.get())) t.own_unseen.push_back(static_cast<int>(k));
    p->fuse_kf_id = tag;
  }
  for (KeyFrame* t : targets)
    for (const auto& p : t->map_points())
      if (p && !p->is_bad() && p->fuse_kf_id != tag) {
        p->fuse_kf_id = tag;
        if (!p->observed_by(kf.get()) && !p->descriptor().empty()) job.candidates.emplace_back(p);
      }
  return job;
}

namespace {

// The keypoint of `target` (at pose T_cw) that the point matches in a projection search, or -1:
// in front, inside the image, within its distance range and seen within 60 deg of its mean
// viewing direction; keypoints at the predicted level or one finer, within 3 px x the level's
// scale, that fit the projection (chi-square, with the virtual right coordinate) and are
// static; the smallest descriptor distance below ORB's strict threshold.
int fusion_keypoint(const KeyFrame& target, const SE3& T_cw, const MapPointView& v) {
  const PinholeRgbd& cam = target.camera();
  const auto& scales = target.scales();
  const int n_levels = static_cast<int>(scales.size());
  const double log_scale = n_levels > 1 ? std::log(scales[1]) : std::log(1.2);
  ViewLimits lim;
  lim.min_distance = v.min_distance;
  lim.max_distance = v.max_distance;
  lim.normal = &v.normal;
  PointInView in;
  if (!project_for_search(target, cam, T_cw, T_cw.inverse().translation(), v.p_w, lim, in))
    return -1;
  const Eigen::Vector2d& uv = in.uv;
  const double ur = uv.x() - cam.bf / in.p_c.z();
  const int level = v.predict_level(in.distance, log_scale, n_levels);
  const float radius = static_cast<float>(3.0 * scales[level]);
  int best = kOrbThLow + 1, best_k = -1;
  for (int k : target.in_area(static_cast<float>(uv.x()), static_cast<float>(uv.y()), radius)) {
    const int kl = target.keypoints()[k].octave;
    if (kl < level - 1 || kl > level) continue;
    const cv::Point2f& ku = target.undistorted()[k];
    double e2 = (uv.x() - ku.x) * (uv.x() - ku.x) + (uv.y() - ku.y) * (uv.y() - ku.y);
    if (target.u_right(k) >= 0) e2 += (ur - target.u_right(k)) * (ur - target.u_right(k));
    if (e2 * target.inv_sigma2(k) > chi2_threshold(target, k)) continue;
    const int d =
        OrbExtractor::distance(v.descriptor.ptr<uint8_t>(), target.descriptors().ptr<uint8_t>(k));
    if (d < best) best = d, best_k = k;
  }
  if (best_k < 0 || !target.is_static(best_k)) return -1;
  return best_k;
}

}  // namespace

LocalMapper::FusionPlan LocalMapper::plan_fusion(const FusionJob& job) const {
  FusionPlan plan;
  plan.into_targets.resize(job.targets.size());
  for (size_t t = 0; t < job.targets.size(); ++t) {
    const FusionJob::Target& tg = job.targets[t];
    for (int k : tg.own_unseen) {
      const int kp = fusion_keypoint(*tg.kf, tg.T_cw, job.own[k]);
      if (kp >= 0) plan.into_targets[t].push_back({k, kp});
    }
  }
  for (size_t c = 0; c < job.candidates.size(); ++c) {
    const int kp = fusion_keypoint(*job.kf, job.T_cw, job.candidates[c]);
    if (kp >= 0) plan.into_kf.push_back({static_cast<int>(c), kp});
  }
  return plan;
}

// Merges point p into keypoint k of target (see fusion_job()); returns whether a point was fused.
bool LocalMapper::merge(KeyFrame* target, const MapPointPtr& p, int k) {
  if (!p || p->is_bad() || target->is_bad() || p->observed_by(target)) return false;
  const MapPointPtr there = target->map_point(k);
  if (there && !there->is_bad()) {
    if (there.get() == p.get()) return false;
    if (there->n_observations() > p->n_observations())
      p->replace_with(there);
    else
      there->replace_with(p);
    return true;
  }
  p->add_observation(target, k);
  target->set_map_point(k, p);
  return false;
}

void LocalMapper::apply_fusion(const KeyFramePtr& kf, const FusionJob& job,
                               const FusionPlan& plan) {
  int fused = 0;
  for (size_t t = 0; t < job.targets.size(); ++t)
    for (const auto& [k, kp] : plan.into_targets[t])
      fused += merge(job.targets[t].kf.get(), job.own[k].point, kp);
  for (const auto& [c, kp] : plan.into_kf) fused += merge(kf.get(), job.candidates[c].point, kp);
  for (const auto& p : kf->map_points())
    if (p && !p->is_bad()) {
      p->compute_distinctive_descriptor();
      p->update_normal_and_depth();
    }
  kf->update_connections();
  std::lock_guard<std::mutex> lk(stats_mutex_);
  stats_.points_fused += static_cast<size_t>(fused);
}

// Local BA: kf and its covisible keyframes move, the other keyframes that see their points stay
// fixed. The problem is copied out under the map lock, solved without it, and written back.
int LocalMapper::local_bundle_adjustment(const KeyFramePtr& kf, int max_iterations, bool* aborted) {
  BundleProblem prob;
  std::vector<KeyFramePtr> kfs;
  std::vector<MapPointPtr> pts;
  std::vector<std::pair<KeyFrame*, int>> obs_of;  // per observation: keyframe and keypoint
  {
    std::lock_guard<std::mutex> lk(map_.mutex());
    if (kf->is_bad()) return 0;
    const uint64_t tag = kf->id();
    std::map<uint64_t, int> pose_index;
    auto add_pose = [&](KeyFrame* k, bool fixed) {
      pose_index[k->id()] = static_cast<int>(kfs.size());
      kfs.push_back(k->shared_from_this());
      prob.poses.push_back({k->T_cw(), fixed || k->is_root()});
    };
    kf->ba_local_for_kf = tag;
    add_pose(kf.get(), false);
    for (KeyFrame* n : kf->best_covisibles(-1))
      if (!n->is_bad() && n->ba_local_for_kf != tag) {
        n->ba_local_for_kf = tag;
        add_pose(n, false);
      }
    const size_t n_local = kfs.size();
    for (size_t k = 0; k < n_local; ++k)
      for (const auto& p : kfs[k]->map_points())
        if (p && !p->is_bad() && p->ba_kf_id != tag) {
          p->ba_kf_id = tag;
          pts.push_back(p);
        }
    prob.camera = kf->camera();
    for (size_t j = 0; j < pts.size(); ++j) {
      prob.points.push_back(pts[j]->position());
      for (const auto& [id, o] : pts[j]->observations()) {
        KeyFrame* k = o.first;
        if (k->is_bad()) continue;
        auto it = pose_index.find(id);
        if (it == pose_index.end()) {
          add_pose(k, true);
          it = pose_index.find(id);
        }
        BundleProblem::Observation ob;
        ob.pose = it->second;
        ob.point = static_cast<int>(j);
        ob.uv = Eigen::Vector2d(k->undistorted()[o.second].x, k->undistorted()[o.second].y);
        ob.u_right = k->u_right(o.second);
        ob.inv_sigma2 = k->inv_sigma2(o.second);
        prob.observations.push_back(ob);
        obs_of.push_back({k, o.second});
      }
    }
  }
  // Nothing to move when every pose is fixed (e.g. only the root).
  if (std::none_of(prob.poses.begin(), prob.poses.end(), [](const auto& p) { return !p.fixed; }))
    return 0;
  BundleOptions bo = opt_.ba;
  if (modelled_)
    bo.max_iterations = max_iterations;
  else
    bo.abort = &abort_ba_;
  const BundleResult r = bundle_adjust(prob, bo);
  *aborted = r.aborted;

  std::lock_guard<std::mutex> lk(map_.mutex());
  size_t removed = 0;
  for (size_t i = 0; i < prob.observations.size(); ++i) {
    if (r.inlier[i]) continue;
    KeyFrame* k = obs_of[i].first;
    const MapPointPtr& p = pts[prob.observations[i].point];
    if (k->is_bad() || p->is_bad() || k->map_point(obs_of[i].second) != p) continue;
    k->erase_map_point(obs_of[i].second);
    p->erase_observation(k);
    ++removed;
  }
  for (size_t k = 0; k < kfs.size(); ++k)
    if (!prob.poses[k].fixed && !kfs[k]->is_bad()) kfs[k]->set_pose(prob.poses[k].T_cw);
  for (size_t j = 0; j < pts.size(); ++j)
    if (!pts[j]->is_bad()) {
      pts[j]->set_position(prob.points[j]);
      pts[j]->update_normal_and_depth();
    }
  std::lock_guard<std::mutex> slk(stats_mutex_);
  ++stats_.ba_runs;
  stats_.ba_aborted += r.aborted;
  stats_.ba_outliers_removed += removed;
  return std::max(1, r.iterations);
}

// A covisible keyframe is redundant when at least redundant_ratio of its close points are seen
// by three other keyframes at the same or a finer scale.
void LocalMapper::cull_keyframes(const KeyFramePtr& kf) {
  size_t culled = 0;
  for (KeyFrame* k : kf->best_covisibles(-1)) {
    if (k->is_bad() || k->is_root() || k->not_erase) continue;
    int valid = 0, redundant = 0;
    for (size_t i = 0; i < k->size(); ++i) {
      const MapPointPtr& p = k->map_point(i);
      if (!p || p->is_bad()) continue;
      if (!(k->depth(i) > 0 && k->is_close(i))) continue;
      ++valid;
      if (p->weighted_observations() <= 3) continue;
      const int level = k->keypoints()[i].octave;
      int seen = 0;
      for (const auto& [id, o] : p->observations()) {
        if (o.first == k) continue;
        if (o.first->keypoints()[o.second].octave <= level + 1 && ++seen >= 3) break;
      }
      if (seen >= 3) ++redundant;
    }
    if (valid > 0 && redundant > opt_.redundant_ratio * valid && k->set_bad()) {
      map_.erase_keyframe(k->id());
      ++culled;
    }
  }
  std::lock_guard<std::mutex> lk(stats_mutex_);
  stats_.keyframes_culled += culled;
}

}  // namespace motionslam

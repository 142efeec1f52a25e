// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "moving_foreground.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Cholesky>

#include "image_depth_clusters.h"
#include "motionslam/core/stats.h"

namespace motionslam::tracking_detail {
namespace {

double median_of(std::vector<double> v) {
  return v.empty() ? 0 : median_upper(v);
}

// The q-quantile (0..1) of a non-empty set, by rank floor(q (n - 1)).
double percentile(std::vector<double> v, double q) {
  return select_rank(v, quantile_rank(v.size(), q));
}

// A surface that recedes across the image (the floor ahead, a wall seen at a slant): the depth
// plane z = a + b u + c v fitted to the group spans more than `max_range_m` (a quarter of its
// median depth) between its 10th and 90th percentile; the floor groups of a forward-moving camera
// span 0.6-1.1 m at 1.9 m, the face of the Fig. 3 box 0.1-0.16 m at 1.25 m. Such a group is
// structure, not an object in front of the scene, and a camera moving along it makes it misfit a
// pose from the rest of the scene alone.
bool receding(const std::vector<int>& g, const std::vector<cv::Point2f>& uv,
              const std::vector<float>& z, double max_range_m) {
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atz = Eigen::Vector3d::Zero();
  for (int a : g) {
    const Eigen::Vector3d r(1.0, uv[a].x, uv[a].y);
    AtA += r * r.transpose();
    Atz += r * z[a];
  }
  const Eigen::Vector3d c = AtA.ldlt().solve(Atz);
  if (!c.allFinite()) return false;
  std::vector<double> fitted;
  fitted.reserve(g.size());
  for (int a : g) fitted.push_back(c[0] + c[1] * uv[a].x + c[2] * uv[a].y);
  std::sort(fitted.begin(), fitted.end());
  const size_t lo = fitted.size() / 10, hi = fitted.size() - 1 - fitted.size() / 10;
  return fitted[hi] - fitted[lo] > max_range_m;
}
}  // namespace

void MovingForeground::flag(Frame& f, size_t i, uint64_t group) {
  kp[i] = 1;
  MapPointPtr& p = f.map_points()[i];
  if (is_real(p)) {
    moving_[p->id()] = MovingPoint{group, 0};
  } else if (p) {
    p.reset();
    f.outlier()[i] = 0;
  }
}

// The moving-foreground test (see MovingClusterOptions): a compact group of inliers in front of
// the scene that the rest of the scene, on its own, says has moved.

bool MovingForeground::test(Frame& f, const std::function<void(Frame&)>& reoptimize) {
  const MovingClusterOptions& mo = mo_;
  // Inliers with depth: real map points and the last frame's temporary ones (these follow a
  // moving object as readily as real ones do, so they belong to its group).
  std::vector<int> in;
  std::vector<cv::Point2f> uv;
  std::vector<float> z;
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!p || p->is_bad() || f.outlier()[i] || !(f.depth(i) > 0)) continue;
    in.push_back(static_cast<int>(i));
    uv.push_back(f.undistorted()[i]);
    z.push_back(f.depth(i));
  }
  const int n = static_cast<int>(in.size());
  if (n < 3 * mo.min_points) return false;
  const int min_group = std::max(mo.min_points, static_cast<int>(std::ceil(mo.min_fraction * n)));
  const auto groups =
      image_depth_clusters(uv, z, mo.link_radius * static_cast<float>(cam_.width), mo.depth_step);
  // Candidates: big enough, in front of the rest; the two largest are tested (ties: the first).
  // A group on a receding surface is tested only where fewer than two others are, and then only
  // by its part that the rest's pose does not explain (below).
  std::vector<const std::vector<int>*> cands, receding_cands;
  for (const auto& g : groups) {
    const int size = static_cast<int>(g.size());
    if (size < min_group || n - size < 2 * mo.min_points) continue;
    std::vector<uint8_t> member(n, 0);
    std::vector<double> zg, zr;
    for (int a : g) member[a] = 1, zg.push_back(z[a]);
    for (int a = 0; a < n; ++a)
      if (!member[a]) zr.push_back(z[a]);
    if (median_of(zg) > mo.foreground_ratio * median_of(zr)) continue;
    (receding(g, uv, z, 0.25 * median_of(zg)) ? receding_cands : cands).push_back(&g);
  }
  const auto by_size = [](const auto* a, const auto* b) { return a->size() > b->size(); };
  std::stable_sort(cands.begin(), cands.end(), by_size);
  std::stable_sort(receding_cands.begin(), receding_cands.end(), by_size);
  if (cands.size() > 2) cands.resize(2);
  const size_t plain = cands.size();
  for (const auto* g : receding_cands)
    if (cands.size() < 2) cands.push_back(g);

  const SE3 A = f.T_cw();
  for (size_t c = 0; c < cands.size(); ++c) {
    // A receding group (a box on the table in front of it, linked to the table by depth) is
    // judged by its core: the members the rest's pose misfits beyond the rest's own spread. The
    // core must itself be a group of its own size and not on the receding surface; the surface
    // stays static. (A floor ahead of a camera moving forward misfits as a whole and stays
    // receding.)
    const bool whole = c < plain;
    std::vector<int> core_members;
    const std::vector<int>* group = cands[c];
    // The rest: every other match to a real, unflagged map point (outliers of A too); not the
    // temporary points, which carry the last frame's pose, right or wrong.
    std::vector<uint8_t> in_group(f.size(), 0);
    std::vector<PoseObservation> rest, grp;
    const auto split = [&](const std::vector<int>& members) {
      std::fill(in_group.begin(), in_group.end(), 0);
      for (int a : members) in_group[in[a]] = 1;
      rest.clear();
      grp.clear();
      for (size_t i = 0; i < f.size(); ++i) {
        const MapPointPtr& p = f.map_points()[i];
        if (in_group[i])
          grp.push_back(observation_of(f, i));
        else if (is_real(p) && !is_moving(p))
          rest.push_back(observation_of(f, i));
      }
    };
    split(*group);
    PoseOptimizationResult B = optimize_pose(A, rest, cam_, pose_);
    if (!B.converged || !B.T_cw.is_finite()) continue;
    if (!whole) {
      // Misfit beyond the rest's own spread under B: MisfitChi2, and MisfitRatio x the rest's
      // median chi-square (a moving camera's rest is noisier than a still one's).
      std::vector<double> rest_chi2;
      for (size_t j = 0; j < rest.size(); ++j)
        if (B.inlier[j]) rest_chi2.push_back(B.chi2[j]);
      const double core_chi2 = std::max(mo.misfit_chi2, mo.misfit_ratio * median_of(rest_chi2));
      for (int a : *group)
        if (observation_chi2(B.T_cw, observation_of(f, in[a]), cam_) >= core_chi2)
          core_members.push_back(a);
      if (static_cast<int>(core_members.size()) < min_group) continue;
      std::vector<double> zc;
      for (int a : core_members) zc.push_back(z[a]);
      if (receding(core_members, uv, z, 0.25 * median_of(zc))) continue;
      // The rest gains the static part of the group; its pose is fitted again with it.
      split(core_members);
      B = optimize_pose(A, rest, cam_, pose_);
      if (!B.converged || !B.T_cw.is_finite()) continue;
    }
    int rest_fit_A = 0;
    std::vector<double> rest_B;
    for (size_t j = 0; j < rest.size(); ++j) {
      const double chi2 = observation_chi2(A, rest[j], cam_);
      rest_fit_A += chi2 < (rest[j].u_right >= 0 ? pose_.chi2_stereo : pose_.chi2_mono);
      if (B.inlier[j]) rest_B.push_back(B.chi2[j]);
    }
    std::vector<double> grp_A, grp_B;
    for (const PoseObservation& o : grp) {
      grp_A.push_back(observation_chi2(A, o, cam_));
      grp_B.push_back(observation_chi2(B.T_cw, o, cam_));
    }
    const double misfit = median_of(grp_B);
    const double own = std::max(median_of(grp_A), median_of(rest_B));
    // The rest's pose must also carry more evidence than the group it accuses: where the group
    // holds most of the matches, one frame cannot tell which of the two moved (a drifted map
    // disagrees with itself as a moving object does), and the majority stays the scene.
    if (misfit < mo.misfit_chi2 || misfit < mo.misfit_ratio * own ||
        B.n_inliers < 0.95 * rest_fit_A || B.n_inliers <= static_cast<int>(grp.size()))
      continue;

    // Moving: flag the group's real points, drop its temporary ones, take the rest's pose.
    const uint64_t gid = next_group_++;
    groups_[gid] = f.id();
    for (size_t i = 0; i < f.size(); ++i)
      if (in_group[i]) flag(f, i, gid);
    f.set_pose(B.T_cw);
    reoptimize(f);
    return true;
  }
  return false;
}

// Before the final pose: where the moving object is in this frame. Two regions, each the box of
// a set of keypoints (widened by half the linking radius) at that set's depths: the keypoints
// matched to the newest group's points, and the keypoints that were on a moving object in the
// last frame (the object has moved on since, and its old points no longer match where it is
// now). Real matches there join the newest group, temporary ones are dropped, and the other
// keypoints there are marked, so that neither new map points nor the next frame's temporary
// points are made on the moving object.
void MovingForeground::extend(Frame& f, const Frame* last) {
  if (moving_.empty() || groups_.empty()) return;
  const MovingClusterOptions& mo = mo_;
  const uint64_t newest = groups_.rbegin()->first;
  struct Region {
    std::vector<double> u, v, z;
    void add(const cv::Point2f& k, float depth) {
      u.push_back(k.x), v.push_back(k.y), z.push_back(depth);
    }
  };
  Region now, before;
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!is_moving(p)) continue;
    kp[i] = 1;
    if (f.depth(i) > 0 && moving_.at(p->id()).group == newest)
      now.add(f.undistorted()[i], f.depth(i));
  }
  if (last && last_kp.size() == last->size())
    for (size_t i = 0; i < last->size(); ++i)
      if (last_kp[i] && last->depth(i) > 0) before.add(last->undistorted()[i], last->depth(i));
  // The box spans the 5th to 95th percentile (a few stray keypoints do not widen it), the
  // depths the median +- the larger of the depth step and half the 10-90 % spread (at most a
  // quarter of the median: never the background behind).
  const double margin = 0.5 * mo.link_radius * static_cast<double>(cam_.width);
  for (const Region* r : {&now, &before}) {
    if (static_cast<int>(r->z.size()) < mo.min_points / 3) continue;
    const double zm = percentile(r->z, 0.5);
    const double dz =
        std::max(mo.depth_step * zm,
                 std::min(0.25 * zm, 0.5 * (percentile(r->z, 0.9) - percentile(r->z, 0.1))));
    const double u0 = percentile(r->u, 0.05) - margin, u1 = percentile(r->u, 0.95) + margin;
    const double v0 = percentile(r->v, 0.05) - margin, v1 = percentile(r->v, 0.95) + margin;
    for (size_t i = 0; i < f.size(); ++i) {
      if (kp[i] || !(std::abs(f.depth(i) - zm) <= dz)) continue;
      const cv::Point2f& k = f.undistorted()[i];
      if (k.x < u0 || k.x > u1 || k.y < v0 || k.y > v1) continue;
      flag(f, i, newest);
    }
  }
}

// After the final pose: a flagged point that fits the camera's pose (its chi-square below the
// test's misfit level) for release_frames frames in a row is freed; groups none of whose points
// was seen moving for a long time are forgotten.
void MovingForeground::release(Frame& f, const std::function<void(int)>& freed) {
  if (moving_.empty()) return;
  const MovingClusterOptions& mo = mo_;
  std::vector<double> inlier_chi2;
  std::vector<std::pair<size_t, double>> flagged;
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!p || p->is_bad()) continue;
    const double chi2 = observation_chi2(f.T_cw(), observation_of(f, i), cam_);
    if (is_moving(p))
      flagged.push_back({i, chi2});
    else if (!f.outlier()[i])
      inlier_chi2.push_back(chi2);
  }
  const double level = std::max(mo.misfit_chi2, mo.misfit_ratio * median_of(inlier_chi2));
  for (const auto& [i, chi2] : flagged) {
    const uint64_t id = f.map_points()[i]->id();
    MovingPoint& m = moving_.at(id);
    if (chi2 >= level) {
      m.fits = 0;
      groups_[m.group] = f.id();
      ++matches;
    } else if (++m.fits >= mo.release_frames) {
      moving_.erase(id);
      kp[i] = 0;
      f.outlier()[i] = 0;  // an inlier again from this frame on
      freed(static_cast<int>(i));
    } else {
      ++matches;
    }
  }
  std::set<uint64_t> forgotten;
  for (const auto& [g, last_misfit] : groups_)
    if (f.id() > last_misfit + 10 * static_cast<uint64_t>(max_frames_)) forgotten.insert(g);
  if (forgotten.empty()) return;
  for (auto it = moving_.begin(); it != moving_.end();)
    it = forgotten.count(it->second.group) ? moving_.erase(it) : std::next(it);
  for (uint64_t g : forgotten) groups_.erase(g);
}

}  // namespace motionslam::tracking_detail

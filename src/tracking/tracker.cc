// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/tracking/tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

#include <opencv2/calib3d.hpp>

#include "image_depth_clusters.h"
#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/timing.h"
#include "motionslam/feature/matcher.h"

namespace motionslam {

const char* to_string(TrackingState s) {
  switch (s) {
    case TrackingState::NotInitialized:
      return "not_initialized";
    case TrackingState::Ok:
      return "ok";
    case TrackingState::Relocalized:
      return "relocalized";
    case TrackingState::Lost:
      return "lost";
  }
  return "?";
}

TrackerOptions TrackerOptions::from_settings(const Settings& s) {
  TrackerOptions o;
  o.min_init_points = s.get_int("Tracking.MinInitPoints");
  o.min_inliers = s.get_int("Tracking.MinInliers");
  o.min_inliers_after_reloc = s.get_int("Tracking.MinInliersAfterReloc");
  o.max_local_keyframes = s.get_int("Tracking.LocalKeyFrames");
  o.max_frames = s.get_int("Tracking.MaxFramesBetweenKeyFrames");
  if (o.max_frames == 0)
    o.max_frames = std::max(1, static_cast<int>(std::lround(s.get_real("Camera.fps"))));
  o.ref_ratio = s.get_real("Tracking.RefRatio");
  o.ref_ratio_idle = s.get_real("Tracking.RefRatioIdle");
  o.close_points_per_keyframe = s.get_int("Tracking.ClosePointsPerKeyFrame");
  o.vo_points = s.get_int("Tracking.VisualOdometryPoints");
  o.seed = static_cast<uint32_t>(s.get_real("System.Seed"));  // [0, 2^32 - 1]
  o.moving.enabled = s.get_bool("Tracking.MovingCluster.Enabled");
  o.moving.min_fraction = s.get_real("Tracking.MovingCluster.MinFraction");
  o.moving.foreground_ratio = s.get_real("Tracking.MovingCluster.ForegroundRatio");
  o.moving.misfit_chi2 = s.get_real("Tracking.MovingCluster.MisfitChi2");
  o.moving.misfit_ratio = s.get_real("Tracking.MovingCluster.MisfitRatio");
  o.validate();
  return o;
}

void TrackerOptions::validate() const {
  if (min_init_points < 10) throw Error("Tracking.MinInitPoints must be >= 10");
  if (min_inliers < 6 || min_inliers_after_reloc < min_inliers)
    throw Error("Tracking.MinInliers must be >= 6 and <= Tracking.MinInliersAfterReloc");
  if (max_local_keyframes < 1) throw Error("Tracking.LocalKeyFrames must be >= 1");
  if (max_frames < 1 || min_frames < 0 || min_frames > max_frames)
    throw Error("Tracking.MaxFramesBetweenKeyFrames must be >= 1 (and >= the minimum)");
  if (!(ref_ratio > 0 && ref_ratio <= 1) || !(ref_ratio_idle > 0 && ref_ratio_idle <= 1))
    throw Error("Tracking.RefRatio and Tracking.RefRatioIdle must be in (0, 1]");
  if (close_points_per_keyframe < 0 || vo_points < 0)
    throw Error("Tracking.ClosePointsPerKeyFrame and Tracking.VisualOdometryPoints must be >= 0");
  pose.validate();
  moving.validate();
}

void MovingClusterOptions::validate() const {
  if (!(link_radius > 0 && link_radius <= 1) || !(depth_step >= 0 && depth_step < 1))
    throw Error("Tracking.MovingCluster: link radius must be in (0, 1], depth step in [0, 1)");
  if (!(min_fraction > 0 && min_fraction <= 1) || min_points < 6)
    throw Error("Tracking.MovingCluster.MinFraction must be in (0, 1] (and min points >= 6)");
  if (!(foreground_ratio > 0 && foreground_ratio <= 1))
    throw Error("Tracking.MovingCluster.ForegroundRatio must be in (0, 1]");
  if (!(misfit_chi2 > 0) || !(misfit_ratio >= 1))
    throw Error("Tracking.MovingCluster.MisfitChi2 must be > 0 and MisfitRatio >= 1");
  if (release_frames < 1) throw Error("Tracking.MovingCluster: release frames must be >= 1");
}

namespace {

// RANSAC over OpenCV's EPnP on 5-point samples drawn from `rng` (cv::solvePnPRansac draws from
// a fixed seed of its own), then EPnP on all inliers of the best model, as cv::solvePnPRansac
// does. A point is an inlier when it reprojects within `threshold_px`. False when no model
// has 6 or more inliers.
bool pnp_ransac(const std::vector<cv::Point3f>& obj, const std::vector<cv::Point2f>& img,
                const PinholeRgbd& cam, int max_draws, double threshold_px, double confidence,
                Rng& rng, cv::Mat& rvec, cv::Mat& tvec, std::vector<int>& inliers) {
  constexpr int kSample = 5;
  const int n = static_cast<int>(obj.size());
  if (n < kSample + 1) return false;
  const cv::Mat K = cam.K();
  const auto inliers_of = [&](const cv::Mat& r, const cv::Mat& t, std::vector<int>& out) {
    out.clear();
    cv::Matx33d R;
    cv::Rodrigues(r, R);
    const cv::Vec3d tv(t.at<double>(0), t.at<double>(1), t.at<double>(2));
    for (int k = 0; k < n; ++k) {
      const cv::Vec3d X = R * cv::Vec3d(obj[k].x, obj[k].y, obj[k].z) + tv;
      if (!(X[2] > 1e-6)) continue;
      const Eigen::Vector2d q = cam.project(Vec3(X[0], X[1], X[2]));
      if ((q - Eigen::Vector2d(img[k].x, img[k].y)).squaredNorm() <= threshold_px * threshold_px)
        out.push_back(k);
    }
  };
  std::vector<int> s, inl, best;
  std::vector<cv::Point3f> so(kSample);
  std::vector<cv::Point2f> si(kSample);
  cv::Mat best_r, best_t;
  for (int draw = 0, draws = max_draws; draw < draws; ++draw) {
    draw_distinct(rng, n, kSample, s);
    for (int k = 0; k < kSample; ++k) so[k] = obj[s[k]], si[k] = img[s[k]];
    cv::Mat r, t;
    try {
      if (!cv::solvePnP(so, si, K, cv::noArray(), r, t, false, cv::SOLVEPNP_EPNP)) continue;
    } catch (const cv::Exception&) {
      continue;
    }
    inliers_of(r, t, inl);
    if (inl.size() > best.size()) {
      best = inl, best_r = r.clone(), best_t = t.clone();
      draws =
          std::min(draws, ransac_draws(confidence, double(best.size()) / n, kSample, max_draws));
    }
  }
  if (best.size() < kSample + 1) return false;
  std::vector<cv::Point3f> bo;
  std::vector<cv::Point2f> bi;
  for (int k : best) bo.push_back(obj[k]), bi.push_back(img[k]);
  cv::Mat r, t;
  try {
    if (cv::solvePnP(bo, bi, K, cv::noArray(), r, t, false, cv::SOLVEPNP_EPNP)) {
      inliers_of(r, t, inl);
      if (inl.size() >= best.size()) best = inl, best_r = r, best_t = t;
    }
  } catch (const cv::Exception&) {
  }
  rvec = best_r, tvec = best_t, inliers = best;
  return true;
}

constexpr int kMotionModelMinMatches = 20;
constexpr int kMinMapMatches = 10;
constexpr int kReferenceMinMatches = 15;
constexpr int kRelocMinCandidateMatches = 15;

// Keypoints that may take part in tracking: static (filters) and not matched yet.
std::vector<uint8_t> usable_mask(const Frame& f) {
  std::vector<uint8_t> m(f.size());
  for (size_t i = 0; i < f.size(); ++i) m[i] = f.is_static()[i] && !f.map_points()[i];
  return m;
}

bool is_real(const MapPointPtr& p) {
  return p && !p->is_bad() && p->n_observations() > 0;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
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

// The q-quantile (0..1) of a non-empty set, by rank floor(q (n - 1)).
double percentile(std::vector<double> v, double q) {
  const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

PoseObservation observation_of(const Frame& f, size_t i) {
  PoseObservation o;
  o.p_w = f.map_points()[i]->position();
  o.uv = Eigen::Vector2d(f.undistorted()[i].x, f.undistorted()[i].y);
  o.u_right = f.u_right(i);
  o.inv_sigma2 = f.inv_sigma2(i);
  return o;
}

// Keypoints of a keyframe that have a map point to match against.
std::vector<uint8_t> with_points(const KeyFrame& kf) {
  std::vector<uint8_t> m(kf.size());
  for (size_t i = 0; i < kf.size(); ++i) m[i] = is_real(kf.map_point(i));
  return m;
}

}  // namespace

struct Tracker::Impl {
  Impl(Map& m, const PinholeRgbd& c, const std::vector<double>& s, const TrackerOptions& o)
      : map(m), cam(c), scales(s), opt(o) {
    n_levels = static_cast<int>(scales.size());
    log_scale = n_levels > 1 ? std::log(scales[1]) : std::log(1.2);
  }

  Map& map;
  PinholeRgbd cam;
  std::vector<double> scales;
  int n_levels = 1;
  double log_scale = 0;
  TrackerOptions opt;

  std::shared_ptr<Frame> last;
  KeyFramePtr last_reference;  // reference keyframe of the last frame
  SE3 last_T_c_ref;            // last frame's pose relative to it (follows BA corrections)
  bool last_is_keyframe = false;
  SE3 velocity;  // T_cur_last
  bool has_velocity = false;
  KeyFramePtr reference;  // current reference keyframe
  uint64_t last_kf_frame_id = 0;
  uint64_t last_reloc_frame_id = 0;
  bool ever_relocalized = false;
  std::vector<KeyFrame*> local_kfs;
  std::vector<MapPointPtr> local_points;
  int inliers = 0;
  std::function<std::vector<KeyFramePtr>(const Frame&)> reloc_candidates;
  // The last tracked frame (relocalisation's motion guess once lost): its pose relative to its
  // reference keyframe (follows corrections), the velocity then, its id.
  bool have_good = false;
  uint64_t good_frame_id = 0;
  KeyFramePtr good_reference;
  SE3 good_T_c_ref, good_velocity;
  bool good_has_velocity = false;

  // Rejections collected over the stages of one frame (keypoint -> record).
  std::map<int, OutlierMatch> rot_out, pos_out;

  // The moving-foreground test: map points flagged moving (by id: the group of the detection, and
  // for how many frames in a row the point has fitted the camera's pose), the groups (the last
  // frame one of their points misfitted), and per keypoint of the current and the last frame
  // whether it is on something moving (no map or temporary points are made there).
  struct MovingPoint {
    uint64_t group = 0;
    int fits = 0;  // frames in a row it fitted the camera's pose
  };
  std::unordered_map<uint64_t, MovingPoint> moving;  // map point id
  std::map<uint64_t, uint64_t> moving_groups;        // group id -> last frame a point misfitted
  uint64_t next_group = 0;
  std::vector<uint8_t> moving_kp, last_moving_kp;
  bool moving_found = false;
  int moving_matches = 0;
  bool is_moving(const MapPointPtr& p) const {
    return p && p->id() != UINT64_MAX && moving.count(p->id()) > 0;
  }
  // Keypoint i is on the moving object of `group`: its real map point is flagged (fits reset), a
  // temporary one is dropped.
  void flag_moving(Frame& f, size_t i, uint64_t group) {
    moving_kp[i] = 1;
    MapPointPtr& p = f.map_points()[i];
    if (is_real(p)) {
      moving[p->id()] = MovingPoint{group, 0};
    } else if (p) {
      p.reset();
      f.outlier()[i] = 0;
    }
  }

  void note(std::map<int, OutlierMatch>& into, const Frame& f, int k, const MapPointPtr& p) {
    if (!p) return;
    into[k] = OutlierMatch{k, p->id(), p->position(), f.depth(k)};
  }

  bool initialize(Frame& f, TrackOutput& out);
  void update_last_frame();
  bool track_motion_model(Frame& f);
  bool track_reference(Frame& f);
  bool relocalize(Frame& f);
  bool relocalize_from_motion(Frame& f);
  bool accept_relocalization(Frame& f, int good, const KeyFramePtr& ref);
  bool track_local_map(Frame& f);
  bool test_moving_cluster(Frame& f);
  void extend_moving(Frame& f);
  void release_moving(Frame& f);
  int optimize(Frame& f, bool drop_outliers);
  bool need_keyframe(const Frame& f, const MapperStatus& m) const;
  KeyFramePtr create_keyframe(Frame& f);
  int add_close_points(Frame& f, const KeyFramePtr& kf, bool all);
  std::vector<ProjectionQuery> project(const Frame& f, const SE3& T_cw,
                                       const std::vector<MapPointPtr>& pts,
                                       const std::vector<float>& ref_angles,
                                       const std::vector<int>& levels, float radius_scale,
                                       int direction) const;
};

Tracker::Tracker(Map& map, const PinholeRgbd& cam, const std::vector<double>& scales,
                 const TrackerOptions& opt)
    : impl_(std::make_shared<Impl>(map, cam, scales, opt)) {
  opt.validate();
  if (scales.empty()) throw Error("tracker: the pyramid has no levels");
}

void Tracker::set_relocalization_candidates(
    std::function<std::vector<KeyFramePtr>(const Frame&)> candidates) {
  impl_->reloc_candidates = std::move(candidates);
}

void Tracker::relocalize_in_map() {
  reset();
  state_ = TrackingState::Lost;
}

void Tracker::reset() {
  Impl& d = *impl_;
  d.last.reset();
  d.last_reference.reset();
  d.reference.reset();
  d.has_velocity = false;
  d.have_good = false;
  d.good_reference.reset();
  d.local_kfs.clear();
  d.local_points.clear();
  d.moving.clear();
  d.moving_groups.clear();
  d.last_moving_kp.clear();
  state_ = TrackingState::NotInitialized;
}

// ---------------------------------------------------------------------------------------------
// Map initialisation: every static keypoint with depth becomes a map point of the first keyframe.

bool Tracker::Impl::initialize(Frame& f, TrackOutput& out) {
  int with_depth = 0;
  for (size_t i = 0; i < f.size(); ++i) with_depth += f.depth(i) > 0 && f.is_static()[i];
  if (with_depth < opt.min_init_points) return false;
  f.set_pose(SE3());
  auto kf = std::make_shared<KeyFrame>(f, map.new_keyframe_id());
  map.add_keyframe(kf);
  add_close_points(f, kf, true);
  reference = kf;
  last_kf_frame_id = f.id();
  out.new_keyframe = kf;
  return true;
}

// New map points from depth for the static keypoints of `f` that have none, nearest first: all
// of them (`all`), or until they are far and close_points_per_keyframe were counted.
int Tracker::Impl::add_close_points(Frame& f, const KeyFramePtr& kf, bool all) {
  std::vector<std::pair<float, int>> by_depth;
  for (size_t i = 0; i < f.size(); ++i)
    if (f.depth(i) > 0 && f.is_static()[i] && !(i < moving_kp.size() && moving_kp[i]))
      by_depth.push_back({f.depth(i), static_cast<int>(i)});
  std::sort(by_depth.begin(), by_depth.end());
  int counted = 0, created = 0;
  for (const auto& [z, i] : by_depth) {
    const MapPointPtr& existing = f.map_points()[i];
    if (!is_real(existing) || f.outlier()[i]) {
      auto p =
          std::make_shared<MapPoint>(map.new_point_id(), kf->unproject_world(i), kf->id(), f.id());
      p->add_observation(kf.get(), i);
      kf->set_map_point(i, p);
      p->compute_distinctive_descriptor();
      p->update_normal_and_depth();
      map.add_point(p);
      f.map_points()[i] = p;
      f.outlier()[i] = 0;
      ++created;
    }
    ++counted;
    if (!all && z > f.th_depth_m() && counted > opt.close_points_per_keyframe) break;
  }
  return created;
}

// ---------------------------------------------------------------------------------------------
// Pose optimisation over the frame's matches; outliers are flagged (and recorded as position
// outliers); with drop_outliers their matches are removed.

int Tracker::Impl::optimize(Frame& f, bool drop_outliers) {
  std::vector<PoseObservation> obs;
  std::vector<int> idx;
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!p || p->is_bad()) continue;
    if (is_moving(p)) {  // on a moving object: never part of the camera's pose
      note(pos_out, f, static_cast<int>(i), p);
      if (i < moving_kp.size()) moving_kp[i] = 1;
      f.outlier()[i] = 1;
      if (drop_outliers) {
        f.map_points()[i].reset();
        f.outlier()[i] = 0;
      }
      continue;
    }
    obs.push_back(observation_of(f, i));
    idx.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(obs.size()) < 3) return 0;
  const PoseOptimizationResult r = optimize_pose(f.T_cw(), obs, cam, opt.pose);
  if (!r.converged || !r.T_cw.is_finite()) return 0;
  f.set_pose(r.T_cw);
  int good = 0;
  for (size_t j = 0; j < obs.size(); ++j) {
    const int i = idx[j];
    if (r.inlier[j]) {
      f.outlier()[i] = 0;
      if (f.map_points()[i]->n_observations() > 0) ++good;
      pos_out.erase(i);
    } else {
      note(pos_out, f, i, f.map_points()[i]);
      f.outlier()[i] = 1;
      if (drop_outliers) {
        f.map_points()[i].reset();
        f.outlier()[i] = 0;
      }
    }
  }
  return good;
}

// ---------------------------------------------------------------------------------------------
// Projection of map points into a frame. direction: +1 camera moved forward (search the same or
// finer levels), -1 backward (same or coarser), 0 either way (level +- 1). `levels[i] < 0`:
// predict the level from the point's distance.

std::vector<ProjectionQuery> Tracker::Impl::project(const Frame& f, const SE3& T_cw,
                                                    const std::vector<MapPointPtr>& pts,
                                                    const std::vector<float>& ref_angles,
                                                    const std::vector<int>& levels,
                                                    float radius_scale, int direction) const {
  std::vector<ProjectionQuery> q(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const MapPointPtr& p = pts[i];
    if (!p || p->is_bad() || p->descriptor().empty()) continue;
    const Vec3 pc = T_cw * p->position();
    if (pc.z() <= 0) continue;
    const Eigen::Vector2d uv = cam.project(pc);
    if (!f.in_image(static_cast<float>(uv.x()), static_cast<float>(uv.y()))) continue;
    int level = levels[i];
    if (level < 0) level = p->predict_level(pc.norm(), log_scale, n_levels);
    q[i].uv = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    q[i].level = level;
    q[i].descriptor = p->descriptor().ptr<uint8_t>();
    q[i].ref_angle = ref_angles[i];
    q[i].radius_scale = radius_scale;
    if (direction > 0) q[i].min_level = level, q[i].max_level = n_levels - 1;
    if (direction < 0) q[i].min_level = 0, q[i].max_level = level;
  }
  return q;
}

// ---------------------------------------------------------------------------------------------
// Motion model: the last frame's pose follows its reference keyframe (refined by BA since), and
// for RGB-D it gets temporary points from its depth so that the search has enough to match.

void Tracker::Impl::update_last_frame() {
  if (!last || !last->has_pose()) return;
  if (last_reference && !last_reference->is_bad())
    last->set_pose(last_T_c_ref * last_reference->T_cw());
  if (last_is_keyframe || opt.vo_points == 0) return;
  std::vector<std::pair<float, int>> by_depth;
  for (size_t i = 0; i < last->size(); ++i)
    if (last->depth(i) > 0 && last->is_static()[i] &&
        !(i < last_moving_kp.size() && last_moving_kp[i]))
      by_depth.push_back({last->depth(i), static_cast<int>(i)});
  std::sort(by_depth.begin(), by_depth.end());
  const SE3 T_wc = last->T_cw().inverse();
  int n = 0;
  for (const auto& [z, i] : by_depth) {
    MapPointPtr& p = last->map_points()[i];
    if (!p || p->n_observations() == 0) {
      p = std::make_shared<MapPoint>(UINT64_MAX, T_wc * last->unproject(i), UINT64_MAX, last->id());
      p->set_descriptor(last->descriptors().row(i));
      last->outlier()[i] = 0;
    }
    ++n;
    if (z > last->th_depth_m() && n > opt.vo_points) break;
  }
}

bool Tracker::Impl::track_motion_model(Frame& f) {
  update_last_frame();
  f.set_pose(velocity * last->T_cw());
  std::fill(f.map_points().begin(), f.map_points().end(), nullptr);
  std::fill(f.outlier().begin(), f.outlier().end(), 0);
  std::vector<MapPointPtr> pts;
  std::vector<float> angles;
  std::vector<int> levels, kp_of;
  for (size_t i = 0; i < last->size(); ++i) {
    const MapPointPtr& p = last->map_points()[i];
    if (!p || p->is_bad() || last->outlier()[i]) continue;
    pts.push_back(p);
    angles.push_back(last->keypoints()[i].angle);
    levels.push_back(last->keypoints()[i].octave);
  }
  // Forward/backward motion along the last camera's axis decides the level range.
  const Vec3 c_in_last = last->T_cw() * (f.T_cw().inverse().translation());
  const double b = cam.baseline_m();
  const int direction = c_in_last.z() > b ? 1 : (-c_in_last.z() > b ? -1 : 0);
  ProjectionMatchOptions mo;
  mo.ratio = 1.0f;
  const std::vector<uint8_t> usable = usable_mask(f);
  ProjectionMatchResult r;
  for (float scale : {1.0f, 2.0f}) {
    const auto q = project(f, f.T_cw(), pts, angles, levels, scale, direction);
    r = match_by_projection(q, f.grid(), f.keypoints(), f.descriptors(), scales, mo, &usable);
    if (r.matches >= kMotionModelMinMatches) break;
  }
  if (r.matches < kMotionModelMinMatches) return false;
  for (size_t j = 0; j < pts.size(); ++j)
    if (r.keypoint[j] >= 0) f.map_points()[r.keypoint[j]] = pts[j];
  for (size_t j = 0; j < r.rotation_outliers.size(); ++j)
    note(rot_out, f, r.rotation_outlier_keypoints[j], pts[r.rotation_outliers[j]]);
  return optimize(f, true) >= kMinMapMatches;
}

// ---------------------------------------------------------------------------------------------
// Reference keyframe: descriptor matching (no pose needed), then pose optimisation from the last
// frame's pose.

bool Tracker::Impl::track_reference(Frame& f) {
  if (!reference || reference->is_bad()) return false;
  std::fill(f.map_points().begin(), f.map_points().end(), nullptr);
  std::fill(f.outlier().begin(), f.outlier().end(), 0);
  const std::vector<uint8_t> kf_mask = with_points(*reference);
  const std::vector<uint8_t> usable = usable_mask(f);
  DescriptorMatchOptions mo;
  mo.ratio = 0.7f;
  const ProjectionMatchResult r =
      match_descriptors(f.descriptors(), f.keypoints(), &usable, reference->descriptors(),
                        reference->keypoints(), &kf_mask, mo);
  if (r.matches < kReferenceMinMatches) return false;
  for (size_t i = 0; i < f.size(); ++i)
    if (r.keypoint[i] >= 0) f.map_points()[i] = reference->map_point(r.keypoint[i]);
  for (size_t j = 0; j < r.rotation_outliers.size(); ++j)
    note(rot_out, f, r.rotation_outliers[j], reference->map_point(r.rotation_outlier_keypoints[j]));
  f.set_pose(last && last->has_pose() ? last->T_cw() : reference->T_cw());
  return optimize(f, true) >= kMinMapMatches;
}

// ---------------------------------------------------------------------------------------------
// Relocalisation: keyframes ranked by descriptor matches; PnP RANSAC on each candidate, pose
// optimisation, and a projection search of the candidate's points when a few inliers are missing.

bool Tracker::Impl::accept_relocalization(Frame& f, int good, const KeyFramePtr& ref) {
  if (good < opt.min_inliers_after_reloc) return false;
  last_reloc_frame_id = f.id();
  ever_relocalized = true;
  reference = ref;
  return true;
}

// The camera kept moving while it saw nothing (lens covered, dropped frames): the last tracked
// pose moved on by the velocity it had then (and, second, held where it was) is a guess that a
// wide-window projection search of the last reference keyframe's neighbourhood verifies. It
// works where the place-recognition candidates cannot: the camera has turned on into a part of
// the scene that only the edges of the last keyframes show.
bool Tracker::Impl::relocalize_from_motion(Frame& f) {
  if (!have_good || !good_reference || good_reference->is_bad() || f.id() <= good_frame_id)
    return false;
  const uint64_t n = f.id() - good_frame_id;
  if (n > static_cast<uint64_t>(4 * opt.max_frames)) return false;  // too long to extrapolate
  const SE3 T_last = good_T_c_ref * good_reference->T_cw();
  std::vector<SE3> guesses;
  if (good_has_velocity) {
    SE3 T = T_last;
    for (uint64_t k = 0; k < n; ++k) T = good_velocity * T;
    if (T.is_finite()) guesses.push_back(T);
  }
  guesses.push_back(T_last);
  std::vector<KeyFrame*> kfs = good_reference->best_covisibles(20);
  kfs.insert(kfs.begin(), good_reference.get());
  std::vector<MapPointPtr> pts;
  std::set<const MapPoint*> seen;
  for (KeyFrame* kf : kfs)
    if (!kf->is_bad())
      for (const auto& p : kf->map_points())
        if (is_real(p) && seen.insert(p.get()).second) pts.push_back(p);
  const std::vector<float> angles(pts.size(), -1.0f);
  const std::vector<int> levels(pts.size(), -1);
  ProjectionMatchOptions po;
  po.ratio = 0.9f;
  auto search = [&](float radius_scale) {
    const std::vector<uint8_t> usable = usable_mask(f);
    const auto q = project(f, f.T_cw(), pts, angles, levels, radius_scale, 0);
    const auto r =
        match_by_projection(q, f.grid(), f.keypoints(), f.descriptors(), scales, po, &usable);
    for (size_t j = 0; j < pts.size(); ++j)
      if (r.keypoint[j] >= 0) f.map_points()[r.keypoint[j]] = pts[j];
    return r.matches;
  };
  for (const SE3& G : guesses) {
    std::fill(f.map_points().begin(), f.map_points().end(), nullptr);
    std::fill(f.outlier().begin(), f.outlier().end(), 0);
    f.set_pose(G);
    if (search(4.0f) < 2 * kMinMapMatches) continue;  // 28 px windows at level 0
    int good = optimize(f, true);
    if (good < kMinMapMatches) continue;
    search(1.5f);  // from the refined pose, the rest
    good = optimize(f, true);
    if (accept_relocalization(f, good, good_reference)) return true;
  }
  std::fill(f.map_points().begin(), f.map_points().end(), nullptr);
  std::fill(f.outlier().begin(), f.outlier().end(), 0);
  return false;
}

bool Tracker::Impl::relocalize(Frame& f) {
  if (relocalize_from_motion(f)) return true;
  struct Candidate {
    int matches;
    KeyFrame* kf;
    ProjectionMatchResult r;
  };
  std::vector<Candidate> cands;
  DescriptorMatchOptions mo;
  mo.ratio = 0.75f;
  std::vector<KeyFramePtr> pool;
  if (reloc_candidates) {
    pool = reloc_candidates(f);
    // Plus the last reference keyframe's neighbourhood: where the camera most likely still is.
    if (have_good && good_reference && !good_reference->is_bad()) {
      std::vector<KeyFrame*> near = good_reference->best_covisibles(10);
      near.insert(near.begin(), good_reference.get());
      for (KeyFrame* k : near) {
        const bool have = std::any_of(pool.begin(), pool.end(),
                                      [&](const KeyFramePtr& c) { return c.get() == k; });
        if (!have && !k->is_bad()) pool.push_back(k->shared_from_this());
      }
    }
  } else {
    for (const auto& [id, kf] : map.keyframes()) pool.push_back(kf);
  }
  for (const KeyFramePtr& kf : pool) {
    if (kf->is_bad()) continue;
    const std::vector<uint8_t> kf_mask = with_points(*kf);
    ProjectionMatchResult r = match_descriptors(f.descriptors(), f.keypoints(), &f.is_static(),
                                                kf->descriptors(), kf->keypoints(), &kf_mask, mo);
    if (r.matches >= kRelocMinCandidateMatches)
      cands.push_back({r.matches, kf.get(), std::move(r)});
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Candidate& a, const Candidate& b) { return a.matches > b.matches; });
  for (const Candidate& c : cands) {
    std::vector<cv::Point3f> obj;
    std::vector<cv::Point2f> img;
    std::vector<int> kp;
    for (size_t i = 0; i < f.size(); ++i) {
      if (c.r.keypoint[i] < 0) continue;
      const Vec3 p = c.kf->map_point(c.r.keypoint[i])->position();
      obj.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                       static_cast<float>(p.z()));
      img.push_back(f.undistorted()[i]);
      kp.push_back(static_cast<int>(i));
    }
    cv::Mat rvec, tvec;
    std::vector<int> inl;
    bool ok = false;
    Rng rng = Rng::for_stream(opt.seed, f.id() * 1000003ull + c.kf->id());
    ok = pnp_ransac(obj, img, cam, 300, 4.0, 0.99, rng, rvec, tvec, inl);
    if (!ok || static_cast<int>(inl.size()) < kMinMapMatches) continue;
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    Mat3 Re;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Re(a, b) = R.at<double>(a, b);
    const SE3 T(Re, Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
    if (!T.is_finite()) continue;
    std::fill(f.map_points().begin(), f.map_points().end(), nullptr);
    std::fill(f.outlier().begin(), f.outlier().end(), 0);
    for (int j : inl) f.map_points()[kp[j]] = c.kf->map_point(c.r.keypoint[kp[j]]);
    f.set_pose(T);
    int good = optimize(f, true);
    if (good < kMinMapMatches) continue;
    if (good < opt.min_inliers_after_reloc) {
      // More matches by projection of the candidate's points with a wide window.
      std::set<const MapPoint*> have;
      for (const auto& m : f.map_points())
        if (m) have.insert(m.get());
      std::vector<MapPointPtr> pts;
      for (const auto& p : c.kf->map_points())
        if (is_real(p) && !have.count(p.get())) pts.push_back(p);
      const std::vector<float> angles(pts.size(), -1.0f);
      const std::vector<int> levels(pts.size(), -1);
      ProjectionMatchOptions po;
      po.ratio = 0.9f;
      const std::vector<uint8_t> usable = usable_mask(f);
      const auto q = project(f, f.T_cw(), pts, angles, levels, 10.0f / po.radius_px, 0);
      const auto r =
          match_by_projection(q, f.grid(), f.keypoints(), f.descriptors(), scales, po, &usable);
      for (size_t j = 0; j < pts.size(); ++j)
        if (r.keypoint[j] >= 0) f.map_points()[r.keypoint[j]] = pts[j];
      good = optimize(f, true);
    }
    if (accept_relocalization(f, good, c.kf->shared_from_this())) return true;
  }
  std::fill(f.map_points().begin(), f.map_points().end(), nullptr);
  std::fill(f.outlier().begin(), f.outlier().end(), 0);
  return false;
}

// ---------------------------------------------------------------------------------------------
// Local map: keyframes that see the frame's points, their best covisibles, children and parents;
// their points are projected into the frame and matched, then the pose is optimised again.

bool Tracker::Impl::track_local_map(Frame& f) {
  const uint64_t fid = f.id();
  // Local keyframes.
  std::map<uint64_t, std::pair<KeyFrame*, int>> counts;
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!is_real(p)) continue;
    for (const auto& [id, o] : p->observations()) {
      auto& c = counts[id];
      c.first = o.first;
      ++c.second;
    }
  }
  local_kfs.clear();
  KeyFrame* best = nullptr;
  int best_n = 0;
  for (const auto& [id, c] : counts) {
    if (c.first->is_bad()) continue;
    if (c.second > best_n) best_n = c.second, best = c.first;
    local_kfs.push_back(c.first);
    c.first->local_for_frame = fid;
  }
  const size_t direct = local_kfs.size();
  auto add = [&](KeyFrame* kf) {
    if (!kf || kf->is_bad() || kf->local_for_frame == fid) return false;
    if (static_cast<int>(local_kfs.size()) >= opt.max_local_keyframes) return false;
    kf->local_for_frame = fid;
    local_kfs.push_back(kf);
    return true;
  };
  for (size_t k = 0; k < direct; ++k) {
    if (static_cast<int>(local_kfs.size()) >= opt.max_local_keyframes) break;
    KeyFrame* kf = local_kfs[k];
    for (KeyFrame* n : kf->best_covisibles(10))
      if (add(n)) break;
    for (const auto& [cid, ch] : kf->children())
      if (add(ch)) break;
    add(kf->parent());
  }
  if (best) reference = best->shared_from_this();

  // Local points, projected.
  local_points.clear();
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!p || p->is_bad()) continue;
    p->increase_visible();
    p->visible_frame_id = fid;
    p->track_frame_id = fid;
  }
  for (KeyFrame* kf : local_kfs)
    for (const auto& p : kf->map_points())
      if (p && !p->is_bad() && p->track_frame_id != fid) {
        p->track_frame_id = fid;
        local_points.push_back(p);
      }
  const SE3 T_cw = f.T_cw();
  const Vec3 center = T_cw.inverse().translation();
  const bool recent_reloc = ever_relocalized && fid < last_reloc_frame_id + 2;
  const float th = recent_reloc ? 5.0f : 1.0f;
  std::vector<ProjectionQuery> queries;
  std::vector<MapPointPtr> qpts;
  for (const auto& p : local_points) {
    const Vec3 pc = T_cw * p->position();
    if (pc.z() <= 0) continue;
    const Eigen::Vector2d uv = cam.project(pc);
    if (!f.in_image(static_cast<float>(uv.x()), static_cast<float>(uv.y()))) continue;
    const Vec3 po = p->position() - center;
    const double dist = po.norm();
    if (dist < p->min_distance() || dist > p->max_distance()) continue;
    const double view_cos = po.dot(p->normal()) / dist;
    if (view_cos < 0.5) continue;
    p->increase_visible();
    ProjectionQuery q;
    q.uv = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    q.level = p->predict_level(dist, log_scale, n_levels);
    q.descriptor = p->descriptor().ptr<uint8_t>();
    const KeyFrame* ref = p->reference();
    const int ri = ref ? p->index_in(ref) : -1;
    q.ref_angle = ri >= 0 ? ref->keypoints()[ri].angle : -1.0f;
    q.radius_scale = th * (view_cos > 0.998 ? 2.5f : 4.0f);
    queries.push_back(q);
    qpts.push_back(p);
  }
  ProjectionMatchOptions mo;
  mo.radius_px = 1.0f;
  mo.ratio = 0.8f;
  const std::vector<uint8_t> usable = usable_mask(f);
  const ProjectionMatchResult r =
      match_by_projection(queries, f.grid(), f.keypoints(), f.descriptors(), scales, mo, &usable);
  for (size_t j = 0; j < qpts.size(); ++j)
    if (r.keypoint[j] >= 0) f.map_points()[r.keypoint[j]] = qpts[j];
  for (size_t j = 0; j < r.rotation_outliers.size(); ++j)
    note(rot_out, f, r.rotation_outlier_keypoints[j], qpts[r.rotation_outliers[j]]);

  // Final pose (the moving-foreground test may replace it); count the inliers that are real map
  // points.
  inliers = 0;
  if (opt.moving.enabled) extend_moving(f);
  // While something moves in view, the last frame's temporary points (the nearest keypoints, so
  // mostly on it) do not take part in the final pose.
  if (!moving.empty())
    for (auto& p : f.map_points())
      if (p && !is_real(p)) p.reset();
  optimize(f, false);
  if (opt.moving.enabled) {
    moving_found = test_moving_cluster(f);
    release_moving(f);
  }
  for (size_t i = 0; i < f.size(); ++i) {
    MapPointPtr& p = f.map_points()[i];
    if (!p) continue;
    if (!f.outlier()[i]) {
      p->increase_found();
      if (p->n_observations() > 0) ++inliers;
    } else {
      p.reset();  // RGB-D: a rejected match is dropped (it stays a position outlier)
      f.outlier()[i] = 0;
    }
  }
  const bool recent = ever_relocalized && fid < last_reloc_frame_id + opt.max_frames;
  return inliers >= (recent ? opt.min_inliers_after_reloc : opt.min_inliers);
}

// ---------------------------------------------------------------------------------------------
// The moving-foreground test (see MovingClusterOptions): a compact group of inliers in front of
// the scene that the rest of the scene, on its own, says has moved.

bool Tracker::Impl::test_moving_cluster(Frame& f) {
  const MovingClusterOptions& mo = opt.moving;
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
  const auto groups = tracking_detail::image_depth_clusters(
      uv, z, mo.link_radius * static_cast<float>(cam.width), mo.depth_step);
  // Candidates: big enough, in front of the rest; the two largest are tested (ties: the first).
  std::vector<const std::vector<int>*> cands;
  for (const auto& g : groups) {
    const int size = static_cast<int>(g.size());
    if (size < min_group || n - size < 2 * mo.min_points) continue;
    std::vector<uint8_t> member(n, 0);
    std::vector<double> zg, zr;
    for (int a : g) member[a] = 1, zg.push_back(z[a]);
    for (int a = 0; a < n; ++a)
      if (!member[a]) zr.push_back(z[a]);
    if (median_of(zg) > mo.foreground_ratio * median_of(zr)) continue;
    if (receding(g, uv, z, 0.25 * median_of(zg))) continue;
    cands.push_back(&g);
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const auto* a, const auto* b) { return a->size() > b->size(); });
  if (cands.size() > 2) cands.resize(2);

  const SE3 A = f.T_cw();
  for (const std::vector<int>* group : cands) {
    // The rest: every other match to a real, unflagged map point (outliers of A too); not the
    // temporary points, which carry the last frame's pose, right or wrong.
    std::vector<uint8_t> in_group(f.size(), 0);
    for (int a : *group) in_group[in[a]] = 1;
    std::vector<PoseObservation> rest, grp;
    for (size_t i = 0; i < f.size(); ++i) {
      const MapPointPtr& p = f.map_points()[i];
      if (in_group[i])
        grp.push_back(observation_of(f, i));
      else if (is_real(p) && !is_moving(p))
        rest.push_back(observation_of(f, i));
    }
    const PoseOptimizationResult B = optimize_pose(A, rest, cam, opt.pose);
    if (!B.converged || !B.T_cw.is_finite()) continue;
    int rest_fit_A = 0;
    std::vector<double> rest_B;
    for (size_t j = 0; j < rest.size(); ++j) {
      const double chi2 = observation_chi2(A, rest[j], cam);
      rest_fit_A += chi2 < (rest[j].u_right >= 0 ? opt.pose.chi2_stereo : opt.pose.chi2_mono);
      if (B.inlier[j]) rest_B.push_back(B.chi2[j]);
    }
    std::vector<double> grp_A, grp_B;
    for (const PoseObservation& o : grp) {
      grp_A.push_back(observation_chi2(A, o, cam));
      grp_B.push_back(observation_chi2(B.T_cw, o, cam));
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
    const uint64_t gid = next_group++;
    moving_groups[gid] = f.id();
    for (size_t i = 0; i < f.size(); ++i)
      if (in_group[i]) flag_moving(f, i, gid);
    f.set_pose(B.T_cw);
    optimize(f, false);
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
void Tracker::Impl::extend_moving(Frame& f) {
  if (moving.empty() || moving_groups.empty()) return;
  const MovingClusterOptions& mo = opt.moving;
  const uint64_t newest = moving_groups.rbegin()->first;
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
    moving_kp[i] = 1;
    if (f.depth(i) > 0 && moving.at(p->id()).group == newest)
      now.add(f.undistorted()[i], f.depth(i));
  }
  if (last && last_moving_kp.size() == last->size())
    for (size_t i = 0; i < last->size(); ++i)
      if (last_moving_kp[i] && last->depth(i) > 0)
        before.add(last->undistorted()[i], last->depth(i));
  // The box spans the 5th to 95th percentile (a few stray keypoints do not widen it), the
  // depths the median +- the larger of the depth step and half the 10-90 % spread (at most a
  // quarter of the median: never the background behind).
  const double margin = 0.5 * mo.link_radius * static_cast<double>(cam.width);
  for (const Region* r : {&now, &before}) {
    if (static_cast<int>(r->z.size()) < mo.min_points / 3) continue;
    const double zm = percentile(r->z, 0.5);
    const double dz =
        std::max(mo.depth_step * zm,
                 std::min(0.25 * zm, 0.5 * (percentile(r->z, 0.9) - percentile(r->z, 0.1))));
    const double u0 = percentile(r->u, 0.05) - margin, u1 = percentile(r->u, 0.95) + margin;
    const double v0 = percentile(r->v, 0.05) - margin, v1 = percentile(r->v, 0.95) + margin;
    for (size_t i = 0; i < f.size(); ++i) {
      if (moving_kp[i] || !(std::abs(f.depth(i) - zm) <= dz)) continue;
      const cv::Point2f& k = f.undistorted()[i];
      if (k.x < u0 || k.x > u1 || k.y < v0 || k.y > v1) continue;
      flag_moving(f, i, newest);
    }
  }
}

// After the final pose: a flagged point that fits the camera's pose (its chi-square below the
// test's misfit level) for release_frames frames in a row is freed; groups none of whose points
// was seen moving for a long time are forgotten.
void Tracker::Impl::release_moving(Frame& f) {
  if (moving.empty()) return;
  const MovingClusterOptions& mo = opt.moving;
  std::vector<double> inlier_chi2;
  std::vector<std::pair<size_t, double>> flagged;
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!p || p->is_bad()) continue;
    const double chi2 = observation_chi2(f.T_cw(), observation_of(f, i), cam);
    if (is_moving(p))
      flagged.push_back({i, chi2});
    else if (!f.outlier()[i])
      inlier_chi2.push_back(chi2);
  }
  const double level = std::max(mo.misfit_chi2, mo.misfit_ratio * median_of(inlier_chi2));
  for (const auto& [i, chi2] : flagged) {
    const uint64_t id = f.map_points()[i]->id();
    MovingPoint& m = moving.at(id);
    if (chi2 >= level) {
      m.fits = 0;
      moving_groups[m.group] = f.id();
      ++moving_matches;
    } else if (++m.fits >= mo.release_frames) {
      moving.erase(id);
      moving_kp[i] = 0;
      f.outlier()[i] = 0;  // an inlier again from this frame on
      pos_out.erase(static_cast<int>(i));
    } else {
      ++moving_matches;
    }
  }
  std::set<uint64_t> forgotten;
  for (const auto& [g, last_misfit] : moving_groups)
    if (f.id() > last_misfit + 10 * static_cast<uint64_t>(opt.max_frames)) forgotten.insert(g);
  if (forgotten.empty()) return;
  for (auto it = moving.begin(); it != moving.end();)
    it = forgotten.count(it->second.group) ? moving.erase(it) : std::next(it);
  for (uint64_t g : forgotten) moving_groups.erase(g);
}

// ---------------------------------------------------------------------------------------------
// Keyframe decision (ORB-SLAM's criteria for RGB-D).

bool Tracker::Impl::need_keyframe(const Frame& f, const MapperStatus& m) const {
  if (!m.accepting || !reference) return false;
  const size_t n_kfs = map.n_keyframes();
  if (ever_relocalized && f.id() < last_reloc_frame_id + opt.max_frames &&
      static_cast<int>(n_kfs) > opt.max_frames)
    return false;
  const int min_obs = n_kfs <= 2 ? 2 : 3;
  const int ref_matches = reference->tracked_points(min_obs);
  int tracked_close = 0, untracked_close = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (!(f.depth(i) > 0 && f.depth(i) < f.th_depth_m()) || !f.is_static()[i]) continue;
    if (i < moving_kp.size() && moving_kp[i]) continue;
    if (is_real(f.map_points()[i]))
      ++tracked_close;
    else
      ++untracked_close;
  }
  const bool need_close = tracked_close < 100 && untracked_close > 70;
  const double ref_ratio = n_kfs < 2 ? 0.4 : (m.idle ? opt.ref_ratio_idle : opt.ref_ratio);
  const uint64_t since = f.id() - last_kf_frame_id;
  const bool c1a = since >= static_cast<uint64_t>(opt.max_frames);
  const bool c1b = since >= static_cast<uint64_t>(opt.min_frames) && m.idle;
  const bool c1c = inliers < ref_matches * 0.25 || need_close;
  const bool c2 = (inliers < ref_matches * ref_ratio || need_close) && inliers > 15;
  if (!((c1a || c1b || c1c) && c2)) return false;
  return m.idle || m.queued < 3;
}

KeyFramePtr Tracker::Impl::create_keyframe(Frame& f) {
  // The keyframe keeps the real matches; the mapper adds their observations.
  for (size_t i = 0; i < f.size(); ++i)
    if (f.map_points()[i] && !is_real(f.map_points()[i])) f.map_points()[i].reset();
  // Keypoints on a moving object are not static in the keyframe either: the mapper makes no
  // points there (triangulation, fusion).
  std::vector<uint8_t> verdicts;
  if (std::find(moving_kp.begin(), moving_kp.end(), 1) != moving_kp.end()) {
    verdicts = f.is_static();
    for (size_t i = 0; i < f.size(); ++i)
      if (moving_kp[i]) f.is_static()[i] = 0;
  }
  auto kf = std::make_shared<KeyFrame>(f, map.new_keyframe_id());
  if (!verdicts.empty()) f.is_static() = std::move(verdicts);
  for (size_t i = 0; i < f.size(); ++i)
    if (f.map_points()[i]) kf->set_map_point(i, f.map_points()[i]);
  add_close_points(f, kf, false);
  reference = kf;
  last_kf_frame_id = f.id();
  return kf;
}

// ---------------------------------------------------------------------------------------------

TrackOutput Tracker::track(const std::shared_ptr<Frame>& frame, const MapperStatus& mapper) {
  if (!frame) throw Error("tracker: null frame");
  Impl& d = *impl_;
  Frame& f = *frame;
  TrackOutput out;
  d.rot_out.clear();
  d.pos_out.clear();
  d.moving_kp.assign(f.size(), 0);
  d.moving_found = false;
  d.moving_matches = 0;

  if (state_ == TrackingState::NotInitialized) {
    if (d.initialize(f, out)) {
      state_ = TrackingState::Ok;
      d.last = frame;
      d.last_is_keyframe = true;
      d.last_reference = d.reference;
      d.last_T_c_ref = SE3();
      out.has_pose = true;
      out.T_cw = f.T_cw();
      out.reference = d.reference;
      out.matches = static_cast<int>(std::count_if(f.map_points().begin(), f.map_points().end(),
                                                   [](const MapPointPtr& p) { return !!p; }));
    }
    out.state = state_;
    return out;
  }

  // Points of the last frame that the mapper fused or culled since.
  if (d.last)
    for (auto& p : d.last->map_points())
      if (p && p->is_bad()) p = p->replaced_by();

  bool ok = false;
  Stopwatch stage;
  if (state_ == TrackingState::Ok || state_ == TrackingState::Relocalized) {
    const bool just_relocalized = d.ever_relocalized && f.id() < d.last_reloc_frame_id + 2;
    if (d.has_velocity && !just_relocalized && d.last && d.last->has_pose())
      ok = d.track_motion_model(f);
    if (!ok) ok = d.track_reference(f);
  } else {
    ok = d.relocalize(f);
    out.relocalized = ok;
  }
  out.initial_pose_ms = stage.elapsed_ms();
  if (ok) {
    Stopwatch sw;
    ok = d.track_local_map(f);
    out.local_map_ms = sw.elapsed_ms();
  }

  if (ok) {
    state_ = out.relocalized ? TrackingState::Relocalized : TrackingState::Ok;
    if (d.last && d.last->has_pose()) {
      d.velocity = f.T_cw() * d.last->T_cw().inverse();
      d.has_velocity = true;
    } else {
      d.has_velocity = false;
    }
    out.has_pose = true;
    out.matches = d.inliers;
    stage.restart();
    if (d.need_keyframe(f, mapper)) out.new_keyframe = d.create_keyframe(f);
    out.keyframe_ms = stage.elapsed_ms();
    // Temporary visual-odometry matches are not carried to the next frame.
    for (auto& p : f.map_points())
      if (p && p->n_observations() == 0 && !p->is_bad() && p->id() == UINT64_MAX) p.reset();
    out.T_cw = f.T_cw();
    out.reference = d.reference;
    d.have_good = true;
    d.good_frame_id = f.id();
    d.good_reference = d.reference;
    d.good_T_c_ref = f.T_cw() * d.reference->T_wc();
    d.good_velocity = d.velocity;
    d.good_has_velocity = d.has_velocity;
    d.last = frame;
    d.last_moving_kp = d.moving_kp;
    d.last_is_keyframe = static_cast<bool>(out.new_keyframe);
    d.last_reference = d.reference;
    d.last_T_c_ref = f.T_cw() * d.reference->T_wc();
  } else {
    state_ = TrackingState::Lost;
    d.has_velocity = false;
    d.last.reset();  // the next pose comes from relocalisation, not from this gap
    std::fill(f.map_points().begin(), f.map_points().end(), nullptr);
  }
  for (auto& [k, o] : d.rot_out)
    if (!f.map_points()[k]) out.rotation_outliers.push_back(o);
  for (auto& [k, o] : d.pos_out)
    if (!f.map_points()[k]) out.position_outliers.push_back(o);
  out.moving_cluster = d.moving_found;
  out.moving_matches = d.moving_matches;
  out.state = state_;
  return out;
}

}  // namespace motionslam

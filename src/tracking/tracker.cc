// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/tracking/tracker.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

#include <opencv2/calib3d.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/timing.h"
#include "motionslam/feature/matcher.h"
#include "motionslam/map/point_projection.h"
#include "moving_foreground.h"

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
  // Absolute when given (ORB-SLAM2's 500), else relative to the features asked for: a sensor
  // configured for 700 features must not need 500 of them with depth.
  const long long absolute = s.get_int("Tracking.MinInitPoints");
  o.min_init_points =
      absolute > 0 ? static_cast<int>(absolute)
                   : std::max(10, static_cast<int>(std::lround(
                                      s.get_real("Tracking.MinInitFraction") *
                                      static_cast<double>(s.get_int("ORBextractor.nFeatures")))));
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
  if (min_init_points < 10)
    throw Error(cat("Tracking.MinInitPoints ", min_init_points, " must be 0 (relative) or >= 10"));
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

using tracking_detail::is_real;
using tracking_detail::MovingForeground;
using tracking_detail::observation_of;

namespace {

// A process-wide count for KeyFrame::shared_for_pass, so that no two counts share a number
// whatever trackers and maps come and go.
uint64_t next_observer_pass() {
  static std::atomic<uint64_t> pass{0};
  return ++pass;
}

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

  // The moving-foreground test's state and steps (moving_foreground.h).
  MovingForeground fg{opt.moving, opt.pose, cam, opt.max_frames};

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
  d.fg.reset();
  state_ = TrackingState::NotInitialized;
}

// ---------------------------------------------------------------------------------------------
// Map initialisation: every static keypoint with depth becomes a map point of the first keyframe.

bool Tracker::Impl::initialize(Frame& f, TrackOutput& out) {
  int with_depth = 0;
  for (size_t i = 0; i < f.size(); ++i) with_depth += f.depth(i) > 0 && f.is_static()[i];
  out.init_points = with_depth;
  out.init_needed = opt.min_init_points;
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
    if (f.depth(i) > 0 && f.is_static()[i] && !(i < fg.kp.size() && fg.kp[i]))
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
    if (fg.is_moving(p)) {  // on a moving object: never part of the camera's pose
      note(pos_out, f, static_cast<int>(i), p);
      if (i < fg.kp.size()) fg.kp[i] = 1;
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
  const Vec3 center = T_cw.inverse().translation();
  const ViewLimits anywhere;  // no distance or angle limits: the points were just matched
  PointInView v;
  for (size_t i = 0; i < pts.size(); ++i) {
    const MapPointPtr& p = pts[i];
    if (!p || p->is_bad() || p->descriptor().empty()) continue;
    if (!project_for_search(f, cam, T_cw, center, p->position(), anywhere, v)) continue;
    int level = levels[i];
    if (level < 0) level = p->predict_level(v.distance, log_scale, n_levels);
    q[i].uv = cv::Point2f(static_cast<float>(v.uv.x()), static_cast<float>(v.uv.y()));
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
    if (last->depth(i) > 0 && last->is_static()[i] && !(i < fg.last_kp.size() && fg.last_kp[i]))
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
  // Local keyframes: those observing the frame's matches (counted on the keyframes themselves,
  // then taken in id order), the best of them the new reference.
  std::vector<KeyFrame*> observers;
  const uint64_t pass = next_observer_pass();
  for (size_t i = 0; i < f.size(); ++i) {
    const MapPointPtr& p = f.map_points()[i];
    if (!is_real(p)) continue;
    for (const auto& [id, o] : p->observations()) {
      KeyFrame* kf = o.first;
      if (kf->shared_for_pass != pass) {
        kf->shared_for_pass = pass;
        kf->shared_points = 0;
        observers.push_back(kf);
      }
      ++kf->shared_points;
    }
  }
  std::sort(observers.begin(), observers.end(),
            [](const KeyFrame* a, const KeyFrame* b) { return a->id() < b->id(); });
  local_kfs.clear();
  KeyFrame* best = nullptr;
  int best_n = 0;
  for (KeyFrame* kf : observers) {
    if (kf->is_bad()) continue;
    if (kf->shared_points > best_n) best_n = kf->shared_points, best = kf;
    local_kfs.push_back(kf);
    kf->local_for_frame = fid;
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
  PointInView v;
  for (const auto& p : local_points) {
    ViewLimits lim;
    lim.min_distance = p->min_distance();
    lim.max_distance = p->max_distance();
    lim.normal = &p->normal();
    if (!project_for_search(f, cam, T_cw, center, p->position(), lim, v)) continue;
    const double view_cos = v.view_cos;
    p->increase_visible();
    ProjectionQuery q;
    q.uv = cv::Point2f(static_cast<float>(v.uv.x()), static_cast<float>(v.uv.y()));
    q.level = p->predict_level(v.distance, log_scale, n_levels);
    q.descriptor = p->descriptor().ptr<uint8_t>();
    const KeyFrame* ref = p->reference();
    const int ri = p->reference_index();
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
  if (opt.moving.enabled) fg.extend(f, last.get());
  // While something moves in view, the last frame's temporary points (the nearest keypoints, so
  // mostly on it) do not take part in the final pose.
  if (fg.any())
    for (auto& p : f.map_points())
      if (p && !is_real(p)) p.reset();
  optimize(f, false);
  if (opt.moving.enabled) {
    fg.found = fg.test(f, [this](Frame& g) { optimize(g, false); });
    fg.release(f, [this](int k) { pos_out.erase(k); });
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
    if (i < fg.kp.size() && fg.kp[i]) continue;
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
  if (std::find(fg.kp.begin(), fg.kp.end(), 1) != fg.kp.end()) {
    verdicts = f.is_static();
    for (size_t i = 0; i < f.size(); ++i)
      if (fg.kp[i]) f.is_static()[i] = 0;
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
  d.fg.begin_frame(f.size());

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
    d.fg.end_frame();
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
  out.moving_cluster = d.fg.found;
  out.moving_matches = d.fg.matches;
  out.state = state_;
  return out;
}

}  // namespace motionslam

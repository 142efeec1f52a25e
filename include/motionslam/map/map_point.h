// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A 3-D landmark of the map: world position, the keyframes that observe it (and at which
/// keypoint), a representative ("distinctive") descriptor, the mean viewing direction and the
/// distance range over which ORB can see it (scale invariance), and tracking statistics.
///
/// Thread safety: a MapPoint is touched only while its Map's mutex is held (Map::mutex()).

#include <cstdint>
#include <limits>
#include <map>
#include <memory>

#include <opencv2/core.hpp>

#include "motionslam/core/se3.h"

namespace motionslam {

class KeyFrame;

class MapPoint {
 public:
  /// A point at `p_w` (m, world) first seen by keyframe `first_kf_id` at frame `first_frame_id`.
  MapPoint(uint64_t id, const Vec3& p_w, uint64_t first_kf_id, uint64_t first_frame_id);

  uint64_t id() const { return id_; }
  uint64_t first_kf_id() const { return first_kf_id_; }
  uint64_t first_frame_id() const { return first_frame_id_; }

  const Vec3& position() const { return p_w_; }  ///< world frame, metres
  void set_position(const Vec3& p_w) { p_w_ = p_w; }
  /// Mean unit viewing direction (world), from the observing cameras to the point.
  const Vec3& normal() const { return normal_; }
  /// The observation's descriptor whose median distance to the others is smallest (1x32 CV_8U).
  const cv::Mat& descriptor() const { return descriptor_; }

  /// Observing keyframes (by id, so iteration order is deterministic) and the keypoint index.
  using Observations = std::map<uint64_t, std::pair<KeyFrame*, int>>;
  const Observations& observations() const { return obs_; }
  int n_observations() const { return static_cast<int>(obs_.size()); }
  /// Observations counted as ORB-SLAM counts them for RGB-D: 2 where the keypoint had depth
  /// (it constrains the point like a stereo pair), 1 otherwise. The count stops once it reaches
  /// `at_most` (a test against a threshold need not count the rest).
  int weighted_observations(int at_most = std::numeric_limits<int>::max()) const;
  bool observed_by(const KeyFrame* kf) const;
  /// Keypoint index in `kf`, or -1.
  int index_in(const KeyFrame* kf) const;
  void add_observation(KeyFrame* kf, int keypoint);
  /// Removes the observation; the point turns bad when fewer than two remain.
  void erase_observation(const KeyFrame* kf);

  /// Reference keyframe (the one that created it, or another observer once that one is gone).
  KeyFrame* reference() const { return reference_; }
  /// The point's keypoint index in reference() (-1 without a reference): index_in(reference())
  /// without the search.
  int reference_index() const { return reference_index_; }

  /// Recomputes normal and distance range from the observations (after they or the point moved).
  void update_normal_and_depth();
  /// Recomputes the distinctive descriptor from the observing keyframes' descriptors.
  void compute_distinctive_descriptor();
  /// Sets the descriptor directly (temporary points that no keyframe observes); shares the
  /// data of `d` (e.g. a row of the frame that owns the temporary point).
  void set_descriptor(const cv::Mat& d) { descriptor_ = d; }
  /// Distance range (m) over which the point can be matched: [min, max].
  float min_distance() const { return 0.8f * min_distance_; }
  float max_distance() const { return 1.2f * max_distance_; }
  /// Distance (m) at which the point appears at pyramid level 0 (where it was first seen, times
  /// that level's scale); predict_level() counts levels from it.
  float level0_distance() const { return max_distance_; }
  /// Pyramid level at which the point appears at `distance` (m), clamped to [0, n_levels).
  int predict_level(double distance, double log_scale_factor, int n_levels) const;

  /// Tracking statistics: frames where it was in view / actually matched.
  void increase_visible(int n = 1) { visible_ += n; }
  void increase_found(int n = 1) { found_ += n; }
  float found_ratio() const { return visible_ > 0 ? static_cast<float>(found_) / visible_ : 0.f; }

  /// Marked bad (culled or fused): every observation is dropped, and it leaves the map.
  bool is_bad() const { return bad_; }
  /// The point that replaced this one in fusion, or null.
  std::shared_ptr<MapPoint> replaced_by() const { return replaced_.lock(); }
  void set_bad();
  /// Fusion: every keyframe that sees this point sees `by` instead (or keeps its own view of
  /// `by`); this point turns bad and remembers its replacement.
  void replace_with(const std::shared_ptr<MapPoint>& by);
  void set_replaced_by(const std::shared_ptr<MapPoint>& p) { replaced_ = p; }

  /// Per-frame scratch used by the tracker (last frame it was tracked / queried in).
  uint64_t track_frame_id = UINT64_MAX;
  uint64_t visible_frame_id = UINT64_MAX;
  /// Per-keyframe scratch used by the mapper (fusion, local BA).
  uint64_t fuse_kf_id = UINT64_MAX;
  uint64_t ba_kf_id = UINT64_MAX;

 private:
  friend struct MapFileAccess;  // map_file.cc restores saved points
  uint64_t id_, first_kf_id_, first_frame_id_;
  Vec3 p_w_;
  Vec3 normal_ = Vec3::Zero();
  cv::Mat descriptor_;
  Observations obs_;
  KeyFrame* reference_ = nullptr;
  int reference_index_ = -1;  // obs_'s keypoint index of reference_
  float min_distance_ = 0, max_distance_ = 0;
  int visible_ = 1, found_ = 1;
  bool bad_ = false;
  std::weak_ptr<MapPoint> replaced_;
};

using MapPointPtr = std::shared_ptr<MapPoint>;

/// A copy of what a projection search reads of a map point, taken while the map's mutex is
/// held, so that the search itself can run without it (descriptor bytes are never written in
/// place: a new descriptor is a new matrix, so the copy's stays valid).
struct MapPointView {
  MapPointPtr point;
  Vec3 p_w = Vec3::Zero();                   ///< world frame, metres
  Vec3 normal = Vec3::Zero();                ///< mean viewing direction (world)
  cv::Mat descriptor;                        ///< 1x32 CV_8U (empty: none yet)
  float min_distance = 0, max_distance = 0;  ///< as MapPoint::min_distance(), max_distance()
  float level0_distance = 0;                 ///< distance at which it appears at level 0 (m)
  explicit MapPointView(const MapPointPtr& p);
  /// As MapPoint::predict_level().
  int predict_level(double distance, double log_scale_factor, int n_levels) const;
};

}  // namespace motionslam

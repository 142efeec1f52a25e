// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// ORB-SLAM's RGB-D tracking: initialise the map from the first frame with enough depth, then for
/// each frame a pose from the constant-velocity motion model (projection search against the last
/// frame), falling back to descriptor matching against the reference keyframe, and to
/// relocalisation (PnP RANSAC over candidate keyframes) once lost; then local-map tracking
/// (projection of the covisible keyframes' points), and the keyframe decision.
///
/// Every frame reports the matches it rejected: **rotation outliers** (descriptor matches whose
/// orientation change disagrees with the frame's dominant ones) and **position outliers**
/// (matches that pose optimisation rejected). Keypoints the filters marked dynamic
/// (Frame::is_static() == 0) take no part in pose estimation or map creation.
///
/// The caller holds the map's mutex during track().

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "motionslam/core/se3.h"
#include "motionslam/map/frame.h"
#include "motionslam/map/map.h"
#include "motionslam/optim/pose_optimizer.h"

namespace motionslam {

class Settings;

/// The moving-foreground test (Tracking.MovingCluster.*). A textured object that covers much of
/// a still camera's view and moves sideways in front of a far background is explained as well by
/// "the camera moves" as by "the object moves": the far background cannot tell lateral motion
/// from a turn, and the object's many points win. After each frame's final pose, the largest
/// group of inliers that is compact in the image, at one depth, and in front of the rest of the
/// scene is left out and the pose is estimated again from the rest alone (the rest's map points,
/// not the last frame's temporary ones). When the group fits that pose clearly worse than the
/// rest does, and the rest fits it at least as well as the full pose, the group is moving: the
/// frame takes the rest's pose, and the group's map points are left out of every pose estimate
/// (they are reported as position outliers, so the mobile-object tracker follows them) until
/// they fit the camera's pose again for `release_frames` frames in a row. Groups on a receding
/// surface (the floor ahead of a camera that moves forward) are structure and are not tested as
/// a whole; where fewer than two other groups are tested, such a group is tested by its core
/// (the members the rest's pose misfits by misfit_chi2 and misfit_ratio x the rest's median
/// chi-square) when that core is as large as a group and not on a receding surface itself: a box
/// on the table in front of it, linked to the table by depth.
struct MovingClusterOptions {
  bool enabled = true;            ///< Tracking.MovingCluster.Enabled
  float link_radius = 0.1f;       ///< keypoints link within this fraction of the image width
  float depth_step = 0.1f;        ///< ... and this fraction of the nearer depth
  double min_fraction = 0.15;     ///< a group has >= this fraction of the frame's inliers
  int min_points = 30;            ///< ... and >= this many (the rest too, twice over)
  double foreground_ratio = 0.6;  ///< group median depth <= this x the rest's (in front)
  double misfit_chi2 = 1.5;       ///< group's median chi2 under the rest's pose at least this
  double misfit_ratio = 3.0;      ///< ... and this many times the group's and the rest's own
  int release_frames = 5;         ///< a flagged point fitting this many frames running is freed
  void validate() const;
};

enum class TrackingState { NotInitialized, Ok, Relocalized, Lost };
const char* to_string(TrackingState s);

struct TrackerOptions {
  /// Static keypoints with depth needed to start the map (Tracking.MinInitPoints, or
  /// Tracking.MinInitFraction x ORBextractor.nFeatures when that is 0).
  int min_init_points = 500;
  int min_inliers = 30;  ///< local-map inliers for a tracked frame (Tracking.MinInliers)
  int min_inliers_after_reloc = 50;  ///< the same within max_frames of a relocalisation
  int max_local_keyframes = 80;      ///< local map size (Tracking.LocalKeyFrames)
  int max_frames = 30;  ///< keyframe at least every this many frames (default: Camera.fps)
  int min_frames = 0;   ///< no keyframe sooner than this after the last
  /// A keyframe when the frame's inliers fall below this x the reference keyframe's tracked
  /// points: while local mapping is busy (ORB-SLAM's 0.75 for RGB-D; Tracking.RefRatio) and
  /// while it is idle (Tracking.RefRatioIdle), when a keyframe delays no waiting mapping work.
  double ref_ratio = 0.75, ref_ratio_idle = 0.9;
  int close_points_per_keyframe = 100;  ///< new close points a keyframe creates at least
  int vo_points = 100;  ///< temporary points from the last frame's depth (motion model)
  uint64_t seed = 0;    ///< RANSAC seed (System.Seed)
  PoseOptimizerOptions pose;
  MovingClusterOptions moving;
  static TrackerOptions from_settings(const Settings& s);
  void validate() const;
};

/// What the local mapper reports to the keyframe decision.
struct MapperStatus {
  bool idle = true;       ///< not processing a keyframe
  size_t queued = 0;      ///< keyframes waiting
  bool accepting = true;  ///< false while stopped (e.g. loop correction)
};

/// A rejected match, kept for the mobile-object tracker.
struct OutlierMatch {
  int keypoint = -1;        ///< index in the frame
  uint64_t point_id = 0;    ///< map point it was matched to
  Vec3 p_w = Vec3::Zero();  ///< that point's world position (m)
  float depth_m = 0;        ///< keypoint depth (m), 0 = none
};

struct TrackOutput {
  TrackingState state = TrackingState::NotInitialized;
  bool has_pose = false;
  SE3 T_cw;
  int matches = 0;  ///< inlier map-point matches after local-map tracking
  std::vector<OutlierMatch> rotation_outliers;
  std::vector<OutlierMatch> position_outliers;
  /// A keyframe made from this frame, for the local mapper (null: none).
  KeyFramePtr new_keyframe;
  KeyFramePtr reference;       ///< reference keyframe of this frame (trajectory bookkeeping)
  double initial_pose_ms = 0;  ///< motion model / reference keyframe / relocalisation
  double local_map_ms = 0;     ///< local-map tracking time
  double keyframe_ms = 0;      ///< keyframe decision and creation
  bool relocalized = false;    ///< the pose came from relocalisation
  /// The moving-foreground test found a moving group in this frame (its matches are position
  /// outliers, and the pose comes from the rest of the scene).
  bool moving_cluster = false;
  int moving_matches = 0;  ///< matches to map points flagged moving (all position outliers)
  /// A frame that tried to start the map: its static keypoints with depth, and how many were
  /// needed (both 0 when the map already existed).
  int init_points = 0, init_needed = 0;
};

class Tracker {
 public:
  /// `scales`: pyramid scale of each level (OrbExtractor::scales()).
  Tracker(Map& map, const PinholeRgbd& cam, const std::vector<double>& scales,
          const TrackerOptions& opt);

  /// Tracks one frame (its pose and matches are written into it). Never throws for bad
  /// tracking: a failure is state Lost, and later frames try to relocalise.
  TrackOutput track(const std::shared_ptr<Frame>& frame, const MapperStatus& mapper);

  /// Where relocalisation looks: candidate keyframes for a lost frame (e.g. a keyframe
  /// database's places), called with the map's mutex held. Unset (or empty function): every
  /// keyframe of the map is tried.
  void set_relocalization_candidates(
      std::function<std::vector<KeyFramePtr>(const Frame&)> candidates);

  TrackingState state() const { return state_; }
  /// Makes the next frame start a new map (the caller clears the map).
  void reset();
  /// The map was loaded, not built here: the next frames relocalise against it instead of
  /// starting a new map.
  void relocalize_in_map();

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  TrackingState state_ = TrackingState::NotInitialized;
};

}  // namespace motionslam

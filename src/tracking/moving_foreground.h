// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Private to the tracking module: the moving-foreground test (Tracking.MovingCluster.*, see
/// MovingClusterOptions in motionslam/tracking/tracker.h). After a frame's pose, a compact group
/// of inliers in front of the scene that the rest of the scene, on its own, says has moved is a
/// moving object: its map points are flagged and take no part in any pose until they fit the
/// camera again, and the region where the object is now is followed from frame to frame.

#include <cstdint>
#include <functional>
#include <map>
#include <unordered_map>
#include <vector>

#include "motionslam/core/camera.h"
#include "motionslam/map/frame.h"
#include "motionslam/map/map_point.h"
#include "motionslam/optim/pose_optimizer.h"
#include "motionslam/tracking/tracker.h"

namespace motionslam::tracking_detail {

/// A map point that is part of the map (not a temporary point of the last frame).
inline bool is_real(const MapPointPtr& p) {
  return p && !p->is_bad() && p->n_observations() > 0;
}

/// The pose observation of keypoint i's map point.
inline PoseObservation observation_of(const Frame& f, size_t i) {
  PoseObservation o;
  o.p_w = f.map_points()[i]->position();
  o.uv = Eigen::Vector2d(f.undistorted()[i].x, f.undistorted()[i].y);
  o.u_right = f.u_right(i);
  o.inv_sigma2 = f.inv_sigma2(i);
  return o;
}

class MovingForeground {
 public:
  /// The options, pose-optimiser options and camera are the tracker's and must outlive this;
  /// `max_frames` (TrackerOptions::max_frames) sets how long a group is remembered (10 x).
  MovingForeground(const MovingClusterOptions& options, const PoseOptimizerOptions& pose,
                   const PinholeRgbd& cam, int max_frames)
      : mo_(options), pose_(pose), cam_(cam), max_frames_(max_frames) {}

  /// A new frame of `n` keypoints: none on anything moving yet.
  void begin_frame(size_t n) {
    kp.assign(n, 0);
    found = false;
    matches = 0;
  }
  /// The frame was tracked: its keypoint flags become the last frame's.
  void end_frame() { last_kp = kp; }
  /// Forgets every flagged point and group (a new map).
  void reset() {
    moving_.clear();
    groups_.clear();
    last_kp.clear();
  }
  /// Whether `p` is flagged moving.
  bool is_moving(const MapPointPtr& p) const {
    return p && p->id() != UINT64_MAX && moving_.count(p->id()) > 0;
  }
  /// Some map point is flagged moving.
  bool any() const { return !moving_.empty(); }

  /// After the final pose: tests the two largest candidate groups; a moving one is flagged and
  /// the frame takes the rest's pose (then `reoptimize` runs, the tracker's pose optimisation).
  /// True when a group was found moving.
  bool test(Frame& f, const std::function<void(Frame&)>& reoptimize);
  /// Before the final pose: marks the region where the newest moving group is now and where the
  /// last frame's moving keypoints were (`last`: the last tracked frame, or null).
  void extend(Frame& f, const Frame* last);
  /// After the final pose: frees flagged points that fit the pose for release_frames frames in a
  /// row (`freed(keypoint)` for each) and forgets groups not seen moving for long.
  void release(Frame& f, const std::function<void(int)>& freed);

  std::vector<uint8_t> kp;       ///< per keypoint of this frame: on something moving
  std::vector<uint8_t> last_kp;  ///< the same for the last tracked frame
  bool found = false;            ///< test() found a moving group in this frame
  int matches = 0;               ///< matches to flagged points in this frame

 private:
  // Keypoint i is on the moving object of `group`: its real map point is flagged (fits reset), a
  // temporary one is dropped.
  void flag(Frame& f, size_t i, uint64_t group);

  struct MovingPoint {
    uint64_t group = 0;
    int fits = 0;  // frames in a row it fitted the camera's pose
  };
  const MovingClusterOptions& mo_;
  const PoseOptimizerOptions& pose_;
  const PinholeRgbd& cam_;
  int max_frames_;
  std::unordered_map<uint64_t, MovingPoint> moving_;  // map point id -> its group and fits
  std::map<uint64_t, uint64_t> groups_;               // group id -> last frame a point misfitted
  uint64_t next_group_ = 0;
};

}  // namespace motionslam::tracking_detail

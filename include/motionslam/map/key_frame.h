// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A keyframe: a Frame kept in the map (its keypoints, descriptors, depths, filter verdicts and
/// pose), the map point seen at each keypoint, its covisibility edges (weight = number of map
/// points shared with another keyframe) and its place in the spanning tree.
///
/// Thread safety: touched only while the Map's mutex is held (Map::mutex()).

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "motionslam/map/frame.h"
#include "motionslam/map/map_point.h"

namespace motionslam {

class KeyFrame : public std::enable_shared_from_this<KeyFrame> {
 public:
  /// Copies what the map needs from `f` (which must have a pose); no map points yet.
  KeyFrame(const Frame& f, uint64_t id);

  uint64_t id() const { return id_; }
  uint64_t frame_id() const { return frame_id_; }
  double timestamp() const { return timestamp_; }

  // ---- features (as in the frame) ----
  size_t size() const { return keypoints_.size(); }
  const std::vector<cv::KeyPoint>& keypoints() const { return keypoints_; }
  const std::vector<cv::Point2f>& undistorted() const { return undistorted_; }
  const cv::Mat& descriptors() const { return descriptors_; }
  float depth(size_t i) const { return depth_[i]; }      ///< m; 0 = none
  float u_right(size_t i) const { return u_right_[i]; }  ///< px; < 0 = none
  bool is_close(size_t i) const { return depth_[i] > 0 && depth_[i] < th_depth_m_; }
  bool is_static(size_t i) const { return is_static_[i] != 0; }
  double inv_sigma2(size_t i) const;
  const std::vector<double>& scales() const { return scales_; }
  const PinholeRgbd& camera() const { return cam_; }
  std::vector<int> in_area(float u, float v, float r, int min_level = 0, int max_level = -1) const {
    return grid_.in_area(u, v, r, min_level, max_level);
  }
  const KeypointGrid& grid() const { return grid_; }
  bool in_image(float u, float v) const {
    return u >= min_x_ && u < max_x_ && v >= min_y_ && v < max_y_;
  }
  /// World point of keypoint i from its depth (depth must be > 0).
  Vec3 unproject_world(size_t i) const;

  // ---- pose ----
  const SE3& T_cw() const { return T_cw_; }
  const SE3& T_wc() const { return T_wc_; }
  Vec3 center() const { return T_wc_.translation(); }
  void set_pose(const SE3& T_cw);

  // ---- map points ----
  const std::vector<MapPointPtr>& map_points() const { return points_; }
  const MapPointPtr& map_point(size_t i) const { return points_[i]; }
  void set_map_point(size_t i, MapPointPtr p) { points_[i] = std::move(p); }
  void erase_map_point(size_t i) { points_[i].reset(); }
  /// Number of good map points with at least `min_obs` weighted observations
  /// (MapPoint::weighted_observations).
  int tracked_points(int min_obs) const;
  /// Median depth (m) of its map points in its camera frame (0 when none).
  double median_depth() const;

  // ---- covisibility ----
  /// Rebuilds this keyframe's edges from its map points (threshold 15 shared points; the best
  /// neighbour is always kept), updates the neighbours' edges, and on first call attaches the
  /// keyframe to the spanning tree under its strongest neighbour.
  void update_connections();
  void add_connection(KeyFrame* kf, int weight);
  void erase_connection(const KeyFrame* kf);
  /// Neighbours by decreasing weight (ties: smaller id first), at most n (n < 0: all).
  std::vector<KeyFrame*> best_covisibles(int n) const;
  /// Neighbours with weight >= w, by decreasing weight.
  std::vector<KeyFrame*> covisibles_with_weight(int w) const;
  int weight(const KeyFrame* kf) const;

  // ---- spanning tree ----
  KeyFrame* parent() const { return parent_.get(); }
  const std::map<uint64_t, KeyFrame*>& children() const { return children_; }
  void change_parent(const std::shared_ptr<KeyFrame>& p);
  /// The first keyframe of the map: root of the spanning tree, never culled (set by Map).
  bool is_root() const { return root_; }
  void mark_root() { root_ = true; }

  /// Culls the keyframe: drops its observations, reattaches its children to the spanning tree,
  /// and keeps only what the trajectory needs (parent and relative pose). The first keyframe
  /// and those marked `not_erase` are never culled (returns false).
  bool set_bad();
  bool is_bad() const { return bad_; }
  /// Pose relative to the parent, valid once bad (T_c_parent).
  const SE3& T_c_parent() const { return T_cp_; }
  bool not_erase = false;

  /// Per-run scratch of the tracker and mapper (avoids sets of pointers).
  uint64_t local_for_frame = UINT64_MAX;
  uint64_t shared_for_pass = 0;  ///< the tracker's count that shared_points belongs to
  int shared_points = 0;         ///< matches of the frame being tracked that this keyframe sees
  uint64_t reloc_query_frame = UINT64_MAX;
  uint64_t ba_local_for_kf = UINT64_MAX;
  uint64_t ba_fixed_for_kf = UINT64_MAX;

 private:
  friend struct MapFileAccess;  // map_file.cc restores saved keyframes
  KeyFrame() = default;
  void sort_connections();

  uint64_t id_ = 0, frame_id_ = 0;
  double timestamp_ = 0;
  PinholeRgbd cam_;
  float th_depth_m_ = 0;
  std::vector<cv::KeyPoint> keypoints_;
  std::vector<cv::Point2f> undistorted_;
  cv::Mat descriptors_;
  std::vector<float> depth_, u_right_;
  std::vector<uint8_t> is_static_;
  std::vector<double> scales_;
  KeypointGrid grid_;
  float min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0;
  SE3 T_cw_, T_wc_, T_cp_;
  std::vector<MapPointPtr> points_;
  std::map<uint64_t, std::pair<KeyFrame*, int>> connections_;
  std::vector<std::pair<int, KeyFrame*>> ordered_;  // by weight desc, then id
  std::shared_ptr<KeyFrame> parent_;
  std::map<uint64_t, KeyFrame*> children_;
  bool first_connection_ = true;
  bool root_ = false;
  bool bad_ = false;
};

using KeyFramePtr = std::shared_ptr<KeyFrame>;

}  // namespace motionslam

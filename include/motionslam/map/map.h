// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The map: keyframes and map points by id (so every iteration order is deterministic), id
/// counters, and the one mutex that guards all of it. The tracker and the local mapper hold
/// mutex() while they read or change keyframes, map points or their links.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "motionslam/map/key_frame.h"
#include "motionslam/map/map_point.h"

namespace motionslam {

class Map {
 public:
  std::mutex& mutex() const { return mutex_; }

  void add_keyframe(const KeyFramePtr& kf);
  void erase_keyframe(uint64_t id);
  void add_point(const MapPointPtr& p);
  void erase_point(uint64_t id);
  /// Removes the points that turned bad (culled, fused, or left with one observation).
  size_t purge_bad_points();

  const std::map<uint64_t, KeyFramePtr>& keyframes() const { return keyframes_; }
  const std::map<uint64_t, MapPointPtr>& points() const { return points_; }
  KeyFramePtr keyframe(uint64_t id) const;
  size_t n_keyframes() const { return keyframes_.size(); }
  size_t n_points() const { return points_.size(); }

  uint64_t new_keyframe_id() { return next_kf_id_++; }
  uint64_t new_point_id() { return next_point_id_++; }
  /// Largest keyframe id handed out so far + 1.
  uint64_t keyframe_id_bound() const { return next_kf_id_; }

  /// Id of the first keyframe (never culled), UINT64_MAX when empty.
  uint64_t origin_id() const { return origin_id_; }

  /// Drops every keyframe and point (a reset after tracking was lost on a tiny map).
  void clear();

 private:
  friend struct MapFileAccess;  // map_file.cc restores a saved map
  mutable std::mutex mutex_;
  std::map<uint64_t, KeyFramePtr> keyframes_;
  std::map<uint64_t, MapPointPtr> points_;
  uint64_t next_kf_id_ = 0, next_point_id_ = 0;
  uint64_t origin_id_ = UINT64_MAX;
};

}  // namespace motionslam

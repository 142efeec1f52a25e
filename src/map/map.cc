// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/map/map.h"

namespace motionslam {

void Map::add_keyframe(const KeyFramePtr& kf) {
  if (keyframes_.empty() && origin_id_ == UINT64_MAX) {
    origin_id_ = kf->id();
    kf->mark_root();
  }
  keyframes_[kf->id()] = kf;
}

void Map::erase_keyframe(uint64_t id) {
  keyframes_.erase(id);
}

void Map::add_point(const MapPointPtr& p) {
  points_[p->id()] = p;
}

void Map::erase_point(uint64_t id) {
  points_.erase(id);
}

KeyFramePtr Map::keyframe(uint64_t id) const {
  auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : it->second;
}

size_t Map::purge_bad_points() {
  size_t n = 0;
  for (auto it = points_.begin(); it != points_.end();) {
    if (it->second->is_bad()) {
      it = points_.erase(it);
      ++n;
    } else {
      ++it;
    }
  }
  return n;
}

void Map::clear() {
  for (auto& [id, p] : points_) p->set_bad();
  points_.clear();
  keyframes_.clear();
  origin_id_ = UINT64_MAX;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/map/map_point.h"

#include <algorithm>
#include <cmath>

#include "motionslam/core/stats.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/map/key_frame.h"

namespace motionslam {

MapPoint::MapPoint(uint64_t id, const Vec3& p_w, uint64_t first_kf_id, uint64_t first_frame_id)
    : id_(id), first_kf_id_(first_kf_id), first_frame_id_(first_frame_id), p_w_(p_w) {}

bool MapPoint::observed_by(const KeyFrame* kf) const {
  return obs_.count(kf->id()) != 0;
}

int MapPoint::weighted_observations(int at_most) const {
  int n = 0;
  for (auto it = obs_.begin(); it != obs_.end() && n < at_most; ++it)
    n += it->second.first->u_right(it->second.second) >= 0 ? 2 : 1;
  return n;
}

int MapPoint::index_in(const KeyFrame* kf) const {
  auto it = obs_.find(kf->id());
  return it == obs_.end() ? -1 : it->second.second;
}

void MapPoint::add_observation(KeyFrame* kf, int keypoint) {
  if (obs_.empty()) reference_ = kf;
  obs_[kf->id()] = {kf, keypoint};
  if (reference_ == kf) reference_index_ = keypoint;
}

void MapPoint::erase_observation(const KeyFrame* kf) {
  if (obs_.erase(kf->id()) == 0) return;
  if (reference_ == kf) {
    reference_ = obs_.empty() ? nullptr : obs_.begin()->second.first;
    reference_index_ = obs_.empty() ? -1 : obs_.begin()->second.second;
  }
  if (obs_.size() < 2) set_bad();
}

void MapPoint::set_bad() {
  bad_ = true;
  Observations obs;
  obs.swap(obs_);
  reference_index_ = -1;
  for (auto& [id, o] : obs) {
    KeyFrame* kf = o.first;
    if (kf->map_point(o.second).get() == this) kf->erase_map_point(o.second);
  }
}

void MapPoint::replace_with(const std::shared_ptr<MapPoint>& by) {
  if (by.get() == this || bad_) return;
  Observations obs;
  obs.swap(obs_);
  reference_index_ = -1;
  bad_ = true;
  replaced_ = by;
  for (auto& [id, o] : obs) {
    KeyFrame* kf = o.first;
    if (kf->map_point(o.second).get() != this) continue;
    if (!by->observed_by(kf)) {
      kf->set_map_point(o.second, by);
      by->add_observation(kf, o.second);
    } else {
      kf->erase_map_point(o.second);
    }
  }
  by->increase_found(found_);
  by->increase_visible(visible_);
  by->compute_distinctive_descriptor();
}

void MapPoint::update_normal_and_depth() {
  if (bad_ || obs_.empty() || reference_ == nullptr) return;
  Vec3 n = Vec3::Zero();
  for (const auto& [id, o] : obs_) {
    const Vec3 d = p_w_ - o.first->center();
    const double len = d.norm();
    if (len > 0) n += d / len;
  }
  normal_ = n / static_cast<double>(obs_.size());
  const int idx = index_in(reference_);
  if (idx < 0) return;
  const double dist = (p_w_ - reference_->center()).norm();
  const auto& scales = reference_->scales();
  const int level = reference_->keypoints()[idx].octave;
  max_distance_ = static_cast<float>(dist * scales[level]);
  min_distance_ = static_cast<float>(max_distance_ / scales.back());
}

void MapPoint::compute_distinctive_descriptor() {
  std::vector<const uint8_t*> d;
  for (const auto& [id, o] : obs_)
    if (!o.first->is_bad()) d.push_back(o.first->descriptors().ptr<uint8_t>(o.second));
  if (d.empty()) return;
  const size_t n = d.size();
  std::vector<int> dist(n * n, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      dist[i * n + j] = dist[j * n + i] = OrbExtractor::distance(d[i], d[j]);
  size_t best = 0;
  int best_median = INT32_MAX;
  std::vector<int> row(n);
  for (size_t i = 0; i < n; ++i) {
    std::copy(dist.begin() + i * n, dist.begin() + (i + 1) * n, row.begin());
    const int median = select_rank(row, (n - 1) / 2);  // the lower median
    if (median < best_median) best_median = median, best = i;
  }
  descriptor_ = cv::Mat(1, 32, CV_8U);
  std::copy(d[best], d[best] + 32, descriptor_.ptr<uint8_t>());
}

namespace {
int level_at(float level0_distance, double distance, double log_scale_factor, int n_levels) {
  if (distance <= 0 || level0_distance <= 0) return 0;
  const int level =
      static_cast<int>(std::ceil(std::log(level0_distance / distance) / log_scale_factor));
  return std::clamp(level, 0, n_levels - 1);
}
}  // namespace

int MapPoint::predict_level(double distance, double log_scale_factor, int n_levels) const {
  return level_at(max_distance_, distance, log_scale_factor, n_levels);
}

MapPointView::MapPointView(const MapPointPtr& p)
    : point(p),
      p_w(p->position()),
      normal(p->normal()),
      descriptor(p->descriptor()),
      min_distance(p->min_distance()),
      max_distance(p->max_distance()),
      level0_distance(p->level0_distance()) {}

int MapPointView::predict_level(double distance, double log_scale_factor, int n_levels) const {
  return level_at(level0_distance, distance, log_scale_factor, n_levels);
}

}  // namespace motionslam

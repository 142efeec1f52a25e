// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/map/key_frame.h"

#include <algorithm>

#include "motionslam/core/error.h"
#include "motionslam/core/stats.h"

namespace motionslam {
namespace {
constexpr int kCovisibilityThreshold = 15;
}

KeyFrame::KeyFrame(const Frame& f, uint64_t id)
    : id_(id),
      frame_id_(f.id()),
      timestamp_(f.timestamp()),
      cam_(f.camera()),
      th_depth_m_(f.th_depth_m()),
      keypoints_(f.keypoints()),
      undistorted_(f.undistorted()),
      descriptors_(f.descriptors().clone()),
      is_static_(f.is_static()),
      scales_(f.scales()),
      grid_(f.grid()),
      points_(f.size()) {
  if (!f.has_pose()) throw Error(cat("keyframe from frame ", f.id(), " without a pose"));
  depth_.resize(f.size());
  u_right_.resize(f.size());
  for (size_t i = 0; i < f.size(); ++i) depth_[i] = f.depth(i), u_right_[i] = f.u_right(i);
  const cv::Rect2f b = f.bounds();
  min_x_ = b.x, min_y_ = b.y, max_x_ = b.x + b.width, max_y_ = b.y + b.height;
  set_pose(f.T_cw());
}

double KeyFrame::inv_sigma2(size_t i) const {
  const double s = scales_[keypoints_[i].octave];
  return 1.0 / (s * s);
}

Vec3 KeyFrame::unproject_world(size_t i) const {
  return T_wc_ * cam_.unproject(undistorted_[i].x, undistorted_[i].y, depth_[i]);
}

void KeyFrame::set_pose(const SE3& T_cw) {
  T_cw_ = T_cw;
  T_wc_ = T_cw.inverse();
}

int KeyFrame::tracked_points(int min_obs) const {
  int n = 0;
  for (const auto& p : points_)
    if (p && !p->is_bad() && p->weighted_observations(min_obs) >= min_obs) ++n;
  return n;
}

double KeyFrame::median_depth() const {
  std::vector<double> z;
  for (const auto& p : points_)
    if (p && !p->is_bad()) z.push_back((T_cw_ * p->position()).z());
  if (z.empty()) return 0.0;
  return median_upper(z);
}

void KeyFrame::sort_connections() {
  ordered_.clear();
  for (const auto& [id, c] : connections_) ordered_.push_back({c.second, c.first});
  std::stable_sort(ordered_.begin(), ordered_.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
}

void KeyFrame::add_connection(KeyFrame* kf, int weight) {
  auto it = connections_.find(kf->id());
  if (it != connections_.end() && it->second.second == weight) return;
  connections_[kf->id()] = {kf, weight};
  sort_connections();
}

void KeyFrame::erase_connection(const KeyFrame* kf) {
  if (connections_.erase(kf->id())) sort_connections();
}

void KeyFrame::update_connections() {
  std::map<uint64_t, std::pair<KeyFrame*, int>> counts;
  for (const auto& p : points_) {
    if (!p || p->is_bad()) continue;
    for (const auto& [id, o] : p->observations()) {
      if (id == id_ || o.first->is_bad()) continue;
      auto& c = counts[id];
      c.first = o.first;
      ++c.second;
    }
  }
  if (counts.empty()) return;
  KeyFrame* best = nullptr;
  int best_w = 0;
  std::map<uint64_t, std::pair<KeyFrame*, int>> edges;
  for (const auto& [id, c] : counts) {
    if (c.second > best_w) best_w = c.second, best = c.first;
    if (c.second >= kCovisibilityThreshold) {
      edges[id] = c;
      c.first->add_connection(this, c.second);
    }
  }
  if (edges.empty()) {
    edges[best->id()] = {best, best_w};
    best->add_connection(this, best_w);
  }
  // Neighbours that lost their edge to this keyframe.
  for (const auto& [id, c] : connections_)
    if (!edges.count(id)) c.first->erase_connection(this);
  connections_ = std::move(edges);
  sort_connections();
  if (first_connection_ && !ordered_.empty()) {
    first_connection_ = false;
    if (!parent_ && !root_) change_parent(ordered_.front().second->shared_from_this());
  }
}

std::vector<KeyFrame*> KeyFrame::best_covisibles(int n) const {
  std::vector<KeyFrame*> out;
  for (const auto& [w, kf] : ordered_) {
    if (n >= 0 && static_cast<int>(out.size()) >= n) break;
    out.push_back(kf);
  }
  return out;
}

std::vector<KeyFrame*> KeyFrame::covisibles_with_weight(int w) const {
  std::vector<KeyFrame*> out;
  for (const auto& [weight, kf] : ordered_) {
    if (weight < w) break;
    out.push_back(kf);
  }
  return out;
}

int KeyFrame::weight(const KeyFrame* kf) const {
  auto it = connections_.find(kf->id());
  return it == connections_.end() ? 0 : it->second.second;
}

void KeyFrame::change_parent(const std::shared_ptr<KeyFrame>& p) {
  if (p.get() == this) return;
  if (parent_) parent_->children_.erase(id_);
  parent_ = p;
  if (p) p->children_[id_] = this;
}

bool KeyFrame::set_bad() {
  if (bad_ || not_erase || root_ || !parent_) return false;  // the root stays
  for (const auto& [id, c] : connections_) c.first->erase_connection(this);
  for (size_t i = 0; i < points_.size(); ++i)
    if (points_[i]) {
      MapPointPtr p = points_[i];
      points_[i].reset();
      p->erase_observation(this);
    }
  connections_.clear();
  ordered_.clear();

  // Reattach the children: repeatedly pick the (child, candidate parent) pair with the strongest
  // covisibility, where candidates start as this keyframe's parent and grow by each reattached
  // child. Children with no link to any candidate go to this keyframe's parent.
  std::vector<KeyFrame*> candidates = {parent_.get()};
  std::map<uint64_t, KeyFrame*> children = children_;
  while (!children.empty()) {
    KeyFrame* best_child = nullptr;
    KeyFrame* best_parent = nullptr;
    int best_w = -1;
    for (const auto& [cid, child] : children) {
      if (child->is_bad()) continue;
      for (const auto& [w, nb] : child->ordered_) {
        if (w <= best_w) break;  // ordered by weight: nothing better further on
        if (std::find(candidates.begin(), candidates.end(), nb) != candidates.end()) {
          best_w = w, best_child = child, best_parent = nb;
          break;
        }
      }
    }
    if (!best_child) break;
    best_child->change_parent(best_parent->shared_from_this());
    candidates.push_back(best_child);
    children.erase(best_child->id());
  }
  for (const auto& [cid, child] : children) child->change_parent(parent_);
  parent_->children_.erase(id_);
  children_.clear();
  T_cp_ = T_cw_ * parent_->T_wc();
  bad_ = true;
  return true;
}

}  // namespace motionslam

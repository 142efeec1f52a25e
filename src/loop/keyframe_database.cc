// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/loop/keyframe_database.h"

#include <algorithm>
#include <set>

namespace motionslam {

BowVector keyframe_bow(const Vocabulary& voc, const KeyFrame& kf) {
  std::vector<uint8_t> mask(kf.size());
  for (size_t i = 0; i < kf.size(); ++i) mask[i] = kf.is_static(i);
  return voc.transform(kf.descriptors(), &mask);
}

void KeyFrameDatabase::add(const KeyFramePtr& kf, const BowVector& bow) {
  std::lock_guard<std::mutex> lk(mutex_);
  const uint64_t id = kf->id();
  if (entries_.count(id)) {
    for (const auto& [w, v] : entries_[id].bow) {
      auto& ids = inverted_[w];
      ids.erase(std::remove(ids.begin(), ids.end(), id), ids.end());
    }
  }
  if (inverted_.size() < voc_.n_words()) inverted_.resize(voc_.n_words());
  entries_[id] = {kf, bow};
  for (const auto& [w, v] : bow) {
    if (w >= inverted_.size()) inverted_.resize(w + 1);
    auto& ids = inverted_[w];
    ids.insert(std::upper_bound(ids.begin(), ids.end(), id), id);
  }
}

void KeyFrameDatabase::erase(uint64_t kf_id) {
  std::lock_guard<std::mutex> lk(mutex_);
  auto it = entries_.find(kf_id);
  if (it == entries_.end()) return;
  for (const auto& [w, v] : it->second.bow) {
    auto& ids = inverted_[w];
    ids.erase(std::remove(ids.begin(), ids.end(), kf_id), ids.end());
  }
  entries_.erase(it);
}

size_t KeyFrameDatabase::purge_bad() {
  std::vector<uint64_t> bad;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    for (const auto& [id, e] : entries_)
      if (e.kf->is_bad()) bad.push_back(id);
  }
  for (uint64_t id : bad) erase(id);
  return bad.size();
}

void KeyFrameDatabase::clear() {
  std::lock_guard<std::mutex> lk(mutex_);
  entries_.clear();
  inverted_.clear();
}

size_t KeyFrameDatabase::size() const {
  std::lock_guard<std::mutex> lk(mutex_);
  return entries_.size();
}

BowVector KeyFrameDatabase::bow(uint64_t kf_id) const {
  std::lock_guard<std::mutex> lk(mutex_);
  auto it = entries_.find(kf_id);
  return it == entries_.end() ? BowVector{} : it->second.bow;
}

template <typename Skip>
std::map<uint64_t, int> KeyFrameDatabase::common_words(const BowVector& bow, Skip skip) const {
  std::map<uint64_t, int> common;
  for (const auto& [w, v] : bow) {
    if (w >= inverted_.size()) continue;
    for (uint64_t id : inverted_[w]) {
      const Entry& e = entries_.at(id);
      if (e.kf->is_bad() || skip(*e.kf)) continue;
      ++common[id];
    }
  }
  return common;
}

std::vector<KeyFramePtr> KeyFrameDatabase::rank(const BowVector& bow,
                                                const std::map<uint64_t, int>& common,
                                                double min_score, size_t max_out,
                                                double common_ratio, double group_ratio) const {
  int max_common = 0;
  for (const auto& [id, n] : common) max_common = std::max(max_common, n);
  const int min_common = static_cast<int>(common_ratio * max_common);
  std::map<uint64_t, double> score;
  for (const auto& [id, n] : common) {
    if (n <= min_common) continue;
    const double s = Vocabulary::score(bow, entries_.at(id).bow);
    if (s >= min_score) score[id] = s;
  }
  if (score.empty()) return {};
  // Accumulate over the covisibility group; the group's best keyframe represents it.
  struct Group {
    double acc;
    uint64_t best;
  };
  std::vector<Group> groups;
  double best_acc = 0;
  for (const auto& [id, s] : score) {
    const KeyFrame& kf = *entries_.at(id).kf;
    double acc = s, best_s = s;
    uint64_t best = id;
    for (KeyFrame* n : kf.best_covisibles(10)) {
      auto it = score.find(n->id());
      if (it == score.end()) continue;
      acc += it->second;
      if (it->second > best_s) best_s = it->second, best = n->id();
    }
    groups.push_back({acc, best});
    best_acc = std::max(best_acc, acc);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return a.acc > b.acc; });
  std::vector<KeyFramePtr> out;
  std::set<uint64_t> taken;
  for (const Group& g : groups) {
    if (g.acc < group_ratio * best_acc) break;
    if (!taken.insert(g.best).second) continue;
    out.push_back(entries_.at(g.best).kf);
    if (out.size() >= max_out) break;
  }
  return out;
}

std::vector<KeyFramePtr> KeyFrameDatabase::loop_candidates(const KeyFrame& kf, const BowVector& bow,
                                                           double min_score) const {
  std::set<uint64_t> excluded = {kf.id()};
  for (KeyFrame* n : kf.best_covisibles(-1)) excluded.insert(n->id());
  std::lock_guard<std::mutex> lk(mutex_);
  const auto common =
      common_words(bow, [&](const KeyFrame& k) { return excluded.count(k.id()) != 0; });
  return rank(bow, common, min_score, SIZE_MAX, 0.8, 0.75);
}

std::vector<KeyFramePtr> KeyFrameDatabase::relocalization_candidates(const BowVector& bow,
                                                                     size_t max_candidates) const {
  std::lock_guard<std::mutex> lk(mutex_);
  const auto common = common_words(bow, [](const KeyFrame&) { return false; });
  // Wider than for loops: the tracker checks every candidate geometrically, and a lost camera
  // may see a place that only part of one keyframe shows.
  return rank(bow, common, 0.0, max_candidates, 0.5, 0.0);
}

}  // namespace motionslam

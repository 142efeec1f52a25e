// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/loop/keyframe_database.h"

#include <flann/flann.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam {

namespace {
constexpr size_t kLshNeighbours = 8;      // per query descriptor
constexpr unsigned kLshMaxDistance = 50;  // Hamming (kOrbThLow)
}  // namespace

const char* to_string(PlaceIndex k) {
  return k == PlaceIndex::Lsh ? "lsh" : "bow";
}

PlaceIndex parse_place_index(const std::string& s) {
  if (s == "bow") return PlaceIndex::Bow;
  if (s == "lsh") return PlaceIndex::Lsh;
  throw Error(cat("Loop.Database: '", s, "' is not an index (bow or lsh)"));
}

BowVector keyframe_bow(const Vocabulary& voc, const KeyFrame& kf) {
  std::vector<uint8_t> mask(kf.size());
  for (size_t i = 0; i < kf.size(); ++i) mask[i] = kf.is_static(i);
  return voc.transform(kf.descriptors(), &mask);
}

// The FLANN LSH index over every stored descriptor. FLANN keeps pointers to the rows, so each
// keyframe's rows stay in `blocks` until clear(); removed rows are only marked.
struct KeyFrameDatabase::Lsh {
  using Index = flann::Index<flann::Hamming<unsigned char>>;
  explicit Lsh(const LshParams& p) : params(p) {}
  LshParams params;
  std::unique_ptr<Index> index;
  std::vector<std::unique_ptr<uint8_t[]>> blocks;
  std::vector<uint64_t> owner;                        // FLANN point id -> keyframe id
  std::map<uint64_t, std::vector<size_t>> points_of;  // keyframe id -> FLANN point ids

  void add(uint64_t kf_id, const cv::Mat& desc, const std::vector<uint8_t>* mask) {
    std::vector<int> rows;
    for (int r = 0; r < desc.rows; ++r)
      if (!mask || (*mask)[r]) rows.push_back(r);
    if (rows.empty()) return;
    std::unique_ptr<uint8_t[]> block(new uint8_t[rows.size() * 32]);
    for (size_t k = 0; k < rows.size(); ++k)
      std::copy_n(desc.ptr<uint8_t>(rows[k]), 32, block.get() + 32 * k);
    flann::Matrix<unsigned char> m(block.get(), rows.size(), 32);
    if (!index) {
      index = std::make_unique<Index>(
          m, flann::LshIndexParams(static_cast<unsigned>(params.tables),
                                   static_cast<unsigned>(params.key_bits),
                                   static_cast<unsigned>(params.probe_level)));
      index->buildIndex();
    } else {
      index->addPoints(m);
    }
    auto& ids = points_of[kf_id];
    for (size_t k = 0; k < rows.size(); ++k) {
      ids.push_back(owner.size());
      owner.push_back(kf_id);
    }
    blocks.push_back(std::move(block));
  }

  void erase(uint64_t kf_id) {
    auto it = points_of.find(kf_id);
    if (it == points_of.end()) return;
    for (size_t id : it->second) index->removePoint(id);
    points_of.erase(it);
  }

  // Votes per keyframe: each query row votes once for every keyframe among its neighbours.
  std::map<uint64_t, int> votes(const cv::Mat& desc, const std::vector<uint8_t>* mask) const {
    std::map<uint64_t, int> v;
    if (!index || points_of.empty()) return v;
    std::vector<unsigned char> q;
    for (int r = 0; r < desc.rows; ++r)
      if (!mask || (*mask)[r]) q.insert(q.end(), desc.ptr<uint8_t>(r), desc.ptr<uint8_t>(r) + 32);
    if (q.empty()) return v;
    flann::Matrix<unsigned char> qm(q.data(), q.size() / 32, 32);
    std::vector<std::vector<size_t>> idx;
    std::vector<std::vector<unsigned int>> dist;
    index->knnSearch(qm, idx, dist, kLshNeighbours, flann::SearchParams(-1));
    std::vector<uint64_t> kfs;
    for (size_t i = 0; i < idx.size(); ++i) {
      kfs.clear();
      for (size_t j = 0; j < idx[i].size(); ++j)
        if (dist[i][j] <= kLshMaxDistance && idx[i][j] < owner.size())
          kfs.push_back(owner[idx[i][j]]);
      std::sort(kfs.begin(), kfs.end());
      kfs.erase(std::unique(kfs.begin(), kfs.end()), kfs.end());
      for (uint64_t k : kfs) ++v[k];
    }
    return v;
  }
};

KeyFrameDatabase::KeyFrameDatabase(const Vocabulary& voc, PlaceIndex kind, const LshParams& lsh)
    : voc_(voc), kind_(kind) {
  if (lsh.tables < 1 || lsh.tables > 64 || lsh.key_bits < 1 || lsh.key_bits > 32 ||
      lsh.probe_level < 0 || lsh.probe_level > 3)
    throw Error(cat("keyframe database: LSH parameters out of range (tables ", lsh.tables,
                    " in [1, 64], key bits ", lsh.key_bits, " in [1, 32], probe level ",
                    lsh.probe_level, " in [0, 3])"));
  if (kind_ == PlaceIndex::Lsh) lsh_ = std::make_unique<Lsh>(lsh);
}

KeyFrameDatabase::~KeyFrameDatabase() = default;

void KeyFrameDatabase::add(const KeyFramePtr& kf, const BowVector& bow) {
  std::lock_guard<std::mutex> lk(mutex_);
  const uint64_t id = kf->id();
  if (entries_.count(id)) erase_locked(id);
  if (inverted_.size() < voc_.n_words()) inverted_.resize(voc_.n_words());
  std::vector<uint8_t> mask(kf->size());
  int n = 0;
  for (size_t i = 0; i < kf->size(); ++i) {
    mask[i] = kf->is_static(i);
    n += mask[i];
  }
  entries_[id] = {kf, bow, n};
  for (const auto& [w, v] : bow) {
    if (w >= inverted_.size()) inverted_.resize(w + 1);
    auto& ids = inverted_[w];
    ids.insert(std::upper_bound(ids.begin(), ids.end(), id), id);
  }
  if (lsh_) lsh_->add(id, kf->descriptors(), &mask);
}

void KeyFrameDatabase::erase_locked(uint64_t kf_id) {
  auto it = entries_.find(kf_id);
  if (it == entries_.end()) return;
  for (const auto& [w, v] : it->second.bow) {
    auto& ids = inverted_[w];
    ids.erase(std::remove(ids.begin(), ids.end(), kf_id), ids.end());
  }
  if (lsh_) lsh_->erase(kf_id);
  entries_.erase(it);
}

void KeyFrameDatabase::erase(uint64_t kf_id) {
  std::lock_guard<std::mutex> lk(mutex_);
  erase_locked(kf_id);
}

size_t KeyFrameDatabase::purge_bad() {
  std::lock_guard<std::mutex> lk(mutex_);
  std::vector<uint64_t> bad;
  for (const auto& [id, e] : entries_)
    if (e.kf->is_bad()) bad.push_back(id);
  for (uint64_t id : bad) erase_locked(id);
  return bad.size();
}

void KeyFrameDatabase::clear() {
  std::lock_guard<std::mutex> lk(mutex_);
  entries_.clear();
  inverted_.clear();
  if (lsh_) lsh_ = std::make_unique<Lsh>(lsh_->params);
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
std::map<uint64_t, int> KeyFrameDatabase::common(const PlaceQuery& q, Skip skip) const {
  std::map<uint64_t, int> c;
  if (lsh_) {
    if (!q.descriptors) throw Error("keyframe database: an lsh query needs descriptors");
    for (const auto& [id, n] : lsh_->votes(*q.descriptors, q.mask)) {
      auto it = entries_.find(id);
      if (it == entries_.end() || it->second.kf->is_bad() || skip(*it->second.kf)) continue;
      c[id] = n;
    }
    return c;
  }
  if (!q.bow) throw Error("keyframe database: a bow query needs its vector");
  for (const auto& [w, v] : *q.bow) {
    if (w >= inverted_.size()) continue;
    for (uint64_t id : inverted_[w]) {
      const Entry& e = entries_.at(id);
      if (e.kf->is_bad() || skip(*e.kf)) continue;
      ++c[id];
    }
  }
  return c;
}

double KeyFrameDatabase::score_of(const PlaceQuery& q, uint64_t id, int common) const {
  const Entry& e = entries_.at(id);
  if (!lsh_) return Vocabulary::score(*q.bow, e.bow);
  int nq = 0;
  if (q.mask)
    for (uint8_t m : *q.mask) nq += m != 0;
  else
    nq = q.descriptors->rows;
  if (nq <= 0 || e.n_descriptors <= 0) return 0;
  return std::min(1.0, common / std::sqrt(static_cast<double>(nq) * e.n_descriptors));
}

std::vector<KeyFramePtr> KeyFrameDatabase::rank(const PlaceQuery& q,
                                                const std::map<uint64_t, int>& common,
                                                double min_score, size_t max_out,
                                                double common_ratio, double group_ratio) const {
  int max_common = 0;
  for (const auto& [id, n] : common) max_common = std::max(max_common, n);
  const int min_common = static_cast<int>(common_ratio * max_common);
  std::map<uint64_t, double> score;
  for (const auto& [id, n] : common) {
    if (n <= min_common) continue;
    const double s = score_of(q, id, n);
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
  std::vector<uint8_t> mask(kf.size());
  for (size_t i = 0; i < kf.size(); ++i) mask[i] = kf.is_static(i);
  const PlaceQuery q{&kf.descriptors(), &mask, &bow};
  std::lock_guard<std::mutex> lk(mutex_);
  const auto c = common(q, [&](const KeyFrame& k) { return excluded.count(k.id()) != 0; });
  return rank(q, c, min_score, SIZE_MAX, 0.8, 0.75);
}

std::vector<KeyFramePtr> KeyFrameDatabase::loop_candidates(const KeyFrame& kf,
                                                           const BowVector& bow) const {
  const std::vector<KeyFrame*> covisible = kf.best_covisibles(-1);
  std::set<uint64_t> excluded = {kf.id()};
  for (KeyFrame* n : covisible) excluded.insert(n->id());
  std::vector<uint8_t> mask(kf.size());
  for (size_t i = 0; i < kf.size(); ++i) mask[i] = kf.is_static(i);
  const PlaceQuery q{&kf.descriptors(), &mask, &bow};
  std::lock_guard<std::mutex> lk(mutex_);
  // The weakest covisible neighbour's score is the bar a place must clear.
  double min_score = 1.0;
  bool any = false;
  std::map<uint64_t, int> all;
  if (lsh_) all = common(q, [](const KeyFrame&) { return false; });
  for (KeyFrame* n : covisible) {
    if (n->is_bad()) continue;
    auto e = entries_.find(n->id());
    if (e == entries_.end() || (!lsh_ && e->second.bow.empty())) continue;
    double s;
    if (lsh_) {
      auto it = all.find(n->id());
      s = it == all.end() ? 0.0 : score_of(q, n->id(), it->second);
    } else {
      s = Vocabulary::score(bow, e->second.bow);
    }
    min_score = std::min(min_score, s);
    any = true;
  }
  if (!any) min_score = 0;
  std::map<uint64_t, int> c;
  if (lsh_) {
    for (const auto& [id, n] : all)
      if (!excluded.count(id)) c[id] = n;
  } else {
    c = common(q, [&](const KeyFrame& k) { return excluded.count(k.id()) != 0; });
  }
  return rank(q, c, min_score, SIZE_MAX, 0.8, 0.75);
}

std::vector<KeyFramePtr> KeyFrameDatabase::relocalization_candidates(const BowVector& bow,
                                                                     size_t max_candidates) const {
  return relocalization_candidates(PlaceQuery{nullptr, nullptr, &bow}, max_candidates);
}

std::vector<KeyFramePtr> KeyFrameDatabase::relocalization_candidates(const PlaceQuery& q,
                                                                     size_t max_candidates) const {
  std::lock_guard<std::mutex> lk(mutex_);
  const auto c = common(q, [](const KeyFrame&) { return false; });
  // Wider than for loops: the tracker checks every candidate geometrically, and a lost camera
  // may see a place that only part of one keyframe shows.
  return rank(q, c, 0.0, max_candidates, 0.5, 0.0);
}

std::vector<std::pair<KeyFramePtr, double>> KeyFrameDatabase::scores(const PlaceQuery& q) const {
  std::lock_guard<std::mutex> lk(mutex_);
  const auto c = common(q, [](const KeyFrame&) { return false; });
  std::vector<std::pair<KeyFramePtr, double>> out;
  for (const auto& [id, n] : c) out.push_back({entries_.at(id).kf, score_of(q, id, n)});
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/loop/vocabulary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "motionslam/feature/orb_extractor.h"

namespace motionslam {
namespace {

constexpr char kMagic[8] = {'M', 'S', 'V', 'O', 'C', 'A', 'B', '\0'};
constexpr uint32_t kVersion = 1;
constexpr size_t kNodeBytes = 4 + 4 + 4 + 32;

using Desc = const uint8_t*;

// Bitwise majority of a set of descriptors (ties: bit 0).
void majority(const std::vector<Desc>& ds, uint8_t out[32]) {
  int count[256] = {};
  for (Desc d : ds)
    for (int b = 0; b < 256; ++b) count[b] += (d[b >> 3] >> (7 - (b & 7))) & 1;
  std::memset(out, 0, 32);
  const int half = static_cast<int>(ds.size());
  for (int b = 0; b < 256; ++b)
    if (2 * count[b] > half) out[b >> 3] |= static_cast<uint8_t>(1u << (7 - (b & 7)));
}

// k-majority clustering of `ds` into at most k groups (k-means++ seeding, Hamming distance).
std::vector<std::vector<Desc>> cluster(const std::vector<Desc>& ds, int k, int iterations, Rng& rng,
                                       std::vector<std::array<uint8_t, 32>>& centres) {
  centres.clear();
  if (static_cast<int>(ds.size()) <= k) {
    std::vector<std::vector<Desc>> groups;
    for (Desc d : ds) {
      std::array<uint8_t, 32> c;
      std::memcpy(c.data(), d, 32);
      // Identical descriptors share one leaf.
      bool dup = false;
      for (size_t g = 0; g < centres.size(); ++g)
        if (std::memcmp(centres[g].data(), d, 32) == 0) groups[g].push_back(d), dup = true;
      if (dup) continue;
      centres.push_back(c);
      groups.push_back({d});
    }
    return groups;
  }
  // k-means++ seeding.
  std::vector<double> d2(ds.size(), 0);
  std::array<uint8_t, 32> c0;
  std::memcpy(c0.data(), ds[rng.uniform_int(ds.size())], 32);
  centres.push_back(c0);
  while (static_cast<int>(centres.size()) < k) {
    double total = 0;
    for (size_t i = 0; i < ds.size(); ++i) {
      const int dist = OrbExtractor::distance(ds[i], centres.back().data());
      const double v = static_cast<double>(dist) * dist;
      d2[i] = centres.size() == 1 ? v : std::min(d2[i], v);
      total += d2[i];
    }
    if (total <= 0) break;  // every descriptor equals a centre
    double r = rng.uniform() * total;
    size_t pick = ds.size() - 1;
    for (size_t i = 0; i < ds.size(); ++i) {
      r -= d2[i];
      if (r <= 0) {
        pick = i;
        break;
      }
    }
    std::array<uint8_t, 32> c;
    std::memcpy(c.data(), ds[pick], 32);
    centres.push_back(c);
  }
  std::vector<int> assign(ds.size(), -1);
  std::vector<std::vector<Desc>> groups;
  for (int it = 0; it < std::max(1, iterations); ++it) {
    bool changed = false;
    for (size_t i = 0; i < ds.size(); ++i) {
      int best = 0, best_d = 257;
      for (size_t c = 0; c < centres.size(); ++c) {
        const int dist = OrbExtractor::distance(ds[i], centres[c].data());
        if (dist < best_d) best_d = dist, best = static_cast<int>(c);
      }
      if (assign[i] != best) assign[i] = best, changed = true;
    }
    groups.assign(centres.size(), {});
    for (size_t i = 0; i < ds.size(); ++i) groups[assign[i]].push_back(ds[i]);
    if (!changed && it > 0) break;
    for (size_t c = 0; c < centres.size(); ++c)
      if (!groups[c].empty()) majority(groups[c], centres[c].data());
  }
  // Drop empty clusters.
  std::vector<std::vector<Desc>> out;
  std::vector<std::array<uint8_t, 32>> kept;
  for (size_t c = 0; c < centres.size(); ++c)
    if (!groups[c].empty()) out.push_back(std::move(groups[c])), kept.push_back(centres[c]);
  centres = std::move(kept);
  return out;
}

}  // namespace

void VocabularyTrainOptions::validate() const {
  if (branching < 2 || branching > 64) throw Error("vocabulary: branching must be in [2, 64]");
  if (depth < 1 || depth > 8) throw Error("vocabulary: depth must be in [1, 8]");
  if (iterations < 1) throw Error("vocabulary: iterations must be >= 1");
}

Vocabulary Vocabulary::train(const std::vector<cv::Mat>& images,
                             const VocabularyTrainOptions& opt) {
  opt.validate();
  std::vector<Desc> all;
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& m = images[i];
    if (m.empty()) continue;
    if (m.type() != CV_8UC1 || m.cols != 32)
      throw Error(cat("vocabulary: descriptors of image ", i, " are not 32-byte CV_8U rows"));
    for (int r = 0; r < m.rows; ++r) all.push_back(m.ptr<uint8_t>(r));
  }
  if (all.empty()) throw Error("vocabulary: no descriptors to train on");
  Vocabulary v;
  v.branching_ = opt.branching;
  v.depth_ = opt.depth;
  v.nodes_.emplace_back();
  Rng rng(opt.seed);
  // Breadth-first so that children of a node are contiguous.
  struct Work {
    uint32_t node;
    int level;
    std::vector<Desc> ds;
  };
  std::vector<Work> queue;
  queue.push_back({0, 0, std::move(all)});
  for (size_t q = 0; q < queue.size(); ++q) {
    Work w = std::move(queue[q]);
    if (w.level >= opt.depth || w.ds.size() <= 1) continue;
    std::vector<std::array<uint8_t, 32>> centres;
    auto groups = cluster(w.ds, opt.branching, opt.iterations, rng, centres);
    if (groups.size() <= 1 && w.level > 0) continue;  // nothing to split
    v.nodes_[w.node].first_child = static_cast<uint32_t>(v.nodes_.size());
    v.nodes_[w.node].n_children = static_cast<uint32_t>(groups.size());
    for (size_t g = 0; g < groups.size(); ++g) {
      Node n;
      std::memcpy(n.desc, centres[g].data(), 32);
      v.nodes_.push_back(n);
      queue.push_back(
          {static_cast<uint32_t>(v.nodes_.size() - 1), w.level + 1, std::move(groups[g])});
    }
  }
  v.index_words();
  // idf from the training images: log(N / images containing the word).
  std::vector<int> n_images(v.words_.size(), 0);
  int n_nonempty = 0;
  std::vector<uint8_t> seen(v.words_.size());
  for (const cv::Mat& m : images) {
    if (m.empty()) continue;
    ++n_nonempty;
    std::fill(seen.begin(), seen.end(), 0);
    for (int r = 0; r < m.rows; ++r) seen[v.word(m.ptr<uint8_t>(r))] = 1;
    for (size_t w = 0; w < seen.size(); ++w) n_images[w] += seen[w];
  }
  for (size_t w = 0; w < v.words_.size(); ++w)
    v.nodes_[v.words_[w]].weight =
        n_images[w] > 0
            ? static_cast<float>(std::log(static_cast<double>(n_nonempty) / n_images[w]))
            : static_cast<float>(std::log(static_cast<double>(n_nonempty)));
  return v;
}

void Vocabulary::index_words() {
  words_.clear();
  word_of_node_.assign(nodes_.size(), UINT32_MAX);
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].n_children == 0) {
      word_of_node_[i] = static_cast<uint32_t>(words_.size());
      words_.push_back(static_cast<uint32_t>(i));
    }
}

uint32_t Vocabulary::word(const uint8_t* d) const {
  uint32_t n = 0;
  while (nodes_[n].n_children > 0) {
    const Node& node = nodes_[n];
    uint32_t best = node.first_child;
    int best_d = 257;
    for (uint32_t c = node.first_child; c < node.first_child + node.n_children; ++c) {
      const int dist = OrbExtractor::distance(d, nodes_[c].desc);
      if (dist < best_d) best_d = dist, best = c;
    }
    n = best;
  }
  return word_of_node_[n];
}

BowVector Vocabulary::transform(const cv::Mat& descriptors,
                                const std::vector<uint8_t>* mask) const {
  BowVector out;
  if (nodes_.empty() || descriptors.empty()) return out;
  std::map<uint32_t, float> acc;
  for (int r = 0; r < descriptors.rows; ++r) {
    if (mask && !(*mask)[r]) continue;
    const uint32_t w = word(descriptors.ptr<uint8_t>(r));
    acc[w] += nodes_[words_[w]].weight;
  }
  double sum = 0;
  for (const auto& [w, v] : acc) sum += std::abs(v);
  if (sum <= 0) return out;
  out.reserve(acc.size());
  for (const auto& [w, v] : acc)
    if (v != 0) out.push_back({w, static_cast<float>(v / sum)});
  return out;
}

double Vocabulary::score(const BowVector& a, const BowVector& b) {
  // 1 - |a - b|_1 / 2 over L1-normalised vectors = sum over common words of
  // (|a_w| + |b_w| - |a_w - b_w|) / 2.
  double s = 0;
  auto i = a.begin(), j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (i->first < j->first) {
      ++i;
    } else if (j->first < i->first) {
      ++j;
    } else {
      const double x = i->second, y = j->second;
      s += std::abs(x) + std::abs(y) - std::abs(x - y);
      ++i, ++j;
    }
  }
  return 0.5 * s;
}

void Vocabulary::save(const std::string& path) const {
  if (nodes_.empty()) throw Error(cat(path, ": cannot save an empty vocabulary"));
  std::string bytes(kMagic, kMagic + 8);
  auto put32 = [&](uint32_t v) {
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<char>((v >> (8 * b)) & 0xff));
  };
  put32(kVersion);
  put32(static_cast<uint32_t>(branching_));
  put32(static_cast<uint32_t>(depth_));
  put32(static_cast<uint32_t>(nodes_.size()));
  for (const Node& n : nodes_) {
    put32(n.first_child);
    put32(n.n_children);
    uint32_t w;
    std::memcpy(&w, &n.weight, 4);
    put32(w);
    bytes.append(reinterpret_cast<const char*>(n.desc), 32);
  }
  write_text_atomically(path, bytes);
}

Vocabulary Vocabulary::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(cat(path, ": cannot open the vocabulary file"));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& what) { return Error(cat(path, ": vocabulary file ", what)); };
  if (bytes.size() < 24 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw fail("has the wrong magic (not a motionslam vocabulary)");
  auto get32 = [&](size_t off) {
    uint32_t v = 0;
    for (int b = 0; b < 4; ++b)
      v |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[off + b])) << (8 * b);
    return v;
  };
  const uint32_t version = get32(8);
  if (version != kVersion)
    throw fail(cat("has version ", version, "; this build reads version ", kVersion));
  Vocabulary v;
  const uint32_t branching = get32(12), depth = get32(16), n_nodes = get32(20);
  if (branching < 2 || branching > 64 || depth < 1 || depth > 8)
    throw fail(cat("has an invalid shape (branching ", branching, ", depth ", depth, ")"));
  if (n_nodes < 1 || n_nodes > 100000000u) throw fail(cat("has an invalid node count ", n_nodes));
  if (bytes.size() != 24 + static_cast<size_t>(n_nodes) * kNodeBytes)
    throw fail(cat("is ", bytes.size(), " bytes; ", n_nodes, " nodes need ",
                   24 + static_cast<size_t>(n_nodes) * kNodeBytes, " (truncated or corrupt)"));
  v.branching_ = static_cast<int>(branching);
  v.depth_ = static_cast<int>(depth);
  v.nodes_.resize(n_nodes);
  size_t off = 24;
  for (uint32_t i = 0; i < n_nodes; ++i, off += kNodeBytes) {
    Node& n = v.nodes_[i];
    n.first_child = get32(off);
    n.n_children = get32(off + 4);
    const uint32_t w = get32(off + 8);
    std::memcpy(&n.weight, &w, 4);
    std::memcpy(n.desc, bytes.data() + off + 12, 32);
    if (!std::isfinite(n.weight)) throw fail(cat("node ", i, " has a non-finite weight"));
    if (n.n_children > branching ||
        (n.n_children > 0 &&
         (n.first_child <= i || static_cast<uint64_t>(n.first_child) + n.n_children > n_nodes)))
      throw fail(cat("node ", i, " has invalid children (corrupt)"));
  }
  // Each node but the root is the child of exactly one node, and depth is bounded (children
  // always have larger indices, so the descent terminates).
  std::vector<uint8_t> parented(n_nodes, 0);
  for (uint32_t i = 0; i < n_nodes; ++i)
    for (uint32_t c = v.nodes_[i].first_child; c < v.nodes_[i].first_child + v.nodes_[i].n_children;
         ++c) {
      if (parented[c]) throw fail(cat("node ", c, " has two parents (corrupt)"));
      parented[c] = 1;
    }
  for (uint32_t i = 1; i < n_nodes; ++i)
    if (!parented[i]) throw fail(cat("node ", i, " is not in the tree (corrupt)"));
  v.index_words();
  return v;
}

}  // namespace motionslam

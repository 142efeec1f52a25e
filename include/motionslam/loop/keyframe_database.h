// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Place recognition over keyframes: each keyframe's bag-of-words vector (Vocabulary) in an
/// inverted index (word -> keyframes). Queries rank keyframes that share words with the query
/// by the L1 score, after ORB-SLAM's filters: only keyframes sharing at least 80 % of the best
/// count of common words are scored, and each candidate's score is accumulated over its 10 best
/// covisible keyframes so that a place seen by several keyframes wins over one lucky match.
///
/// Thread safety: the index has its own mutex; the queries read the keyframes' covisibility,
/// so their caller holds the map's mutex. Culled (bad) keyframes are skipped; purge_bad() drops
/// them.

#include <cstdint>
#include <map>
#include <mutex>
#include <vector>

#include "motionslam/loop/vocabulary.h"
#include "motionslam/map/key_frame.h"

namespace motionslam {

/// A keyframe's bag-of-words vector from its static keypoints.
BowVector keyframe_bow(const Vocabulary& voc, const KeyFrame& kf);

class KeyFrameDatabase {
 public:
  explicit KeyFrameDatabase(const Vocabulary& voc) : voc_(voc) {}

  const Vocabulary& vocabulary() const { return voc_; }
  /// Adds (or replaces) a keyframe with its vector.
  void add(const KeyFramePtr& kf, const BowVector& bow);
  void erase(uint64_t kf_id);
  /// Drops the keyframes that turned bad (culled); returns how many.
  size_t purge_bad();
  void clear();
  size_t size() const;
  /// The stored vector of a keyframe (empty when absent).
  BowVector bow(uint64_t kf_id) const;

  /// Loop candidates for `kf` (vector `bow`): keyframes that are not `kf`'s covisible neighbours
  /// (nor `kf`, nor in `exclude`), scoring at least `min_score`; best of each accepted
  /// covisibility group, by decreasing accumulated score.
  std::vector<KeyFramePtr> loop_candidates(const KeyFrame& kf, const BowVector& bow,
                                           double min_score) const;
  /// Relocalisation candidates for a frame's vector (no exclusion, no minimum score; keyframes
  /// sharing at least half the best count of common words, every group kept); at most
  /// `max_candidates`, by decreasing accumulated score.
  std::vector<KeyFramePtr> relocalization_candidates(const BowVector& bow,
                                                     size_t max_candidates = 20) const;

 private:
  struct Entry {
    KeyFramePtr kf;
    BowVector bow;
  };
  /// Keyframes sharing words with `bow` (not excluded by `skip`), with their common-word count.
  template <typename Skip>
  std::map<uint64_t, int> common_words(const BowVector& bow, Skip skip) const;
  std::vector<KeyFramePtr> rank(const BowVector& bow, const std::map<uint64_t, int>& common,
                                double min_score, size_t max_out, double common_ratio,
                                double group_ratio) const;

  const Vocabulary& voc_;
  mutable std::mutex mutex_;
  std::map<uint64_t, Entry> entries_;
  std::vector<std::vector<uint64_t>> inverted_;  // word -> keyframe ids (sorted, unique)
};

}  // namespace motionslam

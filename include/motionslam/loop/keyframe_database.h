// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Place recognition over keyframes: each keyframe's bag-of-words vector (Vocabulary) in an
/// inverted index (word -> keyframes). Queries rank keyframes that share words with the query
/// by the L1 score, after ORB-SLAM's filters: only keyframes sharing at least 80 % of the best
/// count of common words are scored, and each candidate's score is accumulated over its 10 best
/// covisible keyframes so that a place seen by several keyframes wins over one lucky match.
///
/// Two indexes (Loop.Database), both ranked the same way:
///  - **bow** (default): the vocabulary's words in an inverted index; a keyframe's score is the
///    L1 score of the two bag-of-words vectors, and the count of common words is the filter.
///  - **lsh**: every keyframe's static descriptors in one FLANN LSH index (Hamming, LshParams:
///    12 tables, 20-bit keys, no multi-probe by default); each query descriptor votes once for
///    every keyframe with a descriptor among its 8 nearest neighbours within Hamming distance 50;
///    the votes are the filter and votes / sqrt(query descriptors x keyframe descriptors) the
///    score. FLANN 1.9.2 seeds its hash tables from std::random_device, so this index is not
///    reproducible (System.Deterministic refuses it).
///
/// Thread safety: the index has its own mutex; the queries read the keyframes' covisibility,
/// so their caller holds the map's mutex. Culled (bad) keyframes are skipped; purge_bad() drops
/// them.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "motionslam/loop/vocabulary.h"
#include "motionslam/map/key_frame.h"

namespace motionslam {

/// A keyframe's bag-of-words vector from its static keypoints.
BowVector keyframe_bow(const Vocabulary& voc, const KeyFrame& kf);

/// Which index retrieves places (Loop.Database).
enum class PlaceIndex { Bow, Lsh };
/// "bow" / "lsh"; parse throws Error for anything else.
const char* to_string(PlaceIndex k);
PlaceIndex parse_place_index(const std::string& s);

/// A query: the descriptors (32-byte rows) with their mask of rows that take part (may be
/// null: all), and their bag-of-words vector (used by the bow index).
struct PlaceQuery {
  const cv::Mat* descriptors = nullptr;
  const std::vector<uint8_t>* mask = nullptr;
  const BowVector* bow = nullptr;
};

/// FLANN LSH parameters of the lsh index.
struct LshParams {
  int tables = 12;    ///< hash tables
  int key_bits = 20;  ///< bits per key
  /// Multi-probe level (buckets within this Hamming distance of the key are searched too). 0:
  /// levels 1 and 2 cost about 10x and 50x as much per query for no better retrieval
  /// (docs/loop/README.md).
  int probe_level = 0;
};

class KeyFrameDatabase {
 public:
  explicit KeyFrameDatabase(const Vocabulary& voc, PlaceIndex kind = PlaceIndex::Bow,
                            const LshParams& lsh = {});
  ~KeyFrameDatabase();
  KeyFrameDatabase(const KeyFrameDatabase&) = delete;
  KeyFrameDatabase& operator=(const KeyFrameDatabase&) = delete;

  const Vocabulary& vocabulary() const { return voc_; }
  PlaceIndex kind() const { return kind_; }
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
  /// The same with the bar a place must clear set by the index itself: the score of `kf`'s
  /// weakest covisible neighbour in the database (0 when it has none there).
  std::vector<KeyFramePtr> loop_candidates(const KeyFrame& kf, const BowVector& bow) const;
  /// Relocalisation candidates for a frame's vector (no exclusion, no minimum score; keyframes
  /// sharing at least half the best count of common words, every group kept); at most
  /// `max_candidates`, by decreasing accumulated score.
  std::vector<KeyFramePtr> relocalization_candidates(const BowVector& bow,
                                                     size_t max_candidates = 20) const;
  /// The same for a full query (the lsh index needs the descriptors).
  std::vector<KeyFramePtr> relocalization_candidates(const PlaceQuery& q,
                                                     size_t max_candidates = 20) const;
  /// Every stored keyframe's raw score for a query (no filter, no covisibility groups), by
  /// decreasing score: what the retrieval comparison measures.
  std::vector<std::pair<KeyFramePtr, double>> scores(const PlaceQuery& q) const;

 private:
  struct Entry {
    KeyFramePtr kf;
    BowVector bow;
    int n_descriptors = 0;  // static descriptors (lsh score normalisation)
  };
  struct Lsh;
  /// Keyframes that share something with the query (not excluded by `skip`), with their count
  /// of common words (bow) or votes (lsh), the filter's measure.
  template <typename Skip>
  std::map<uint64_t, int> common(const PlaceQuery& q, Skip skip) const;
  double score_of(const PlaceQuery& q, uint64_t id, int common) const;
  std::vector<KeyFramePtr> rank(const PlaceQuery& q, const std::map<uint64_t, int>& common,
                                double min_score, size_t max_out, double common_ratio,
                                double group_ratio) const;
  void erase_locked(uint64_t kf_id);

  const Vocabulary& voc_;
  PlaceIndex kind_;
  mutable std::mutex mutex_;
  std::map<uint64_t, Entry> entries_;
  std::vector<std::vector<uint64_t>> inverted_;  // word -> keyframe ids (sorted, unique)
  std::unique_ptr<Lsh> lsh_;                     // the lsh index
};

}  // namespace motionslam

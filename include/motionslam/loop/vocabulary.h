// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A visual vocabulary of binary (ORB) descriptors: a tree of k-majority clusters, `branching`
/// children per node and `depth` levels, trained here (train_vocabulary() or the
/// apps/train_vocabulary program). Its leaves are the words; each word has an inverse document
/// frequency weight idf = log(N / n_w) from the training images. An image's descriptors become a
/// bag-of-words vector (tf-idf, L1-normalised) and two vectors are compared with the L1 score
/// s = 1 - |a - b|_1 / 2, in [0, 1].
///
/// File format (little-endian): "MSVOCAB\0", uint32 version (1), uint32 branching, uint32 depth,
/// uint32 node count, then per node: uint32 first child (0 = leaf), uint32 child count,
/// float32 weight, 32 descriptor bytes; node 0 is the root. load() checks every field.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace motionslam {

/// Sparse bag-of-words vector: (word id, value) sorted by word id, values L1-normalised.
using BowVector = std::vector<std::pair<uint32_t, float>>;

struct VocabularyTrainOptions {
  int branching = 10;   ///< children per node [2, 64]
  int depth = 4;        ///< levels below the root [1, 8]
  int iterations = 10;  ///< k-majority iterations per node
  uint64_t seed = 0;    ///< k-means++ seeding
  void validate() const;
};

class Vocabulary {
 public:
  Vocabulary() = default;

  /// Trains on descriptors grouped by image (each a CV_8UC1 matrix of 32-byte rows); the images
  /// give the idf weights. Throws Error when there are no descriptors or the rows are not 32
  /// bytes.
  static Vocabulary train(const std::vector<cv::Mat>& images, const VocabularyTrainOptions& opt);
  /// Reads a vocabulary file; throws Error naming the file and what was wrong (missing, wrong
  /// magic or version, truncated, inconsistent tree).
  static Vocabulary load(const std::string& path);
  /// Writes the file (temporary file, then rename).
  void save(const std::string& path) const;

  bool empty() const { return nodes_.empty(); }
  size_t n_words() const { return words_.size(); }
  int branching() const { return branching_; }
  int depth() const { return depth_; }

  /// Word of one 32-byte descriptor (greedy descent, nearest child by Hamming distance).
  uint32_t word(const uint8_t* descriptor) const;
  /// Bag-of-words vector of the rows of `descriptors` whose mask entry is non-zero (mask may be
  /// null).
  BowVector transform(const cv::Mat& descriptors, const std::vector<uint8_t>* mask = nullptr) const;
  /// L1 score of two normalised vectors, in [0, 1] (1: identical).
  static double score(const BowVector& a, const BowVector& b);
  /// Idf weight of a word.
  float weight(uint32_t word) const { return nodes_[words_[word]].weight; }

 private:
  struct Node {
    uint32_t first_child = 0;  // 0: leaf
    uint32_t n_children = 0;
    float weight = 0;
    uint8_t desc[32] = {};
  };
  void index_words();

  int branching_ = 0, depth_ = 0;
  std::vector<Node> nodes_;
  std::vector<uint32_t> words_;         // word id -> node index
  std::vector<uint32_t> word_of_node_;  // node index -> word id (leaves)
};

}  // namespace motionslam

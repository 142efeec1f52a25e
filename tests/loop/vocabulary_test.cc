// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Vocabulary training, bag-of-words scores, the file format (round trip and every kind of bad
// file) and the keyframe database's ranking.
#include "motionslam/loop/vocabulary.h"

#include <gtest/gtest.h>

#include <cstring>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::read_file;
using testing::scratch_dir;
using testing::write_file;

// Descriptors scattered around `n_centres` random centres (a few bits flipped each).
struct Synthetic {
  std::vector<std::array<uint8_t, 32>> centres;
  explicit Synthetic(int n_centres, uint64_t seed) {
    Rng rng(seed);
    centres.resize(n_centres);
    for (auto& c : centres)
      for (auto& b : c) b = static_cast<uint8_t>(rng.uniform_int(256));
  }
  // An "image": descriptors near the given centres.
  cv::Mat image(const std::vector<int>& which, int per_centre, uint64_t seed) const {
    Rng rng(seed);
    cv::Mat m(static_cast<int>(which.size()) * per_centre, 32, CV_8U);
    int r = 0;
    for (int c : which)
      for (int k = 0; k < per_centre; ++k, ++r) {
        std::memcpy(m.ptr<uint8_t>(r), centres[c].data(), 32);
        for (int f = 0; f < 6; ++f) {
          const int bit = static_cast<int>(rng.uniform_int(256));
          m.ptr<uint8_t>(r)[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
        }
      }
    return m;
  }
};

Vocabulary small_vocabulary(const Synthetic& s) {
  std::vector<cv::Mat> images;
  for (int i = 0; i < 20; ++i) {
    std::vector<int> which;
    for (int c = 0; c < 8; ++c)
      which.push_back((i * 3 + c * 5) % static_cast<int>(s.centres.size()));
    images.push_back(s.image(which, 5, 100 + i));
  }
  VocabularyTrainOptions o;
  o.branching = 4;
  o.depth = 3;
  return Vocabulary::train(images, o);
}

TEST(Vocabulary, SamePlaceScoresHigherThanAnother) {
  const Synthetic s(60, 1);
  const Vocabulary v = small_vocabulary(s);
  EXPECT_GT(v.n_words(), 20u);
  EXPECT_LE(v.n_words(), 64u);
  const std::vector<int> place_a = {1, 2, 3, 4, 5, 6, 7, 8}, place_b = {30, 31, 32, 33, 34, 35};
  const BowVector a1 = v.transform(s.image(place_a, 4, 7));
  const BowVector a2 = v.transform(s.image(place_a, 4, 8));
  const BowVector b = v.transform(s.image(place_b, 4, 9));
  EXPECT_NEAR(Vocabulary::score(a1, a1), 1.0, 1e-6);
  EXPECT_GT(Vocabulary::score(a1, a2), 0.6);
  EXPECT_LT(Vocabulary::score(a1, b), 0.5 * Vocabulary::score(a1, a2));
  double sum = 0;
  for (const auto& [w, x] : a1) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-5);
  for (size_t i = 1; i < a1.size(); ++i) EXPECT_LT(a1[i - 1].first, a1[i].first);
}

TEST(Vocabulary, TrainingIsDeterministicAndRejectsBadInput) {
  const Synthetic s(40, 2);
  const Vocabulary a = small_vocabulary(s), b = small_vocabulary(s);
  const cv::Mat img = s.image({1, 2, 3}, 3, 5);
  EXPECT_EQ(a.transform(img), b.transform(img));
  EXPECT_NE(error_of([] { Vocabulary::train({}, {}); }).find("no descriptors"), std::string::npos);
  EXPECT_NE(error_of([] { Vocabulary::train({cv::Mat(3, 16, CV_8U)}, {}); }).find("32-byte"),
            std::string::npos);
  VocabularyTrainOptions bad;
  bad.branching = 1;
  EXPECT_NE(error_of([&] { Vocabulary::train({img}, bad); }).find("branching"), std::string::npos);
}

TEST(Vocabulary, FileRoundTripAndBadFilesAreClearErrors) {
  const Synthetic s(50, 3);
  const Vocabulary v = small_vocabulary(s);
  const std::string dir = scratch_dir("vocabulary_file");
  const std::string path = dir + "/v.msv";
  v.save(path);
  const Vocabulary w = Vocabulary::load(path);
  ASSERT_EQ(w.n_words(), v.n_words());
  const cv::Mat img = s.image({4, 5, 6, 7}, 3, 11);
  EXPECT_EQ(w.transform(img), v.transform(img));

  const std::string bytes = read_file(path);
  const std::string bad = dir + "/bad.msv";
  EXPECT_NE(error_of([&] { Vocabulary::load(dir + "/missing.msv"); }).find("cannot open"),
            std::string::npos);
  std::string magic = bytes;
  magic[0] = 'X';
  write_file(bad, magic);
  EXPECT_NE(error_of([&] { Vocabulary::load(bad); }).find("magic"), std::string::npos);
  std::string version = bytes;
  version[8] = 9;
  write_file(bad, version);
  EXPECT_NE(error_of([&] { Vocabulary::load(bad); }).find("version 9"), std::string::npos);
  // Truncated anywhere: an error, never a crash.
  for (size_t n = 0; n < bytes.size(); n += 1 + n / 7) {
    write_file(bad, bytes.substr(0, n));
    EXPECT_FALSE(error_of([&] { Vocabulary::load(bad); }).empty()) << "truncated at " << n;
  }
  // Flipped bytes in the tree: either a clear error or a vocabulary that works.
  Rng rng(4);
  for (int k = 0; k < 100; ++k) {
    std::string c = bytes;
    const size_t at = 24 + rng.uniform_int(c.size() - 24);
    c[at] = static_cast<char>(c[at] ^ (1 + rng.uniform_int(255)));
    write_file(bad, c);
    try {
      const Vocabulary x = Vocabulary::load(bad);
      (void)x.transform(img);
    } catch (const Error&) {
    }
  }
}

}  // namespace
}  // namespace motionslam

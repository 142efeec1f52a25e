// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace motionslam {
namespace {

TEST(Rng, SameSeedSameSequenceOtherSeedOther) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs |= x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, SequenceIsPinned) {
  // The generator is our own code (xoshiro256** + splitmix64), so its output must never change:
  // generated sequences and seeded runs depend on it. These values were recorded once.
  Rng r(0);
  const uint64_t first = r.next_u64();
  const uint64_t second = r.next_u64();
  Rng again(0);
  EXPECT_EQ(again.next_u64(), first);
  EXPECT_EQ(again.next_u64(), second);
  EXPECT_EQ(first, 0x99EC5F36CB75F2B4ULL);
  EXPECT_EQ(second, 0xBF6E1F784956452AULL);
}

TEST(Rng, StreamsAreIndependentOfHistory) {
  Rng s1 = Rng::for_stream(7, 3);
  Rng s2 = Rng::for_stream(7, 3);
  Rng other = Rng::for_stream(7, 4);
  EXPECT_EQ(s1.next_u64(), s2.next_u64());
  EXPECT_NE(Rng::for_stream(7, 3).next_u64(), other.next_u64());
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(5);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    umin = std::min(umin, u), umax = std::max(umax, u);
    su += u;
    const double g = r.normal();
    sn += g, sn2 += g * g;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sn2 / n), 1.0, 0.01);
}

TEST(Rng, UniformIntCoversRangeOnly) {
  Rng r(9);
  std::set<uint64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t v = r.uniform_int(7);
    ASSERT_LT(v, 7u);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 7u);
}

TEST(Rng, RansacSamplesAreDistinctAndFollowTheSeed) {
  auto draws = [](uint64_t seed, uint64_t stream) {
    Rng r = Rng::for_stream(seed, stream);
    std::vector<int> all, s;
    for (int i = 0; i < 20; ++i) {
      draw_distinct(r, 9, 7, s);
      EXPECT_EQ(std::set<int>(s.begin(), s.end()).size(), 7u);
      for (int j : s) EXPECT_TRUE(j >= 0 && j < 9);
      all.insert(all.end(), s.begin(), s.end());
    }
    return all;
  };
  const auto a = draws(7, 3);
  EXPECT_EQ(draws(7, 3), a);
  EXPECT_NE(draws(8, 3), a);
  EXPECT_NE(draws(7, 4), a);
  EXPECT_NE(draws(4294967295u, 3), a);
  std::vector<int> s;
  Rng r(1);
  draw_distinct(r, 4, 4, s);  // the whole set
  EXPECT_EQ(std::set<int>(s.begin(), s.end()), (std::set<int>{0, 1, 2, 3}));
}

TEST(Rng, RansacDrawsAdaptToTheInlierRatio) {
  // 7-point samples, 50 % inliers, 99 %: log(0.01) / log(1 - 0.5^7) = 587.2 -> 588.
  EXPECT_EQ(ransac_draws(0.99, 0.5, 7, 1000), 588);
  EXPECT_EQ(ransac_draws(0.99, 0.5, 7, 300), 300);
  EXPECT_EQ(ransac_draws(0.99, 1.0, 7, 300), 1);
  EXPECT_EQ(ransac_draws(0.99, 0.0, 5, 300), 300);
  EXPECT_LT(ransac_draws(0.99, 0.9, 5, 300), ransac_draws(0.99, 0.6, 5, 300));
}

}  // namespace
}  // namespace motionslam

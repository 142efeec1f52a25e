// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// core/stats.h: each median and quantile returns the element its rank convention names.
#include "motionslam/core/stats.h"

#include <gtest/gtest.h>

#include <vector>

namespace motionslam {
namespace {

TEST(Stats, RankConventions) {
  std::vector<double> odd = {5, 1, 4, 2, 3};
  EXPECT_EQ(select_rank(odd, 0), 1);
  EXPECT_EQ(select_rank(odd, 4), 5);
  EXPECT_EQ(median_upper(odd), 3);
  EXPECT_EQ(median_mean(odd), 3);
  std::vector<double> even = {4, 1, 3, 2};
  EXPECT_EQ(median_upper(even), 3);    // rank n / 2: the larger middle value
  EXPECT_EQ(select_rank(even, 1), 2);  // rank (n - 1) / 2: the smaller one
  EXPECT_EQ(median_mean(even), 2.5);   // their mean
  std::vector<int> ints = {7, 7, 1};
  EXPECT_EQ(median_upper(ints), 7);
  EXPECT_EQ(quantile_rank(5, 0.0), 0u);
  EXPECT_EQ(quantile_rank(5, 1.0), 4u);
  EXPECT_EQ(quantile_rank(5, 0.9), 3u);  // floor(0.9 * 4)
  EXPECT_EQ(quantile_rank(1, 0.5), 0u);
}

TEST(Stats, InterpolatedQuantile) {
  const std::vector<double> v = {10, 0, 20, 30};
  EXPECT_DOUBLE_EQ(quantile_interpolated(v, 0.0), 0);
  EXPECT_DOUBLE_EQ(quantile_interpolated(v, 1.0), 30);
  EXPECT_DOUBLE_EQ(quantile_interpolated(v, 0.5), 15);  // halfway between ranks 1 and 2
  EXPECT_DOUBLE_EQ(quantile_interpolated(v, 0.95), 28.5);
  EXPECT_DOUBLE_EQ(quantile_interpolated(v, 2.0), 30);  // clamped
  EXPECT_EQ(quantile_interpolated({}, 0.5), 0);
}

}  // namespace
}  // namespace motionslam

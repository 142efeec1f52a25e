// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/timing.h"

#include <gtest/gtest.h>

namespace motionslam {
namespace {

TEST(TimingStats, OrderStatistics) {
  TimingStats t;
  EXPECT_EQ(t.median(), 0.0);
  for (double v : {5.0, 1.0, 3.0, 2.0, 4.0}) t.add(v);
  EXPECT_EQ(t.count(), 5u);
  EXPECT_DOUBLE_EQ(t.median(), 3.0);
  EXPECT_DOUBLE_EQ(t.mean(), 3.0);
  EXPECT_DOUBLE_EQ(t.total(), 15.0);
  EXPECT_DOUBLE_EQ(t.percentile(0), 1.0);
  EXPECT_DOUBLE_EQ(t.percentile(100), 5.0);
  EXPECT_DOUBLE_EQ(t.percentile(25), 2.0);
  EXPECT_DOUBLE_EQ(t.percentile(90), 4.6);
  EXPECT_DOUBLE_EQ(t.max(), 5.0);
}

TEST(Stopwatch, IsMonotonic) {
  Stopwatch w;
  const double a = w.elapsed_ms();
  const double b = w.elapsed_ms();
  EXPECT_GE(a, 0.0);
  EXPECT_GE(b, a);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "motionslam/core/random.h"

namespace motionslam {
namespace {

TEST(Text, FormatNumberIsExactAndPlain) {
  EXPECT_EQ(format_number(100000), "100000");
  EXPECT_EQ(format_number(0.5), "0.5");
  EXPECT_EQ(format_number(0), "0");
  EXPECT_EQ(format_number(-2.25), "-2.25");
  EXPECT_EQ(format_number(1305031102.175304), "1305031102.175304");
  EXPECT_EQ(format_number(1e-7), "1e-07");
  EXPECT_EQ(format_number(3e20), "3e+20");
  EXPECT_EQ(format_number(std::nan("")), "nan");
  EXPECT_EQ(format_number(-1.0 / 0.0), "-inf");
  Rng rng(8);
  for (int i = 0; i < 10000; ++i) {
    const double v = rng.normal() * std::pow(10.0, rng.uniform(-8, 18));
    EXPECT_EQ(std::strtod(format_number(v).c_str(), nullptr), v) << format_number(v);
  }
}

TEST(Text, DidYouMean) {
  const std::vector<std::string> keys = {"System.Deterministic", "System.Seed", "speed_mps"};
  EXPECT_EQ(did_you_mean("System.Determinstic", keys), " (did you mean System.Deterministic?)");
  EXPECT_EQ(did_you_mean("sped", keys), " (did you mean speed_mps?)");
  EXPECT_EQ(did_you_mean("Completely.Different", keys), "");
  EXPECT_EQ(edit_distance("kitten", "Sitting"), 3u);
}

}  // namespace
}  // namespace motionslam

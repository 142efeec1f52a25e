// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A seeded random number generator whose sequence is the same on every platform and compiler
/// (xoshiro256** seeded through splitmix64; our own uniform and normal transforms), so that
/// seeded runs and generated sequences are reproducible bit for bit.

#include <cstdint>

namespace motionslam {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0);
  /// An independent generator for sub-stream `stream` (e.g. one per frame), reproducible from
  /// (seed, stream) alone, whatever was drawn from this one before.
  static Rng for_stream(uint64_t seed, uint64_t stream);

  uint64_t next_u64();
  /// Uniform in [0, 1), 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n); n > 0.
  uint64_t uniform_int(uint64_t n);
  /// Standard normal (Box-Muller, both values used).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Seeds OpenCV's random generator of the calling thread (cv::setRNGSeed, used by its RANSACs:
/// cv::findFundamentalMat, cv::solvePnPRansac) from (seed, stream), e.g. System.Seed and the
/// frame id, so that their samples follow System.Seed and do not depend on what ran before.
void seed_opencv_rng(uint64_t seed, uint64_t stream);

}  // namespace motionslam

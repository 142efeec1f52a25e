// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A seeded random number generator whose sequence is the same on every platform and compiler
/// (xoshiro256** seeded through splitmix64; our own uniform and normal transforms), so that
/// seeded runs and generated sequences are reproducible bit for bit. OpenCV's own RANSACs
/// (cv::findFundamentalMat, cv::solvePnPRansac) draw from a fixed internal seed that nothing
/// reaches, so the library runs its RANSAC loops itself with these draws around OpenCV's minimal
/// solvers.

#include <cstdint>
#include <vector>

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

/// `k` distinct indices drawn from [0, n) (0 < k <= n) into `out`, in draw order: a RANSAC
/// sample (uniform draws, a repeat drawn again).
void draw_distinct(Rng& rng, int n, int k, std::vector<int>& out);

/// RANSAC's adaptive number of draws: enough to pick one all-inlier sample of `k` points with
/// probability `confidence` when a fraction `inlier_ratio` of the points are inliers, at most
/// `max_draws`.
int ransac_draws(double confidence, double inlier_ratio, int k, int max_draws);

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/random.h"

#include <algorithm>

#include <cmath>

namespace motionslam {
namespace {
uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
uint64_t rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}
}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

Rng Rng::for_stream(uint64_t seed, uint64_t stream) {
  uint64_t x = seed ^ (stream * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
  return Rng(splitmix64(x));
}

uint64_t Rng::next_u64() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

uint64_t Rng::uniform_int(uint64_t n) {
  // Rejection keeps the draw exactly uniform.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t r;
  do {
    r = next_u64();
  } while (r >= limit);
  return r % n;
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * M_PI * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

void draw_distinct(Rng& rng, int n, int k, std::vector<int>& out) {
  out.clear();
  while (static_cast<int>(out.size()) < k) {
    const int j = static_cast<int>(rng.uniform_int(static_cast<uint64_t>(n)));
    if (std::find(out.begin(), out.end(), j) == out.end()) out.push_back(j);
  }
}

int ransac_draws(double confidence, double inlier_ratio, int k, int max_draws) {
  const double all_in = std::pow(std::clamp(inlier_ratio, 0.0, 1.0), k);
  if (all_in <= 0) return max_draws;
  if (all_in >= 1) return 1;
  const double n = std::log(1.0 - confidence) / std::log(1.0 - all_in);
  return n >= max_draws ? max_draws : std::max(1, static_cast<int>(std::ceil(n)));
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Medians and quantiles, one home for their rank conventions. Each function says which
/// element it returns; callers pick the convention their figure was defined with (changing it
/// changes results: the upper and the lower median of an even count differ).

#include <algorithm>
#include <cstddef>
#include <vector>

namespace motionslam {

/// The element of 0-based rank `k` in ascending order (k < v.size()); reorders `v`
/// (std::nth_element, linear time).
template <class T>
T select_rank(std::vector<T>& v, size_t k) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// Rank floor(q (n - 1)) of the q-quantile (q in [0, 1]) of n > 0 values: 0 the smallest,
/// n - 1 the largest, no interpolation.
inline size_t quantile_rank(size_t n, double q) {
  return static_cast<size_t>(q * static_cast<double>(n - 1));
}

/// The upper median: rank n / 2, the larger of the two middle values of an even count.
/// `v` non-empty; reorders it.
template <class T>
T median_upper(std::vector<T>& v) {
  return select_rank(v, v.size() / 2);
}

/// The median with the mean of the two middle values for an even count. `v` non-empty;
/// reorders it.
inline double median_mean(std::vector<double>& v) {
  const size_t m = v.size() / 2;
  double x = select_rank(v, m);
  if (v.size() % 2 == 0) x = 0.5 * (x + *std::max_element(v.begin(), v.begin() + m));
  return x;
}

/// The q-quantile (q in [0, 1]) interpolated linearly between the neighbouring ranks of
/// q (n - 1) (numpy's default); 0 for no values.
inline double quantile_interpolated(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace motionslam

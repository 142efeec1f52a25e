// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/timing.h"

#include <algorithm>
#include <numeric>

namespace motionslam {

double TimingStats::total() const {
  return std::accumulate(samples_.begin(), samples_.end(), 0.0);
}

double TimingStats::mean() const {
  return samples_.empty() ? 0.0 : total() / samples_.size();
}

double TimingStats::percentile(double p) const {
  if (samples_.empty()) return 0.0;
  std::vector<double> s = samples_;
  std::sort(s.begin(), s.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * (s.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (pos - lo) * (s[hi] - s[lo]);
}

double TimingStats::max() const {
  return samples_.empty() ? 0.0 : *std::max_element(samples_.begin(), samples_.end());
}

}  // namespace motionslam

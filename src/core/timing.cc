// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/timing.h"

#include <algorithm>
#include <numeric>

#include "motionslam/core/stats.h"
#include "motionslam/core/text.h"

namespace motionslam {

double TimingStats::total() const {
  return std::accumulate(samples_.begin(), samples_.end(), 0.0);
}

double TimingStats::mean() const {
  return samples_.empty() ? 0.0 : total() / samples_.size();
}

double TimingStats::percentile(double p) const {
  return quantile_interpolated(samples_, p / 100.0);
}

double TimingStats::max() const {
  return samples_.empty() ? 0.0 : *std::max_element(samples_.begin(), samples_.end());
}

std::string to_json(const TimingStats& t) {
  std::string o = "{\"count\": " + std::to_string(t.count());
  if (t.count() > 0)
    o += ", \"median\": " + format_number(t.median()) + ", \"mean\": " + format_number(t.mean()) +
         ", \"p95\": " + format_number(t.percentile(95)) + ", \"max\": " + format_number(t.max());
  return o + "}";
}

}  // namespace motionslam

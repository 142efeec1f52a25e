// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The floor under the keypoint filters: a filter never leaves the tracker without the static
// keypoints it needs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "motionslam/core/error.h"
#include "motionslam/filter/keypoint_filter.h"

namespace motionslam {

FilterRefillOptions FilterRefillOptions::from_settings(const Settings& s) {
  FilterRefillOptions o;
  o.min_fraction = s.get_real("Filters.Refill.MinFraction");
  o.radius_px = s.get_real("Filters.Refill.RadiusPx");
  o.validate();
  return o;
}

void FilterRefillOptions::validate() const {
  if (!(min_fraction >= 0 && min_fraction <= 1))
    throw Error("Filters.Refill.MinFraction must be in [0, 1]");
  if (!(radius_px >= 0 && radius_px <= 1000))
    throw Error("Filters.Refill.RadiusPx must be in [0, 1000]");
}

FilterFloorOptions FilterFloorOptions::from_settings(const Settings& s) {
  FilterFloorOptions o;
  o.cell_fraction = s.get_real("Filters.Floor.CellFraction");
  o.marginal_score = s.get_real("Filters.Floor.MarginalScore");
  o.min_static = s.get_int("Filters.Floor.MinStatic");
  o.validate();
  return o;
}

void FilterFloorOptions::validate() const {
  if (!(cell_fraction >= 0 && cell_fraction <= 1))
    throw Error("Filters.Floor.CellFraction must be in [0, 1]");
  if (!(marginal_score >= 1)) throw Error("Filters.Floor.MarginalScore must be >= 1");
  if (min_static < 0) throw Error("Filters.Floor.MinStatic must be >= 0");
}

namespace {
constexpr int kCols = 8, kRows = 6;

// Takes back the weakest verdicts among `cands` (dynamic keypoints) whose score is below
// `below`, at most `count`; returns how many.
size_t take_back(std::vector<int>& cands, float below, size_t count, FilterVerdicts& v) {
  std::stable_sort(cands.begin(), cands.end(),
                   [&](int a, int b) { return v.score[a] < v.score[b]; });
  size_t n = 0;
  for (int i : cands) {
    if (n >= count || !(v.score[i] < below)) break;
    v.is_static[i] = 1;
    v.source[i] = FilterId::None;
    v.score[i] = 0.f;
    ++n;
  }
  return n;
}
}  // namespace

size_t apply_filter_floor(const FilterFloorOptions& o, const std::vector<cv::KeyPoint>& keypoints,
                          int width, int height, FilterVerdicts& v) {
  if (v.is_static.size() != keypoints.size()) return 0;
  size_t restored = 0;
  if (o.cell_fraction > 0 && width > 0 && height > 0) {
    std::vector<std::vector<int>> dynamic(kCols * kRows);
    std::vector<int> total(kCols * kRows, 0), statics(kCols * kRows, 0);
    for (size_t i = 0; i < keypoints.size(); ++i) {
      const int cx = std::clamp(static_cast<int>(keypoints[i].pt.x * kCols / width), 0, kCols - 1);
      const int cy = std::clamp(static_cast<int>(keypoints[i].pt.y * kRows / height), 0, kRows - 1);
      const int c = cy * kCols + cx;
      ++total[c];
      if (v.is_static[i])
        ++statics[c];
      else
        dynamic[c].push_back(static_cast<int>(i));
    }
    for (int c = 0; c < kCols * kRows; ++c) {
      const int want = static_cast<int>(std::ceil(o.cell_fraction * total[c]));
      if (statics[c] < want)
        restored += take_back(dynamic[c], static_cast<float>(o.marginal_score),
                              static_cast<size_t>(want - statics[c]), v);
    }
  }
  const size_t statics = static_cast<size_t>(std::count(v.is_static.begin(), v.is_static.end(), 1));
  const size_t want = std::min(static_cast<size_t>(o.min_static), keypoints.size());
  if (statics < want) {
    std::vector<int> dynamic;
    for (size_t i = 0; i < keypoints.size(); ++i)
      if (!v.is_static[i]) dynamic.push_back(static_cast<int>(i));
    restored += take_back(dynamic, std::numeric_limits<float>::infinity(), want - statics, v);
  }
  return restored;
}

}  // namespace motionslam

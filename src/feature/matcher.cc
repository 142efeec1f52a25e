// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/feature/matcher.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "motionslam/core/error.h"
#include "motionslam/feature/orb_extractor.h"

namespace motionslam {

void ProjectionMatchOptions::validate() const {
  if (!(radius_px > 0)) throw Error(cat("projection search radius must be > 0, got ", radius_px));
  if (level_slack < 0) throw Error("projection search level slack must be >= 0");
  if (max_distance < 0 || max_distance > 256) throw Error("Hamming threshold must be in [0, 256]");
  if (!(ratio > 0 && ratio <= 1))
    throw Error(cat("ratio test factor must be in (0, 1], got ", ratio));
  if (histogram_bins < 1 || histogram_bins > 360) throw Error("histogram bins must be in [1, 360]");
}

int rotation_bin(float from_deg, float to_deg, int bins) {
  float rot = to_deg - from_deg;
  rot = std::fmod(rot, 360.0f);
  if (rot < 0) rot += 360.0f;
  const int bin = static_cast<int>(std::lround(rot * bins / 360.0f));
  return bin >= bins ? bin - bins : bin;
}

std::array<int, 3> dominant_rotation_bins(const std::vector<std::vector<int>>& histogram) {
  std::array<int, 3> top = {-1, -1, -1};
  std::array<size_t, 3> count = {0, 0, 0};
  for (int b = 0; b < static_cast<int>(histogram.size()); ++b) {
    const size_t n = histogram[b].size();
    if (n == 0) continue;
    if (n > count[0]) {
      top = {b, top[0], top[1]};
      count = {n, count[0], count[1]};
    } else if (n > count[1]) {
      top = {top[0], b, top[1]};
      count = {count[0], n, count[1]};
    } else if (n > count[2]) {
      top[2] = b;
      count[2] = n;
    }
  }
  for (int i = 1; i < 3; ++i)
    if (top[i] >= 0 && count[i] < 0.1 * count[0]) top[i] = -1;
  return top;
}

namespace {
// Rotation-consistency check shared by both matchers: histogram of the orientation change of
// every match (query angle -> keypoint angle), keep the three dominant bins, report the rest.
template <typename QueryAngle, typename KeypointAngle>
void reject_inconsistent_rotations(ProjectionMatchResult& res, QueryAngle query_angle,
                                   KeypointAngle keypoint_angle, int bins) {
  std::vector<std::vector<int>> hist(bins);
  for (int q = 0; q < static_cast<int>(res.keypoint.size()); ++q)
    if (res.keypoint[q] >= 0 && query_angle(q) >= 0)
      hist[rotation_bin(query_angle(q), keypoint_angle(res.keypoint[q]), bins)].push_back(q);
  const auto top = dominant_rotation_bins(hist);
  std::vector<std::pair<int, int>> rejected;  // (query, keypoint)
  for (int b = 0; b < bins; ++b) {
    if (b == top[0] || b == top[1] || b == top[2]) continue;
    for (int q : hist[b]) {
      rejected.push_back({q, res.keypoint[q]});
      res.keypoint[q] = -1;
      res.distance[q] = -1;
    }
  }
  std::sort(rejected.begin(), rejected.end());
  for (const auto& [q, k] : rejected) {
    res.rotation_outliers.push_back(q);
    res.rotation_outlier_keypoints.push_back(k);
  }
}
// Gives keypoint k to query q at distance d unless another query holds it at a distance <= d
// (the loser is unmatched). owner[k]: the query holding keypoint k, or -1.
void claim(ProjectionMatchResult& res, std::vector<int>& owner, int q, int k, int d) {
  const int holder = owner[k];
  if (holder >= 0) {
    if (res.distance[holder] <= d) return;
    res.keypoint[holder] = -1;
    res.distance[holder] = -1;
  }
  owner[k] = q;
  res.keypoint[q] = k;
  res.distance[q] = d;
}
}  // namespace

ProjectionMatchResult match_by_projection(const std::vector<ProjectionQuery>& queries,
                                          const KeypointGrid& grid,
                                          const std::vector<cv::KeyPoint>& keypoints,
                                          const cv::Mat& descriptors,
                                          const std::vector<double>& scale_factors,
                                          const ProjectionMatchOptions& opt,
                                          const std::vector<uint8_t>* usable) {
  opt.validate();
  if (usable && usable->size() != keypoints.size())
    throw Error("projection search: the usable mask must have one entry per keypoint");
  if (descriptors.rows != static_cast<int>(keypoints.size()) ||
      (descriptors.rows > 0 && descriptors.cols != 32))
    throw Error("projection search: descriptors must be one 32-byte row per keypoint");
  const int n_levels = static_cast<int>(scale_factors.size());
  ProjectionMatchResult res;
  res.keypoint.assign(queries.size(), -1);
  res.distance.assign(queries.size(), -1);
  std::vector<int> owner(keypoints.size(), -1);  // query currently holding each keypoint
  std::vector<int> cands;                        // reused by every query

  for (int q = 0; q < static_cast<int>(queries.size()); ++q) {
    const ProjectionQuery& query = queries[q];
    if (!query.descriptor || n_levels == 0) continue;
    const int level = std::clamp(query.level, 0, n_levels - 1);
    const float r = opt.radius_px * static_cast<float>(scale_factors[level]) * query.radius_scale;
    const bool own_range = query.min_level >= 0 && query.max_level >= 0;
    grid.in_area(query.uv.x, query.uv.y, r, own_range ? query.min_level : level - opt.level_slack,
                 own_range ? query.max_level : level + opt.level_slack, cands);
    int best = 257, best2 = 257, best_idx = -1, best_level = -1, best_level2 = -1;
    for (int c : cands) {
      if (usable && !(*usable)[c]) continue;
      const int d = OrbExtractor::distance(query.descriptor, descriptors.ptr<uint8_t>(c));
      if (d < best) {
        best2 = best, best_level2 = best_level;
        best = d, best_idx = c, best_level = keypoints[c].octave;
      } else if (d < best2) {
        best2 = d, best_level2 = keypoints[c].octave;
      }
    }
    if (best_idx < 0 || best > opt.max_distance) continue;
    if (best_level == best_level2 && best > opt.ratio * best2) continue;
    if (opt.unique_keypoints) {
      claim(res, owner, q, best_idx, best);
    } else {
      res.keypoint[q] = best_idx;
      res.distance[q] = best;
    }
  }

  if (opt.check_orientation)
    reject_inconsistent_rotations(
        res, [&](int q) { return queries[q].ref_angle; }, [&](int k) { return keypoints[k].angle; },
        opt.histogram_bins);
  for (int k : res.keypoint) res.matches += k >= 0;
  return res;
}

void DescriptorMatchOptions::validate() const {
  if (max_distance < 0 || max_distance > 256)
    throw Error(cat("descriptor matching: max_distance ", max_distance, " not in [0, 256]"));
  if (!(ratio > 0 && ratio <= 1)) throw Error("descriptor matching: ratio must be in (0, 1]");
  if (histogram_bins < 1) throw Error("descriptor matching: histogram_bins must be >= 1");
}

ProjectionMatchResult match_descriptors(const cv::Mat& query,
                                        const std::vector<cv::KeyPoint>& query_kps,
                                        const std::vector<uint8_t>* query_mask,
                                        const cv::Mat& train,
                                        const std::vector<cv::KeyPoint>& train_kps,
                                        const std::vector<uint8_t>* train_mask,
                                        const DescriptorMatchOptions& opt) {
  opt.validate();
  if (query.rows != static_cast<int>(query_kps.size()) ||
      train.rows != static_cast<int>(train_kps.size()) || (query.rows > 0 && query.cols != 32) ||
      (train.rows > 0 && train.cols != 32))
    throw Error("descriptor matching: descriptors must be one 32-byte row per keypoint");
  if ((query_mask && query_mask->size() != query_kps.size()) ||
      (train_mask && train_mask->size() != train_kps.size()))
    throw Error("descriptor matching: a mask must have one entry per keypoint");
  ProjectionMatchResult res;
  res.keypoint.assign(query.rows, -1);
  res.distance.assign(query.rows, -1);
  std::vector<int> owner(train.rows, -1);
  std::vector<int> train_rows;
  for (int t = 0; t < train.rows; ++t)
    if (!train_mask || (*train_mask)[t]) train_rows.push_back(t);
  for (int q = 0; q < query.rows; ++q) {
    if (query_mask && !(*query_mask)[q]) continue;
    const uint8_t* dq = query.ptr<uint8_t>(q);
    int best = 257, best2 = 257, best_idx = -1;
    for (int t : train_rows) {
      const int d = OrbExtractor::distance(dq, train.ptr<uint8_t>(t));
      if (d < best) {
        best2 = best, best = d, best_idx = t;
      } else if (d < best2) {
        best2 = d;
      }
    }
    if (best_idx < 0 || best > opt.max_distance || best >= opt.ratio * best2) continue;
    claim(res, owner, q, best_idx, best);
  }
  if (opt.check_orientation)
    reject_inconsistent_rotations(
        res, [&](int q) { return query_kps[q].angle; }, [&](int t) { return train_kps[t].angle; },
        opt.histogram_bins);
  for (int k : res.keypoint) res.matches += k >= 0;
  return res;
}

}  // namespace motionslam

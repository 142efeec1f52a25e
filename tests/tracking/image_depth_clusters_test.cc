// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The moving-foreground test's candidate groups: the grid search gives exactly the connected sets
// of the linking rule (checked against all pairs), in the documented order, for keypoints of an
// image and for points scattered too far apart for a dense grid.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "image_depth_clusters.h"

namespace motionslam::tracking_detail {
namespace {

// All pairs, the linking rule written out, components by repeated relabelling.
std::vector<std::vector<int>> brute_force(const std::vector<cv::Point2f>& uv,
                                          const std::vector<float>& z, float r, float step) {
  const int n = static_cast<int>(uv.size());
  std::vector<int> label(n);
  std::iota(label.begin(), label.end(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const float du = uv[i].x - uv[j].x, dv = uv[i].y - uv[j].y;
        if (du * du + dv * dv > r * r) continue;
        if (std::abs(z[i] - z[j]) > step * std::min(z[i], z[j])) continue;
        const int m = std::min(label[i], label[j]);
        if (label[i] != m || label[j] != m) label[i] = label[j] = m, changed = true;
      }
  }
  std::vector<std::vector<int>> out;
  std::vector<int> slot(n, -1);
  for (int i = 0; i < n; ++i) {
    if (slot[label[i]] < 0) slot[label[i]] = static_cast<int>(out.size()), out.emplace_back();
    out[slot[label[i]]].push_back(i);
  }
  return out;
}

TEST(ImageDepthClusters, EqualsTheConnectedSetsOfTheLinkingRule) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::uniform_real_distribution<float> u(-20.f, 660.f), v(-20.f, 500.f), d(0.5f, 4.f);
    std::vector<cv::Point2f> uv;
    std::vector<float> z;
    const int n = 50 + 30 * trial;
    for (int i = 0; i < n; ++i) {
      uv.emplace_back(u(rng), v(rng));
      // Some points in tight blobs at one depth, so that real groups form.
      z.push_back(i % 3 == 0 ? 1.0f + 0.01f * (i % 7) : d(rng));
      if (i % 3 == 0) uv.back() = cv::Point2f(100.f + (i % 40), 200.f + (i % 13));
    }
    const float radius = 8.f + trial, step = 0.05f;
    EXPECT_EQ(image_depth_clusters(uv, z, radius, step), brute_force(uv, z, radius, step))
        << "trial " << trial;
  }
}

TEST(ImageDepthClusters, PointsFarApartAndFarOutsideTheImage) {
  // Too spread for a dense grid of 8-px cells: the sparse path, with the same result.
  std::vector<cv::Point2f> uv = {{0, 0},     {5, 0},     {1e6f, 1e6f}, {1e6f + 3, 1e6f},
                                 {-1e7f, 3}, {-1e7f, 9}, {300, 300}};
  std::vector<float> z = {1, 1.01f, 2, 2, 3, 3, 1};
  const auto groups = image_depth_clusters(uv, z, 8.f, 0.05f);
  EXPECT_EQ(groups, brute_force(uv, z, 8.f, 0.05f));
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_EQ(groups[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(groups[1], (std::vector<int>{2, 3}));
  EXPECT_EQ(groups[2], (std::vector<int>{4, 5}));
  EXPECT_EQ(groups[3], (std::vector<int>{6}));
  EXPECT_TRUE(image_depth_clusters({}, {}, 8.f, 0.05f).empty());
}

TEST(ImageDepthClusters, DepthStepSeparatesNeighbours) {
  // Two keypoints a pixel apart, one on a person at 1 m, one on the wall at 3 m.
  const std::vector<cv::Point2f> uv = {{10, 10}, {11, 10}, {12, 10}};
  EXPECT_EQ(image_depth_clusters(uv, {1.f, 3.f, 1.02f}, 8.f, 0.05f),
            (std::vector<std::vector<int>>{{0, 2}, {1}}));
}

}  // namespace
}  // namespace motionslam::tracking_detail

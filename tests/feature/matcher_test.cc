// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/feature/matcher.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "motionslam/feature/orb_extractor.h"

namespace motionslam {
namespace {

struct Scene {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  KeypointGrid grid;
  std::vector<double> scales = {1.0, 1.2, 1.44, 1.728};
};

// n keypoints on a jittered grid with random descriptors, all at angle `angle`.
Scene make_scene(int n, float angle, Rng& rng) {
  Scene s;
  s.desc.create(n, 32, CV_8U);
  std::vector<cv::Point2f> pts;
  std::vector<int> levels;
  for (int i = 0; i < n; ++i) {
    cv::KeyPoint k;
    k.pt = {20.0f + (i % 30) * 20.0f + float(rng.uniform(-3, 3)),
            20.0f + (i / 30) * 20.0f + float(rng.uniform(-3, 3))};
    k.octave = static_cast<int>(rng.uniform_int(4));
    k.angle = angle;
    s.kps.push_back(k);
    pts.push_back(k.pt);
    levels.push_back(k.octave);
    for (int b = 0; b < 32; ++b)
      s.desc.at<uint8_t>(i, b) = static_cast<uint8_t>(rng.uniform_int(256));
  }
  s.grid = KeypointGrid(pts, levels, 0, 0, 640, 480);
  return s;
}

// A copy of descriptor row i with `flips` bits flipped.
std::vector<uint8_t> noisy(const cv::Mat& desc, int i, int flips, Rng& rng) {
  std::vector<uint8_t> d(desc.ptr<uint8_t>(i), desc.ptr<uint8_t>(i) + 32);
  for (int f = 0; f < flips; ++f) {
    const int bit = static_cast<int>(rng.uniform_int(256));
    d[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
  return d;
}

TEST(KeypointGrid, InAreaMatchesBruteForce) {
  Rng rng(1);
  std::vector<cv::Point2f> pts;
  std::vector<int> levels;
  for (int i = 0; i < 2000; ++i) {
    pts.emplace_back(float(rng.uniform(0, 640)), float(rng.uniform(0, 480)));
    levels.push_back(static_cast<int>(rng.uniform_int(8)));
  }
  const KeypointGrid g(pts, levels, 0, 0, 640, 480);
  for (int t = 0; t < 200; ++t) {
    const float u = float(rng.uniform(-20, 660)), v = float(rng.uniform(-20, 500)),
                r = float(rng.uniform(1, 40));
    const int lo = static_cast<int>(rng.uniform_int(4)),
              hi = lo + static_cast<int>(rng.uniform_int(4));
    std::vector<int> want;
    for (int i = 0; i < 2000; ++i)
      if (std::abs(pts[i].x - u) <= r && std::abs(pts[i].y - v) <= r && levels[i] >= lo &&
          levels[i] <= hi)
        want.push_back(i);
    EXPECT_EQ(g.in_area(u, v, r, lo, hi), want);
  }
  EXPECT_TRUE(g.in_area(std::nanf(""), 10, 5).empty());
}

// A keypoint or a query far outside the image (a crafted map file, a projection of a point
// almost in the camera plane) is outside the grid; no int overflow (UBSan found 9.85e20).
TEST(KeypointGrid, CoordinatesFarOutsideTheImageAreOutside) {
  const std::vector<cv::Point2f> pts = {{9.85e20f, 10}, {10, -3e38f}, {100, 100}};
  const std::vector<int> levels = {0, 0, 0};
  const KeypointGrid g(pts, levels, 0, 0, 640, 480);
  EXPECT_TRUE(g.in_area(9.85e20f, 10, 5).empty());
  EXPECT_TRUE(g.in_area(10, -3e38f, 5).empty());
  EXPECT_EQ(g.in_area(100, 100, 3e38f), std::vector<int>({2}));
  EXPECT_EQ(g.in_area(100, 100, 1), std::vector<int>({2}));
}

TEST(RotationHistogram, BinsAndDominantBins) {
  EXPECT_EQ(rotation_bin(10, 10, 30), 0);
  EXPECT_EQ(rotation_bin(350, 10, 30), 2);   // +20 deg
  EXPECT_EQ(rotation_bin(10, 350, 30), 28);  // -20 deg
  EXPECT_EQ(rotation_bin(0, 359, 30), 0);    // wraps
  std::vector<std::vector<int>> h(30);
  h[3].assign(50, 0);
  h[4].assign(20, 0);
  h[10].assign(4, 0);  // < 10 % of 50: not dominant
  h[20].assign(2, 0);
  const auto top = dominant_rotation_bins(h);
  EXPECT_EQ(top[0], 3);
  EXPECT_EQ(top[1], 4);
  EXPECT_EQ(top[2], -1);
}

TEST(MatchByProjection, FindsTrueMatchesAndFlagsPlantedRotationOutlier) {
  Rng rng(2);
  const Scene s = make_scene(600, 45.0f, rng);
  std::vector<std::vector<uint8_t>> descs;
  std::vector<ProjectionQuery> queries;
  for (int i = 0; i < 300; ++i) descs.push_back(noisy(s.desc, i, 10, rng));
  for (int i = 0; i < 300; ++i) {
    ProjectionQuery q;
    q.uv = s.kps[i].pt + cv::Point2f(float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)));
    q.level = s.kps[i].octave;
    q.descriptor = descs[i].data();
    q.ref_angle = 40.0f;  // every keypoint turned by +5 deg since it was last seen ...
    queries.push_back(q);
  }
  queries[17].ref_angle = 200.0f;  // ... except this planted one, which turned by -155 deg
  const ProjectionMatchResult r = match_by_projection(queries, s.grid, s.kps, s.desc, s.scales);
  EXPECT_EQ(r.rotation_outliers, std::vector<int>{17});
  EXPECT_EQ(r.keypoint[17], -1);
  EXPECT_EQ(r.matches, 299);
  for (int i = 0; i < 300; ++i)
    if (i != 17) {
      EXPECT_EQ(r.keypoint[i], i);
    }
  // Without the orientation check the planted match survives.
  ProjectionMatchOptions opt;
  opt.check_orientation = false;
  const ProjectionMatchResult plain =
      match_by_projection(queries, s.grid, s.kps, s.desc, s.scales, opt);
  EXPECT_EQ(plain.keypoint[17], 17);
  EXPECT_TRUE(plain.rotation_outliers.empty());
}

TEST(MatchByProjection, ThresholdsWindowAndUniqueness) {
  Rng rng(3);
  const Scene s = make_scene(300, 0.0f, rng);
  std::vector<uint8_t> far_desc = noisy(s.desc, 5, 120, rng);  // too different
  std::vector<uint8_t> d5 = noisy(s.desc, 5, 5, rng), d6 = noisy(s.desc, 5, 20, rng);
  std::vector<ProjectionQuery> q(4);
  q[0] = {s.kps[5].pt, s.kps[5].octave, far_desc.data(), -1, 1};
  q[1] = {s.kps[5].pt + cv::Point2f(60, 0), s.kps[5].octave, d5.data(), -1,
          1};  // outside the window
  q[2] = {s.kps[5].pt, s.kps[5].octave, d6.data(), -1, 1};
  q[3] = {s.kps[5].pt, s.kps[5].octave, d5.data(), -1, 1};  // closer: takes keypoint 5 from q[2]
  const ProjectionMatchResult r = match_by_projection(q, s.grid, s.kps, s.desc, s.scales);
  EXPECT_EQ(r.keypoint[0], -1);
  EXPECT_EQ(r.keypoint[1], -1);
  EXPECT_EQ(r.keypoint[2], -1);
  EXPECT_EQ(r.keypoint[3], 5);
  EXPECT_EQ(r.matches, 1);
  ProjectionMatchOptions bad;
  bad.ratio = 0;
  EXPECT_THROW(match_by_projection(q, s.grid, s.kps, s.desc, s.scales, bad), Error);
}

TEST(MatchByProjection, RealOrbFeaturesUnderShift) {
  // Extract ORB on a cluttered image and on a copy shifted by (6, -4) px; projection search with
  // the known shift recovers most matches, none of them wrong.
  Rng rng(4);
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(128));
  for (int i = 0; i < 800; ++i) {
    const cv::Point p(int(rng.uniform_int(640)), int(rng.uniform_int(480)));
    const cv::Scalar g(double(rng.uniform_int(256)));
    if (i % 2) {
      cv::rectangle(img, {p.x, p.y, 4 + int(rng.uniform_int(20)), 4 + int(rng.uniform_int(20))}, g,
                    cv::FILLED);
    } else {
      cv::circle(img, p, 2 + int(rng.uniform_int(10)), g, cv::FILLED, cv::LINE_AA);
    }
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  cv::Mat shifted;
  const cv::Mat H = (cv::Mat_<double>(2, 3) << 1, 0, 6, 0, 1, -4);
  cv::warpAffine(img, shifted, H, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const OrbExtractor orb;
  const OrbFeatures a = orb.extract(img), b = orb.extract(shifted);
  std::vector<cv::Point2f> pts;
  std::vector<int> levels;
  for (const auto& k : b.keypoints) pts.push_back(k.pt), levels.push_back(k.octave);
  const KeypointGrid grid(pts, levels, 0, 0, 640, 480);
  std::vector<ProjectionQuery> q;
  for (size_t i = 0; i < a.keypoints.size(); ++i)
    q.push_back({a.keypoints[i].pt + cv::Point2f(6, -4), a.keypoints[i].octave,
                 a.descriptors.ptr<uint8_t>(static_cast<int>(i)), a.keypoints[i].angle, 1});
  const ProjectionMatchResult r =
      match_by_projection(q, grid, b.keypoints, b.descriptors, orb.scales());
  int wrong = 0;
  for (size_t i = 0; i < q.size(); ++i)
    if (r.keypoint[i] >= 0 && cv::norm(b.keypoints[r.keypoint[i]].pt - q[i].uv) > 3.0) ++wrong;
  // Re-detection of FAST corners under a sub-pixel resampling is about 50 % on this image; of
  // what is found again, most must match, and almost none wrongly.
  EXPECT_GT(r.matches, static_cast<int>(0.4 * q.size())) << q.size() << " queries";
  EXPECT_LE(wrong, r.matches / 25) << r.matches << " matches";
}

}  // namespace
}  // namespace motionslam

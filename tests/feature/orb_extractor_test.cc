// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/feature/orb_extractor.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "test_support.h"

namespace motionslam {
namespace {

// A cluttered grey image: many random rectangles and discs of random grey levels, lightly blurred.
cv::Mat clutter(int w, int h, uint64_t seed) {
  Rng rng(seed);
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(128));
  for (int i = 0; i < w * h / 400; ++i) {
    const int x = static_cast<int>(rng.uniform_int(w)), y = static_cast<int>(rng.uniform_int(h));
    const int s = 3 + static_cast<int>(rng.uniform_int(25));
    const cv::Scalar g(static_cast<double>(rng.uniform_int(256)));
    if (rng.bernoulli(0.5)) {
      cv::rectangle(img, {x, y, s, 2 + static_cast<int>(rng.uniform_int(25))}, g, cv::FILLED);
    } else {
      cv::circle(img, {x, y}, s / 2, g, cv::FILLED, cv::LINE_AA);
    }
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

// Fraction of keypoints of `a` whose descriptor nearest neighbour in `b` lies where the known
// transform H (2x3, a -> b) sends them (within tol px), among keypoints of `a` that stay inside b.
double correct_match_rate(const OrbFeatures& a, const OrbFeatures& b, const cv::Mat& H,
                          cv::Size b_size, double tol) {
  int total = 0, good = 0;
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    const cv::Point2f p = a.keypoints[i].pt;
    const double x = H.at<double>(0, 0) * p.x + H.at<double>(0, 1) * p.y + H.at<double>(0, 2);
    const double y = H.at<double>(1, 0) * p.x + H.at<double>(1, 1) * p.y + H.at<double>(1, 2);
    if (x < 40 || y < 40 || x > b_size.width - 40 || y > b_size.height - 40) continue;
    ++total;
    int best = -1, best_d = 257;
    for (int j = 0; j < b.descriptors.rows; ++j) {
      const int d = OrbExtractor::distance(a.descriptors, static_cast<int>(i), b.descriptors, j);
      if (d < best_d) best_d = d, best = j;
    }
    if (best >= 0 && std::hypot(b.keypoints[best].pt.x - x, b.keypoints[best].pt.y - y) < tol)
      ++good;
  }
  return total ? double(good) / total : 0.0;
}

TEST(OrbExtractor, BudgetsFollowLevelArea) {
  const OrbExtractor orb;
  const auto& n = orb.features_per_level();
  ASSERT_EQ(n.size(), 8u);
  int sum = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    sum += n[i];
    if (i > 0 && i + 1 < n.size()) {
      EXPECT_NEAR(double(n[i]) / n[i - 1], 1 / 1.44, 0.03) << i;
    }
  }
  EXPECT_EQ(sum, 1000);
  EXPECT_NEAR(orb.scales()[3], 1.2 * 1.2 * 1.2, 1e-12);
}

TEST(OrbExtractor, FillsBudgetAndSpreadsOverTheImage) {
  const cv::Mat img = clutter(640, 480, 1);
  const OrbExtractor orb;
  const OrbFeatures f = orb.extract(img);
  ASSERT_EQ(f.descriptors.rows, static_cast<int>(f.keypoints.size()));
  EXPECT_EQ(f.descriptors.cols, 32);
  EXPECT_GE(f.keypoints.size(), 900u);
  EXPECT_LE(f.keypoints.size(), 1000u);
  std::vector<int> per_level(8, 0);
  for (const auto& k : f.keypoints) {
    ASSERT_GE(k.octave, 0);
    ASSERT_LT(k.octave, 8);
    ++per_level[k.octave];
    EXPECT_GE(k.pt.x, 0);
    EXPECT_LT(k.pt.x, 640);
  }
  for (int l = 0; l < 8; ++l) EXPECT_LE(per_level[l], orb.features_per_level()[l]) << l;
  // Spread: a 4x4 grid of the image; every cell gets features, none more than 3x its share.
  int grid[4][4] = {};
  for (const auto& k : f.keypoints)
    ++grid[std::min(3, int(k.pt.y / 120))][std::min(3, int(k.pt.x / 160))];
  const double share = f.keypoints.size() / 16.0;
  for (auto& row : grid)
    for (int c : row) {
      EXPECT_GT(c, share / 4) << "a cell of the image is nearly empty";
      EXPECT_LT(c, 3 * share) << "features bunch up";
    }
}

TEST(OrbExtractor, FewCornersFallBackToTheLowThreshold) {
  // Low-contrast texture: FAST at 20 finds (almost) nothing, at 7 it finds corners.
  cv::Mat img = clutter(320, 240, 2);
  img.convertTo(img, CV_8U, 0.08, 120);
  OrbOptions strict;
  strict.min_th_fast = 20;
  const size_t n_strict = OrbExtractor(strict).extract(img).keypoints.size();
  const size_t n_fallback = OrbExtractor().extract(img).keypoints.size();
  EXPECT_GT(n_fallback, 4 * n_strict + 50);
}

TEST(OrbExtractor, Deterministic) {
  const cv::Mat img = clutter(640, 480, 3);
  const OrbExtractor orb;
  const OrbFeatures a = orb.extract(img), b = orb.extract(img);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    EXPECT_EQ(a.keypoints[i].pt, b.keypoints[i].pt);
    EXPECT_EQ(a.keypoints[i].angle, b.keypoints[i].angle);
  }
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0);
}

// An allowed-area mask: every keypoint where it allows (in level-0 pixels), the budget spread
// over that part, and an empty mask the same as none.
TEST(OrbExtractor, AllowedAreaTakesTheWholeBudget) {
  const cv::Mat img = clutter(640, 480, 3);
  const OrbExtractor orb;
  const OrbFeatures all = orb.extract(img), same = orb.extract(img, cv::Mat());
  ASSERT_EQ(all.keypoints.size(), same.keypoints.size());
  EXPECT_EQ(cv::norm(all.descriptors, same.descriptors, cv::NORM_HAMMING), 0);
  cv::Mat allowed(img.size(), CV_8UC1, cv::Scalar(0));
  allowed(cv::Rect(320, 0, 320, 480)).setTo(255);
  const OrbFeatures right = orb.extract(img, allowed);
  size_t all_right = 0;
  for (const cv::KeyPoint& k : all.keypoints) all_right += cvRound(k.pt.x) >= 320;
  for (const cv::KeyPoint& k : right.keypoints) EXPECT_GE(cvRound(k.pt.x), 319) << k.pt;
  // The half image gets (nearly) the whole budget, not half of it.
  EXPECT_GT(right.keypoints.size(), all_right + 250);
  EXPECT_GT(right.keypoints.size(), 850u);
  // The second pass from the first's scratch equals a fresh extraction with that mask.
  OrbScratch scratch;
  const OrbFeatures first = orb.extract(img, cv::Mat(), &scratch);
  ASSERT_EQ(first.keypoints.size(), all.keypoints.size());
  const OrbFeatures again = orb.extract_again(scratch, allowed);
  ASSERT_EQ(again.keypoints.size(), right.keypoints.size());
  for (size_t i = 0; i < again.keypoints.size(); ++i) {
    EXPECT_EQ(again.keypoints[i].pt, right.keypoints[i].pt);
    EXPECT_EQ(again.keypoints[i].angle, right.keypoints[i].angle);
    EXPECT_EQ(again.keypoints[i].octave, right.keypoints[i].octave);
  }
  EXPECT_EQ(cv::norm(again.descriptors, right.descriptors, cv::NORM_HAMMING), 0);
  OrbScratch empty;
  EXPECT_THROW(orb.extract_again(empty, allowed), Error);
  EXPECT_THROW(orb.extract(img, cv::Mat(10, 10, CV_8UC1)), Error);
  EXPECT_THROW(orb.extract(img, cv::Mat(img.size(), CV_32FC1)), Error);
}

TEST(OrbExtractor, RepeatableUnderRotation) {
  const cv::Mat img = clutter(640, 480, 4);
  const cv::Mat H = cv::getRotationMatrix2D({320, 240}, 30.0, 1.0);
  cv::Mat rotated;
  cv::warpAffine(img, rotated, H, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const OrbExtractor orb;
  const OrbFeatures a = orb.extract(img), b = orb.extract(rotated);
  const double rate = correct_match_rate(a, b, H, rotated.size(), 3.0);
  EXPECT_GT(rate, 0.5) << "steered BRIEF must survive a 30 degree rotation";
  // Orientation follows the rotation: for correct matches the angle differs by about -30 deg
  // (image y points down, so a counter-clockwise warp lowers the angle).
  int checked = 0, consistent = 0;
  for (const auto& ka : a.keypoints) {
    const double x =
        H.at<double>(0, 0) * ka.pt.x + H.at<double>(0, 1) * ka.pt.y + H.at<double>(0, 2);
    const double y =
        H.at<double>(1, 0) * ka.pt.x + H.at<double>(1, 1) * ka.pt.y + H.at<double>(1, 2);
    for (const auto& kb : b.keypoints) {
      if (kb.octave != ka.octave || std::hypot(kb.pt.x - x, kb.pt.y - y) > 1.5) continue;
      ++checked;
      const double d = std::remainder(kb.angle - ka.angle + 30.0, 360.0);
      consistent += std::abs(d) < 15.0;
      break;
    }
  }
  ASSERT_GT(checked, 100);
  EXPECT_GT(double(consistent) / checked, 0.75);
}

TEST(OrbExtractor, RepeatableUnderScale) {
  const cv::Mat img = clutter(640, 480, 5);
  cv::Mat small;
  cv::resize(img, small, cv::Size(), 1 / 1.3, 1 / 1.3, cv::INTER_AREA);
  const cv::Mat H = (cv::Mat_<double>(2, 3) << 1 / 1.3, 0, 0, 0, 1 / 1.3, 0);
  const OrbExtractor orb;
  const double rate =
      correct_match_rate(orb.extract(img), orb.extract(small), H, small.size(), 3.0);
  EXPECT_GT(rate, 0.4) << "the pyramid must make features repeatable across a 1.3x scale change";
}

TEST(OrbExtractor, RealKitchenFrame) {
  const std::string shared = testing::shared_dir();
  if (shared.empty()) MOTIONSLAM_SKIP("../shared is absent");
  const cv::Mat img = cv::imread(shared + "/data/sevenscenes_redkitchen/rgb/" + "1.000000.jpg",
                                 cv::IMREAD_GRAYSCALE);
  if (img.empty()) MOTIONSLAM_SKIP("first 7-Scenes frame not found under its usual name");
  EXPECT_GE(OrbExtractor().extract(img).keypoints.size(), 800u);
}

TEST(OrbExtractor, BadInputAndOptions) {
  const OrbExtractor orb;
  EXPECT_THROW(orb.extract(cv::Mat()), Error);
  EXPECT_THROW(orb.extract(cv::Mat(100, 100, CV_16UC1)), Error);
  EXPECT_TRUE(orb.extract(cv::Mat(480, 640, CV_8UC1, cv::Scalar(50))).keypoints.empty());
  EXPECT_TRUE(orb.extract(cv::Mat(20, 20, CV_8UC1, cv::Scalar(50))).keypoints.empty());
  OrbOptions o;
  o.min_th_fast = 30;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.scale_factor = 1.0;
  EXPECT_THROW(OrbExtractor{o}, Error);
}

TEST(OrbExtractor, HammingDistance) {
  uint8_t a[32] = {}, b[32] = {};
  EXPECT_EQ(OrbExtractor::distance(a, b), 0);
  b[0] = 0xFF;
  b[31] = 0x01;
  EXPECT_EQ(OrbExtractor::distance(a, b), 9);
  std::memset(b, 0xFF, 32);
  EXPECT_EQ(OrbExtractor::distance(a, b), 256);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/map/frame.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"

namespace motionslam {
namespace {

PinholeRgbd camera() {
  PinholeRgbd c;
  c.fx = c.fy = 525, c.cx = 319.5, c.cy = 239.5, c.bf = 40, c.depth_factor = 5000;
  c.th_depth_m = 40 * 40 / 525.0;  // ThDepth 40: about 3.05 m
  c.rgb = false;
  return c;
}

RgbdImage textured(uint64_t seed) {
  Rng rng(seed);
  RgbdImage img;
  img.timestamp = 12.5;
  img.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  for (int i = 0; i < 900; ++i) {
    const cv::Point p(int(rng.uniform_int(640)), int(rng.uniform_int(480)));
    const cv::Scalar g(double(rng.uniform_int(256)), double(rng.uniform_int(256)),
                       double(rng.uniform_int(256)));
    if (i % 2) {
      cv::rectangle(img.color,
                    {p.x, p.y, 4 + int(rng.uniform_int(20)), 4 + int(rng.uniform_int(20))}, g,
                    cv::FILLED);
    } else {
      cv::circle(img.color, p, 2 + int(rng.uniform_int(10)), g, cv::FILLED, cv::LINE_AA);
    }
  }
  // Left half at 2 m, right half at 5 m (far), a hole with no reading.
  img.depth_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
  img.depth_m(cv::Rect(320, 0, 320, 480)).setTo(5.0f);
  img.depth_m(cv::Rect(100, 100, 60, 60)).setTo(0.0f);
  img.depth_m.at<float>(300, 50) = std::nanf("");
  return img;
}

TEST(Frame, DepthRightCoordinateAndCloseFlags) {
  const OrbExtractor orb;
  const Frame f(textured(1), camera(), orb, 7);
  EXPECT_EQ(f.id(), 7u);
  EXPECT_EQ(f.timestamp(), 12.5);
  ASSERT_GT(f.size(), 800u);
  int close = 0, far = 0, none = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const cv::Point2f p = f.keypoints()[i].pt;
    const bool in_hole = p.x >= 99.5f && p.x < 159.5f && p.y >= 99.5f && p.y < 159.5f;
    if (in_hole) {
      EXPECT_EQ(f.depth(i), 0.0f);
      EXPECT_LT(f.u_right(i), 0.0f);
      EXPECT_FALSE(f.is_close(i));
      ++none;
      continue;
    }
    const float want = std::lround(p.x) < 320 ? 2.0f : 5.0f;
    ASSERT_EQ(f.depth(i), want) << p;
    EXPECT_NEAR(f.u_right(i), f.undistorted()[i].x - 40.0f / want, 1e-4);
    EXPECT_EQ(f.is_close(i), want < 3.0f);
    (f.is_close(i) ? close : far)++;
    const Vec3 pc = f.unproject(i);
    EXPECT_NEAR(pc.z(), want, 1e-6);
    EXPECT_NEAR(camera().project(pc).x(), f.undistorted()[i].x, 1e-3);
  }
  EXPECT_GT(close, 100);
  EXPECT_GT(far, 100);
  EXPECT_GT(none, 0);
  for (uint8_t s : f.is_static()) EXPECT_EQ(s, 1);
  EXPECT_DOUBLE_EQ(f.inv_sigma2(0), 1.0 / std::pow(f.scales()[f.keypoints()[0].octave], 2));
}

// Filters.Refill: the features again outside discs around kept keypoints, which follow the
// new ones unchanged (position, level, descriptor) with their depth read again.
TEST(Frame, RefillExtractsOutsideTheKeptKeypoints) {
  const OrbExtractor orb;
  const RgbdImage img = textured(2);
  Frame f(img, camera(), orb, 3);
  std::vector<size_t> keep;
  for (size_t i = 0; i < f.size(); ++i)
    if (f.keypoints()[i].pt.x < 200) keep.push_back(i);
  ASSERT_GT(keep.size(), 100u);
  const std::vector<cv::KeyPoint> before = f.keypoints();
  const cv::Mat desc = f.descriptors().clone();
  const std::vector<size_t> at = f.refill(orb, keep, 16, img.depth_m);
  ASSERT_EQ(at.size(), keep.size());
  ASSERT_EQ(f.size(), at.back() + 1);
  for (size_t j = 0; j < keep.size(); ++j) {
    EXPECT_EQ(f.keypoints()[at[j]].pt, before[keep[j]].pt);
    EXPECT_EQ(f.keypoints()[at[j]].octave, before[keep[j]].octave);
    EXPECT_EQ(cv::norm(f.descriptors().row(int(at[j])), desc.row(int(keep[j])), cv::NORM_HAMMING),
              0);
  }
  const size_t fresh = at.front();
  EXPECT_GT(fresh, 800u);  // the budget, on the rest of the image
  for (size_t i = 0; i < fresh; ++i) {
    const cv::KeyPoint& k = f.keypoints()[i];
    for (size_t j : keep) {
      const float r = std::max(16.f, 0.5f * before[j].size);
      ASSERT_GT(cv::norm(k.pt - before[j].pt), r - 1.5f) << k.pt << " near " << before[j].pt;
    }
    const float want = std::lround(k.pt.x) < 320 ? 2.0f : 5.0f;
    const bool in_hole = k.pt.x >= 99.5f && k.pt.x < 159.5f && k.pt.y >= 99.5f && k.pt.y < 159.5f;
    if (!in_hole) EXPECT_TRUE(f.depth(i) == want || f.depth(i) == 0.0f) << k.pt;
  }
  // Gaps between two kept discs narrower than two radii are closed: no new feature midway
  // between two level-0 kept keypoints 36-60 px apart (their discs 4-28 px apart).
  size_t pairs = 0;
  for (size_t a = 0; a < keep.size(); ++a)
    for (size_t b = a + 1; b < keep.size(); ++b) {
      const cv::KeyPoint &ka = before[keep[a]], &kb = before[keep[b]];
      if (ka.octave || kb.octave) continue;
      const double d = cv::norm(ka.pt - kb.pt);
      if (d < 36 || d > 60) continue;
      ++pairs;
      const cv::Point2f mid = 0.5f * (ka.pt + kb.pt);
      for (size_t i = 0; i < fresh; ++i)
        ASSERT_GT(cv::norm(f.keypoints()[i].pt - mid), 2.0)
            << "a new feature between " << ka.pt << " and " << kb.pt;
    }
  EXPECT_GT(pairs, 20u);
  // From the extraction's scratch (no second pyramid or FAST): the same keypoints.
  OrbScratch scratch;
  Frame g(
      img.color, img.timestamp, [&img] { return img.depth_m; }, camera(), orb, 3, &scratch);
  ASSERT_EQ(g.size(), before.size());
  g.refill(orb, keep, 16, img.depth_m, &scratch);
  ASSERT_EQ(g.size(), f.size());
  for (size_t i = 0; i < g.size(); ++i) ASSERT_EQ(g.keypoints()[i].pt, f.keypoints()[i].pt);
  EXPECT_EQ(cv::norm(g.descriptors(), f.descriptors(), cv::NORM_HAMMING), 0);
  EXPECT_EQ(f.is_static().size(), f.size());
  EXPECT_THROW(f.refill(orb, keep, 16, cv::Mat()), Error);
}

TEST(Frame, DepthBeyondMaxDepthIsNoReading) {
  const OrbExtractor orb;
  PinholeRgbd cam = camera();
  cam.max_depth_m = 4.0;  // the 5 m half is beyond it
  const Frame f(textured(1), cam, orb, 7);
  int right = 0;
  for (size_t i = 0; i < f.size(); ++i)
    if (std::lround(f.keypoints()[i].pt.x) >= 320) {
      EXPECT_EQ(f.depth(i), 0.0f);
      ++right;
    }
  EXPECT_GT(right, 100);
}

TEST(Frame, NearDepthSeesTheNearerSurfaceAcrossAnEdge) {
  // Keypoints of the 5 m half within their patch radius of the 2 m half read 2 m as the
  // nearest depth; keypoints far from the edge read their own.
  const OrbExtractor orb;
  const Frame f(textured(1), camera(), orb, 7);
  int edge = 0, inside = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const float x = f.keypoints()[i].pt.x, r = 0.5f * f.keypoints()[i].size;
    if (f.depth(i) != 5.0f) continue;
    if (x - r < 318.0f) {
      EXPECT_EQ(f.near_depth(i), 2.0f) << x << " r " << r;
      ++edge;
    } else if (x - r > 322.0f) {
      EXPECT_EQ(f.near_depth(i), 5.0f) << x << " r " << r;
      ++inside;
    }
  }
  EXPECT_GT(edge, 0);
  EXPECT_GT(inside, 100);
}

TEST(Frame, ColourIsBgrWhateverCameraRgbSays) {
  // An RgbdImage is BGR; Camera.RGB (1 in every TUM settings file) must not make the frame read
  // it as RGB, which would give another grey image and other keypoints.
  const OrbExtractor orb;
  const RgbdImage img = textured(4);
  PinholeRgbd rgb_cam = camera();
  rgb_cam.rgb = true;
  const Frame a(img, camera(), orb, 0), b(img, rgb_cam, orb, 0);
  cv::Mat gray;
  cv::cvtColor(img.color, gray, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(b.gray(), gray, cv::NORM_INF), 0);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.keypoints()[i].pt, b.keypoints()[i].pt);
}

TEST(Frame, AreaSearchUsesUndistortedPositions) {
  PinholeRgbd cam = camera();
  cam.k1 = 0.2;
  cam.k2 = -0.5;
  const OrbExtractor orb;
  const Frame f(textured(2), cam, orb, 0);
  // Distortion moved the keypoints; the grid finds each at its undistorted position.
  double moved = 0;
  for (size_t i = 0; i < f.size(); i += 17) {
    const cv::Point2f u = f.undistorted()[i];
    moved = std::max(moved, double(cv::norm(u - f.keypoints()[i].pt)));
    const auto near = f.in_area(u.x, u.y, 0.5f);
    EXPECT_NE(std::find(near.begin(), near.end(), static_cast<int>(i)), near.end()) << i;
    EXPECT_TRUE(f.in_image(u.x, u.y));
  }
  EXPECT_GT(moved, 1.0);
  EXPECT_FALSE(f.in_image(-50, 10));
}

TEST(Frame, BadInput) {
  const OrbExtractor orb;
  RgbdImage img = textured(3);
  RgbdImage no_depth = img;
  no_depth.depth_m = cv::Mat();
  EXPECT_THROW(Frame(no_depth, camera(), orb, 0), Error);
  RgbdImage small_depth = img;
  cv::resize(img.depth_m, small_depth.depth_m, cv::Size(320, 240));
  EXPECT_THROW(Frame(small_depth, camera(), orb, 0), Error);
  RgbdImage raw16 = img;
  img.depth_m.convertTo(raw16.depth_m, CV_16U, 5000);
  EXPECT_THROW(Frame(raw16, camera(), orb, 0), Error);
  RgbdImage no_colour = img;
  no_colour.color = cv::Mat();
  EXPECT_THROW(Frame(no_colour, camera(), orb, 0), Error);
  RgbdImage black = img;
  black.color.setTo(0);
  const Frame empty(black, camera(), orb, 1);
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_TRUE(empty.in_area(100, 100, 50).empty());
}

}  // namespace
}  // namespace motionslam

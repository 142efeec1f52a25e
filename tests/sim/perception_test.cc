// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Ground-truth boxes of instance masks, and the simulated detector and segmenter's noise.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "motionslam/sim/perception_sim.h"
#include "motionslam/sim/world.h"
#include "sim_test_util.h"

namespace motionslam::sim {
namespace {

// A world whose objects have classes person, chair, person (the masks below are hand-made).
World three_objects() {
  Scenario s = testing::empty_room();
  ObjectSpec p;
  p.kind = "person";
  p.motion = "static";
  p.position = Vec3(0, 1, 0);
  s.objects.push_back(p);
  ObjectSpec c = testing::static_box(Vec3(1, 0, 0), Vec3(0.4, 0.4, 0.8));
  c.class_name = "chair";
  s.objects.push_back(c);
  p.position = Vec3(0, -1, 0);
  s.objects.push_back(p);
  return World(s);
}

cv::Mat mask_with_rects() {
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::rectangle(m, cv::Rect(100, 50, 60, 80), 1, cv::FILLED);   // id 1: 60 x 80
  cv::rectangle(m, cv::Rect(300, 200, 50, 40), 2, cv::FILLED);  // id 2: 50 x 40
  cv::rectangle(m, cv::Rect(0, 400, 30, 80), 3, cv::FILLED);    // id 3: at the image corner
  return m;
}

TEST(Perception, InstanceBoxesAreTightInclusiveBounds) {
  const auto boxes = instance_boxes(mask_with_rects());
  ASSERT_EQ(boxes.size(), 3u);
  EXPECT_EQ(boxes[0].id, 1);
  EXPECT_EQ(boxes[0].u0, 100);
  EXPECT_EQ(boxes[0].v0, 50);
  EXPECT_EQ(boxes[0].u1, 159);
  EXPECT_EQ(boxes[0].v1, 129);
  EXPECT_EQ(boxes[0].visible_pixels, 60 * 80);
  EXPECT_EQ(boxes[2].u0, 0);
  EXPECT_EQ(boxes[2].v1, 479);
}

TEST(Perception, ClassesInOrderOfFirstUse) {
  const World w = three_objects();
  const PerceptionSimulator p(w);
  ASSERT_EQ(p.classes().size(), 3u);
  EXPECT_EQ(p.classes()[0], "background");
  EXPECT_EQ(p.classes()[1], "person");
  EXPECT_EQ(p.classes()[2], "chair");
  EXPECT_EQ(p.class_of(1), 1);
  EXPECT_EQ(p.class_of(2), 2);
  EXPECT_EQ(p.class_of(3), 1);
}

TEST(Perception, NoiselessDetectorReturnsTheTruth) {
  const World w = three_objects();
  const PerceptionSimulator p(w);  // empty_room: no miss, no jitter
  const auto boxes = instance_boxes(mask_with_rects());
  const auto d = p.detect(boxes, 640, 480, 0);
  ASSERT_EQ(d.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d[i].id, boxes[i].id);
    EXPECT_EQ(d[i].u0, boxes[i].u0);
    EXPECT_EQ(d[i].v1, boxes[i].v1);
    EXPECT_GE(d[i].confidence, 0.6);
    EXPECT_LE(d[i].confidence, 0.95);
  }
  EXPECT_EQ(d[1].class_name, "chair");
  PerceptionSpec small;
  small.min_visible_px = 2001;  // id 2 has 2000 pixels
  small.miss_prob = 0;
  EXPECT_EQ(PerceptionSimulator(w, small, 0).detect(boxes, 640, 480, 0).size(), 2u);
}

TEST(Perception, MissesAndJitterFollowTheirSettings) {
  const World w = three_objects();
  PerceptionSpec n;
  n.miss_prob = 0.25;
  n.box_jitter_px = 4;
  n.min_visible_px = 0;
  const PerceptionSimulator p(w, n, 9);
  const auto boxes = instance_boxes(mask_with_rects());
  int found = 0, total = 0;
  double s2 = 0;
  long edges = 0;
  for (uint64_t frame = 0; frame < 2000; ++frame) {
    for (const auto& d : p.detect(boxes, 640, 480, frame)) {
      ++found;
      if (d.id != 2) continue;  // away from the image border: no clipping
      const auto& b = boxes[1];
      for (double e : {d.u0 - b.u0, d.v0 - b.v0, d.u1 - b.u1, d.v1 - b.v1}) s2 += e * e, ++edges;
    }
    total += 3;
  }
  EXPECT_NEAR(static_cast<double>(found) / total, 0.75, 0.02);
  EXPECT_NEAR(std::sqrt(s2 / edges), std::sqrt(16 + 1.0 / 12), 0.15);  // rounding adds 1/12 px^2
  // The same frame always gives the same detections.
  const auto a = p.detect(boxes, 640, 480, 77), b = p.detect(boxes, 640, 480, 77);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].u0, b[i].u0);
}

TEST(Perception, FalsePositivesAtTheConfiguredRate) {
  const World w = three_objects();
  PerceptionSpec n;
  n.miss_prob = 0;
  n.false_positives_per_frame = 0.5;
  const PerceptionSimulator p(w, n, 1);
  int fp = 0;
  for (uint64_t f = 0; f < 2000; ++f)
    for (const auto& d : p.detect({}, 640, 480, f)) {
      ++fp;
      EXPECT_EQ(d.id, 0);
      EXPECT_GE(d.u0, 0);
      EXPECT_LE(d.u1, 639);
      EXPECT_LE(d.v1, 479);
    }
  EXPECT_NEAR(fp / 2000.0, 0.5, 0.05);
}

TEST(Perception, SegmentationMissesTheContourByKPixels) {
  const World w = three_objects();
  const cv::Mat mask = mask_with_rects();
  const auto boxes = instance_boxes(mask);
  for (int k : {0, 2, 5}) {
    SCOPED_TRACE(k);
    PerceptionSpec n;
    n.segmentation_miss_prob = 0;
    n.contour_px = k;
    const cv::Mat seg = PerceptionSimulator(w, n, 0).segment(mask, boxes, 0);
    // Eroding a rectangle by a disc of radius k gives the rectangle shrunk by k on every side.
    const cv::Rect r1(100 + k, 50 + k, 60 - 2 * k, 80 - 2 * k);   // id 1, a person: class 1
    const cv::Rect r2(300 + k, 200 + k, 50 - 2 * k, 40 - 2 * k);  // id 2, the chair: class 2
    const cv::Rect r3(0, 400 + k, 30 - k, 80 - k);  // id 3 touches the border: inner sides only
    EXPECT_EQ(cv::countNonZero(seg(r1) == 1), r1.area());
    EXPECT_EQ(cv::countNonZero(seg(r2) == 2), r2.area());
    EXPECT_EQ(cv::countNonZero(seg(r3) == 1), r3.area());
    EXPECT_EQ(cv::countNonZero(seg == 1), r1.area() + r3.area());
    EXPECT_EQ(cv::countNonZero(seg == 2), r2.area());
  }
  {
    // Negative: the segmentation spills over the contour by up to k pixels.
    PerceptionSpec n;
    n.segmentation_miss_prob = 0;
    n.contour_px = -3;
    const cv::Mat seg = PerceptionSimulator(w, n, 0).segment(mask, boxes, 0);
    EXPECT_EQ(cv::countNonZero(seg(cv::Rect(300, 200, 50, 40)) == 2), 50 * 40);
    EXPECT_EQ(cv::countNonZero(seg == 2), cv::countNonZero(seg(cv::Rect(297, 197, 56, 46)) == 2));
    EXPECT_GT(cv::countNonZero(seg == 2), 50 * 40 + 2 * 3 * (50 + 40));
  }
  PerceptionSpec all_missed;
  all_missed.segmentation_miss_prob = 1;
  EXPECT_EQ(cv::countNonZero(PerceptionSimulator(w, all_missed, 0).segment(mask, boxes, 0)), 0);
}

}  // namespace
}  // namespace motionslam::sim

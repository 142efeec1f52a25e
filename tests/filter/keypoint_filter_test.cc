// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/filter/keypoint_filter.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "test_support.h"

using namespace motionslam;
using namespace motionslam::testing;

namespace {

PinholeRgbd test_camera() {
  PinholeRgbd c;
  c.fx = c.fy = 500;
  c.cx = 159.5;
  c.cy = 119.5;
  c.width = 320;
  c.height = 240;
  c.bf = 40;
  c.depth_factor = 5000;
  return c;
}

// Keypoints, their undistorted copies and depths for a filter input.
struct Points {
  std::vector<cv::KeyPoint> kps;
  std::vector<cv::Point2f> und;
  std::vector<float> depth;
  void add(float u, float v, float z = 0) {
    kps.emplace_back(u, v, 7.f);
    und.emplace_back(u, v);
    depth.push_back(z);
  }
};

FilterInput input_of(const Points& p, const PerceptionResult& seen, const PinholeRgbd& cam) {
  FilterInput in;
  in.keypoints = &p.kps;
  in.undistorted = &p.und;
  in.depth = &p.depth;
  in.camera = &cam;
  in.seen = &seen;
  return in;
}

FilterVerdicts run_filter(const std::string& type, const FilterInput& in, FilterOptions o = {}) {
  o.types = {type};
  auto f = make_keypoint_filter(o);
  FilterVerdicts v;
  v.reset(in.keypoints->size());
  f->apply(in, v);
  return v;
}

// A person segmented as the disc of radius 20 at (100, 100), class 1; its box is larger.
PerceptionResult person_scene() {
  PerceptionResult seen;
  seen.segmentation = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(seen.segmentation, cv::Rect(80, 60, 40, 80), cv::Scalar(1), cv::FILLED);
  seen.segment_classes = {"background", "person"};
  seen.segment_dynamic.assign(256, 0);
  seen.segment_dynamic[1] = 1;
  Detection2D d;
  d.class_name = "person";
  d.box = cv::Rect(60, 40, 80, 120);  // 60..139 x 40..159
  d.dynamic = true;
  seen.detections.push_back(d);
  return seen;
}

}  // namespace

TEST(KeypointFilter, BboxReductionUsesTheL1DistanceToTheClassPixels) {
  const PinholeRgbd cam = test_camera();
  const PerceptionResult seen = person_scene();  // class pixels x 80..119, y 60..139
  Points p;
  p.add(100, 100);  // 0 on the object
  p.add(78, 100);   // 1 L1 distance 2: dynamic
  p.add(77, 100);   // 2 distance 3: static
  p.add(121, 138);  // 3 dx 2, dy 0: dynamic
  p.add(121, 141);  // 4 dx 2, dy 2: L1 4 (Chebyshev 2): static
  p.add(120, 140);  // 5 dx 1, dy 1: L1 2: dynamic
  p.add(65, 45);    // 6 in the box, far from the object: static
  p.add(200, 100);  // 7 outside the box: static
  const FilterVerdicts v = run_filter("bbox_reduction", input_of(p, seen, cam));
  const std::vector<uint8_t> expect = {0, 0, 1, 0, 1, 0, 1, 1};
  EXPECT_EQ(v.is_static, expect);
  EXPECT_EQ(v.source[0], FilterId::BboxReduction);
  EXPECT_EQ(v.source[2], FilterId::None);

  FilterOptions wide;
  wide.bbox_threshold_px = 3;
  EXPECT_EQ(run_filter("bbox_reduction", input_of(p, seen, cam), wide).is_static[2], 0);

  // The whole-image mask agrees with the per-keypoint verdicts.
  const cv::Mat m = bbox_reduction_mask(seen, cv::Size(320, 240), 2);
  for (size_t i = 0; i < p.kps.size(); ++i)
    EXPECT_EQ(m.at<uint8_t>(cvRound(p.kps[i].pt.y), cvRound(p.kps[i].pt.x)) != 0, expect[i] == 0)
        << i;
}

TEST(KeypointFilter, BboxAndSemanticAreTheNaiveVariants) {
  const PinholeRgbd cam = test_camera();
  const PerceptionResult seen = person_scene();
  Points p;
  p.add(100, 100);  // on the object
  p.add(65, 45);    // in the box only
  p.add(78, 100);   // next to the object, in the box
  p.add(200, 100);  // outside
  EXPECT_EQ(run_filter("bbox", input_of(p, seen, cam)).is_static,
            (std::vector<uint8_t>{0, 0, 0, 1}));
  EXPECT_EQ(run_filter("semantic", input_of(p, seen, cam)).is_static,
            (std::vector<uint8_t>{0, 1, 1, 1}));
  // A box of a class that is not dynamic marks nothing.
  PerceptionResult chair = seen;
  chair.detections[0].dynamic = false;
  EXPECT_EQ(run_filter("bbox", input_of(p, chair, cam)).is_static,
            (std::vector<uint8_t>{1, 1, 1, 1}));
}

TEST(KeypointFilter, FlowMedianMarksBoxKeypointsOffTheMedian) {
  const PinholeRgbd cam = test_camera();
  PerceptionResult seen = person_scene();
  seen.flow = cv::Mat(240, 320, CV_32FC2, cv::Scalar(3.0f, -1.0f));
  seen.flow(cv::Rect(80, 60, 40, 80)).setTo(cv::Scalar(-4.0f, -1.0f));  // the person
  Points p;
  p.add(100, 100);  // person: flow differs by 7 px in u
  p.add(65, 45);    // box, background flow
  p.add(200, 100);  // outside the box (never tested)
  EXPECT_EQ(run_filter("flow_median", input_of(p, seen, cam)).is_static,
            (std::vector<uint8_t>{0, 1, 1}));
  FilterOptions o;
  o.flow_median_delta_px = 8;
  EXPECT_EQ(run_filter("flow_median", input_of(p, seen, cam), o).is_static[0], 1);
}

namespace {
// Rigid flow of a static scene at depth z(u, v) under camera motion T_cur_prev, plus a moving
// patch; keypoints on a grid.
struct RigidScene {
  PinholeRgbd cam = test_camera();
  PerceptionResult seen;
  Points p;
  std::vector<uint8_t> moving;
  RigidScene(const SE3& T_cur_prev, const cv::Rect& patch, cv::Vec2f extra) {
    seen.flow = cv::Mat(240, 320, CV_32FC2);
    const SE3 T_prev_cur = T_cur_prev.inverse();
    auto depth_at = [](int u, int v) { return 1.5f + 0.01f * u + 0.004f * v; };
    for (int v = 0; v < 240; ++v)
      for (int u = 0; u < 320; ++u) {
        const Vec3 X = cam.unproject(u, v, depth_at(u, v));
        const Eigen::Vector2d q = cam.project(T_prev_cur * X);
        cv::Vec2f f(static_cast<float>(q.x() - u), static_cast<float>(q.y() - v));
        if (patch.contains(cv::Point(u, v))) f += extra;
        seen.flow.at<cv::Vec2f>(v, u) = f;
      }
    for (int v = 10; v < 240; v += 23)
      for (int u = 10; u < 320; u += 23) {
        p.add(static_cast<float>(u), static_cast<float>(v), depth_at(u, v));
        moving.push_back(patch.contains(cv::Point(u, v)));
      }
  }
};
}  // namespace

TEST(KeypointFilter, FlowRigidHoldsUnderRotationWhereTheMedianFails) {
  // Roll + yaw of 2 degrees and a small translation between frames (as walking_rpy).
  const SE3 T(Eigen::AngleAxisd(0.035, Vec3(0.3, 1.0, 0.8).normalized()).toRotationMatrix(),
              Vec3(0.01, 0.0, 0.005));
  const cv::Rect patch(200, 60, 70, 100);
  RigidScene s(T, patch, cv::Vec2f(0.0f, 4.0f));
  FilterInput in = input_of(s.p, s.seen, s.cam);
  in.has_motion = true;
  in.T_cur_prev = T;
  FilterVerdicts v = run_filter("flow_rigid", in);
  for (size_t i = 0; i < s.moving.size(); ++i)
    EXPECT_EQ(v.is_static[i], s.moving[i] ? 0 : 1) << i << " at " << s.p.kps[i].pt;
  // Without the prediction, the refinement from identity finds the motion on the flow.
  in.has_motion = false;
  v = run_filter("flow_rigid", in);
  int errors = 0;
  for (size_t i = 0; i < s.moving.size(); ++i) errors += v.is_static[i] != (s.moving[i] ? 0 : 1);
  EXPECT_EQ(errors, 0);
  // A wrong prediction (no motion, as when a hand-held camera starts to turn): the whole scene
  // misfits it, so the motion is fitted to the flow, and only the patch moves.
  FilterOptions o;
  o.rigid_refine = false;
  in.has_motion = true;
  in.T_cur_prev = SE3();
  v = run_filter("flow_rigid", in, o);
  errors = 0;
  for (size_t i = 0; i < s.moving.size(); ++i) errors += v.is_static[i] != (s.moving[i] ? 0 : 1);
  EXPECT_EQ(errors, 0);
  // The median test under the same rotation: a box around static background is "moving".
  PerceptionResult boxed = s.seen;
  Detection2D d;
  d.box = cv::Rect(0, 0, 100, 240);
  d.dynamic = true;
  boxed.detections.push_back(d);
  FilterInput in2 = input_of(s.p, boxed, s.cam);
  const FilterVerdicts med = run_filter("flow_median", in2);
  int static_marked = 0;
  for (size_t i = 0; i < s.moving.size(); ++i) static_marked += !s.moving[i] && !med.is_static[i];
  EXPECT_GT(static_marked, 0);
}

TEST(KeypointFilter, FlowRigidRelativeErrorToleratesAFlowThatErrsWithTheMotion) {
  // The rotation of the test above, with a flow 12 % too long everywhere (as a coarse flow over
  // frames with drops in between).
  const SE3 T(Eigen::AngleAxisd(0.035, Vec3(0.3, 1.0, 0.8).normalized()).toRotationMatrix(),
              Vec3(0.01, 0.0, 0.005));
  const cv::Rect patch(200, 60, 70, 100);
  RigidScene s(T, patch, cv::Vec2f(0.0f, 4.0f));
  s.seen.flow *= 1.12;
  FilterInput in = input_of(s.p, s.seen, s.cam);
  in.has_motion = true;
  in.T_cur_prev = T;
  const auto wrong = [&](double relative, int* moving_missed) {
    FilterOptions o;
    o.rigid_relative = relative;
    const FilterVerdicts v = run_filter("flow_rigid", in, o);
    int static_marked = 0;
    *moving_missed = 0;
    for (size_t i = 0; i < s.moving.size(); ++i) {
      static_marked += !s.moving[i] && !v.is_static[i];
      *moving_missed += s.moving[i] && v.is_static[i];
    }
    return static_marked;
  };
  // Against the prediction the fixed tolerance marks background; but the whole scene misfits
  // the prediction then, so the motion is fitted to the flow, which absorbs the error: neither
  // tolerance marks background, and the patch stays marked.
  int missed = 0;
  EXPECT_EQ(wrong(0.0, &missed), 0);
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(wrong(0.15, &missed), 0);
  EXPECT_EQ(missed, 0);
  FilterOptions bad;
  bad.rigid_relative = -0.1;
  EXPECT_NE(error_of([&] { bad.validate(); }).find("RelativeError"), std::string::npos);
}

namespace {
cv::Mat texture(int seed) {
  cv::Mat t(240, 320, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(t, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(t, t, cv::Size(0, 0), 1.5);
  cv::normalize(t, t, 0, 255, cv::NORM_MINMAX);
  return t;
}
}  // namespace

TEST(KeypointFilter, EpipolarFindsMotionOffTheEpipolarLinesAndVotesObjects) {
  // Camera moves along x: a far half shifts 2 px, a near half 5 px (two planes, so F is
  // defined); a patch moves 4 px down as well.
  const cv::Mat prev = texture(3);
  cv::Mat cur(prev.size(), CV_8UC1);
  const cv::Rect patch(120, 80, 50, 50);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const float shift = u < 160 ? 2.0f : 5.0f;
      float su = u + shift, sv = static_cast<float>(v);
      if (patch.contains(cv::Point(u, v))) sv -= 4.0f;
      const int iu = std::clamp(static_cast<int>(su), 0, 319);
      const int iv = std::clamp(static_cast<int>(sv), 0, 239);
      cur.at<uint8_t>(v, u) = prev.at<uint8_t>(iv, iu);
    }
  const PinholeRgbd cam = test_camera();
  PerceptionResult seen;
  Points p;
  std::vector<uint8_t> moving;
  for (int v = 20; v < 220; v += 12)
    for (int u = 20; u < 300; u += 12) {
      if (std::abs(u - 160) < 10) continue;  // the seam between the halves
      p.add(static_cast<float>(u), static_cast<float>(v), 2.0f);
      moving.push_back(patch.contains(cv::Point(u, v)));
    }
  FilterInput in = input_of(p, seen, cam);
  in.gray = cur;
  in.prev_gray = prev;
  FilterOptions o;
  o.vote_fraction = 1.0;  // no vote first
  o.types = {"epipolar"};
  auto f = make_keypoint_filter(o);
  FilterVerdicts v;
  v.reset(p.kps.size());
  f->apply(in, v);
  int tp = 0, fp = 0, n_moving = 0;
  for (size_t i = 0; i < moving.size(); ++i) {
    n_moving += moving[i];
    // Keypoints within the LK window of the patch edge see both motions; skip them.
    const cv::Point2f& q = p.kps[i].pt;
    const bool near_edge =
        (cv::Rect(patch.x - 8, patch.y - 8, patch.width + 16, patch.height + 16).contains(q)) &&
        !(cv::Rect(patch.x + 8, patch.y + 8, patch.width - 16, patch.height - 16).contains(q));
    if (near_edge) continue;
    if (!v.is_static[i]) (moving[i] ? tp : fp)++;
  }
  EXPECT_GE(tp, 4);
  EXPECT_EQ(fp, 0);
  // Object vote: a detection box around the patch makes every keypoint in it dynamic.
  Detection2D d;
  d.class_name = "person";
  d.box = cv::Rect(110, 70, 70, 70);
  d.dynamic = true;
  seen.detections.push_back(d);
  o.vote_fraction = 0.3;
  f = make_keypoint_filter(o);
  v.reset(p.kps.size());
  f->apply(in, v);
  for (size_t i = 0; i < p.kps.size(); ++i)
    if (d.box.contains(p.kps[i].pt)) {
      EXPECT_EQ(v.is_static[i], 0) << p.kps[i].pt;
    }
  bool voted = false;
  for (FilterId s : v.source) voted |= s == FilterId::ObjectVote;
  EXPECT_TRUE(voted);
}

// System.Seed reaches the epipolar test's RANSAC (ours, over OpenCV's 7-point solver: OpenCV's
// FM_RANSAC draws from a fixed seed of its own, so a seed never reached it): the same seed gives
// the same fundamental matrix, so the same residual for every keypoint; another seed other
// minimal samples, so other residuals. Sensor noise makes the point motions inexact, so that
// different samples give different matrices.
TEST(KeypointFilter, EpipolarRansacFollowsTheSeed) {
  const cv::Mat prev = texture(5);
  cv::Mat cur(prev.size(), CV_8UC1);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const float shift = u < 160 ? 2.0f : 5.0f;
      cur.at<uint8_t>(v, u) = prev.at<uint8_t>(v, std::clamp(static_cast<int>(u + shift), 0, 319));
    }
  cv::Mat noise(cur.size(), CV_16SC1);
  cv::RNG(11).fill(noise, cv::RNG::NORMAL, 0, 6);
  cv::Mat noisy;
  cur.convertTo(noisy, CV_16S);
  noisy += noise;
  noisy.convertTo(cur, CV_8U);
  const PinholeRgbd cam = test_camera();
  PerceptionResult seen;
  Points p;
  for (int v = 20; v < 220; v += 10)
    for (int u = 20; u < 300; u += 10)
      if (std::abs(u - 160) >= 10) p.add(static_cast<float>(u), static_cast<float>(v), 2.0f);
  FilterInput in = input_of(p, seen, cam);
  in.gray = cur;
  in.prev_gray = prev;
  const auto scores = [&](uint64_t seed) {
    FilterOptions o;
    o.vote_fraction = 1.0;
    o.types = {"epipolar"};
    o.epi_threshold_px = 0.05;  // a residual for (nearly) every keypoint
    o.seed = seed;
    FilterVerdicts v;
    v.reset(p.kps.size());
    make_keypoint_filter(o)->apply(in, v);
    return v.score;
  };
  const std::vector<float> a = scores(1), again = scores(1), b = scores(2);
  size_t nonzero = 0;
  for (float x : a) nonzero += x > 0;
  ASSERT_GT(nonzero, p.kps.size() / 4);
  EXPECT_EQ(a, again);
  EXPECT_NE(a, b);
}

TEST(KeypointFilter, CombinedCatchesAMovedObjectNobodySegmentedButNotIsolatedNoise) {
  // A "pushed box" moves (extra flow) but is neither detected nor segmented as dynamic.
  const SE3 T(Eigen::AngleAxisd(0.01, Vec3::UnitY()).toRotationMatrix(), Vec3(0.01, 0, 0));
  const cv::Rect patch(200, 60, 70, 100);
  RigidScene s(T, patch, cv::Vec2f(5.0f, 0.0f));
  // One isolated keypoint with a wrong flow (noise) far from everything.
  s.seen.flow.at<cv::Vec2f>(10 + 23 * 9, 10) += cv::Vec2f(6.0f, 0.0f);
  s.seen.segmentation = cv::Mat::zeros(240, 320, CV_8UC1);
  s.seen.segment_classes = {"background", "person"};
  s.seen.segment_dynamic.assign(256, 0);
  s.seen.segment_dynamic[1] = 1;
  FilterInput in = input_of(s.p, s.seen, s.cam);
  in.has_motion = true;
  in.T_cur_prev = T;
  const FilterVerdicts v = run_filter("combined", in);
  for (size_t i = 0; i < s.moving.size(); ++i) {
    EXPECT_EQ(v.is_static[i], s.moving[i] ? 0 : 1) << i << " at " << s.p.kps[i].pt;
    if (s.moving[i]) {
      EXPECT_EQ(v.source[i], FilterId::FlowRigid);
    }
  }
  // flow_rigid alone does mark the isolated one.
  const FilterVerdicts r = run_filter("flow_rigid", in);
  size_t noisy = 0;
  for (size_t i = 0; i < s.p.kps.size(); ++i)
    if (s.p.kps[i].pt == cv::Point2f(10, 10 + 23 * 9)) noisy = i;
  EXPECT_EQ(r.is_static[noisy], 0);
  EXPECT_EQ(v.is_static[noisy], 1);
}

TEST(KeypointFilter, CombinedLeavesBackgroundSmearedByTheFlowInsideABoxStatic) {
  // A person at 1.5 m in front of a wall at 3 m moves 5 px right; the dense flow smears that
  // motion 10 px over the wall around it. The segmentation misses the person's contour by 6 px.
  const PinholeRgbd cam = test_camera();
  const SE3 T(Eigen::Matrix3d::Identity(), Vec3(0.01, 0, 0));
  const cv::Rect person(200, 60, 70, 100), smear(190, 50, 90, 120), box(185, 45, 100, 130);
  PerceptionResult seen;
  seen.flow = cv::Mat(240, 320, CV_32FC2);
  auto depth_at = [&](int u, int v) { return person.contains(cv::Point(u, v)) ? 1.5f : 3.0f; };
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector2d q = cam.project(T.inverse() * cam.unproject(u, v, depth_at(u, v)));
      cv::Vec2f f(static_cast<float>(q.x() - u), static_cast<float>(q.y() - v));
      if (smear.contains(cv::Point(u, v))) f += cv::Vec2f(5.0f, 0.0f);
      seen.flow.at<cv::Vec2f>(v, u) = f;
    }
  seen.segmentation = cv::Mat::zeros(240, 320, CV_8UC1);
  seen.segmentation(cv::Rect(206, 66, 58, 88)).setTo(1);
  seen.segment_classes = {"background", "person"};
  seen.segment_dynamic.assign(256, 0);
  seen.segment_dynamic[1] = 1;
  Detection2D d;
  d.class_name = "person";
  d.box = box;
  d.dynamic = true;
  seen.detections.push_back(d);
  Points p;
  std::vector<int> kind;  // 0 wall, 1 person contour (missed by the segmentation), 2 smeared wall
  for (int v = 6; v < 240; v += 7)
    for (int u = 6; u < 320; u += 7) {
      const cv::Point q(u, v);
      p.add(static_cast<float>(u), static_cast<float>(v), depth_at(u, v));
      kind.push_back(person.contains(q) ? 1 : smear.contains(q) ? 2 : 0);
    }
  FilterInput in = input_of(p, seen, cam);
  in.has_motion = true;
  in.T_cur_prev = T;
  const FilterVerdicts v = run_filter("combined", in);
  int person_missed = 0, smeared = 0, smeared_marked = 0;
  for (size_t i = 0; i < kind.size(); ++i) {
    if (kind[i] == 0) {
      EXPECT_EQ(v.is_static[i], 1) << p.kps[i].pt;
    }
    person_missed += kind[i] == 1 && v.is_static[i];
    smeared += kind[i] == 2;
    smeared_marked += kind[i] == 2 && !v.is_static[i];
  }
  EXPECT_EQ(person_missed, 0);  // the contour the segmentation missed: by depth and flow
  EXPECT_GT(smeared, 20);
  EXPECT_EQ(smeared_marked, 0);
  // Without the depth gate the smeared wall in the box is dynamic.
  FilterOptions o;
  o.combined_depth_margin_m = 0;
  const FilterVerdicts w = run_filter("combined", in, o);
  int marked = 0;
  for (size_t i = 0; i < kind.size(); ++i) marked += kind[i] == 2 && !w.is_static[i];
  EXPECT_GT(marked, 20);
}

TEST(KeypointFilter, OracleChainAndFactory) {
  const PinholeRgbd cam = test_camera();
  PerceptionResult seen = person_scene();
  seen.gt_moving = cv::Mat::zeros(240, 320, CV_8UC1);
  seen.gt_moving(cv::Rect(0, 0, 10, 10)).setTo(255);
  Points p;
  p.add(5, 5);
  p.add(100, 100);
  p.add(300, 200);
  EXPECT_EQ(run_filter("oracle", input_of(p, seen, cam)).is_static,
            (std::vector<uint8_t>{0, 1, 1}));
  FilterOptions o;
  o.types = {"oracle", "semantic"};
  auto chain = make_keypoint_filter(o);
  EXPECT_EQ(chain->name(), "oracle,semantic");
  EXPECT_TRUE(chain->needs().ground_truth);
  EXPECT_TRUE(chain->needs().segmenter);
  FilterVerdicts v;
  v.reset(3);
  chain->apply(input_of(p, seen, cam), v);
  EXPECT_EQ(v.is_static, (std::vector<uint8_t>{0, 0, 1}));
  EXPECT_EQ(v.source[0], FilterId::Oracle);
  EXPECT_EQ(v.source[1], FilterId::Semantic);

  o.types = {"none"};
  EXPECT_EQ(make_keypoint_filter(o), nullptr);
  o.types = {"bbox_reduktion"};
  EXPECT_NE(error_of([&] { make_keypoint_filter(o); }).find("did you mean bbox_reduction"),
            std::string::npos);
  o.types = {"none", "bbox"};
  EXPECT_NE(error_of([&] { make_keypoint_filter(o); }), "");
  // Settings: the schema knows the keys and refuses a bad type.
  Settings s;
  s.set("Filters.Type", "combined");
  EXPECT_EQ(make_keypoint_filter(s)->name(), "combined");
  EXPECT_NE(error_of([&] { s.set("Filters.Type", "magic"); }), "");
  EXPECT_NE(error_of([&] { s.set("Filters.BboxReduction.ThresholdPx", "-1"); }), "");
}

TEST(KeypointFilter, KeypointScoreLeavesTheSilhouetteBandOut) {
  cv::Mat gt = cv::Mat::zeros(50, 50, CV_8UC1);
  gt(cv::Rect(10, 10, 10, 10)).setTo(255);
  std::vector<cv::KeyPoint> k = {{15, 15, 7}, {15, 15, 7}, {21, 15, 7}, {40, 40, 7}, {40, 40, 7}};
  const std::vector<uint8_t> st = {0, 1, 0, 0, 1};
  KeypointScore s;
  s.add(k, st, gt);
  EXPECT_EQ(s.tp, 1u);
  EXPECT_EQ(s.fn, 1u);
  EXPECT_EQ(s.ambiguous, 1u);
  EXPECT_EQ(s.fp, 1u);
  EXPECT_EQ(s.tn, 1u);
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
}

// The floor: marginal geometric verdicts go back to static where a cell would be left without
// enough static keypoints, any geometric verdict where the frame would be; network verdicts never.
TEST(FilterFloor, KeepsEnoughStaticKeypointsWithoutUndoingTheNetworks) {
  // 48 cells of 80 x 80 px on 640 x 480; 10 keypoints per cell.
  std::vector<cv::KeyPoint> kps;
  for (int cy = 0; cy < 6; ++cy)
    for (int cx = 0; cx < 8; ++cx)
      for (int k = 0; k < 10; ++k)
        kps.emplace_back(cv::Point2f(80.f * cx + 5.f + 7.f * k, 80.f * cy + 40.f), 7.f);
  FilterVerdicts v;
  v.reset(kps.size());
  // Cell 0: all ten marked by the geometric test, scores 1.1 .. 2.0 (marginal) and 5 (strong).
  for (int k = 0; k < 10; ++k) v.mark(k, FilterId::FlowRigid, k < 5 ? 1.1f + 0.2f * k : 5.f);
  // Cell 1: all ten inside a person mask.
  for (int k = 10; k < 20; ++k) v.mark(k, FilterId::Semantic);
  FilterFloorOptions o;
  o.min_static = 0;
  FilterVerdicts a = v;
  EXPECT_EQ(apply_filter_floor(o, kps, 640, 480, a), 3u);         // ceil(0.25 * 10) in cell 0
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a.is_static[k], 1) << k;  // the weakest three
  for (int k = 3; k < 20; ++k) EXPECT_EQ(a.is_static[k], 0) << k;
  EXPECT_EQ(a.source[0], FilterId::None);
  // The frame floor: 480 keypoints, 20 dynamic; asking for 465 static takes back 5 more, but
  // never the person's.
  o.cell_fraction = 0;
  o.min_static = 465;
  FilterVerdicts b = v;
  EXPECT_EQ(apply_filter_floor(o, kps, 640, 480, b), 5u);
  EXPECT_EQ(std::count(b.is_static.begin(), b.is_static.end(), 1), 465);
  o.min_static = 480;
  FilterVerdicts c = v;
  EXPECT_EQ(apply_filter_floor(o, kps, 640, 480, c), 10u);  // cell 0 only
  for (int k = 10; k < 20; ++k) EXPECT_EQ(c.is_static[k], 0) << k;
  o.cell_fraction = 1.5;
  EXPECT_THROW(o.validate(), Error);
}

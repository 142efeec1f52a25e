// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// System end to end on rendered synthetic frames: tracking accuracy, a blacked-out gap (lost,
// then relocalised), bad input that changes nothing, and deterministic runs.
#include "motionslam/system/system.h"

#include <gtest/gtest.h>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/io/trajectory.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::source_dir;

Settings synthetic_settings(bool deterministic) {
  Settings s = Settings::load(source_dir() + "/config/synthetic.yaml");
  s.set("System.Deterministic", deterministic ? "1" : "0");
  return s;
}

// Renders frames of a scenario in-process (no files).
class Scene {
 public:
  Scene(const std::string& scenario, int frames, std::vector<std::string> overrides = {})
      : world_(sim::load_scenario(sim::resolve_scenario_path(scenario),
                                  with_frames(std::move(overrides), frames))),
        renderer_(world_) {}
  RgbdImage frame(int i) {
    const double t = world_.frame_time(i);
    return renderer_.render(world_, t, world_.camera_pose(t), static_cast<uint64_t>(i)).to_rgbd(t);
  }
  double time(int i) const { return world_.frame_time(i); }
  SE3 T_wc(int i) const { return world_.camera_pose(world_.frame_time(i)); }

 private:
  static std::vector<std::string> with_frames(std::vector<std::string> o, int frames) {
    o.push_back("frames=" + std::to_string(frames));
    return o;
  }
  sim::World world_;
  sim::Renderer renderer_;
};

// Error of the estimated pose against ground truth expressed in the first camera's frame
// (the map starts at the first frame's camera).
double position_error(const Scene& scene, int i, const SE3& est_T_wc) {
  const SE3 gt = scene.T_wc(0).inverse() * scene.T_wc(i);
  return (gt.translation() - est_T_wc.translation()).norm();
}

TEST(System, TracksThroughABlackedOutGapAndRelocalises) {
  constexpr int kFrames = 150, kGapBegin = 60, kGapEnd = 75;
  Scene scene("static_room", kFrames);
  System slam(synthetic_settings(true));
  int lost_in_gap = 0, first_after = -1;
  bool relocalised = false;
  double worst_after = 0;
  for (int i = 0; i < kFrames; ++i) {
    RgbdImage img = scene.frame(i);
    if (i >= kGapBegin && i < kGapEnd) {  // lens covered: black colour, no depth
      img.color.setTo(cv::Scalar::all(0));
      img.depth_m.setTo(0.0f);
    }
    const TrackResult r = slam.track(img);
    if (i < kGapBegin) {
      ASSERT_TRUE(r.has_pose) << "frame " << i;
      EXPECT_LT(position_error(scene, i, r.T_wc), 0.02) << "frame " << i;
    } else if (i < kGapEnd) {
      EXPECT_FALSE(r.has_pose) << "frame " << i;
      lost_in_gap += r.state == TrackingState::Lost;
    } else {
      if (r.state == TrackingState::Relocalized) relocalised = true;
      if (r.has_pose && first_after < 0) first_after = i;
      if (r.has_pose) worst_after = std::max(worst_after, position_error(scene, i, r.T_wc));
    }
  }
  EXPECT_EQ(lost_in_gap, kGapEnd - kGapBegin);
  EXPECT_TRUE(relocalised);
  ASSERT_GE(first_after, 0);
  EXPECT_LE(first_after, kGapEnd + 2) << "relocalisation took too long";
  EXPECT_LT(worst_after, 0.03);
  slam.shutdown();
  // The trajectory has no poses for the gap.
  EXPECT_EQ(slam.camera_trajectory().size(),
            static_cast<size_t>(kFrames - (kGapEnd - kGapBegin) - (first_after - kGapEnd)));
}

// A first frame that cannot start the map says why: its static keypoints with depth against
// how many are needed. Tracking.MinInitPoints 0 (the default) asks for Tracking.MinInitFraction
// (0.5) x ORBextractor.nFeatures, so 700 features need 350 (an absolute 500 of 700 would not
// start on a low camera that sees little with depth); an explicit absolute value still holds.
TEST(System, InitialisationNeedsAShareOfTheFeaturesAndSaysWhyNot) {
  Scene scene("static_room", 3);
  Settings few = synthetic_settings(true);
  few.set("ORBextractor.nFeatures", "700");
  System a(few);
  const TrackResult r = a.track(scene.frame(0));
  EXPECT_TRUE(r.has_pose);
  EXPECT_EQ(r.init_needed, 350);
  EXPECT_GE(r.init_points, 350);

  Settings absolute = synthetic_settings(true);
  absolute.set("Tracking.MinInitPoints", "100000");  // more than any frame has
  System b(absolute);
  for (int i = 0; i < 3; ++i) {
    const TrackResult n = b.track(scene.frame(i));
    EXPECT_EQ(n.state, TrackingState::NotInitialized);
    EXPECT_FALSE(n.has_pose);
    EXPECT_EQ(n.init_needed, 100000);
    EXPECT_GT(n.init_points, 100);  // the frame had keypoints with depth, just not enough
    EXPECT_LT(n.init_points, n.init_needed);
  }
  few.set("Tracking.MinInitPoints", "5");
  EXPECT_NE(error_of([&] { System c(few); }).find("Tracking.MinInitPoints"), std::string::npos);
}

// The second report's Fig. 3: a textured box covering about a third of a still camera's view
// crosses it in front of a far wall. Without the moving-foreground test the camera estimate
// follows the box (centimetres within a second); with it the camera stays within 1 cm.
TEST(System, LargeBoxCrossingAStillCameraIsNotCameraMotion) {
  constexpr int kFrames = 45;
  Scene scene("box_large", kFrames, {"objects.0.speed_mps=0.1", "objects.0.distance_m=1.55"});
  auto largest_drift = [&](bool test_on) {
    Settings s = synthetic_settings(true);
    s.set("Tracking.MovingCluster.Enabled", test_on ? "1" : "0");
    System slam(s);
    double worst = 0;
    for (int i = 0; i < kFrames; ++i) {
      const TrackResult r = slam.track(scene.frame(i));
      EXPECT_TRUE(r.has_pose) << "frame " << i;
      if (r.has_pose) worst = std::max(worst, r.T_wc.translation().norm());
    }
    return worst;
  };
  const double with_test = largest_drift(true), without = largest_drift(false);
  std::printf("box_large at 10 cm/s: largest camera drift %.4f m with the test, %.4f m without\n",
              with_test, without);
  EXPECT_LT(with_test, 0.01);
  EXPECT_GT(without, 0.03);  // the scene is the hard case it is meant to be
}

TEST(System, BadInputIsAnErrorAndChangesNothing) {
  Scene scene("static_room", 5);
  System slam(synthetic_settings(true));
  RgbdImage f0 = scene.frame(0);
  ASSERT_TRUE(slam.track(f0).has_pose);

  RgbdImage f1 = scene.frame(1);
  cv::Mat depth8;
  f1.depth_m.convertTo(depth8, CV_8U);
  EXPECT_NE(error_of([&] { slam.track_rgbd(f1.color, depth8, f1.timestamp); }).find("8-bit"),
            std::string::npos);
  cv::Mat small;
  cv::resize(f1.color, small, cv::Size(320, 240));
  cv::Mat small_depth;
  cv::resize(f1.depth_m, small_depth, cv::Size(320, 240));
  EXPECT_NE(
      error_of([&] { slam.track_rgbd(small, small_depth, f1.timestamp); }).find("Camera.width"),
      std::string::npos);
  EXPECT_NE(error_of([&] {
              RgbdImage dup = f1;
              dup.timestamp = f0.timestamp;
              slam.track(dup);
            }).find("must increase"),
            std::string::npos);
  EXPECT_THROW(
      {
        RgbdImage nan = f1;
        nan.timestamp = std::numeric_limits<double>::quiet_NaN();
        slam.track(nan);
      },
      Error);
  EXPECT_THROW(slam.track_rgbd(cv::Mat(), f1.depth_m, f1.timestamp), Error);
  // None of that consumed a frame: the good frame 1 tracks, and is frame 1.
  const TrackResult r1 = slam.track(f1);
  EXPECT_TRUE(r1.has_pose);
  EXPECT_EQ(r1.frame_id, 1u);
  slam.shutdown();
  EXPECT_EQ(slam.camera_trajectory().size(), 2u);
}

TEST(System, RgbInputIsReorderedAndRawDepthScaled) {
  Scene scene("static_room", 3);
  System a(synthetic_settings(true)), b(synthetic_settings(true));  // Camera.RGB: 1
  for (int i = 0; i < 3; ++i) {
    const RgbdImage img = scene.frame(i);
    cv::Mat rgb, raw;
    cv::cvtColor(img.color, rgb, cv::COLOR_BGR2RGB);
    img.depth_m.convertTo(raw, CV_16U, 5000.0);
    const TrackResult ra = a.track(img);
    const TrackResult rb = b.track_rgbd(rgb, raw, img.timestamp);
    EXPECT_EQ(ra.keypoints.size(), rb.keypoints.size());
    EXPECT_NEAR((ra.T_wc.translation() - rb.T_wc.translation()).norm(), 0.0, 2e-3);
  }
}

TEST(System, DeferredDepthGivesTheSameResult) {
  // track_rgbd_deferred() fetches the depth after the ORB extraction: same poses, bit for bit.
  Scene scene("static_room", 6);
  System a(synthetic_settings(true)), b(synthetic_settings(true));
  for (int i = 0; i < 6; ++i) {
    const RgbdImage img = scene.frame(i);
    cv::Mat raw;
    img.depth_m.convertTo(raw, CV_16U, 5000.0);
    const TrackResult ra = a.track_rgbd(img.color, raw, img.timestamp);
    int calls = 0;
    if (i == 2) {
      // A depth that cannot come (a decoder failed): its exception goes through, nothing changes.
      EXPECT_THROW(
          b.track_rgbd_deferred(
              img.color, [&]() -> cv::Mat { throw std::runtime_error("no depth"); }, img.timestamp),
          std::runtime_error);
      // A bad one: an Error naming it, nothing changes.
      EXPECT_NE(error_of([&] {
                  b.track_rgbd_deferred(
                      img.color, [] { return cv::Mat(); }, img.timestamp);
                }).find("empty depth"),
                std::string::npos);
    }
    const TrackResult rb = b.track_rgbd_deferred(
        img.color,
        [&] {
          ++calls;
          return raw;
        },
        img.timestamp);
    EXPECT_EQ(calls, 1);
    EXPECT_EQ(rb.frame_id, ra.frame_id);
    ASSERT_EQ(ra.has_pose, rb.has_pose) << i;
    EXPECT_EQ(ra.keypoints.size(), rb.keypoints.size());
    EXPECT_EQ(ra.matches, rb.matches);
    EXPECT_TRUE(ra.T_wc.translation() == rb.T_wc.translation()) << i;
    EXPECT_TRUE(ra.T_wc.rotation().coeffs() == rb.T_wc.rotation().coeffs()) << i;
    EXPECT_GE(rb.timings.depth_wait_ms, 0.0);
    EXPECT_EQ(ra.timings.depth_wait_ms, 0.0);
  }
}

TEST(System, GreyServesAsColourWhenNoFilterReadsColour) {
  // Without a detector or segmenter nothing reads the colour: a grey image tracks the same.
  Scene scene("static_room", 4);
  Settings flow = synthetic_settings(true);
  flow.set("Filters.Type", "flow_rigid");
  EXPECT_FALSE(System(flow).needs_color());
  System a(synthetic_settings(true)), b(synthetic_settings(true));
  EXPECT_FALSE(a.needs_color());
  for (int i = 0; i < 4; ++i) {
    const RgbdImage img = scene.frame(i);
    cv::Mat grey;
    // track_rgbd() takes the colour in Camera.RGB order (1 in synthetic.yaml): reordered here.
    cv::cvtColor(img.color, grey, cv::COLOR_RGB2GRAY);
    const TrackResult ra = a.track_rgbd(img.color, img.depth_m, img.timestamp);
    const TrackResult rb = b.track_rgbd(grey, img.depth_m, img.timestamp);
    ASSERT_EQ(ra.has_pose, rb.has_pose) << i;
    EXPECT_EQ(ra.matches, rb.matches) << i;
    EXPECT_TRUE(ra.T_wc.translation() == rb.T_wc.translation()) << i;
  }
}

std::string run_trajectory(int frames) {
  Scene scene("walking_xyz", frames);
  System slam(synthetic_settings(true));
  for (int i = 0; i < frames; ++i) slam.track(scene.frame(i));
  slam.shutdown();
  const Trajectory t = slam.camera_trajectory();
  std::string s;
  for (size_t i = 0; i < t.size(); ++i) s += format_tum_pose(t.stamps[i], t.poses[i]) + "\n";
  return s;
}

TEST(System, DeterministicModeGivesIdenticalTrajectories) {
  // People walking through the view: outliers, relocated points, culling, BA every keyframe.
  const std::string a = run_trajectory(30), b = run_trajectory(30);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

// Deterministic mode with the epipolar filter (OpenCV's fundamental-matrix RANSAC every frame)
// and a relocalisation (OpenCV's PnP RANSAC): both are seeded from System.Seed, so two runs give
// the same trajectory bit for bit, whatever ran before in the process.
TEST(System, DeterministicEpipolarAndRelocalisationAreBitIdentical) {
  constexpr int kFrames = 70, kGapBegin = 40, kGapEnd = 50;
  Scene scene("static_room", kFrames);
  const auto run = [&] {
    Settings s = synthetic_settings(true);
    s.set("Filters.Type", "epipolar");
    System slam(s);
    bool relocalised = false;
    for (int i = 0; i < kFrames; ++i) {
      RgbdImage img = scene.frame(i);
      if (i >= kGapBegin && i < kGapEnd) {
        img.color.setTo(cv::Scalar::all(0));
        img.depth_m.setTo(0.0f);
      }
      relocalised |= slam.track(img).state == TrackingState::Relocalized;
    }
    slam.shutdown();
    EXPECT_TRUE(relocalised);
    std::string text;
    const Trajectory t = slam.camera_trajectory();
    for (size_t i = 0; i < t.size(); ++i) text += format_tum_pose(t.stamps[i], t.poses[i]) + "\n";
    return text;
  };
  const std::string a = run(), b = run();
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

// Threaded mode as robots run it: local mapping, loop closing and plane segmentation on their
// own threads while the caller tracks and, between frames, reads the map, the trajectory and the
// mapping log (the ThreadSanitizer run, scripts/test.sh --tsan, runs this one). Every frame
// tracked, the map grows, and tracking never waited for the map during triangulation, fusion
// or bundle adjustment: those run on copies, so any wait is short (the bound is loose; no
// wall-clock assertion on speed).
TEST(System, ThreadedModeTracksWhileMappingRunsAlongside) {
  constexpr int kFrames = 90;
  Scene scene("static_room", kFrames);
  System slam(synthetic_settings(false));
  size_t reads = 0;
  for (int i = 0; i < kFrames; ++i) {
    const TrackResult r = slam.track(scene.frame(i));
    ASSERT_TRUE(r.has_pose) << "frame " << i;
    EXPECT_LT(position_error(scene, i, r.T_wc), 0.03) << "frame " << i;
    if (i % 10 == 9) {
      reads += slam.map_points().size() + slam.camera_trajectory().size() +
               slam.mapping_steps().size() + slam.map_summary().keyframes;
    }
  }
  slam.shutdown();
  EXPECT_GT(reads, 0u);
  const MapSummary m = slam.map_summary();
  EXPECT_GE(m.keyframes, 3u);
  EXPECT_GT(m.points, 500u);
  const std::vector<MappingStep> steps = slam.mapping_steps();
  ASSERT_FALSE(steps.empty());
  for (const MappingStep& st : steps) {
    EXPECT_GE(st.total_ms, 0.0);
    EXPECT_EQ(st.arrival_s, 0.0);  // no modelled clock in threaded mode
  }
  EXPECT_EQ(slam.camera_trajectory().size(), static_cast<size_t>(kFrames));
}

// Deterministic runs price local mapping with the cost model (Mapping.ModelledTime): a keyframe
// arrives at its frame's time, starts when mapping is free, and its work lands in the map when
// the model says it is done; with mapping a hundred times faster it lands before the next frame,
// and the run inserts at least as many keyframes (the mapper is never busy when asked).
TEST(System, ModelledMappingTakesFrameTimeAndFollowsTheModel) {
  constexpr int kFrames = 60;
  Scene scene("static_room", kFrames);
  auto run = [&](const char* speed) {
    Settings s = synthetic_settings(true);
    s.set("Mapping.ModelSpeed", speed);
    System slam(s);
    for (int i = 0; i < kFrames; ++i) EXPECT_TRUE(slam.track(scene.frame(i)).has_pose);
    slam.shutdown();
    return slam.mapping_steps();
  };
  const std::vector<MappingStep> slow = run("0.05"), fast = run("100");
  ASSERT_GE(slow.size(), 2u);
  for (size_t k = 0; k < slow.size(); ++k) {
    const MappingStep& st = slow[k];
    EXPECT_GE(st.start_s, st.arrival_s);
    EXPECT_GT(st.end_s, st.start_s);
    EXPECT_NEAR(st.total_ms, 1e3 * (st.end_s - st.start_s), 1e-6);
    if (k > 0) {
      EXPECT_GE(st.start_s, slow[k - 1].end_s);  // one keyframe at a time
    }
  }
  // At 1/20 of the reference speed the mapper is busy when the tracker would like keyframes: a
  // busy mapper gets them only when tracking weakens, so there are fewer.
  std::printf("keyframes mapped at 0.05x / 100x the reference speed: %zu / %zu\n", slow.size(),
              fast.size());
  EXPECT_LT(slow.size(), fast.size());
  for (const MappingStep& st : fast) EXPECT_LT(st.end_s - st.arrival_s, 1.0 / 30);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// slam_node's node over memq:// with a fake SLAM backend: a pose and a follow target (without
// target: none is invented) per processed frame, newest-only frames with the dropped ones counted,
// malformed frames (truncated, garbage, absurd array lengths, bad headers, undecodable images)
// counted and skipped, one map-points request outstanding (answer by seq, stale answers, timeout),
// obstacle_ahead from a planes answer, the mobile-object hook, and the worker thread under load.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "lcm_test_support.h"
#include "motionslam/control/mbot_sim.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/camera_perception.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/slam_node.h"
#include "motionslam/system/system.h"
#include "motionslam_lcm/follow_target_t.hpp"
#include "motionslam_lcm/map_points_t.hpp"
#include "motionslam_lcm/slam_pose_t.hpp"
#include "test_support.h"

namespace motionslam::lcmio {
namespace {

using motionslam_lcm::follow_target_t;
using motionslam_lcm::map_points_t;
using motionslam_lcm::mobile_objects_t;
using motionslam_lcm::planes_t;
using motionslam_lcm::rgbd_frame_t;
using motionslam_lcm::slam_pose_t;
using testing::encoded;
using testing::ManualClock;
using testing::publish_bytes;
using testing::Recorder;

/// Poses along +z (camera forward), a keyframe on frame 0 and every 3rd; a fixed map.
struct FakeBackend : SlamBackend {
  std::atomic<int> calls{0};
  int delay_ms = 0;
  std::vector<Eigen::Vector3f> points;
  double hold_z = -1;  ///< >= 0: the camera stays at this z instead of moving 0.1 m per frame
  bool color = true;   ///< needs_color()
  int lost_from = -1;  ///< >= 0: from this call on, tracking is lost until new_map()
  int32_t map_id = 0;
  bool new_map() override {
    ++map_id;
    lost_from = -1;
    return true;
  }
  std::atomic<int> last_channels{0};  ///< of the last colour image tracked
  bool needs_color() const override { return color; }
  SlamFrame track(const DecodedRgbd& im, const PinholeRgbd& cam, double) override {
    if (cam.width != im.color.cols) throw Error("size");
    last_channels = im.color.channels();
    if (cam.fx == 77) throw Error("refused");  // a frame the backend cannot use
    if (delay_ms) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    const int k = calls++;
    SlamFrame f;
    f.map_id = map_id;
    if (lost_from >= 0 && k >= lost_from) {
      f.state = slam_pose_t::STATE_LOST;
      return f;
    }
    f.has_pose = true;
    f.T_wc = SE3(Eigen::Quaterniond::Identity(), Vec3(0, 0, hold_z >= 0 ? hold_z : 0.1 * k));
    f.state = slam_pose_t::STATE_OK;
    f.inliers = 100 + k;
    f.map_changed = k % 3 == 0;
    f.tracking_ms = 5;
    return f;
  }
  std::vector<Eigen::Vector3f> map_points() override { return points; }
};

// A small frame; every depth pixel reads `depth_raw` / 5000 m (default 1 m).
rgbd_frame_t frame(int64_t seq, int w = 32, int h = 24, uint16_t depth_raw = 5000) {
  rgbd_frame_t f{};
  cv::Mat color(h, w, CV_8UC3, cv::Scalar(10, 20, 30)),
      depth(h, w, CV_16UC1, cv::Scalar(depth_raw));
  RgbdEncoding e;
  e.compress = false;
  encode_images(color, depth, e, f);
  f.fx = f.fy = 30;
  f.cx = w / 2.0;
  f.cy = h / 2.0;
  f.depth_factor = 5000;
  f.seq = seq;
  f.utime = 1000000 + seq * 33333;
  f.depth_utime = f.utime;
  return f;
}

// `f` with its images as a JPEG whose quantisation table was renamed away (valid headers, an
// error in libjpeg) and a PNG whose image data is flipped (valid IHDR, a CRC error in libpng).
rgbd_frame_t with_corrupt_images(rgbd_frame_t f, bool color, bool depth) {
  DecodedRgbd im;
  EXPECT_TRUE(decode_images(f, im, nullptr));
  RgbdEncoding e;
  encode_images(im.color, im.depth, e, f);
  if (color) {
    for (size_t i = 2; i + 1 < f.color.size(); ++i)
      if (f.color[i] == 0xFF && f.color[i + 1] == 0xDB) f.color[i + 1] = 0xEE;  // DQT -> APP14
  } else {
    RgbdEncoding raw;
    raw.compress = false;
    rgbd_frame_t r = f;
    encode_images(im.color, im.depth, raw, r);
    f.color = r.color, f.color_encoding = r.color_encoding, f.color_size = r.color_size;
  }
  if (depth)
    for (size_t i = 45; i < f.depth.size() - 12; ++i) f.depth[i] ^= 0x5a;
  return f;
}

void deliver(::lcm::LCM& lc) {
  while (lc.handleTimeout(0) > 0) {
  }
}

SlamNodeOptions quick_options() {
  SlamNodeOptions o;
  o.map_min_interval_s = 0;
  o.map_request_timeout_s = 2;
  o.seq_base = 0;
  return o;
}

struct Fixture {
  std::shared_ptr<::lcm::LCM> lc = connect("memq://");
  ManualClock clock;
  FakeBackend* backend = nullptr;
  std::unique_ptr<SlamNode> node;
  Recorder<slam_pose_t> poses{*lc, channels::kSlamPose};
  Recorder<follow_target_t> targets{*lc, channels::kFollowTarget};
  Recorder<map_points_t> requests{*lc, channels::kSlamMapPoints};
  Recorder<mobile_objects_t> objects{*lc, channels::kMobileObjects};
  explicit Fixture(const SlamNodeOptions& o = quick_options()) {
    auto b = std::make_unique<FakeBackend>();
    backend = b.get();
    node = std::make_unique<SlamNode>(lc, o, std::move(b), clock, clock);
  }
  void send(const rgbd_frame_t& f) { lc->publish(channels::kRgbdFrame, &f); }
  /// Sends `f`, lets the node track it and delivers what it published.
  void track(const rgbd_frame_t& f) {
    send(f);
    deliver(*lc);
    node->process_next(0);
    deliver(*lc);
  }
  void answer(int64_t seq, std::vector<motionslam_lcm::plane_t> planes = {}) {
    planes_t a{};
    a.seq = seq;
    a.n_planes = int32_t(planes.size());
    a.planes = std::move(planes);
    lc->publish(channels::kSlamPlanes, &a);
  }
};

TEST(LcmSlamNode, PoseAndTargetWithoutTargetForEveryFrame) {
  Fixture fx;
  for (int i = 0; i < 3; ++i) {
    fx.send(frame(i));
    deliver(*fx.lc);
    EXPECT_TRUE(fx.node->process_next(0));
  }
  EXPECT_FALSE(fx.node->process_next(0));  // nothing waiting
  deliver(*fx.lc);
  ASSERT_EQ(fx.poses.got.size(), 3u);
  ASSERT_EQ(fx.targets.got.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const slam_pose_t& p = fx.poses.got[size_t(i)];
    EXPECT_EQ(p.frame_seq, i);
    EXPECT_EQ(p.utime, frame(i).utime);
    EXPECT_EQ(p.state, +slam_pose_t::STATE_OK);
    EXPECT_NEAR(p.position[2], 0.1 * i, 1e-12);
    EXPECT_DOUBLE_EQ(p.orientation[0], 1);
    EXPECT_FLOAT_EQ(p.tracking_ms, 5);
    EXPECT_EQ(p.frames_dropped, 0);
    const follow_target_t& t = fx.targets.got[size_t(i)];
    EXPECT_EQ(t.utime, frame(i).utime);
    EXPECT_FALSE(t.has_target);  // no mobile-object tracker: no target invented
    EXPECT_EQ(t.target_id, -1);
    EXPECT_FALSE(t.obstacle_ahead);  // no planes yet
  }
  EXPECT_TRUE(fx.objects.got.empty());  // MOBILE_OBJECTS only with a tracker hook
  EXPECT_EQ(fx.node->stats().frames_processed, 3u);
}

TEST(LcmSlamNode, DecodesJpegToGreyOnlyWhenTheBackendReadsNoColour) {
  Fixture fx;
  rgbd_frame_t jpeg = frame(0);
  const cv::Mat color(24, 32, CV_8UC3, cv::Scalar(10, 20, 30));
  encode_images(color, cv::Mat(24, 32, CV_16UC1, cv::Scalar(5000)), RgbdEncoding{}, jpeg);
  ASSERT_EQ(jpeg.color_encoding, +rgbd_frame_t::COLOR_JPEG);
  const auto channels_of = [&](const rgbd_frame_t& f) {
    fx.send(f);
    deliver(*fx.lc);
    EXPECT_TRUE(fx.node->process_next(0));
    return fx.backend->last_channels.load();
  };
  EXPECT_EQ(channels_of(jpeg), 3);
  fx.backend->color = false;
  jpeg.seq = 1, jpeg.utime += 33333;
  EXPECT_EQ(channels_of(jpeg), 1);  // the luma alone
  rgbd_frame_t raw = frame(2);
  EXPECT_EQ(channels_of(raw), 3);  // raw colour is only copied: it stays BGR
  deliver(*fx.lc);
  ASSERT_EQ(fx.poses.got.size(), 3u);
}

TEST(LcmSlamNode, StartsANewMapWhenTrackingStaysLost) {
  SlamNodeOptions o = quick_options();
  o.new_map_after_lost_s = 0.1;  // frames come every 33.333 ms
  Fixture fx(o);
  fx.backend->lost_from = 2;
  const auto step = [&](int i) {
    fx.send(frame(i));
    deliver(*fx.lc);
    EXPECT_TRUE(fx.node->process_next(0));
    deliver(*fx.lc);
  };
  for (int i = 0; i < 2; ++i) step(i);  // frame 0 a keyframe: a map-points request goes out
  ASSERT_GE(fx.node->outstanding_request(), 0);
  for (int i = 2; i < 6; ++i) step(i);  // lost since frame 2, for 100 ms less a microsecond
  EXPECT_EQ(fx.node->stats().new_maps, 0u);
  EXPECT_EQ(fx.backend->map_id, 0);
  EXPECT_EQ(fx.targets.got.size(), 2u);  // no FOLLOW_TARGET without a pose
  step(6);                               // 133 ms: a new map
  EXPECT_EQ(fx.node->stats().new_maps, 1u);
  EXPECT_EQ(fx.backend->map_id, 1);
  EXPECT_EQ(fx.node->outstanding_request(), -1);  // the old map's request is given up
  fx.answer(fx.node->last_request_seq());         // its late answer is stale
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->stats().stale_answers, 1u);
  step(7);
  ASSERT_EQ(fx.poses.got.size(), 8u);
  EXPECT_EQ(fx.poses.got[6].state, +slam_pose_t::STATE_LOST);
  EXPECT_EQ(fx.poses.got[6].map_id, 0);
  EXPECT_EQ(fx.poses.got[7].state, +slam_pose_t::STATE_OK);
  EXPECT_EQ(fx.poses.got[7].map_id, 1);
  EXPECT_EQ(fx.targets.got.size(), 3u);
  EXPECT_NE(fx.node->summary().find("new maps 1"), std::string::npos);

  // 0: the map is kept however long tracking is lost.
  o.new_map_after_lost_s = 0;
  Fixture keep(o);
  keep.backend->lost_from = 0;
  for (int i = 0; i < 100; ++i) {
    keep.send(frame(i));
    deliver(*keep.lc);
    EXPECT_TRUE(keep.node->process_next(0));
  }
  EXPECT_EQ(keep.node->stats().new_maps, 0u);
  EXPECT_EQ(keep.backend->map_id, 0);
  o.new_map_after_lost_s = -1;
  try {
    o.validate();
    ADD_FAILURE() << "a negative Lcm.Slam.NewMapAfterLostS passed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Lcm.Slam.NewMapAfterLostS"), std::string::npos);
  }
}

TEST(LcmSlamNode, KeepsOnlyTheNewestFrameAndCountsTheDropped) {
  Fixture fx;
  for (int i = 0; i < 5; ++i) fx.send(frame(i));
  deliver(*fx.lc);
  EXPECT_TRUE(fx.node->process_next(0));
  EXPECT_FALSE(fx.node->process_next(0));
  deliver(*fx.lc);
  ASSERT_EQ(fx.poses.got.size(), 1u);
  EXPECT_EQ(fx.poses.got[0].frame_seq, 4);
  EXPECT_EQ(fx.poses.got[0].frames_dropped, 4);
  const SlamNodeStats s = fx.node->stats();
  EXPECT_EQ(s.frames_received, 5u);
  EXPECT_EQ(s.frames_dropped, 4u);
  EXPECT_EQ(s.frames_processed, 1u);
}

TEST(LcmSlamNode, MalformedFramesAreCountedAndSkipped) {
  Fixture fx;
  const rgbd_frame_t good = frame(0);
  std::vector<uint8_t> bytes = encoded(good);
  publish_bytes(*fx.lc, channels::kRgbdFrame, encoded(good, 100));               // truncated
  publish_bytes(*fx.lc, channels::kRgbdFrame, std::vector<uint8_t>(300, 0x5a));  // garbage
  publish_bytes(*fx.lc, channels::kRgbdFrame, {});                               // empty
  // color_size (offset 88) claims 2 GB: refused before any allocation.
  std::vector<uint8_t> huge = bytes;
  huge[88] = 0x7f, huge[89] = 0xff, huge[90] = 0xff, huge[91] = 0xf0;
  publish_bytes(*fx.lc, channels::kRgbdFrame, huge);
  std::vector<uint8_t> negative = bytes;
  negative[88] = 0xff;  // color_size < 0
  publish_bytes(*fx.lc, channels::kRgbdFrame, negative);
  rgbd_frame_t f = good;
  f.width = 33;  // raw colour no longer width x height x 3
  fx.send(f);
  f = good;
  f.color_encoding = 9;
  fx.send(f);
  f = good;
  f.fx = NAN;
  fx.send(f);
  f = good;
  f.width = 0;
  fx.send(f);
  // Compressed images whose own headers are not images, or not the frame's size: refused from
  // the header, before anything is decoded.
  f = good;
  f.color_encoding = rgbd_frame_t::COLOR_JPEG;
  f.color.assign(50, 0x11);
  f.color_size = 50;
  fx.send(f);
  f = good;
  f.depth_encoding = rgbd_frame_t::DEPTH_PNG16;
  f.depth.assign(80, 0x22);
  f.depth_size = 80;
  fx.send(f);
  // Decompression bombs: 23 bytes of JPEG that declare 30000 x 30000 (2.7 GB decoded) in a
  // 32 x 24 frame; a frame that declares 16384 x 16384 with images that say so too (33 bytes of
  // PNG: 512 MB); both were decoded (allocated) before their headers were read.
  f = good;
  f.color_encoding = rgbd_frame_t::COLOR_JPEG;
  f.color = ::motionslam::testing::jpeg_header_only(30000, 30000, 3);
  f.color_size = int32_t(f.color.size());
  fx.send(f);
  f = good;
  f.width = f.height = 16384;
  f.color_encoding = rgbd_frame_t::COLOR_JPEG;
  f.color = ::motionslam::testing::jpeg_header_only(16384, 16384, 3);
  f.color_size = int32_t(f.color.size());
  f.depth_encoding = rgbd_frame_t::DEPTH_PNG16;
  f.depth = ::motionslam::testing::png_header_only(16384, 16384, 16, 0);
  f.depth_size = int32_t(f.depth.size());
  fx.send(f);
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->stats().frames_received, 0u);
  EXPECT_EQ(
      fx.node->stats_line().find("RGBD_FRAME 13 received (13 malformed)") != std::string::npos,
      true)
      << fx.node->stats_line();
  // Well-formed headers, undecodable JPEG data: taken, then counted by the decoder; no pose.
  fx.send(with_corrupt_images(good, true, false));
  deliver(*fx.lc);
  EXPECT_TRUE(fx.node->process_next(0));
  // Undecodable PNG depth: the colour goes to the worker first, the depth fails there; counted
  // as undecodable, not as refused, and no pose.
  fx.send(with_corrupt_images(good, false, true));
  deliver(*fx.lc);
  EXPECT_TRUE(fx.node->process_next(0));
  f = good;
  f.fx = 77;  // the backend refuses it
  fx.send(f);
  deliver(*fx.lc);
  EXPECT_TRUE(fx.node->process_next(0));
  fx.send(good);  // and a good frame still goes through
  deliver(*fx.lc);
  EXPECT_TRUE(fx.node->process_next(0));
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->stats().frames_undecodable, 2u);
  EXPECT_EQ(fx.node->stats().frames_refused, 1u);
  EXPECT_EQ(fx.node->stats().last_refusal, "refused");
  EXPECT_NE(fx.node->summary().find("last refusal: refused"), std::string::npos);
  ASSERT_EQ(fx.poses.got.size(), 1u);
  EXPECT_EQ(fx.poses.got[0].frame_seq, 0);
}

// No frame for Lcm.Slam.InputStaleS (0.5 s; camera or its link down): SLAM_POSE says so, twice
// a second while it lasts, with the last frame's seq and no pose, stamped in the camera's clock;
// nothing before a first frame.
TEST(LcmSlamNode, InputStaleIsReportedOnSlamPose) {
  Fixture fx;
  fx.clock.advance_s(2);
  fx.node->process_next(0);
  deliver(*fx.lc);
  EXPECT_TRUE(fx.poses.got.empty());           // no frame yet: nothing to call stale
  const int64_t frame_utime = frame(7).utime;  // the camera's clock: 0.77 s behind this node's
  fx.track(frame(7));
  ASSERT_EQ(fx.poses.got.size(), 1u);
  fx.clock.advance_s(0.3);
  fx.node->process_next(0);
  deliver(*fx.lc);
  EXPECT_EQ(fx.poses.got.size(), 1u);
  fx.clock.advance_s(0.3);  // 0.6 s without a frame
  fx.node->process_next(0);
  fx.node->process_next(0);
  deliver(*fx.lc);
  ASSERT_EQ(fx.poses.got.size(), 2u);
  EXPECT_EQ(int(fx.poses.got[1].state), int(slam_pose_t::STATE_INPUT_STALE));
  EXPECT_EQ(fx.poses.got[1].frame_seq, 7);
  // In the camera's clock: the last frame's utime plus the 0.6 s since it arrived.
  EXPECT_NEAR(double(fx.poses.got[1].utime), double(frame_utime + 600000), 1.0);
  fx.clock.advance_s(0.5);
  fx.node->process_next(0);
  deliver(*fx.lc);
  EXPECT_EQ(fx.poses.got.size(), 3u);
  EXPECT_EQ(fx.node->stats().input_stale_reports, 2u);
  fx.track(frame(8));  // frames again: poses again
  ASSERT_EQ(fx.poses.got.size(), 4u);
  EXPECT_EQ(int(fx.poses.got[3].state), int(slam_pose_t::STATE_OK));
}

TEST(LcmSlamNode, OneMapRequestOutstandingAnsweredBySeq) {
  Fixture fx;
  fx.backend->points = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  auto step = [&](int i) {
    fx.send(frame(i));
    deliver(*fx.lc);
    ASSERT_TRUE(fx.node->process_next(0));
    deliver(*fx.lc);
    fx.clock.advance_s(0.033);
  };
  step(0);  // keyframe: request 1
  ASSERT_EQ(fx.requests.got.size(), 1u);
  EXPECT_EQ(fx.requests.got[0].seq, 1);
  EXPECT_EQ(fx.requests.got[0].n, 3);
  EXPECT_FLOAT_EQ(fx.requests.got[0].xyz[1][0], 1.0f);
  EXPECT_EQ(fx.node->outstanding_request(), 1);
  for (int i = 1; i <= 6; ++i) step(i);  // keyframes 3 and 6 wait: request 1 is outstanding
  EXPECT_EQ(fx.requests.got.size(), 1u);
  EXPECT_EQ(fx.poses.got.size(), 7u);  // tracking went on meanwhile
  fx.answer(99);                       // not the answer we wait for
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->stats().stale_answers, 1u);
  EXPECT_EQ(fx.node->outstanding_request(), 1);
  fx.answer(1);
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->outstanding_request(), -1);
  EXPECT_EQ(fx.node->stats().map_answers, 1u);
  step(7);  // the map changed meanwhile: the next request goes out now
  ASSERT_EQ(fx.requests.got.size(), 2u);
  EXPECT_EQ(fx.requests.got[1].seq, 2);
  // No answer: after the timeout the request no longer blocks.
  fx.clock.advance_s(2.5);
  step(8);
  step(9);  // keyframe
  ASSERT_EQ(fx.requests.got.size(), 3u);
  EXPECT_EQ(fx.requests.got[2].seq, 3);
  EXPECT_EQ(fx.node->stats().map_timeouts, 1u);
  fx.answer(2);  // the late answer to the timed-out request
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->stats().stale_answers, 2u);
  EXPECT_EQ(fx.node->outstanding_request(), 3);
}

TEST(LcmSlamNode, MinimumIntervalBetweenRequests) {
  SlamNodeOptions o = quick_options();
  o.map_min_interval_s = 1.0;
  Fixture fx(o);
  fx.track(frame(0));
  fx.answer(1);
  deliver(*fx.lc);
  for (int i = 1; i <= 3; ++i) {  // keyframe 3 comes 0.1 s later: too soon
    fx.clock.advance_s(0.033);
    fx.send(frame(i));
    deliver(*fx.lc);
    fx.node->process_next(0);
  }
  deliver(*fx.lc);
  EXPECT_EQ(fx.requests.got.size(), 1u);
  fx.clock.advance_s(1.0);
  fx.node->process_next(0);  // no frame, but the dirty map is sent once the interval passed
  deliver(*fx.lc);
  EXPECT_EQ(fx.requests.got.size(), 2u);
}

motionslam_lcm::plane_t plane_msg(std::vector<int32_t> inliers, int8_t label) {
  motionslam_lcm::plane_t p{};
  p.normal[1] = -1;
  p.d = 0.2f;
  p.label = label;
  p.n_inliers = int32_t(inliers.size());
  p.inlier_indices = std::move(inliers);
  return p;
}

/// A ground plane and 8 points 15 cm high, 0.6 m ahead of the first camera (world = first camera
/// frame, y down; the camera 0.2 m above the ground); returns the ground's point indices.
std::vector<int32_t> obstacle_scene(FakeBackend& backend) {
  std::vector<Eigen::Vector3f> pts;
  std::vector<int32_t> ground;
  for (int i = 0; i < 40; ++i) {
    ground.push_back(int32_t(pts.size()));
    pts.emplace_back(-1.0f + 0.05f * i, 0.2f, 0.2f + 0.05f * i);
  }
  for (int i = 0; i < 8; ++i) pts.emplace_back(0.01f * i, 0.05f, 0.6f);
  backend.points = pts;
  return ground;
}

TEST(LcmSlamNode, ObstacleAheadFromThePlanesAnswer) {
  SlamNodeOptions opt = quick_options();
  opt.obstacle_depth_min_m = 0.3;  // the points are 0.5 m from the camera below
  Fixture fx(opt);
  const std::vector<int32_t> ground = obstacle_scene(*fx.backend);
  fx.track(frame(0));
  ASSERT_EQ(fx.requests.got.size(), 1u);
  EXPECT_FALSE(fx.targets.got.back().obstacle_ahead);
  // No planes answer yet: nothing is known to be clear.
  EXPECT_TRUE(fx.targets.got.back().obstacle_stale);
  // An answer with an inlier index outside the request is refused (malformed).
  fx.answer(1, {plane_msg({0, 1, 5000}, motionslam_lcm::plane_t::LABEL_GROUND)});
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->outstanding_request(), 1);
  EXPECT_EQ(fx.node->malformed_total(), 1u);
  fx.answer(1, {plane_msg(ground, motionslam_lcm::plane_t::LABEL_GROUND)});
  deliver(*fx.lc);
  EXPECT_EQ(fx.node->outstanding_request(), -1);
  // Camera at z = 0.1: the points are 0.5 m ahead, inside the corridor, and the depth image
  // sees something at 0.4 m there (it does not see through them).
  fx.track(frame(1, 32, 24, 2000));
  EXPECT_TRUE(fx.targets.got.back().obstacle_ahead);
  EXPECT_FALSE(fx.targets.got.back().obstacle_stale);
  EXPECT_FALSE(fx.targets.got.back().has_target);
  EXPECT_EQ(fx.node->stats().obstacle_frames, 1u);
  // A depth image that reads 1 m where the points are sees through them: stale map points (where
  // someone stood) are no obstacle.
  fx.track(frame(2, 32, 24, 5000));
  EXPECT_FALSE(fx.targets.got.back().obstacle_ahead);
  EXPECT_EQ(fx.node->stats().obstacle_frames, 1u);
  // A depth image with no reading around them (a hole: the floor at a grazing angle, where the
  // mapper triangulated points without depth a few cm too high) cannot confirm them either
  // beyond the camera's minimum range (ObstacleDepthMinM).
  fx.track(frame(3, 32, 24, 0));
  EXPECT_FALSE(fx.targets.got.back().obstacle_ahead);
  EXPECT_EQ(fx.node->stats().obstacle_frames, 1u);
  // A mobile object standing among the points (within Lcm.Slam.MobileClearanceM, 0.4 m, in the
  // ground plane; its position is up on its body) clears them: the followed person is no
  // obstacle. 0.5 m to the side it does not. The camera stays at z = 0.1.
  fx.backend->hold_z = 0.1;
  bool beside = false;
  fx.node->set_mobile_object_hook([&beside](const SlamFrame&, int64_t) {
    MobileObjects mo;
    motionslam_lcm::mobile_object_t o{};
    o.id = 4;
    o.position[0] = beside ? 0.55 : 0.05, o.position[1] = -0.3, o.position[2] = 0.65;
    o.n_points = 20;
    mo.objects.push_back(o);
    return mo;
  });
  for (const bool side : {false, true}) {
    beside = side;
    fx.track(frame(side ? 5 : 4, 32, 24, 2000));
    EXPECT_EQ(fx.targets.got.back().obstacle_ahead, side) << "object beside: " << side;
  }
  EXPECT_EQ(fx.node->stats().obstacle_frames, 2u);
  // The same object beside them, now followed: points farther ahead than the target less the
  // clearance (0.55 - 0.4 m; they are 0.5 m ahead) do not count, the robot stops before them.
  // Followed 1.5 m ahead, they count again.
  double ahead_z = 0.65;
  fx.node->set_mobile_object_hook([&ahead_z](const SlamFrame&, int64_t) {
    MobileObjects mo;
    motionslam_lcm::mobile_object_t o{};
    o.id = 4;
    o.position[0] = 0.55, o.position[1] = -0.3, o.position[2] = ahead_z;
    o.n_points = 20;
    mo.objects.push_back(o);
    mo.follow = 0;
    return mo;
  });
  for (const double z : {0.65, 1.6}) {
    ahead_z = z;
    fx.track(frame(z < 1 ? 10 : 11, 32, 24, 2000));
    ASSERT_TRUE(fx.targets.got.back().has_target);
    EXPECT_EQ(fx.targets.got.back().obstacle_ahead, z > 1) << "target at camera z " << z;
  }
  EXPECT_EQ(fx.node->stats().obstacle_frames, 3u);
  EXPECT_FALSE(fx.targets.got.back().obstacle_stale);
  // Once the answer is older than Lcm.Slam.ObstacleMaxAgeS it no longer counts, and the
  // information is stale (plane_node down or behind): never a false "clear".
  fx.clock.advance_s(6);
  fx.track(frame(12, 32, 24, 2000));
  EXPECT_FALSE(fx.targets.got.back().obstacle_ahead);
  EXPECT_TRUE(fx.targets.got.back().obstacle_stale);
  EXPECT_EQ(fx.node->stats().obstacle_stale_frames, 2u);
}

TEST(LcmSlamNode, PointsNearerThanTheDepthRangeBlockWithoutAReading) {
  SlamNodeOptions o = quick_options();
  o.obstacle_depth_min_m = 0.7;  // the points are 0.5 m from the camera below
  Fixture fx(o);
  const std::vector<int32_t> ground = obstacle_scene(*fx.backend);
  fx.track(frame(0));
  fx.answer(1, {plane_msg(ground, motionslam_lcm::plane_t::LABEL_GROUND)});
  deliver(*fx.lc);
  fx.send(frame(1, 32, 24, 0));  // camera at z = 0.1, no depth reading anywhere
  deliver(*fx.lc);
  fx.node->process_next(0);
  deliver(*fx.lc);
  EXPECT_TRUE(fx.targets.got.back().obstacle_ahead);
}

TEST(LcmSlamNode, MobileObjectHookGivesTheTargetInTheRobotFrame) {
  Fixture fx;
  fx.node->set_mobile_object_hook([](const SlamFrame& f, int64_t) {
    MobileObjects mo;
    motionslam_lcm::mobile_object_t o{};
    o.id = 7;
    // 1 m in front of the first camera, on the ground; walking to the camera's right (+x).
    o.position[0] = 0, o.position[1] = 0.2, o.position[2] = 1.0 + f.T_wc.translation().z() * 0;
    o.velocity[0] = 0.3;
    o.n_points = 20;
    mo.objects.push_back(o);
    mo.follow = 0;
    return mo;
  });
  fx.track(frame(0));
  ASSERT_EQ(fx.objects.got.size(), 1u);
  EXPECT_EQ(fx.objects.got[0].n, 1);
  ASSERT_EQ(fx.targets.got.size(), 1u);
  const follow_target_t& t = fx.targets.got[0];
  EXPECT_TRUE(t.has_target);
  EXPECT_EQ(t.target_id, 7);
  EXPECT_NEAR(t.x, 1.0, 1e-5);  // forward
  EXPECT_NEAR(t.y, 0.0, 1e-5);
  EXPECT_NEAR(t.angle, 0.0, 1e-5);
  EXPECT_NEAR(t.vx, 0.0, 1e-5);
  EXPECT_NEAR(t.vy, -0.3, 1e-5);  // camera right = robot -y
}

/// A System-like backend whose full result carries mobile objects: frame 0 objects 3 (10 points)
/// and 5 (30 points); frame 1 the same with 3 now larger; frame 2 only 3.
struct MobileBackend : SlamBackend {
  int calls = 0;
  TrackResult full;
  SlamFrame track(const DecodedRgbd&, const PinholeRgbd&, double) override {
    const int k = calls++;
    SlamFrame f;
    f.has_pose = true;
    f.state = slam_pose_t::STATE_OK;
    auto object = [](uint64_t id, int n, double x) {
      MobileObject o;
      o.id = id;
      o.n_points = n;
      o.position_w = Vec3(x, 0.2, 1.5);  // camera frame of a level camera: right, down, ahead
      o.velocity_w = Vec3(0.25, 0, 0);
      o.box = cv::Rect2f(100, 50, 40, 60);
      return o;
    };
    full.mobile_objects.clear();
    if (k == 0) full.mobile_objects = {object(3, 10, -0.5), object(5, 30, 0.5)};
    if (k == 1) full.mobile_objects = {object(3, 40, -0.5), object(5, 20, 0.5)};
    if (k == 2) full.mobile_objects = {object(3, 40, -0.5)};
    f.full = &full;
    return f;
  }
  std::vector<Eigen::Vector3f> map_points() override { return {}; }
};

TEST(LcmSlamNode, SystemMobileHookPublishesTheTrackersObjectsAndKeepsItsTarget) {
  auto lc = connect("memq://");
  ManualClock clock;
  SlamNode node(lc, quick_options(), std::make_unique<MobileBackend>(), clock, clock);
  node.set_mobile_object_hook(make_system_mobile_hook());
  Recorder<follow_target_t> targets{*lc, channels::kFollowTarget};
  Recorder<mobile_objects_t> objects{*lc, channels::kMobileObjects};
  for (int i = 0; i < 3; ++i) {
    const rgbd_frame_t f = frame(i);
    lc->publish(channels::kRgbdFrame, &f);
    deliver(*lc);
    node.process_next(0);
    deliver(*lc);
  }
  ASSERT_EQ(objects.got.size(), 3u);
  ASSERT_EQ(objects.got[0].n, 2);
  EXPECT_EQ(objects.got[0].objects[1].id, 5);
  EXPECT_EQ(objects.got[0].objects[1].n_points, 30);
  EXPECT_DOUBLE_EQ(objects.got[0].objects[1].position[0], 0.5);
  EXPECT_DOUBLE_EQ(objects.got[0].objects[1].velocity[0], 0.25);
  EXPECT_EQ(objects.got[0].objects[1].box[2], 140);
  EXPECT_EQ(objects.got[0].objects[1].box[3], 110);
  ASSERT_EQ(targets.got.size(), 3u);
  EXPECT_EQ(targets.got[0].target_id, 5);  // most points
  EXPECT_EQ(targets.got[1].target_id, 5);  // still reported: kept, though 3 has more now
  EXPECT_EQ(targets.got[2].target_id, 3);  // 5 gone
  EXPECT_TRUE(targets.got[2].has_target);
  EXPECT_NEAR(targets.got[2].y, 0.5, 1e-5);  // camera left (-x) = robot +y
  // Another backend (no full result): no objects, no target. (The choice itself:
  // tests/control/target_choice_test.cc.)
  SlamFrame bare;
  EXPECT_TRUE(make_system_mobile_hook()(bare, 0).objects.empty());
}

TEST(LcmSlamNode, WorkerThreadTakesTheNewestWhenBehind) {
  auto lc = connect("memq://");
  auto b = std::make_unique<FakeBackend>();
  b->delay_ms = 15;  // slower than the frames come
  FakeBackend* backend = b.get();
  SlamNode node(lc, quick_options(), std::move(b));
  Recorder<slam_pose_t> poses(*lc, channels::kSlamPose);
  std::atomic<bool> stop{false};
  std::thread lcm_thread([&] { node.run(stop, 30.0); });
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    const rgbd_frame_t f = frame(i);
    lc->publish(channels::kRgbdFrame, &f);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stop = true;
  lcm_thread.join();
  const SlamNodeStats s = node.stats();
  EXPECT_EQ(s.frames_received, uint64_t(n));
  EXPECT_EQ(s.frames_processed + s.frames_dropped, uint64_t(n));
  EXPECT_EQ(s.frames_processed, uint64_t(backend->calls.load()));
  EXPECT_GT(s.frames_dropped, 0u);  // 15 ms a frame against one every ~2 ms
  EXPECT_GT(s.frames_processed, 1u);
  // Nothing was processed twice or out of order.
  deliver(*lc);
  EXPECT_EQ(poses.got.size(), s.frames_processed);
  for (size_t i = 1; i < poses.got.size(); ++i)
    EXPECT_GT(poses.got[i].frame_seq, poses.got[i - 1].frame_seq);
}

TEST(LcmSlamNode, RequestSeqStartsAtTheClockByDefault) {
  SlamNodeOptions o = quick_options();
  o.seq_base = -1;
  auto lc = connect("memq://");
  ManualClock clock;  // 1 s
  SlamNode node(lc, o, std::make_unique<FakeBackend>(), clock, clock);
  Recorder<map_points_t> requests(*lc, channels::kSlamMapPoints);
  const rgbd_frame_t f = frame(0);
  lc->publish(channels::kRgbdFrame, &f);
  deliver(*lc);
  node.process_next(0);
  deliver(*lc);
  ASSERT_EQ(requests.got.size(), 1u);
  EXPECT_EQ(requests.got[0].seq, 1000001);
}

// The real System behind the node, on frames of mbot_sim's camera (the robot turning on the
// spot): poses from the frames' intrinsics (no Camera.* in the settings), the turn measured, and
// a frame with other intrinsics refused with a reason.
TEST(LcmSlamNode, SystemBackendTracksRenderedFrames) {
  control::MbotSimOptions so;
  so.target_path.clear();  // an empty room
  control::MbotSim sim(so);
  CameraPerceptionOptions co;
  co.compress = false;
  CameraPerception cam(so, co);
  auto lc = connect("memq://");
  ManualClock clock;
  SlamNode node(lc, quick_options(), make_system_backend(Settings()), clock, clock);
  Recorder<slam_pose_t> poses(*lc, channels::kSlamPose);
  sim.set_command({0.0, 0.6});
  const int n = 12;
  rgbd_frame_t f;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) sim.step(1.0 / 120);
    f = cam.render(sim, 1000000 + i * 33333);
    lc->publish(channels::kRgbdFrame, &f);
    deliver(*lc);
    ASSERT_TRUE(node.process_next(0));
    deliver(*lc);
  }
  ASSERT_EQ(poses.got.size(), size_t(n)) << node.summary();
  int ok = 0;
  for (const auto& p : poses.got) ok += p.state == slam_pose_t::STATE_OK;
  EXPECT_GE(ok, n - 1) << node.summary();
  // The camera turned with the robot: compare the rotation angles of the first and last poses.
  const auto q = [](const slam_pose_t& p) {
    return Eigen::Quaterniond(p.orientation[0], p.orientation[1], p.orientation[2],
                              p.orientation[3]);
  };
  const double slam_turn = q(poses.got.front()).angularDistance(q(poses.got.back()));
  const double true_turn = std::abs(sim.pose().theta - (so.start.theta));
  EXPECT_GT(true_turn, 0.05);
  EXPECT_NEAR(slam_turn, true_turn, 0.03) << "the first frame was rendered after one step";
  f.fx *= 1.1;
  lc->publish(channels::kRgbdFrame, &f);
  deliver(*lc);
  node.process_next(0);
  EXPECT_EQ(node.stats().frames_refused, 1u);
  EXPECT_NE(node.stats().last_refusal.find("differs from the camera"), std::string::npos)
      << node.stats().last_refusal;
}

TEST(LcmSlamNode, RobotFrameOfALevelCamera) {
  const Eigen::Isometry3f T_wr = robot_pose_from_camera(SE3(), 0.2);
  // Robot origin on the ground below the camera (+y down); robot x = camera z, y = -x, z = -y.
  EXPECT_TRUE(T_wr.translation().isApprox(Eigen::Vector3f(0, 0.2f, 0)));
  EXPECT_TRUE((T_wr.linear() * Eigen::Vector3f::UnitX()).isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_TRUE((T_wr.linear() * Eigen::Vector3f::UnitY()).isApprox(-Eigen::Vector3f::UnitX()));
  EXPECT_TRUE((T_wr.linear() * Eigen::Vector3f::UnitZ()).isApprox(-Eigen::Vector3f::UnitY()));
  SlamNodeOptions o;
  o.map_request_timeout_s = 0;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace motionslam::lcmio

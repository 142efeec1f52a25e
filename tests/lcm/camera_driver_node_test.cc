// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// camera_driver's node over memq://: RGBD_FRAME from a small TUM-layout folder written here
// (JPEG/PNG-16 and raw, decoded back), repeated and stale depth flagged, counted and dropped on
// request, --loop timestamps, the frame limit; the image codec refuses bad frames; the OpenNI2
// path fails with a clear message when no device is attached (or OpenNI2 is not built in).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lcm_test_support.h"
#include "motionslam/core/error.h"
#include "motionslam/lcm/camera_driver_node.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/rgbd_codec.h"
#include "test_support.h"

// LeakSanitizer: the OpenNI2 driver plugins (PS1080, PSLink) keep small allocations for the life
// of the process; they are not ours.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libPS1080\nleak:libPSLink\nleak:libOpenNI2\n";
}

namespace motionslam::lcmio {
namespace {

using motionslam_lcm::rgbd_frame_t;

constexpr int kW = 64, kH = 48;

PinholeRgbd small_camera() {
  PinholeRgbd c;
  c.fx = c.fy = 50;
  c.cx = 31.5;
  c.cy = 23.5;
  c.width = kW;
  c.height = kH;
  c.depth_factor = 5000;
  return c;
}

cv::Mat depth_image(int k) {
  cv::Mat d(kH, kW, CV_16UC1);
  for (int r = 0; r < kH; ++r)
    for (int x = 0; x < kW; ++x)
      d.at<uint16_t>(r, x) = static_cast<uint16_t>(5000 + 37 * k + x + r);
  return d;
}

cv::Mat color_image(int k) {
  cv::Mat c(kH, kW, CV_8UC3, cv::Scalar(20 * k % 255, 100, 200));
  cv::rectangle(c, {5 + k, 5}, {30 + k, 30}, cv::Scalar(0, 0, 0), -1);
  return c;
}

/// Five frames at 30 Hz; frame 2's depth equals frame 1's (content), frame 4's depth lags its
/// colour by 15 ms.
std::string write_sequence(const std::string& name) {
  const std::string dir = motionslam::testing::scratch_dir(name);
  std::filesystem::create_directories(dir + "/rgb");
  std::filesystem::create_directories(dir + "/depth");
  std::string rgb = "# colour\n", depth = "# depth\n";
  for (int k = 0; k < 5; ++k) {
    const double t = 100.0 + k / 30.0;
    const double td = t - (k == 4 ? 0.015 : 0.0);
    char rn[64], dn[64];
    std::snprintf(rn, sizeof rn, "rgb/%d.png", k);
    std::snprintf(dn, sizeof dn, "depth/%d.png", k);
    cv::imwrite(dir + "/" + rn, color_image(k));
    cv::imwrite(dir + "/" + dn, depth_image(k == 2 ? 1 : k));
    char line[128];
    std::snprintf(line, sizeof line, "%.6f %s\n", t, rn);
    rgb += line;
    std::snprintf(line, sizeof line, "%.6f %s\n", td, dn);
    depth += line;
  }
  motionslam::testing::write_file(dir + "/rgb.txt", rgb);
  motionslam::testing::write_file(dir + "/depth.txt", depth);
  return dir;
}

CameraDriverOptions options() {
  CameraDriverOptions o;
  o.max_depth_lag_s = 0.01;
  return o;
}

TEST(LcmCameraDriver, PublishesFramesAndFlagsRepeatedAndStaleDepth) {
  const std::string dir = write_sequence("lcm_camera_driver_flags");
  auto lc = connect("memq://");
  testing::Recorder<rgbd_frame_t> rec(*lc, channels::kRgbdFrame);
  int64_t fake_now = 5000000;
  CameraDriverNode node(lc, options(), open_tum_source(dir, small_camera(), false), steady_utime,
                        [&] { return fake_now += 1000; });
  int steps = 0;
  while (node.step()) ++steps;
  EXPECT_EQ(steps, 5);
  lc->handleTimeout(0);
  while (lc->handleTimeout(0) > 0) {
  }
  ASSERT_EQ(rec.got.size(), 5u);
  for (size_t i = 0; i < rec.got.size(); ++i) {
    const rgbd_frame_t& f = rec.got[i];
    EXPECT_EQ(f.seq, int64_t(i));
    EXPECT_EQ(f.color_encoding, +rgbd_frame_t::COLOR_JPEG);
    EXPECT_EQ(f.depth_encoding, +rgbd_frame_t::DEPTH_PNG16);
    EXPECT_EQ(f.width, kW);
    EXPECT_DOUBLE_EQ(f.fx, 50);
    EXPECT_DOUBLE_EQ(f.depth_factor, 5000);
    DecodedRgbd im;
    std::string why;
    ASSERT_TRUE(decode_images(f, im, &why)) << why;
    // PNG-16 is lossless: the depth is exactly the file's.
    EXPECT_EQ(cv::norm(im.depth, depth_image(i == 2 ? 1 : int(i)), cv::NORM_INF), 0);
    EXPECT_LT(cv::norm(im.color, color_image(int(i)), cv::NORM_L1) / (kW * kH * 3), 6.0);
    if (i > 0) {
      EXPECT_GT(f.utime, rec.got[i - 1].utime);
    }
  }
  EXPECT_FALSE(rec.got[1].depth_repeated);
  EXPECT_TRUE(rec.got[2].depth_repeated);  // same content as frame 1
  EXPECT_FALSE(rec.got[2].depth_stale);
  EXPECT_FALSE(rec.got[3].depth_repeated);
  EXPECT_TRUE(rec.got[4].depth_stale);  // 15 ms behind the colour, limit 10 ms
  EXPECT_EQ(rec.got[4].utime - rec.got[4].depth_utime, 15000);
  EXPECT_EQ(rec.got[1].repeated_count, 0);
  EXPECT_EQ(rec.got[2].repeated_count, 1);
  EXPECT_EQ(rec.got[4].repeated_count, 2);
  EXPECT_EQ(node.detector().repeated(), 1u);
  EXPECT_EQ(node.detector().stale(), 1u);
  EXPECT_EQ(node.frames_published(), 5u);
  EXPECT_NE(node.summary().find("1 repeated, 1 stale"), std::string::npos) << node.summary();
}

TEST(LcmCameraDriver, DropsSuspectFramesOnRequest) {
  const std::string dir = write_sequence("lcm_camera_driver_drop");
  auto lc = connect("memq://");
  testing::Recorder<rgbd_frame_t> rec(*lc, channels::kRgbdFrame);
  CameraDriverOptions o = options();
  o.drop_suspect_depth = true;
  CameraDriverNode node(lc, o, open_tum_source(dir, small_camera(), false));
  while (node.step()) {
  }
  while (lc->handleTimeout(0) > 0) {
  }
  ASSERT_EQ(rec.got.size(), 3u);
  EXPECT_EQ(node.frames_dropped(), 2u);
  for (size_t i = 0; i < rec.got.size(); ++i) {
    EXPECT_EQ(rec.got[i].seq, int64_t(i));  // no gaps: seq counts published frames
    EXPECT_FALSE(rec.got[i].depth_repeated || rec.got[i].depth_stale);
  }
}

TEST(LcmCameraDriver, RawEncodingLoopAndFrameLimit) {
  const std::string dir = write_sequence("lcm_camera_driver_raw");
  auto source = open_tum_source(dir, small_camera(), true);
  std::vector<double> t;
  CameraFrame f;
  for (int i = 0; i < 12; ++i) {
    ASSERT_TRUE(source->next(f));
    t.push_back(f.t_color_s);
  }
  for (size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]) << i;  // increasing over passes
  EXPECT_NEAR(t[5] - t[4], 1 / 30.0, 1e-6);                              // one period at the seam

  auto lc = connect("memq://");
  testing::Recorder<rgbd_frame_t> rec(*lc, channels::kRgbdFrame);
  CameraDriverOptions o = options();
  o.encoding.compress = false;
  o.max_frames = 7;
  o.rate = 50;  // paced, but fast
  CameraDriverNode node(lc, o, open_tum_source(dir, small_camera(), true));
  std::atomic<bool> stop{false};
  node.run(stop, 10.0);
  while (lc->handleTimeout(0) > 0) {
  }
  ASSERT_EQ(rec.got.size(), 7u);
  const rgbd_frame_t& r = rec.got[6];
  EXPECT_EQ(r.color_encoding, +rgbd_frame_t::COLOR_RAW_BGR8);
  EXPECT_EQ(r.color_size, kW * kH * 3);
  EXPECT_EQ(r.depth_size, kW * kH * 2);
  DecodedRgbd im;
  ASSERT_TRUE(decode_images(r, im, nullptr));
  EXPECT_EQ(cv::norm(im.depth, depth_image(1), cv::NORM_INF), 0);  // frame 6 = frame 1 of pass 2
  EXPECT_EQ(cv::norm(im.color, color_image(1), cv::NORM_INF), 0);
  // Paced at 50x: 6 periods of 33 ms take about 4 ms; only sanity (no speed dependence).
  EXPECT_GT(r.utime, rec.got[0].utime);
}

// --sequence-stamps: utime and depth_utime are the sequence's own times (increasing over --loop
// passes), whatever the replay rate and the wall clock.
TEST(LcmCameraDriver, SourceStampsCarryTheSequencesTimes) {
  const std::string dir = write_sequence("lcm_camera_driver_stamps");
  auto lc = connect("memq://");
  testing::Recorder<rgbd_frame_t> rec(*lc, channels::kRgbdFrame);
  CameraDriverOptions o = options();
  o.max_frames = 7;
  o.rate = 50;
  o.source_stamps = true;
  CameraDriverNode node(lc, o, open_tum_source(dir, small_camera(), true));
  std::atomic<bool> stop{false};
  node.run(stop, 10.0);
  while (lc->handleTimeout(0) > 0) {
  }
  ASSERT_EQ(rec.got.size(), 7u);
  EXPECT_EQ(rec.got[0].utime, 100000000);
  EXPECT_EQ(rec.got[3].utime, std::llround((100.0 + 3 / 30.0) * 1e6));
  EXPECT_EQ(rec.got[4].utime - rec.got[4].depth_utime, 15000);  // the depth's own time
  // The second pass goes on one period after the first one's last frame (within 1 us).
  EXPECT_NEAR(double(rec.got[5].utime), (100.0 + 5 / 30.0) * 1e6, 1.0);
  EXPECT_NEAR(double(rec.got[6].utime - rec.got[5].utime), 1e6 / 30, 1.0);
}

TEST(LcmCameraDriver, PreloadedSourceServesTheSameFramesAndLoops) {
  const std::string dir = write_sequence("lcm_camera_driver_preload");
  auto direct = open_tum_source(dir, small_camera(), true);
  auto pre = preload_source(open_tum_source(dir, small_camera(), false), true, size_t(1) << 30);
  EXPECT_FALSE(pre->live());
  EXPECT_NE(pre->describe().find("preloaded"), std::string::npos) << pre->describe();
  CameraFrame a, b;
  for (int i = 0; i < 12; ++i) {  // over two passes and the seam
    ASSERT_TRUE(direct->next(a));
    ASSERT_TRUE(pre->next(b)) << i;
    EXPECT_DOUBLE_EQ(a.t_color_s, b.t_color_s) << i;
    EXPECT_DOUBLE_EQ(a.t_depth_s, b.t_depth_s) << i;
    EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0) << i;
    EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0) << i;
    EXPECT_EQ(a.depth_png, b.depth_png) << i;
  }
  auto once = preload_source(open_tum_source(dir, small_camera(), false), false, size_t(1) << 30);
  int n = 0;
  while (once->next(b)) ++n;
  EXPECT_EQ(n, 5);
  // Over the memory limit: a clear error, not a partial replay.
  try {
    preload_source(open_tum_source(dir, small_camera(), false), false, 1000);
    ADD_FAILURE() << "no error for a sequence over the limit";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--preload"), std::string::npos) << e.what();
  }
}

TEST(LcmCameraDriver, CodecRefusesBadFrames) {
  rgbd_frame_t f{};
  RgbdEncoding raw;
  raw.compress = false;
  encode_images(color_image(0), depth_image(0), raw, f);
  DecodedRgbd im;
  std::string why;
  EXPECT_TRUE(decode_images(f, im, &why));
  rgbd_frame_t g = f;
  g.color.pop_back();
  g.color_size -= 1;
  EXPECT_FALSE(decode_images(g, im, &why));
  EXPECT_NE(why.find("raw colour"), std::string::npos) << why;
  g = f;
  g.width = 65;  // header and bytes disagree
  EXPECT_FALSE(decode_images(g, im, &why));
  g = f;
  g.color_encoding = 7;
  EXPECT_FALSE(decode_images(g, im, &why));
  RgbdEncoding jpeg;
  encode_images(color_image(0), depth_image(0), jpeg, f);
  ASSERT_TRUE(decode_images(f, im, &why)) << why;
  g = f;
  std::fill(g.color.begin(), g.color.end(), uint8_t(0x55));  // not a JPEG any more
  EXPECT_FALSE(decode_images(g, im, &why));
  g = f;
  g.depth.resize(g.depth.size() / 2);  // truncated PNG
  g.depth_size = int32_t(g.depth.size());
  EXPECT_FALSE(decode_images(g, im, &why));
  g = f;
  g.height = 24;  // decodes, but to another size than declared
  EXPECT_FALSE(decode_images(g, im, &why));
  RgbdEncoding raw_depth;
  raw_depth.raw_depth = true;  // JPEG colour, raw depth
  encode_images(color_image(0), depth_image(3), raw_depth, f);
  EXPECT_EQ(f.color_encoding, +rgbd_frame_t::COLOR_JPEG);
  EXPECT_EQ(f.depth_encoding, +rgbd_frame_t::DEPTH_RAW_U16);
  ASSERT_TRUE(decode_images(f, im, &why)) << why;
  EXPECT_EQ(cv::norm(im.depth, depth_image(3), cv::NORM_INF), 0);
  EXPECT_THROW(encode_images(color_image(0), cv::Mat(kH, kW, CV_32FC1), jpeg, f), Error);
  EXPECT_THROW(encode_images(color_image(0), cv::Mat(10, 10, CV_16UC1), jpeg, f), Error);
}

TEST(LcmCameraDriver, BadSequenceAndOptionsAreErrors) {
  EXPECT_THROW(open_tum_source("/nonexistent/sequence", small_camera(), false), Error);
  const std::string dir = write_sequence("lcm_camera_driver_size");
  PinholeRgbd other = small_camera();
  other.width = 640;
  other.height = 480;
  auto source = open_tum_source(dir, other, false);
  CameraFrame f;
  const std::string e = motionslam::testing::error_of([&] { source->next(f); });
  EXPECT_NE(e.find("differs from Camera.width/height"), std::string::npos) << e;
  CameraDriverOptions o;
  o.rate = 0;
  EXPECT_THROW(o.validate(), Error);
  o = CameraDriverOptions{};
  o.encoding.jpeg_quality = 0;
  EXPECT_THROW(o.validate(), Error);
}

TEST(LcmCameraDriver, LiveCameraFailsClearlyWithoutDevice) {
  const std::string e = motionslam::testing::error_of([] { open_openni2_source(); });
  if (have_openni2()) {
    // A machine with a camera plugged in would open it: then there is nothing to check here.
    if (e.empty()) MOTIONSLAM_SKIP("an OpenNI2 device is attached");
    EXPECT_NE(e.find("no OpenNI2 device attached"), std::string::npos) << e;
  } else {
    EXPECT_NE(e.find("built without OpenNI2"), std::string::npos) << e;
  }
}

TEST(LcmCameraDriver, DetectorUsesTimestampsAndDeviceIndex) {
  DepthRepeatDetector d(0.04);
  CameraFrame f;
  f.depth = depth_image(0);
  f.t_color_s = f.t_depth_s = 1.0;
  f.depth_index = 10;
  EXPECT_FALSE(d.check(f).repeated);  // the first frame has nothing to repeat
  f.depth = depth_image(1);
  f.t_color_s = 1.033;  // new colour, same depth timestamp: the depth did not update
  EXPECT_TRUE(d.check(f).repeated);
  f.depth = depth_image(2);
  f.t_color_s = f.t_depth_s = 1.066;  // new timestamp, same device index
  EXPECT_TRUE(d.check(f).repeated);
  f.depth = depth_image(3);
  f.t_color_s = f.t_depth_s = 1.1;
  f.depth_index = 12;
  const DepthCheck ok = d.check(f);
  EXPECT_FALSE(ok.repeated || ok.stale);
  f.depth = depth_image(4);
  f.depth_index = 13;
  f.t_color_s = 1.2;
  f.t_depth_s = 1.15;  // 50 ms behind
  EXPECT_TRUE(d.check(f).stale);
  EXPECT_EQ(d.repeated(), 2u);
  EXPECT_EQ(d.stale(), 1u);
  EXPECT_EQ(d.suspect(), 3u);
}

}  // namespace
}  // namespace motionslam::lcmio

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// One small valid encoded message of every LCM type (with LCM's 8-byte type fingerprint, as a
// handler receives it), for the fuzz seeds (tests/fuzz/make_seeds.cc) and the flood tool
// (tests/lcm/flood.cc). Header-only: the fuzz build links only the lcmtypes and the RGB-D codec.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "motionslam/core/error.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/nested_types.h"
#include "motionslam/lcm/rgbd_codec.h"
#include "motionslam_lcm/follow_target_t.hpp"
#include "motionslam_lcm/map_points_t.hpp"
#include "motionslam_lcm/mbot_encoder_t.hpp"
#include "motionslam_lcm/mbot_motor_command_t.hpp"
#include "motionslam_lcm/odometry_t.hpp"
#include "motionslam_lcm/slam_pose_t.hpp"

namespace motionslam::testing {

/// An encoded message: its name, the LCM fuzz target's type byte (tests/fuzz/fuzz_lcm.cc), the
/// channel it travels on ("" for the nested types plane_t and mobile_object_t, never published
/// alone) and its bytes (fingerprint first).
struct LcmSample {
  std::string name;
  uint8_t fuzz_type = 0;
  std::string channel;
  std::vector<uint8_t> bytes;
};

/// A blurred random grey texture, w x h (deterministic in `seed`).
inline cv::Mat sample_texture(int w, int h, uint64_t seed) {
  cv::Mat g(h, w, CV_8U);
  cv::RNG rng(seed);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.5);
  return g;
}

template <class Msg>
LcmSample encode_sample(const std::string& name, uint8_t type, const char* channel, const Msg& m) {
  LcmSample s{name, type, channel, std::vector<uint8_t>(static_cast<size_t>(m.getEncodedSize()))};
  if (m.encode(s.bytes.data(), 0, static_cast<int>(s.bytes.size())) !=
      static_cast<int>(s.bytes.size()))
    throw Error(cat("LCM encoding of ", name, " failed"));
  return s;
}

/// Every type once (RGBD_FRAME twice: raw, and JPEG + PNG), in the fuzz target's type order.
inline std::vector<LcmSample> lcm_samples() {
  std::vector<LcmSample> out;
  cv::Mat bgr;
  cv::cvtColor(sample_texture(32, 24, 4), bgr, cv::COLOR_GRAY2BGR);
  const cv::Mat depth(24, 32, CV_16UC1, cv::Scalar(5000));
  for (bool compress : {false, true}) {
    motionslam_lcm::rgbd_frame_t f{};
    lcmio::RgbdEncoding e;
    e.compress = compress;
    lcmio::encode_images(bgr, depth, e, f);
    f.fx = f.fy = 30, f.cx = 16, f.cy = 12, f.depth_factor = 5000;
    out.push_back(
        encode_sample(compress ? "rgbd_jpeg_png" : "rgbd_raw", 0, lcmio::channels::kRgbdFrame, f));
  }
  motionslam_lcm::slam_pose_t pose{};
  pose.orientation[0] = 1;
  out.push_back(encode_sample("slam_pose", 1, lcmio::channels::kSlamPose, pose));
  motionslam_lcm::map_points_t pts{};
  pts.n = 2;
  pts.xyz = {{0, 0, 1}, {1, 2, 3}};
  out.push_back(encode_sample("map_points", 2, lcmio::channels::kSlamMapPoints, pts));
  motionslam_lcm::plane_t plane{};
  plane.normal[1] = -1;
  plane.d = 0.5;
  plane.n_inliers = 1;
  plane.inlier_indices = {0};
  motionslam_lcm::planes_t planes{};
  planes.n_planes = 1;
  planes.planes = {plane};
  out.push_back(encode_sample("planes", 3, lcmio::channels::kSlamPlanes, planes));
  out.push_back(encode_sample("plane", 4, "", plane));
  motionslam_lcm::mobile_object_t obj{};
  obj.id = 3;
  motionslam_lcm::mobile_objects_t objs{};
  objs.n = 1;
  objs.objects = {obj};
  out.push_back(encode_sample("mobile_objects", 5, lcmio::channels::kMobileObjects, objs));
  out.push_back(encode_sample("mobile_object", 6, "", obj));
  out.push_back(encode_sample("follow_target", 7, lcmio::channels::kFollowTarget,
                              motionslam_lcm::follow_target_t{}));
  out.push_back(encode_sample("motor_command", 8, lcmio::channels::kMotorCommand,
                              motionslam_lcm::mbot_motor_command_t{}));
  out.push_back(
      encode_sample("encoder", 9, lcmio::channels::kEncoders, motionslam_lcm::mbot_encoder_t{}));
  out.push_back(
      encode_sample("odometry", 10, lcmio::channels::kOdometry, motionslam_lcm::odometry_t{}));
  return out;
}

}  // namespace motionslam::testing

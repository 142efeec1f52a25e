// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Every LCM type as the nodes receive it: the first byte picks the type, the rest is the
// message (with LCM's 8-byte type fingerprint, as handlers receive it). Each is decoded the way
// Node::subscribe() does (wire_check.h, then the generated decoder, which must use every byte);
// an RGBD_FRAME that decodes goes on through the image codec's header checks and decoding.
#include "fuzz_support.h"
#include "motionslam/lcm/rgbd_codec.h"
#include "motionslam/lcm/wire_check.h"
#include "motionslam_lcm/follow_target_t.hpp"
#include "motionslam_lcm/map_points_t.hpp"
#include "motionslam_lcm/mbot_encoder_t.hpp"
#include "motionslam_lcm/mbot_motor_command_t.hpp"
#include "motionslam_lcm/mobile_object_t.hpp"
#include "motionslam_lcm/mobile_objects_t.hpp"
#include "motionslam_lcm/odometry_t.hpp"
#include "motionslam_lcm/plane_t.hpp"
#include "motionslam_lcm/planes_t.hpp"
#include "motionslam_lcm/rgbd_frame_t.hpp"
#include "motionslam_lcm/slam_pose_t.hpp"

namespace {
template <class Msg>
void decode(const uint8_t* data, int size) {
  Msg m;
  (void)motionslam::lcmio::decode_checked(data, size, m);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam_lcm;
  if (size == 0 || size > (64u << 20)) return 0;
  const uint8_t* d = data + 1;
  const int n = static_cast<int>(size - 1);
  switch (data[0] % 11) {
    case 0: {
      rgbd_frame_t f;
      if (!motionslam::lcmio::decode_checked(d, n, f)) break;
      motionslam::lcmio::DecodedRgbd im;
      std::string why;
      (void)motionslam::lcmio::decode_images(f, im, &why);
      break;
    }
    case 1:
      decode<slam_pose_t>(d, n);
      break;
    case 2:
      decode<map_points_t>(d, n);
      break;
    case 3:
      decode<planes_t>(d, n);
      break;
    case 4:
      decode<plane_t>(d, n);
      break;
    case 5:
      decode<mobile_objects_t>(d, n);
      break;
    case 6:
      decode<mobile_object_t>(d, n);
      break;
    case 7:
      decode<follow_target_t>(d, n);
      break;
    case 8:
      decode<mbot_motor_command_t>(d, n);
      break;
    case 9:
      decode<mbot_encoder_t>(d, n);
      break;
    case 10:
      decode<odometry_t>(d, n);
      break;
  }
  return 0;
}

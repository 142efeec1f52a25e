// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// RGBD_FRAME images in and out: colour BGR8 as JPEG or raw, depth u16 (raw units, the
/// message's depth_factor per metre) as PNG-16 or raw little-endian.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/core/camera.h"
#include "motionslam_lcm/rgbd_frame_t.hpp"

namespace motionslam::lcmio {

struct RgbdEncoding {
  bool compress = true;  ///< JPEG colour and PNG-16 depth (else raw BGR8 and raw u16)
  /// With compress: depth raw u16 all the same (JPEG + raw: ~0.7 MB a 640x480 frame; saves the
  /// PNG encoding and decoding, ~10-40 ms a noisy depth image, on the latency path).
  bool raw_depth = false;
  int jpeg_quality = 90;  ///< [1, 100]
  int png_level = 1;      ///< zlib level of the depth PNG, [0, 9] (1: fast)
  /// Send a source's own depth PNG (a sequence's file) as is instead of encoding the depth here.
  /// Re-encoding (false) gives the SUB filter, quicker to undo than the adaptive (Paeth) filters
  /// of files written with an explicit zlib level, but on the noisy synthetic depth slam_node's
  /// decoding went only from 33 to 30 ms (loaded machine) while the driver's encoding held a
  /// looped 30 Hz sequence to ~12 frames/s there; so on by default.
  bool pass_depth_png = true;
  /// Throws Error for a value out of range.
  void validate() const;
};

/// Fills size, encodings and image bytes of `f` from `color` (CV_8UC3, BGR) and `depth`
/// (CV_16UC1, same size). `depth_png`, when given, compressing and `e.pass_depth_png`, is `depth`
/// already encoded as PNG-16 and sent as is. Throws Error for wrong types or sizes, or when
/// encoding fails.
void encode_images(const cv::Mat& color, const cv::Mat& depth, const RgbdEncoding& e,
                   motionslam_lcm::rgbd_frame_t& f,
                   const std::vector<uint8_t>* depth_png = nullptr);
/// Fills the intrinsics and depth factor of `f` from `cam`.
void set_intrinsics(const PinholeRgbd& cam, motionslam_lcm::rgbd_frame_t& f);

/// Decoded images of a frame.
struct DecodedRgbd {
  cv::Mat color;  ///< CV_8UC3, BGR
  cv::Mat depth;  ///< CV_16UC1, raw units (depth_factor per metre)
};
/// Decodes the images of `f`. Returns false with `why` set when the frame is unusable: unknown
/// encoding, size out of range, byte count of a raw image not width x height x bytes per pixel,
/// undecodable JPEG/PNG, or an image of another size or type than the header says.
bool decode_images(const motionslam_lcm::rgbd_frame_t& f, DecodedRgbd& out, std::string* why);
/// decode_images() in parts, so that the colour and the depth can be decoded apart (slam_node
/// tracks the colour while the depth decodes): check_images() checks the header (size,
/// encodings, byte counts), decode_color() / decode_depth() decode one image of a checked frame
/// (false with `why`: undecodable, or another size or type than the header says).
bool check_images(const motionslam_lcm::rgbd_frame_t& f, std::string* why);
/// grey: a JPEG is decoded to its luma only (CV_8UC1); raw colour stays BGR8 either way.
bool decode_color(const motionslam_lcm::rgbd_frame_t& f, cv::Mat& color, std::string* why,
                  bool grey = false);
bool decode_depth(const motionslam_lcm::rgbd_frame_t& f, cv::Mat& depth, std::string* why);

/// A 64-bit FNV-1a-style hash of the pixels of `m` (row by row, eight bytes at a step): equal
/// images hash equal.
uint64_t image_hash(const cv::Mat& m);

}  // namespace motionslam::lcmio

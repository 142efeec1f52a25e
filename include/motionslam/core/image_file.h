// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Encoded images (PNG, JPEG) decoded only after their header says what the decoding will
/// allocate: a few bytes that declare a 2^30-pixel image are refused before any pixel is made.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace motionslam {

/// The most pixels any reader in the library decodes from one image (8192 x 8192: 64 Mpx,
/// 192 MB as BGR8). Sensors give 0.3-2 Mpx.
constexpr int64_t kMaxImagePixels = int64_t(8192) * 8192;
/// The largest image file read (bytes; core/file_limits.h lists every reader's).
constexpr int64_t kMaxImageFileBytes = int64_t(256) << 20;

/// What an encoded image's header declares.
struct ImageHeader {
  enum class Format { Png, Jpeg };
  Format format = Format::Png;
  int width = 0;      ///< pixels
  int height = 0;     ///< pixels
  int channels = 0;   ///< as stored: PNG 1 (grey), 2 (grey + alpha), 3 (RGB, palette), 4 (RGBA)
  int bit_depth = 0;  ///< bits per sample: PNG 1, 2, 4, 8 or 16; JPEG 8 or 12
};

/// Reads the header of a PNG (signature and IHDR) or JPEG (markers up to the first start of
/// frame) in `data[0, size)`. Returns false with `why` set when the bytes are neither, or the
/// header is truncated or invalid (zero size, unknown colour type). Reads only the header.
bool read_image_header(const uint8_t* data, size_t size, ImageHeader& out, std::string* why);

/// cv::imdecode(`bytes`, `flags`) after read_image_header(): refuses (empty Mat, `why` set)
/// bytes that are no PNG/JPEG, an image of more than `max_pixels`, or one whose header says
/// another size than `expect_width` x `expect_height` (when > 0). Never throws.
cv::Mat decode_image(const std::vector<uint8_t>& bytes, int flags, std::string* why,
                     int64_t max_pixels = kMaxImagePixels, int expect_width = 0,
                     int expect_height = 0);

/// Reads and decodes the image file `path` (PNG or JPEG, at most kMaxImageFileBytes and
/// `max_pixels`) with cv::imdecode `flags`. Throws Error naming the file (missing, unreadable,
/// too large, not PNG/JPEG, corrupt); `what` names the image in the message ("depth image").
/// `bytes`, when given, receives the file's bytes (to pass the encoded image on).
cv::Mat read_image_file(const std::string& path, int flags, const std::string& what,
                        int64_t max_pixels = kMaxImagePixels,
                        std::vector<uint8_t>* bytes = nullptr);

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/image_file.h"

#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/file_limits.h"

namespace motionslam {
namespace {

bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

uint32_t be32(const uint8_t* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}
uint32_t be16(const uint8_t* p) {
  return uint32_t(p[0]) << 8 | uint32_t(p[1]);
}

bool png_header(const uint8_t* d, size_t n, ImageHeader& out, std::string* why) {
  // Signature (8), then the first chunk: length (4) = 13, "IHDR", width, height (4 each),
  // bit depth, colour type, compression, filter, interlace (1 each).
  if (n < 8 + 8 + 13) return fail(why, "PNG header is truncated");
  if (be32(d + 8) != 13 || std::memcmp(d + 12, "IHDR", 4) != 0)
    return fail(why, "PNG does not start with an IHDR chunk");
  const uint32_t w = be32(d + 16), h = be32(d + 20);
  if (w == 0 || h == 0 || w > uint32_t(std::numeric_limits<int>::max()) ||
      h > uint32_t(std::numeric_limits<int>::max()))
    return fail(why, cat("PNG declares an image of ", w, "x", h, " pixels"));
  const int bits = d[24], type = d[25];
  int channels = 0;
  switch (type) {
    case 0:
      channels = 1;
      break;
    case 2:
      channels = 3;
      break;
    case 3:
      channels = 3;
      break;  // palette, decoded as RGB
    case 4:
      channels = 2;
      break;
    case 6:
      channels = 4;
      break;
    default:
      return fail(why, cat("PNG has an unknown colour type ", type));
  }
  if (bits != 1 && bits != 2 && bits != 4 && bits != 8 && bits != 16)
    return fail(why, cat("PNG has an invalid bit depth ", bits));
  out.format = ImageHeader::Format::Png;
  out.width = static_cast<int>(w);
  out.height = static_cast<int>(h);
  out.channels = channels;
  out.bit_depth = bits;
  return true;
}

bool is_start_of_frame(int m) {
  // SOF0-SOF15 less DHT (C4), JPG (C8) and DAC (CC).
  return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

bool jpeg_header(const uint8_t* d, size_t n, ImageHeader& out, std::string* why) {
  size_t pos = 2;  // after SOI
  while (true) {
    if (pos >= n) return fail(why, "JPEG ends before its frame header (truncated)");
    if (d[pos] != 0xFF) return fail(why, cat("JPEG has no marker at byte ", pos));
    while (pos < n && d[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= n) return fail(why, "JPEG ends before its frame header (truncated)");
    const int marker = d[pos++];
    if (marker == 0x01 || marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7)) continue;
    if (marker == 0xD9 || marker == 0xDA || marker == 0x00)
      return fail(why, "JPEG has no frame header before its image data");
    if (n - pos < 2) return fail(why, "JPEG ends inside a segment (truncated)");
    const uint32_t len = be16(d + pos);
    if (len < 2 || n - pos < len) return fail(why, "JPEG ends inside a segment (truncated)");
    if (is_start_of_frame(marker)) {
      if (len < 8) return fail(why, "JPEG frame header is too short");
      const int bits = d[pos + 2];
      const uint32_t h = be16(d + pos + 3), w = be16(d + pos + 5);
      const int comps = d[pos + 7];
      if (w == 0 || h == 0)
        return fail(why, cat("JPEG declares an image of ", w, "x", h, " pixels"));
      if (comps < 1 || comps > 4) return fail(why, cat("JPEG has ", comps, " components"));
      out.format = ImageHeader::Format::Jpeg;
      out.width = static_cast<int>(w);
      out.height = static_cast<int>(h);
      out.channels = comps;
      out.bit_depth = bits;
      return true;
    }
    pos += len;
  }
}

}  // namespace

bool read_image_header(const uint8_t* data, size_t size, ImageHeader& out, std::string* why) {
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (data && size >= 8 && std::memcmp(data, kPng, 8) == 0) return png_header(data, size, out, why);
  if (data && size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF)
    return jpeg_header(data, size, out, why);
  return fail(why, size == 0 ? "no image bytes" : "neither a PNG nor a JPEG");
}

cv::Mat decode_image(const std::vector<uint8_t>& bytes, int flags, std::string* why,
                     int64_t max_pixels, int expect_width, int expect_height) {
  ImageHeader h;
  if (!read_image_header(bytes.data(), bytes.size(), h, why)) return cv::Mat();
  if (int64_t(h.width) * h.height > max_pixels) {
    fail(why, cat("the image declares ", h.width, "x", h.height, " pixels, more than the ",
                  max_pixels, " read at most"));
    return cv::Mat();
  }
  if ((expect_width > 0 && h.width != expect_width) ||
      (expect_height > 0 && h.height != expect_height)) {
    fail(why, cat("the image declares ", h.width, "x", h.height, " pixels; expected ", expect_width,
                  "x", expect_height));
    return cv::Mat();
  }
  cv::Mat m;
  try {
    m = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    fail(why, cat("cannot decode: ", e.err));
    return cv::Mat();
  }
  if (m.empty()) {
    fail(why, "corrupt image data");
    return cv::Mat();
  }
  if (m.cols != h.width || m.rows != h.height) {
    fail(why,
         cat("decoded ", m.cols, "x", m.rows, " pixels, its header says ", h.width, "x", h.height));
    return cv::Mat();
  }
  return m;
}

cv::Mat read_image_file(const std::string& path, int flags, const std::string& what,
                        int64_t max_pixels, std::vector<uint8_t>* bytes_out) {
  const uint64_t size = checked_file_size(path, uint64_t(kMaxImageFileBytes), what);
  std::vector<uint8_t> bytes(size);
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    throw Error::at(path, 0, cat("cannot read ", what));
  std::string why;
  cv::Mat m = decode_image(bytes, flags, &why, max_pixels);
  if (m.empty()) throw Error::at(path, 0, cat("cannot read ", what, ": ", why));
  if (bytes_out) *bytes_out = std::move(bytes);
  return m;
}

}  // namespace motionslam

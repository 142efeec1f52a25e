// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/rgbd_codec.h"

#include <cstring>
#include <functional>
#include <future>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "motionslam/core/error.h"
#include "motionslam/core/image_file.h"

namespace motionslam::lcmio {

using motionslam_lcm::rgbd_frame_t;

void RgbdEncoding::validate() const {
  if (jpeg_quality < 1 || jpeg_quality > 100)
    throw Error(cat("JPEG quality ", jpeg_quality, " is outside [1, 100]"));
  if (png_level < 0 || png_level > 9)
    throw Error(cat("PNG compression level ", png_level, " is outside [0, 9]"));
}

void set_intrinsics(const PinholeRgbd& cam, rgbd_frame_t& f) {
  f.fx = cam.fx;
  f.fy = cam.fy;
  f.cx = cam.cx;
  f.cy = cam.cy;
  f.depth_factor = cam.depth_factor;
}

void encode_images(const cv::Mat& color, const cv::Mat& depth, const RgbdEncoding& e,
                   rgbd_frame_t& f, const std::vector<uint8_t>* depth_png) {
  if (color.type() != CV_8UC3) throw Error("RGBD_FRAME: colour must be 8-bit, 3 channels (BGR)");
  if (depth.type() != CV_16UC1) throw Error("RGBD_FRAME: depth must be 16-bit, 1 channel");
  if (color.size() != depth.size())
    throw Error(cat("RGBD_FRAME: colour ", color.cols, "x", color.rows, " and depth ", depth.cols,
                    "x", depth.rows, " differ in size"));
  f.width = color.cols;
  f.height = color.rows;
  f.color_encoding = e.compress ? rgbd_frame_t::COLOR_JPEG : rgbd_frame_t::COLOR_RAW_BGR8;
  f.depth_encoding =
      e.compress && !e.raw_depth ? rgbd_frame_t::DEPTH_PNG16 : rgbd_frame_t::DEPTH_RAW_U16;
  if (e.compress) {
    std::vector<uchar> c;
    if (!cv::imencode(".jpg", color, c, {cv::IMWRITE_JPEG_QUALITY, e.jpeg_quality}))
      throw Error("RGBD_FRAME: JPEG encoding failed");
    f.color.assign(c.begin(), c.end());
  } else {
    const cv::Mat c = color.isContinuous() ? color : color.clone();
    f.color.assign(c.data, c.data + c.total() * c.elemSize());
  }
  if (f.depth_encoding == rgbd_frame_t::DEPTH_PNG16) {
    if (e.pass_depth_png && depth_png && !depth_png->empty()) {
      f.depth = *depth_png;
    } else {
      // Level 1 is OpenCV's speed path, taken only when no IMWRITE_PNG_COMPRESSION is given:
      // the SUB row filter (one add per byte to undo) and zlib level 1 with run-length matches.
      // An explicit level brings libpng's adaptive filters (Paeth: the slowest to undo). On a TUM
      // depth frame (loaded machine) this decodes in 16 ms against 27 ms for level 1 + Huffman
      // only (the previous choice) at 75 KB against 110 KB; on the noisy synthetic depth both
      // are ~450 KB and decode alike. Encoding is 2-3x faster too.
      const std::vector<int> params =
          e.png_level == 1
              ? std::vector<int>{cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE}
              : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, e.png_level, cv::IMWRITE_PNG_STRATEGY,
                                 cv::IMWRITE_PNG_STRATEGY_RLE};
      std::vector<uchar> d;
      if (!cv::imencode(".png", depth, d, params)) throw Error("RGBD_FRAME: PNG encoding failed");
      f.depth.assign(d.begin(), d.end());
    }
  } else {
    f.depth.resize(depth.total() * 2);
    size_t k = 0;
    for (int r = 0; r < depth.rows; ++r) {
      const uint16_t* p = depth.ptr<uint16_t>(r);
      for (int x = 0; x < depth.cols; ++x) {  // little endian, whatever the host
        f.depth[k++] = static_cast<uint8_t>(p[x] & 0xff);
        f.depth[k++] = static_cast<uint8_t>(p[x] >> 8);
      }
    }
  }
  f.color_size = static_cast<int32_t>(f.color.size());
  f.depth_size = static_cast<int32_t>(f.depth.size());
}

namespace {
bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}
}  // namespace

namespace {
const char* bytes_format_name(ImageHeader::Format f) {
  return f == ImageHeader::Format::Jpeg ? "JPEG" : "PNG";
}
}  // namespace

bool check_images(const rgbd_frame_t& f, std::string* why) {
  if (f.width < 1 || f.height < 1 || f.width > 16384 || f.height > 16384)
    return fail(why, cat("image size ", f.width, "x", f.height, " out of range"));
  if (f.color_size != static_cast<int32_t>(f.color.size()) ||
      f.depth_size != static_cast<int32_t>(f.depth.size()))
    return fail(why, "array sizes disagree with their length fields");
  const bool jpeg = f.color_encoding == rgbd_frame_t::COLOR_JPEG;
  const bool png = f.depth_encoding == rgbd_frame_t::DEPTH_PNG16;
  if (!jpeg && f.color_encoding != rgbd_frame_t::COLOR_RAW_BGR8)
    return fail(why, cat("unknown colour encoding ", int(f.color_encoding)));
  if (!png && f.depth_encoding != rgbd_frame_t::DEPTH_RAW_U16)
    return fail(why, cat("unknown depth encoding ", int(f.depth_encoding)));
  const size_t pixels = size_t(f.width) * size_t(f.height);
  if (!jpeg && f.color.size() != pixels * 3)
    return fail(why, cat("raw colour has ", f.color.size(), " bytes, ", pixels * 3, " expected"));
  if (!png && f.depth.size() != pixels * 2)
    return fail(why, cat("raw depth has ", f.depth.size(), " bytes, ", pixels * 2, " expected"));
  if (int64_t(pixels) > kMaxImagePixels)
    return fail(why, cat("image size ", f.width, "x", f.height, " is more than the ",
                         kMaxImagePixels, " pixels read at most"));
  // The compressed images' own headers, before anything is decoded: they must declare the
  // frame's size (a few bytes can declare a 2^30-pixel image), and the depth PNG 16-bit grey.
  // One image's header: of `format`, declaring the frame's size.
  const auto header = [&](const std::vector<uint8_t>& bytes, ImageHeader::Format format,
                          const char* what, ImageHeader& h) {
    std::string bad;
    if (!read_image_header(bytes.data(), bytes.size(), h, &bad))
      return fail(why, cat(what, ": ", bad));
    if (h.format != format) return fail(why, cat(what, " is not a ", bytes_format_name(format)));
    if (h.width != f.width || h.height != f.height)
      return fail(why, cat(what, " declares ", h.width, "x", h.height, ", the frame ", f.width, "x",
                           f.height));
    return true;
  };
  ImageHeader h;
  if (jpeg) {
    if (!header(f.color, ImageHeader::Format::Jpeg, "colour JPEG", h)) return false;
    if (h.channels != 1 && h.channels != 3)
      return fail(why, cat("colour JPEG has ", h.channels, " components"));
  }
  if (png) {
    if (!header(f.depth, ImageHeader::Format::Png, "depth PNG", h)) return false;
    if (h.bit_depth != 16 || h.channels != 1)
      return fail(why, cat("depth PNG is ", h.bit_depth, "-bit with ", h.channels,
                           " channels; 16-bit grey expected"));
  }
  return true;
}

bool decode_color(const rgbd_frame_t& f, cv::Mat& out, std::string* why, bool grey) {
  cv::Mat color;
  std::string bad;
  if (f.color_encoding == rgbd_frame_t::COLOR_JPEG)
    color = decode_image(f.color, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR, &bad,
                         kMaxImagePixels, f.width, f.height);
  else if (f.color.size() == size_t(f.width) * size_t(f.height) * 3)
    color = cv::Mat(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.color.data())).clone();
  else
    bad = "raw colour of another size than the frame";
  if (color.empty())
    return fail(why, f.color_encoding == rgbd_frame_t::COLOR_JPEG
                         ? cat("undecodable JPEG colour: ", bad)
                         : bad);
  if (color.cols != f.width || color.rows != f.height)
    return fail(why, cat("decoded images differ from the declared size ", f.width, "x", f.height));
  out = color;
  return true;
}

bool decode_depth(const rgbd_frame_t& f, cv::Mat& out, std::string* why) {
  cv::Mat depth;
  if (f.depth_encoding == rgbd_frame_t::DEPTH_PNG16) {
    std::string bad;
    depth = decode_image(f.depth, cv::IMREAD_UNCHANGED, &bad, kMaxImagePixels, f.width, f.height);
    if (depth.empty()) return fail(why, cat("undecodable PNG depth: ", bad));
    if (depth.type() != CV_16UC1) return fail(why, "PNG depth is not 16-bit, 1 channel");
  } else {
    if (f.depth.size() != size_t(f.width) * size_t(f.height) * 2)
      return fail(why, "raw depth of another size than the frame");
    depth.create(f.height, f.width, CV_16UC1);
    size_t k = 0;
    for (int r = 0; r < depth.rows; ++r) {
      uint16_t* p = depth.ptr<uint16_t>(r);
      for (int x = 0; x < depth.cols; ++x, k += 2)
        p[x] = static_cast<uint16_t>(f.depth[k] | (uint16_t(f.depth[k + 1]) << 8));
    }
  }
  if (depth.cols != f.width || depth.rows != f.height)
    return fail(why, cat("decoded images differ from the declared size ", f.width, "x", f.height));
  out = depth;
  return true;
}

bool decode_images(const rgbd_frame_t& f, DecodedRgbd& out, std::string* why) {
  if (!check_images(f, why)) return false;
  // Both compressed: the JPEG decodes on a second thread while this one inflates the PNG.
  cv::Mat color, depth;
  std::string color_why;
  std::future<bool> color_job;
  const bool both =
      f.color_encoding == rgbd_frame_t::COLOR_JPEG && f.depth_encoding == rgbd_frame_t::DEPTH_PNG16;
  if (both)
    color_job = std::async(std::launch::async, [&] { return decode_color(f, color, &color_why); });
  else if (!decode_color(f, color, why))
    return false;
  const bool depth_ok = decode_depth(f, depth, why);
  if (both && !color_job.get()) return fail(why, color_why);
  if (!depth_ok) return false;
  out.color = color;
  out.depth = depth;
  return true;
}

uint64_t image_hash(const cv::Mat& m) {
  uint64_t h = 1469598103934665603ull;
  const size_t row_bytes = size_t(m.cols) * m.elemSize();
  for (int r = 0; r < m.rows; ++r) {
    const uint8_t* p = m.ptr<uint8_t>(r);
    // Eight bytes at a time (FNV-1a over 64-bit words), then the tail byte by byte.
    size_t i = 0;
    for (; i + 8 <= row_bytes; i += 8) {
      uint64_t w;
      std::memcpy(&w, p + i, 8);
      h = (h ^ w) * 1099511628211ull;
    }
    for (; i < row_bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

}  // namespace motionslam::lcmio

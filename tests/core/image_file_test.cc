// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Image headers read without decoding (PNG IHDR, JPEG start of frame), and decoding refused
// before any pixel is allocated when a header declares more than the limit or another size than
// expected: a 27-byte PNG that declares 100000 x 100000 pixels is an error, not 20 GB.
#include "motionslam/core/image_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::jpeg_header_only;
using testing::png_header_only;
using testing::scratch_dir;
using testing::write_file;

std::vector<uint8_t> encode(const cv::Mat& m, const std::string& ext) {
  std::vector<uint8_t> b;
  EXPECT_TRUE(cv::imencode(ext, m, b));
  return b;
}

// A progressive JPEG's frame header (SOF2) after an APP0 segment.
std::vector<uint8_t> progressive_header_only(int w, int h) {
  return {0xFF,       0xD8,
          0xFF,       0xE0,
          0,          4,
          'J',        'F',
          0xFF,       0xC2,
          0,          11,
          8,          uint8_t(h >> 8),
          uint8_t(h), uint8_t(w >> 8),
          uint8_t(w), 1,
          1,          0x11,
          0,          0xFF,
          0xD9};
}

std::string why_of(const std::vector<uint8_t>& b) {
  ImageHeader h;
  std::string why;
  EXPECT_FALSE(read_image_header(b.data(), b.size(), h, &why));
  return why;
}

TEST(ImageFile, HeadersOfEncodedImages) {
  const cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat d16(48, 64, CV_16UC1, cv::Scalar(5000));
  const cv::Mat grey(48, 64, CV_8UC1, cv::Scalar(7));
  struct Case {
    std::vector<uint8_t> bytes;
    ImageHeader::Format format;
    int channels, bits;
  };
  for (const Case& c : {Case{encode(bgr, ".png"), ImageHeader::Format::Png, 3, 8},
                        Case{encode(d16, ".png"), ImageHeader::Format::Png, 1, 16},
                        Case{encode(grey, ".png"), ImageHeader::Format::Png, 1, 8},
                        Case{encode(bgr, ".jpg"), ImageHeader::Format::Jpeg, 3, 8},
                        Case{encode(grey, ".jpg"), ImageHeader::Format::Jpeg, 1, 8}}) {
    ImageHeader h;
    std::string why;
    ASSERT_TRUE(read_image_header(c.bytes.data(), c.bytes.size(), h, &why)) << why;
    EXPECT_EQ(h.format, c.format);
    EXPECT_EQ(h.width, 64);
    EXPECT_EQ(h.height, 48);
    EXPECT_EQ(h.channels, c.channels);
    EXPECT_EQ(h.bit_depth, c.bits);
    EXPECT_EQ(decode_image(c.bytes, cv::IMREAD_UNCHANGED, &why).size(), cv::Size(64, 48)) << why;
  }
  ImageHeader h;
  const auto prog = progressive_header_only(300, 200);
  ASSERT_TRUE(read_image_header(prog.data(), prog.size(), h, nullptr));
  EXPECT_EQ(h.width, 300);
  EXPECT_EQ(h.height, 200);
  EXPECT_EQ(h.channels, 1);
}

TEST(ImageFile, BadHeadersAreRefused) {
  const std::vector<uint8_t> png = encode(cv::Mat(8, 8, CV_8UC1, cv::Scalar(0)), ".png");
  const std::vector<uint8_t> jpg = encode(cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)), ".jpg");
  EXPECT_NE(why_of({}).find("no image bytes"), std::string::npos);
  EXPECT_NE(why_of({'B', 'M', 0, 0}).find("neither a PNG nor a JPEG"), std::string::npos);
  for (size_t n : {size_t(8), size_t(20), size_t(28)})
    EXPECT_NE(why_of({png.begin(), png.begin() + n}).find("truncated"), std::string::npos) << n;
  for (size_t n : {size_t(3), size_t(5), size_t(30)})
    EXPECT_NE(why_of({jpg.begin(), jpg.begin() + n}).find("JPEG"), std::string::npos) << n;
  EXPECT_NE(why_of(png_header_only(0, 5, 8, 0)).find("0x5"), std::string::npos);
  EXPECT_NE(why_of(png_header_only(5, 0x80000000u, 8, 0)).find("pixels"), std::string::npos);
  EXPECT_NE(why_of(png_header_only(5, 5, 8, 5)).find("colour type 5"), std::string::npos);
  EXPECT_NE(why_of(png_header_only(5, 5, 7, 0)).find("bit depth 7"), std::string::npos);
  EXPECT_NE(why_of(jpeg_header_only(0, 10, 1)).find("0x10"), std::string::npos);
  // Scan data before any frame header.
  EXPECT_NE(why_of({0xFF, 0xD8, 0xFF, 0xDA, 0, 2}).find("no frame header"), std::string::npos);
}

TEST(ImageFile, DecodingIsRefusedFromTheHeaderBeforeAnyPixel) {
  std::string why;
  // 29 bytes declaring 100000 x 100000 16-bit pixels (20 GB): refused by the limit.
  EXPECT_TRUE(
      decode_image(png_header_only(100000, 100000, 16, 0), cv::IMREAD_UNCHANGED, &why).empty());
  EXPECT_NE(why.find("100000x100000"), std::string::npos) << why;
  EXPECT_NE(why.find("more than"), std::string::npos) << why;
  EXPECT_TRUE(decode_image(jpeg_header_only(20000, 20000, 3), cv::IMREAD_COLOR, &why).empty());
  EXPECT_NE(why.find("more than"), std::string::npos) << why;
  // Within the limit but not the size the caller expects.
  const std::vector<uint8_t> png = encode(cv::Mat(48, 64, CV_16UC1, cv::Scalar(9)), ".png");
  EXPECT_TRUE(decode_image(png, cv::IMREAD_UNCHANGED, &why, kMaxImagePixels, 640, 480).empty());
  EXPECT_NE(why.find("expected 640x480"), std::string::npos) << why;
  EXPECT_TRUE(decode_image(png, cv::IMREAD_UNCHANGED, &why, 64 * 47).empty());
  EXPECT_FALSE(decode_image(png, cv::IMREAD_UNCHANGED, &why, 64 * 48, 64, 48).empty());
  // A valid header with corrupt data after it.
  std::vector<uint8_t> bad = png;
  for (size_t i = 40; i < bad.size(); ++i) bad[i] ^= 0x3c;
  EXPECT_TRUE(decode_image(bad, cv::IMREAD_UNCHANGED, &why).empty());
  EXPECT_FALSE(why.empty());
}

TEST(ImageFile, FilesNameWhatWasWrong) {
  const std::string d = scratch_dir("image_file");
  EXPECT_NE(error_of([&] {
              read_image_file(d + "/none.png", cv::IMREAD_UNCHANGED, "mask");
            }).find("none.png: mask does not exist"),
            std::string::npos);
  write_file(d + "/bomb.png", [] {
    const auto b = png_header_only(100000, 100000, 16, 0);
    return std::string(b.begin(), b.end());
  }());
  const std::string bomb =
      error_of([&] { read_image_file(d + "/bomb.png", cv::IMREAD_UNCHANGED, "depth image"); });
  EXPECT_NE(bomb.find("bomb.png: cannot read depth image: the image declares 100000x100000"),
            std::string::npos)
      << bomb;
  // A (sparse) file above the size limit: refused from its size, nothing read.
  const std::string big = d + "/big.png";
  write_file(big, "");
  std::filesystem::resize_file(big, uint64_t(kMaxImageFileBytes) + 1);
  const std::string e = error_of([&] { read_image_file(big, cv::IMREAD_UNCHANGED, "image"); });
  EXPECT_NE(e.find("image is 268435457 bytes; the largest read is 268435456 bytes"),
            std::string::npos)
      << e;
  std::vector<uint8_t> bytes;
  const cv::Mat m(10, 12, CV_8UC3, cv::Scalar(4, 5, 6));
  cv::imwrite(d + "/ok.png", m);
  EXPECT_EQ(
      read_image_file(d + "/ok.png", cv::IMREAD_UNCHANGED, "image", kMaxImagePixels, &bytes).size(),
      m.size());
  // The file's bytes are handed back: they decode to the image.
  EXPECT_EQ(cv::norm(cv::imdecode(bytes, cv::IMREAD_UNCHANGED), m, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Encoded images: the PNG/JPEG header reader, the checked decoder (at most 1024 x 1024 pixels
// here, so that the fuzzer's memory stays small), and the sequence readers of colour and depth
// files on the same bytes.
#include <opencv2/imgcodecs.hpp>

#include "fuzz_support.h"
#include "motionslam/core/error.h"
#include "motionslam/core/image_file.h"
#include "motionslam/io/tum_sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam;
  ImageHeader h;
  std::string why;
  if (!read_image_header(data, size, h, &why)) return 0;
  const std::vector<uint8_t> bytes(data, data + size);
  (void)decode_image(bytes, cv::IMREAD_UNCHANGED, &why, 1024 * 1024);
  if (int64_t(h.width) * h.height > 1024 * 1024) return 0;
  const std::string path =
      fuzz::write(h.format == ImageHeader::Format::Png ? "image.png" : "image.jpg", data, size);
  try {
    (void)read_color_image(path);
  } catch (const Error&) {
  }
  try {
    (void)read_depth_image(path, 5000.0);
  } catch (const Error&) {
  }
  return 0;
}

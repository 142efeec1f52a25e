// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/flow_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"
#include "motionslam/core/file_limits.h"

namespace motionslam {
namespace {
constexpr float kTag = 202021.25f;
constexpr float kUnknownThreshold = 1e9f;
}  // namespace

cv::Mat read_flo(const std::string& path) {
  const uint64_t size = checked_file_size(path, uint64_t(1) << 30, "flow file");
  std::ifstream in(path, std::ios::binary);
  float tag = 0;
  int32_t w = 0, h = 0;
  if (!in.read(reinterpret_cast<char*>(&tag), 4) || !in.read(reinterpret_cast<char*>(&w), 4) ||
      !in.read(reinterpret_cast<char*>(&h), 4))
    throw Error::at(path, 0, "flow file is shorter than its 12-byte header");
  if (tag != kTag) throw Error::at(path, 0, "not a Middlebury .flo file (tag is not PIEH)");
  if (w <= 0 || h <= 0 || w > 100000 || h > 100000)
    throw Error::at(path, 0, cat("implausible flow size ", w, "x", h));
  const uint64_t want = 12 + uint64_t(w) * uint64_t(h) * 8;
  if (size != want)
    throw Error::at(path, 0,
                    cat("flow file has ", size, " bytes; a ", w, "x", h, " field needs ", want,
                        size < want ? " (truncated)" : " (trailing data)"));
  cv::Mat flow(h, w, CV_32FC2);
  for (int r = 0; r < h; ++r)
    if (!in.read(reinterpret_cast<char*>(flow.ptr<float>(r)), static_cast<std::streamsize>(w) * 8))
      throw Error::at(path, 0, "read error in flow data");
  for (int r = 0; r < h; ++r) {
    float* p = flow.ptr<float>(r);
    for (int c = 0; c < 2 * w; c += 2)
      if (!(std::abs(p[c]) < kUnknownThreshold && std::abs(p[c + 1]) < kUnknownThreshold))
        p[c] = p[c + 1] = std::numeric_limits<float>::quiet_NaN();
  }
  return flow;
}

void write_flo(const std::string& path, const cv::Mat& flow) {
  if (flow.type() != CV_32FC2 || flow.empty())
    throw Error::at(path, 0, "flow must be a non-empty CV_32FC2 image");
  std::string out(12 + flow.total() * 8, '\0');
  const int32_t w = flow.cols, h = flow.rows;
  std::memcpy(out.data(), &kTag, 4);
  std::memcpy(out.data() + 4, &w, 4);
  std::memcpy(out.data() + 8, &h, 4);
  char* p = out.data() + 12;
  for (int r = 0; r < h; ++r) {
    const float* row = flow.ptr<float>(r);
    for (int c = 0; c < 2 * w; ++c, p += 4) {
      const float v = std::isfinite(row[c]) ? row[c] : 1e10f;
      std::memcpy(p, &v, 4);
    }
  }
  write_text_atomically(path, out);
}

}  // namespace motionslam

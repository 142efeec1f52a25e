// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/wire_check.h"

#include <cstdint>

namespace motionslam::lcmio {

namespace {
constexpr int64_t kHash = 8;  // fingerprint in front of every message

// A big-endian int32 at `pos`, or false when the buffer ends before it.
bool read_i32(const void* data, int64_t size, int64_t pos, int32_t& out) {
  if (pos < 0 || pos + 4 > size) return false;
  const auto* b = static_cast<const uint8_t*>(data) + pos;
  out = static_cast<int32_t>((uint32_t(b[0]) << 24) | (uint32_t(b[1]) << 16) |
                             (uint32_t(b[2]) << 8) | uint32_t(b[3]));
  return true;
}
}  // namespace

bool wire_plausible(const motionslam_lcm::rgbd_frame_t*, const void* data, int size) {
  // utime, depth_utime, seq (3 x 8), width, height (2 x 4), fx..depth_factor (5 x 8),
  // encodings and flags (4 x 1), repeated_count (4): then color_size.
  int64_t pos = kHash + 24 + 8 + 40 + 4 + 4;
  int32_t color_size = 0, depth_size = 0;
  if (!read_i32(data, size, pos, color_size) || color_size < 0) return false;
  pos += 4 + int64_t(color_size);
  if (!read_i32(data, size, pos, depth_size) || depth_size < 0) return false;
  return pos + 4 + int64_t(depth_size) == size;
}

bool wire_plausible(const motionslam_lcm::map_points_t*, const void* data, int size) {
  int32_t n = 0;
  const int64_t pos = kHash + 16;
  if (!read_i32(data, size, pos, n) || n < 0) return false;
  return pos + 4 + int64_t(n) * 12 == size;
}

namespace {
// The end of the plane_t encoded at `pos` (no fingerprint: nested), or -1 past the buffer.
int64_t plane_end(const void* data, int64_t size, int64_t pos) {
  // normal (12), d (4), label (1), centroid (12), extent (12): then n_inliers.
  constexpr int64_t kFixed = 12 + 4 + 1 + 12 + 12;
  int32_t n_inliers = 0;
  if (!read_i32(data, size, pos + kFixed, n_inliers) || n_inliers < 0) return -1;
  pos += kFixed + 4 + int64_t(n_inliers) * 4;
  return pos > size ? -1 : pos;
}
}  // namespace

bool wire_plausible(const motionslam_lcm::plane_t*, const void* data, int size) {
  return plane_end(data, size, kHash) == size;
}

bool wire_plausible(const motionslam_lcm::planes_t*, const void* data, int size) {
  int64_t pos = kHash + 16 + 4;  // utime, seq, time_ms
  int32_t n_planes = 0;
  if (!read_i32(data, size, pos, n_planes) || n_planes < 0) return false;
  pos += 4;
  for (int32_t i = 0; i < n_planes && pos >= 0; ++i) pos = plane_end(data, size, pos);
  return pos == size;
}

bool wire_plausible(const motionslam_lcm::mobile_objects_t*, const void* data, int size) {
  int32_t n = 0;
  const int64_t pos = kHash + 8;
  if (!read_i32(data, size, pos, n) || n < 0) return false;
  // id (4), position (24), velocity (24), n_points (4), box (8).
  return pos + 4 + int64_t(n) * 64 == size;
}

}  // namespace motionslam::lcmio

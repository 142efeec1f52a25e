// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Point clouds in PLY (the map rgbd_slam writes, the input of segment_planes): vertices with
/// x y z (float or double), optional red green blue (uchar) and an optional integer `label`.
/// Reads ASCII and binary little-endian files; writes binary little-endian, atomically.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace motionslam {

struct PointCloud {
  std::vector<Eigen::Vector3f> xyz;  ///< metres, in the frame of the file (world for maps)
  std::vector<Eigen::Matrix<uint8_t, 3, 1>> rgb;  ///< empty, or one colour per point (R, G, B)
  std::vector<int32_t> label;                     ///< empty, or one label per point

  size_t size() const { return xyz.size(); }
};

/// Reads a PLY file. Throws Error naming the file (and header line) for: not a PLY file, an
/// unsupported format (big endian) or property type, a vertex element without x/y/z, fewer bytes
/// or values than the header announces. NaN/inf coordinates are kept (callers decide).
PointCloud read_ply(const std::string& path);

/// Writes a binary little-endian PLY atomically. `rgb` and `label` are written when non-empty
/// (their size must equal xyz's; Error otherwise).
void write_ply(const std::string& path, const PointCloud& cloud, const std::string& comment = "");

}  // namespace motionslam

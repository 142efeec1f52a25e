// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Dense optical flow in the Middlebury `.flo` format (as RAFT and most flow tools write it):
/// "PIEH" tag (float 202021.25), int32 width, int32 height, then width*height (u, v) float pairs,
/// little endian, row-major. u, v in pixels (from the first image to the second).

#include <string>

#include <opencv2/core.hpp>

namespace motionslam {

/// Reads a .flo file as CV_32FC2. Throws Error naming the file for a wrong tag, an absurd size, a
/// truncated or oversized file. Unknown flow (|u| or |v| >= 1e9, Middlebury's convention) is NaN.
cv::Mat read_flo(const std::string& path);

/// Writes CV_32FC2 flow as .flo, atomically. NaN is written as Middlebury's unknown (1e10).
void write_flo(const std::string& path, const cv::Mat& flow);

}  // namespace motionslam

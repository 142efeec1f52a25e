// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// One RGB-D observation as the library consumes it.

#include <opencv2/core.hpp>

namespace motionslam {

struct RgbdImage {
  double timestamp = 0.0;  ///< seconds (the colour image's timestamp)
  cv::Mat color;           ///< CV_8UC3, BGR channel order
  cv::Mat depth_m;         ///< CV_32FC1, metres along the optical axis, 0 = no reading
};

}  // namespace motionslam

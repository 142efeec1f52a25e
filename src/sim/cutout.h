// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// People cut out of real RGB-D images (internal to sim): the region of a mask, its colour and its
// depth relief about the median depth, ready to be drawn as an upright billboard (renderer.cc).

#include <string>

#include <opencv2/core.hpp>

#include "motionslam/sim/scenario.h"

namespace motionslam::sim::detail {

/// One cut-out in its own metric frame: lateral offset s (m, + right) from its vertical axis and
/// height h (m) above its bottom edge map to the pixel (u_axis + s / m_per_px_x,
/// v_bottom - h / m_per_px_y) of `color` and `relief_m`.
struct Cutout {
  cv::Mat color;     ///< CV_8UC3, the region's bounding box
  cv::Mat relief_m;  ///< CV_32FC1, depth minus the median depth (m, + away); NaN: not part of it
  double m_per_px_x = 0, m_per_px_y = 0;  ///< metres per pixel at the median depth
  double u_axis = 0;                      ///< column (continuous) of the vertical axis
  double v_bottom = 0;                    ///< row (continuous) of the bottom edge
  double left_m = 0, right_m = 0;         ///< lateral extent left (<= 0) and right of the axis
  double height_m = 0;                    ///< top edge above the bottom edge
  double max_relief_m = 0;                ///< largest |relief|
  int pixels = 0;                         ///< pixels that are part of it
};

/// Reads and cuts out `spec` (region `component` of the mask pixels equal to mask_value; pixels
/// whose depth is farther than max_relief_m from the region's median are background; pixels
/// without depth take the relief of the nearest pixel with depth, and are background when that
/// one is). Throws Error naming the file and the key `key` (e.g. "objects[0].cutout").
Cutout load_cutout(const CutoutSpec& spec, const std::string& key);

}  // namespace motionslam::sim::detail

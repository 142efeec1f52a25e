// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// rgbd_slam's plane shading of the --viz overlays.
#include <opencv2/core.hpp>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"
#include "motionslam/plane/map_planes.h"

namespace motionslam {

/// `bgr` with every plane of `planes` shaded in its label's colour (plane_label_rgb): the convex
/// hull of its inliers that lie in front of the camera at pose T_wc (camera to world), blended
/// with weight `alpha`. Occlusion is ignored (a plane behind a wall shades through it).
cv::Mat shade_planes(const cv::Mat& bgr, const MapPlanes& planes, const PinholeRgbd& camera,
                     const SE3& T_wc, double alpha = 0.35);

}  // namespace motionslam

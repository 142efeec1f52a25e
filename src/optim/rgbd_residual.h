// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The RGB-D reprojection measurement shared by pose-only optimisation and bundle adjustment:
// (u, v) and, where the keypoint has depth, the virtual right coordinate u_r = u - bf / z; each
// residual is weight * (projection - measurement), weight = 1 / sigma of the keypoint's pyramid
// level. A point behind the camera gets a large constant residual (no gradient).
#pragma once

#include <cmath>

#include "motionslam/core/camera.h"

namespace motionslam::optim_detail {

struct RgbdMeasurement {
  double u = 0, v = 0;
  double u_right = -1;  // < 0: no depth, two residuals
  double weight = 1;    // 1 / sigma
  double fx = 0, fy = 0, cx = 0, cy = 0, bf = 0;

  RgbdMeasurement(double u_px, double v_px, double ur, double inv_sigma2, const PinholeRgbd& c);

  bool stereo() const { return u_right >= 0; }
};

inline RgbdMeasurement::RgbdMeasurement(double u_px, double v_px, double ur, double inv_sigma2,
                                        const PinholeRgbd& c)
    : u(u_px),
      v(v_px),
      u_right(ur),
      weight(std::sqrt(inv_sigma2)),
      fx(c.fx),
      fy(c.fy),
      cx(c.cx),
      cy(c.cy),
      bf(c.bf) {}

}  // namespace motionslam::optim_detail

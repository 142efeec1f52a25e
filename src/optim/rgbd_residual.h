// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The RGB-D reprojection residual shared by pose-only optimisation and bundle adjustment:
// (u, v) and, where the keypoint has depth, the virtual right coordinate u_r = u - bf / z,
// whitened by 1 / sigma of the keypoint's pyramid level.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motionslam/core/camera.h"

namespace motionslam::optim_detail {

struct RgbdMeasurement {
  double u = 0, v = 0;
  double u_right = -1;  // < 0: no depth, two residuals
  double weight = 1;    // 1 / sigma
  double fx = 0, fy = 0, cx = 0, cy = 0, bf = 0;

  RgbdMeasurement(double u_px, double v_px, double ur, double inv_sigma2, const PinholeRgbd& c);

  /// r = weight * (projection - measurement) of world point p under T_cw = (q, t) (quaternion
  /// x y z w, translation); 2 or 3 entries. A point behind the camera gets a large constant
  /// residual (no gradient).
  template <typename T>
  void residual(const T* q_raw, const T* t_raw, const T* p_raw, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_raw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(t_raw), p(p_raw);
    const Eigen::Matrix<T, 3, 1> pc = q * p + t;
    if (pc.z() <= T(1e-6)) {
      r[0] = r[1] = T(1e3);
      if (u_right >= 0) r[2] = T(1e3);
      return;
    }
    const T iz = T(1) / pc.z();
    const T up = T(fx) * pc.x() * iz + T(cx);
    r[0] = T(weight) * (up - T(u));
    r[1] = T(weight) * (T(fy) * pc.y() * iz + T(cy) - T(v));
    if (u_right >= 0) r[2] = T(weight) * (up - T(bf) * iz - T(u_right));
  }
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

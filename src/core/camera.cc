// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/camera.h"

#include <cmath>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"

namespace motionslam {

PinholeRgbd PinholeRgbd::from_settings(const Settings& s) {
  PinholeRgbd c;
  c.fx = s.get_real("Camera.fx");
  c.fy = s.get_real("Camera.fy");
  c.cx = s.get_real("Camera.cx");
  c.cy = s.get_real("Camera.cy");
  c.k1 = s.get_real("Camera.k1");
  c.k2 = s.get_real("Camera.k2");
  c.p1 = s.get_real("Camera.p1");
  c.p2 = s.get_real("Camera.p2");
  c.k3 = s.get_real("Camera.k3");
  c.width = s.get_int("Camera.width");
  c.height = s.get_int("Camera.height");
  c.fps = s.get_real("Camera.fps");
  c.bf = s.get_real("Camera.bf");
  c.rgb = s.get_int("Camera.RGB") != 0;
  c.th_depth_m = s.get_real("ThDepth") * c.bf / c.fx;
  c.depth_factor = s.get_real("DepthMapFactor");
  c.max_depth_m = s.get_real("Camera.MaxDepthM");
  try {
    c.validate();
  } catch (const Error& e) {
    throw Error::at(s.source(), 0, e.what());
  }
  return c;
}

void PinholeRgbd::validate() const {
  auto positive = [](double v, const char* what) {
    if (!(std::isfinite(v) && v > 0)) throw Error(cat(what, " must be > 0, got ", v));
  };
  positive(fx, "Camera.fx");
  positive(fy, "Camera.fy");
  positive(bf, "Camera.bf");
  positive(fps, "Camera.fps");
  positive(depth_factor, "DepthMapFactor");
  positive(th_depth_m, "ThDepth");
  positive(max_depth_m, "Camera.MaxDepthM");
  if (width <= 0 || height <= 0) throw Error(cat("Camera.width/height must be > 0"));
  if (!(cx >= 0 && cx <= width))
    throw Error(cat("Camera.cx ", cx, " is outside [0, width=", width, "]"));
  if (!(cy >= 0 && cy <= height))
    throw Error(cat("Camera.cy ", cy, " is outside [0, height=", height, "]"));
  for (double d : {k1, k2, p1, p2, k3})
    if (!std::isfinite(d)) throw Error("distortion coefficients must be finite");
}

cv::Mat PinholeRgbd::K() const {
  return (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1);
}

cv::Mat PinholeRgbd::dist_coeffs() const {
  return (cv::Mat_<double>(1, 5) << k1, k2, p1, p2, k3);
}

}  // namespace motionslam

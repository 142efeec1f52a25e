// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/camera.h"

#include <gtest/gtest.h>

#include "motionslam/core/error.h"

namespace motionslam {
namespace {

PinholeRgbd make_camera() {
  PinholeRgbd c;
  c.fx = 525, c.fy = 520, c.cx = 319.5, c.cy = 239.5, c.bf = 40, c.th_depth_m = 3,
  c.depth_factor = 5000;
  return c;
}

TEST(PinholeRgbd, ProjectUnprojectRoundTrip) {
  const PinholeRgbd c = make_camera();
  const Eigen::Vector3d p(0.3, -0.2, 2.5);
  const Eigen::Vector2d uv = c.project(p);
  EXPECT_NEAR(uv.x(), 525 * 0.3 / 2.5 + 319.5, 1e-12);
  const Eigen::Vector3d back = c.unproject(uv.x(), uv.y(), 2.5);
  EXPECT_LT((back - p).norm(), 1e-12);
  EXPECT_NEAR(c.baseline_m(), 40.0 / 525.0, 1e-15);
  EXPECT_FALSE(c.has_distortion());
  EXPECT_EQ(c.K().at<double>(1, 1), 520);
  EXPECT_EQ(c.dist_coeffs().cols, 5);
}

TEST(PinholeRgbd, ValidateRejectsNonsense) {
  PinholeRgbd c = make_camera();
  EXPECT_NO_THROW(c.validate());
  c.fx = 0;
  EXPECT_THROW(c.validate(), Error);
  c = make_camera();
  c.cx = 700;
  EXPECT_THROW(c.validate(), Error);
  c = make_camera();
  c.depth_factor = -1;
  EXPECT_THROW(c.validate(), Error);
  c = make_camera();
  c.k2 = std::nan("");
  EXPECT_THROW(c.validate(), Error);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "plane_viz.h"

#include <vector>

#include <opencv2/imgproc.hpp>

namespace motionslam {

cv::Mat shade_planes(const cv::Mat& bgr, const MapPlanes& planes, const PinholeRgbd& camera,
                     const SE3& T_wc, double alpha) {
  cv::Mat base;
  if (bgr.channels() == 1)
    cv::cvtColor(bgr, base, cv::COLOR_GRAY2BGR);
  else
    base = bgr.clone();
  cv::Mat layer = base.clone();
  const SE3 T_cw = T_wc.inverse();
  const float w = static_cast<float>(base.cols), h = static_cast<float>(base.rows);
  bool any = false;
  std::vector<cv::Point2f> px;
  std::vector<cv::Point2f> hull;
  // Smallest planes last, so that a table top stays visible on the floor behind it.
  for (const MapPlane& p : planes.planes) {
    px.clear();
    for (const Eigen::Vector3f& x : p.xyz) {
      const Vec3 c = T_cw * x.cast<double>();
      if (c.z() < 0.1) continue;
      const Eigen::Vector2d uv = camera.project(c);
      // Keep points a little outside the image too: the hull then reaches the border.
      if (uv.x() < -w || uv.x() > 2 * w || uv.y() < -h || uv.y() > 2 * h) continue;
      px.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    if (px.size() < 3) continue;
    cv::convexHull(px, hull);
    std::vector<cv::Point> poly;
    poly.reserve(hull.size());
    for (const auto& q : hull) poly.emplace_back(cvRound(q.x), cvRound(q.y));
    const Eigen::Matrix<uint8_t, 3, 1> rgb = plane_label_rgb(p.label);
    cv::fillConvexPoly(layer, poly, cv::Scalar(rgb[2], rgb[1], rgb[0]), cv::LINE_AA);
    any = true;
  }
  if (!any) return base;
  cv::Mat out;
  cv::addWeighted(layer, alpha, base, 1.0 - alpha, 0.0, out);
  return out;
}

}  // namespace motionslam

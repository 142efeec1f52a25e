// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Where a map point falls in an image for a projection search: the one test that tracking's
/// local map and motion model, the loop closer's two searches and the mapper's fusion share
/// (in front of the camera, inside the image's undistorted bounds, within the point's
/// scale-invariance distance range, seen within an angle of its mean viewing direction). The
/// predicted pyramid level is left to the caller (MapPoint::predict_level or
/// MapPointView::predict_level with the returned distance).

#include <Eigen/Core>
#include <limits>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"

namespace motionslam {

/// A map point seen from a camera.
struct PointInView {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  ///< level-0 undistorted pixel
  Vec3 p_c = Vec3::Zero();                       ///< the point in the camera frame (m)
  double distance = 0;  ///< from the camera centre (m), = |p_c|, for the level prediction
  double view_cos = 1;  ///< cosine of the angle between the camera->point ray and the point's
                        ///< mean viewing direction (1 when no direction was given)
};

/// What a search asks of the point besides lying in front of the camera and inside the image.
struct ViewLimits {
  double min_distance = 0;  ///< the point's scale-invariance range (m; MapPoint::min_distance)
  double max_distance = std::numeric_limits<double>::infinity();
  const Vec3* normal = nullptr;  ///< mean viewing direction (world, unit); null: no angle test
  double min_view_cos = 0.5;     ///< with `normal`: the ray within acos(this) of it (0.5: 60 deg)
};

/// Projects the world point `p_w` into `image` (a Frame or KeyFrame: in_image(u, v)) at pose
/// `T_cw` (world to camera), whose centre is `center_w` (= T_cw.inverse().translation(), passed
/// in because a search projects many points from one pose). False when the point is behind the
/// camera, outside the image, outside [min_distance, max_distance] or seen at a wider angle than
/// the limits allow; `out` is then unspecified.
template <class Image>
bool project_for_search(const Image& image, const PinholeRgbd& cam, const SE3& T_cw,
                        const Vec3& center_w, const Vec3& p_w, const ViewLimits& limits,
                        PointInView& out) {
  out.p_c = T_cw * p_w;
  if (out.p_c.z() <= 0) return false;
  out.uv = cam.project(out.p_c);
  if (!image.in_image(static_cast<float>(out.uv.x()), static_cast<float>(out.uv.y()))) return false;
  const Vec3 ray = p_w - center_w;
  out.distance = ray.norm();
  if (out.distance < limits.min_distance || out.distance > limits.max_distance) return false;
  if (limits.normal) {
    out.view_cos = ray.dot(*limits.normal) / out.distance;
    if (out.view_cos < limits.min_view_cos) return false;
  }
  return true;
}

}  // namespace motionslam

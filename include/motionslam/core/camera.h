// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The RGB-D pinhole camera: intrinsics, distortion (OpenCV's k1 k2 p1 p2 k3 model), the
/// virtual-stereo baseline bf and the depth conventions of ORB-SLAM2. Camera frame: x right,
/// y down, z forward (optical axis), metres.

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace motionslam {

class Settings;

struct PinholeRgbd {
  double fx = 0, fy = 0, cx = 0, cy = 0;          ///< pixels
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  ///< distortion (OpenCV order)
  int width = 640, height = 480;                  ///< pixels
  double fps = 30;                                ///< frames per second
  double bf = 0;          ///< baseline (m) times fx: virtual right coordinate u_r = u - bf / z
  double th_depth_m = 0;  ///< close/far threshold in metres (ThDepth * bf / fx)
  /// Depth readings beyond this (m) are no readings (Camera.MaxDepthM): a Kinect-class sensor's
  /// noise there exceeds decimetres, and a raw "no reading" code scaled by DepthMapFactor
  /// (65535 / 1000 = 65.5 m) is no point.
  double max_depth_m = 20;
  double depth_factor = 1;  ///< raw depth units per metre (DepthMapFactor)
  /// Camera.RGB: channel order of colour handed over through the API (converted to BGR where it
  /// enters); an RgbdImage is always BGR, whatever this says.
  bool rgb = true;

  /// From Camera.*, ThDepth and DepthMapFactor; validated.
  static PinholeRgbd from_settings(const Settings& s);
  /// Throws Error when a value makes no sense (non-positive focal length, size, bf, ...).
  void validate() const;

  /// Stereo baseline in metres (bf / fx).
  double baseline_m() const { return bf / fx; }
  bool has_distortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
  /// Pixel of a camera-frame point (no distortion applied); z must be > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_c) const {
    return {fx * p_c.x() / p_c.z() + cx, fy * p_c.y() / p_c.z() + cy};
  }
  /// Camera-frame point of an undistorted pixel at depth z (m).
  Eigen::Vector3d unproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  /// 3x3 intrinsic matrix, CV_64F.
  cv::Mat K() const;
  /// Distortion coefficients k1 k2 p1 p2 k3, CV_64F 1x5.
  cv::Mat dist_coeffs() const;
};

}  // namespace motionslam

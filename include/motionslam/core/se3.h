// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Rigid transforms. A transform is named by its frames: `T_wc` maps points from the camera frame
/// to the world frame (p_w = T_wc * p_c). Translations are in metres, angles in radians.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motionslam {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

/// Skew-symmetric matrix [v]x, so that skew(a) * b == a.cross(b).
Mat3 skew(const Vec3& v);
/// Rotation matrix of the rotation vector phi (axis * angle, rad).
Mat3 so3_exp(const Vec3& phi);
/// Rotation vector (axis * angle, rad, angle in [0, pi]) of a rotation matrix.
Vec3 so3_log(const Mat3& R);

/// A rigid transform in SE(3): unit quaternion + translation (m).
class SE3 {
 public:
  SE3() : q_(Eigen::Quaterniond::Identity()), t_(Vec3::Zero()) {}
  /// From a rotation (normalised here) and a translation.
  SE3(const Eigen::Quaterniond& q, const Vec3& t);
  /// From a rotation matrix (re-orthonormalised through the quaternion) and a translation.
  SE3(const Mat3& R, const Vec3& t);
  /// From a 4x4 homogeneous matrix; the rotation block is projected to the nearest rotation
  /// (polar decomposition) and the last row is ignored.
  static SE3 from_matrix(const Mat4& T);
  /// Exponential map of the twist xi = [rho (translation part, m); phi (rotation vector, rad)].
  static SE3 exp(const Vec6& xi);
  /// Inverse of exp(): [rho; phi].
  Vec6 log() const;

  SE3 inverse() const;
  SE3 operator*(const SE3& other) const;
  /// Applies the transform to a point.
  Vec3 operator*(const Vec3& p) const { return q_ * p + t_; }

  const Eigen::Quaterniond& rotation() const { return q_; }
  Mat3 rotation_matrix() const { return q_.toRotationMatrix(); }
  const Vec3& translation() const { return t_; }
  Mat4 matrix() const;
  /// Rotation angle in radians, in [0, pi].
  double angle() const;
  /// True when every coefficient is finite.
  bool is_finite() const;

 private:
  Eigen::Quaterniond q_;
  Vec3 t_;
};

}  // namespace motionslam

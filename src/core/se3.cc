// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/se3.h"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

namespace motionslam {

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Mat3 so3_exp(const Vec3& phi) {
  const double theta = phi.norm();
  if (theta < 1e-12) return Mat3::Identity() + skew(phi);
  return Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
}

Vec3 so3_log(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double sin_half = q.vec().norm();
  if (sin_half < 1e-12) return 2.0 * q.vec();  // first order; exact enough near identity
  const double theta = 2.0 * std::atan2(sin_half, q.w());
  return q.vec() * (theta / sin_half);
}

namespace {
// Normalises unless already unit to within rounding, so that a unit quaternion passes through
// bit-exactly (trajectory files read back to the very same poses).
Eigen::Quaterniond unit(const Eigen::Quaterniond& q) {
  const double n2 = q.squaredNorm();
  return std::abs(n2 - 1.0) <= 4.0 * std::numeric_limits<double>::epsilon() ? q : q.normalized();
}
}  // namespace

SE3::SE3(const Eigen::Quaterniond& q, const Vec3& t) : q_(unit(q)), t_(t) {}

SE3::SE3(const Mat3& R, const Vec3& t) : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}

SE3 SE3::from_matrix(const Mat4& T) {
  // Nearest rotation (polar decomposition), so that scaled or slightly skewed input is repaired.
  Eigen::JacobiSVD<Mat3> svd(T.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  return SE3(Mat3(svd.matrixU() * D * svd.matrixV().transpose()), Vec3(T.topRightCorner<3, 1>()));
}

namespace {
// Left Jacobian of SO(3) and its inverse, which couple translation and rotation in exp/log.
Mat3 left_jacobian(const Vec3& phi) {
  const double theta = phi.norm();
  const Mat3 W = skew(phi);
  if (theta < 1e-8) return Mat3::Identity() + 0.5 * W;
  const double t2 = theta * theta;
  return Mat3::Identity() + (1.0 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Mat3 left_jacobian_inverse(const Vec3& phi) {
  const double theta = phi.norm();
  const Mat3 W = skew(phi);
  if (theta < 1e-8) return Mat3::Identity() - 0.5 * W;
  const double half = 0.5 * theta;
  const double cot_term = (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Mat3::Identity() - 0.5 * W + cot_term * W * W;
}
}  // namespace

SE3 SE3::exp(const Vec6& xi) {
  const Vec3 rho = xi.head<3>();
  const Vec3 phi = xi.tail<3>();
  return SE3(so3_exp(phi), left_jacobian(phi) * rho);
}

Vec6 SE3::log() const {
  const Vec3 phi = so3_log(rotation_matrix());
  Vec6 xi;
  xi.head<3>() = left_jacobian_inverse(phi) * t_;
  xi.tail<3>() = phi;
  return xi;
}

SE3 SE3::inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return SE3(qi, -(qi * t_));
}

SE3 SE3::operator*(const SE3& other) const {
  return SE3(q_ * other.q_, q_ * other.t_ + t_);
}

Mat4 SE3::matrix() const {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = rotation_matrix();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

double SE3::angle() const {
  return 2.0 * std::atan2(q_.vec().norm(), std::abs(q_.w()));
}

bool SE3::is_finite() const {
  return q_.coeffs().allFinite() && t_.allFinite();
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/pose_optimizer.h"

#include <ceres/tiny_solver.h>

#include <cmath>
#include <limits>

#include "motionslam/core/error.h"
#include "rgbd_residual.h"

namespace motionslam {
namespace {

// The pose of a round is T(delta) = (so3_exp(phi) R0, so3_exp(phi) t0 + rho) for a 6-vector
// delta = [rho; phi] around the round's start T0 = (R0, t0): a plain Euclidean parameter vector,
// so the solver needs no manifold.
SE3 apply_delta(const SE3& T0, const double* delta) {
  const Eigen::Map<const Vec3> rho(delta), phi(delta + 3);
  const Eigen::Quaterniond dq(so3_exp(phi));
  return SE3((dq * T0.rotation()).normalized(), dq * T0.translation() + rho);
}

// The residuals of one round for ceres::TinySolver, Ceres' dense Levenberg-Marquardt for small
// problems (the general Ceres problem costs more in per-solve setup than this 6-parameter solve
// does): three rows per observation (the third is zero without depth), analytic Jacobian with
// respect to the round's delta, column-major as TinySolver wants it. With `robust`, each
// observation's rows are scaled so that their squared norm is Huber's rho(s) of its whitened
// squared error s (threshold a^2 = the chi-square value), with the exact Jacobian of that
// scaling: the same objective as ceres::HuberLoss.
class PoseRoundResiduals {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 6 };

  PoseRoundResiduals(std::vector<Vec3> points, std::vector<optim_detail::RgbdMeasurement> meas,
                     std::vector<double> huber_a, bool robust, const SE3& T0)
      : p_(std::move(points)),
        m_(std::move(meas)),
        a_(std::move(huber_a)),
        robust_(robust),
        T0_(T0) {}
  int NumResiduals() const { return 3 * static_cast<int>(p_.size()); }

  bool operator()(const double* params, double* r, double* jac) const {
    const int n_res = NumResiduals();
    const SE3 T = apply_delta(T0_, params);
    const Mat3 R = T.rotation_matrix();
    const Vec3& t = T.translation();
    // p_c = exp(phi) q + rho with q = R0 p + t0: d p_c / d rho = I and
    // d p_c / d phi = -[exp(phi) q]x J_l(phi) = -[p_c - rho]x J_l(phi), J_l the left Jacobian
    // of SO(3); exact for every delta, so Levenberg-Marquardt converges as fast as it can.
    const Eigen::Map<const Vec3> rho(params), phi(params + 3);
    const double th = phi.norm();
    const Mat3 W = skew(phi);
    const Mat3 Jl = th < 1e-8 ? Mat3(Mat3::Identity() + 0.5 * W)
                              : Mat3(Mat3::Identity() + (1 - std::cos(th)) / (th * th) * W +
                                     (th - std::sin(th)) / (th * th * th) * W * W);
    const bool want_j = jac != nullptr;
    // Rows 3i..3i+2 of the column-major n_res x 6 Jacobian.
    auto store_jacobian = [&](size_t i, const Eigen::Matrix<double, 3, 6>& J) {
      for (int c = 0; c < 6; ++c)
        for (int k = 0; k < 3; ++k) jac[c * n_res + 3 * static_cast<int>(i) + k] = J(k, c);
    };
    for (size_t i = 0; i < p_.size(); ++i) {
      const optim_detail::RgbdMeasurement& m = m_[i];
      double* ri = r + 3 * i;
      const Vec3 pc = R * p_[i] + t;
      if (pc.z() <= 1e-6) {  // behind the camera: a large constant residual, no gradient
        ri[0] = ri[1] = 1e3;
        ri[2] = m.stereo() ? 1e3 : 0.0;
        if (want_j) store_jacobian(i, Eigen::Matrix<double, 3, 6>::Zero());
        continue;
      }
      const double iz = 1.0 / pc.z(), iz2 = iz * iz;
      const double u = m.fx * pc.x() * iz + m.cx;
      Eigen::Vector3d e(m.weight * (u - m.u), m.weight * (m.fy * pc.y() * iz + m.cy - m.v),
                        m.stereo() ? m.weight * (u - m.bf * iz - m.u_right) : 0.0);
      Eigen::Matrix<double, 3, 6> J;
      if (want_j) {
        // Weighted derivative of (u, v, u_r) by p_c; then J = [D | D A] with A = -[p_c - rho]x Jl.
        const double w = m.weight;
        Mat3 D;
        D << w * m.fx * iz, 0, -w * m.fx * pc.x() * iz2, 0, w * m.fy * iz, -w * m.fy * pc.y() * iz2,
            w * m.fx * iz, 0, w * (-m.fx * pc.x() * iz2 + m.bf * iz2);
        if (!m.stereo()) D.row(2).setZero();
        const Vec3 q = pc - rho;
        Mat3 negskew;
        negskew << 0, q.z(), -q.y(), -q.z(), 0, q.x(), q.y(), -q.x(), 0;
        J.leftCols<3>() = D;
        J.rightCols<3>().noalias() = D * (negskew * Jl);
      }
      const double s = e.squaredNorm(), a = a_[i];
      if (robust_ && s > a * a) {
        // rows g(s) e with g = sqrt(rho(s) / s), rho(s) = 2 a sqrt(s) - a^2.
        const double sq = std::sqrt(s);
        const double g = std::sqrt((2 * a * sq - a * a) / s);
        if (want_j) {
          // d g / d s = (a^2 - a sqrt(s)) / (s^2 g); d(g e) = g J + e (dg/ds) 2 e^T J.
          const double dg = (a * a - a * sq) / (s * s * g);
          J = g * J + (2 * dg) * e * (e.transpose() * J);
        }
        e *= g;
      }
      ri[0] = e[0], ri[1] = e[1], ri[2] = e[2];
      if (want_j) store_jacobian(i, J);
    }
    return true;
  }

 private:
  std::vector<Vec3> p_;
  std::vector<optim_detail::RgbdMeasurement> m_;
  std::vector<double> a_;
  bool robust_;
  SE3 T0_;
};

}  // namespace

void PoseOptimizerOptions::validate() const {
  if (rounds < 1 || iterations_per_round < 1)
    throw Error("pose optimisation needs >= 1 round and iteration");
  if (!(chi2_mono > 0 && chi2_stereo > 0)) throw Error("chi-square thresholds must be > 0");
  if (min_inliers < 1) throw Error("min_inliers must be >= 1");
}

double observation_chi2(const SE3& T_cw, const PoseObservation& o, const PinholeRgbd& cam) {
  const Vec3 pc = T_cw * o.p_w;
  if (pc.z() <= 1e-6) return std::numeric_limits<double>::infinity();
  const double u = cam.fx * pc.x() / pc.z() + cam.cx, v = cam.fy * pc.y() / pc.z() + cam.cy;
  double e2 = (u - o.uv.x()) * (u - o.uv.x()) + (v - o.uv.y()) * (v - o.uv.y());
  if (o.u_right >= 0) {
    const double ur = u - cam.bf / pc.z();
    e2 += (ur - o.u_right) * (ur - o.u_right);
  }
  return e2 * o.inv_sigma2;
}

PoseOptimizationResult optimize_pose(const SE3& T_cw_init, const std::vector<PoseObservation>& obs,
                                     const PinholeRgbd& cam, const PoseOptimizerOptions& opt) {
  opt.validate();
  PoseOptimizationResult res;
  res.T_cw = T_cw_init;
  res.inlier.assign(obs.size(), 1);
  res.chi2.assign(obs.size(), 0.0);
  if (!T_cw_init.is_finite()) throw Error("pose optimisation: the initial pose is not finite");

  SE3 T_cw = T_cw_init;
  auto threshold = [&](const PoseObservation& o) {
    return o.u_right >= 0 ? opt.chi2_stereo : opt.chi2_mono;
  };

  for (int round = 0; round < opt.rounds; ++round) {
    int n_in = 0;
    for (uint8_t f : res.inlier) n_in += f;
    if (n_in < opt.min_inliers) break;
    std::vector<Vec3> pts;
    std::vector<optim_detail::RgbdMeasurement> meas;
    std::vector<double> huber_a;
    for (size_t i = 0; i < obs.size(); ++i) {
      if (!res.inlier[i]) continue;
      const PoseObservation& o = obs[i];
      pts.push_back(o.p_w);
      meas.emplace_back(o.uv.x(), o.uv.y(), o.u_right, o.inv_sigma2, cam);
      huber_a.push_back(std::sqrt(threshold(o)));
    }
    const PoseRoundResiduals f(std::move(pts), std::move(meas), std::move(huber_a),
                               round < opt.robust_rounds, T_cw);
    ceres::TinySolver<PoseRoundResiduals> solver;
    solver.options.max_num_iterations = opt.iterations_per_round;
    Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();  // around T_cw
    solver.Solve(f, &delta);
    res.converged = true;
    if (delta.allFinite()) T_cw = apply_delta(T_cw, delta.data());
    const SE3& T = T_cw;
    // Re-classify every observation, the current outliers too: they may come back.
    for (size_t i = 0; i < obs.size(); ++i) {
      res.chi2[i] = observation_chi2(T, obs[i], cam);
      res.inlier[i] = res.chi2[i] <= threshold(obs[i]) ? 1 : 0;
    }
  }
  if (res.converged) {
    res.T_cw = T_cw;
  } else {
    for (size_t i = 0; i < obs.size(); ++i) res.chi2[i] = observation_chi2(res.T_cw, obs[i], cam);
  }
  res.n_inliers = 0;
  for (uint8_t f : res.inlier) res.n_inliers += f;
  return res;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/pose_optimizer.h"

#include <ceres/ceres.h>

#include <cmath>
#include <limits>

#include "motionslam/core/error.h"
#include "rgbd_residual.h"

namespace motionslam {
namespace {

// The pose T_cw as one block [qx qy qz qw tx ty tz], updated on the left:
// Plus(x, [rho; phi]) = (so3_exp(phi) R, so3_exp(phi) t + rho). PlusJacobian is [I6; 0], so the
// cost function reports its Jacobian directly in the 6-dim tangent space (columns 0-5).
class LeftSe3Manifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(x);
    const Eigen::Map<const Vec3> t(x + 4), rho(delta), phi(delta + 3);
    const Eigen::Quaterniond dq(so3_exp(phi));
    Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta);
    Eigen::Map<Vec3> t_out(x_plus_delta + 4);
    q_out = (dq * q).normalized();
    t_out = dq * t + rho;
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    J.topRows<6>().setIdentity();
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
    const Eigen::Map<const Vec3> ty(y + 4), tx(x + 4);
    const Eigen::Quaterniond dq = qy * qx.conjugate();
    Eigen::Map<Vec3> rho(y_minus_x), phi(y_minus_x + 3);
    phi = so3_log(dq.toRotationMatrix());
    rho = ty - dq * tx;
    return true;
  }
  bool MinusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    J.leftCols<6>().setIdentity();
    return true;
  }
};

// All observations of a round in one residual block (three rows each; the third is zero without
// depth), analytic Jacobian in the tangent space of LeftSe3Manifold (d p_c / d rho = I,
// d p_c / d phi = -[p_c]x). One block instead of hundreds keeps Ceres' per-block overhead out of
// the tracker's budget. With `robust`, each observation's rows are scaled so that their squared
// norm is Huber's rho(s) of its whitened squared error s (threshold a^2 = the chi-square value),
// with the exact Jacobian of that scaling: the same objective as ceres::HuberLoss.
class PoseBatchResidual : public ceres::CostFunction {
 public:
  PoseBatchResidual(std::vector<Vec3> points, std::vector<optim_detail::RgbdMeasurement> meas,
                    std::vector<double> huber_a, bool robust)
      : p_(std::move(points)), m_(std::move(meas)), a_(std::move(huber_a)), robust_(robust) {
    set_num_residuals(3 * static_cast<int>(p_.size()));
    mutable_parameter_block_sizes()->push_back(7);
  }

  bool Evaluate(double const* const* params, double* r, double** jac) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(params[0]);
    const Eigen::Map<const Vec3> t(params[0] + 4);
    const Mat3 R = q.toRotationMatrix();
    const bool want_j = jac && jac[0];
    for (size_t i = 0; i < p_.size(); ++i) {
      const optim_detail::RgbdMeasurement& m = m_[i];
      double* ri = r + 3 * i;
      double* ji = want_j ? jac[0] + 21 * i : nullptr;  // 3 rows x 7 columns, row-major
      const Vec3 pc = R * p_[i] + t;
      if (pc.z() <= 1e-6) {  // behind the camera: a large constant residual, no gradient
        ri[0] = ri[1] = 1e3;
        ri[2] = m.stereo() ? 1e3 : 0.0;
        if (ji) std::fill(ji, ji + 21, 0.0);
        continue;
      }
      const double iz = 1.0 / pc.z(), iz2 = iz * iz;
      const double u = m.fx * pc.x() * iz + m.cx;
      Eigen::Vector3d e(m.weight * (u - m.u), m.weight * (m.fy * pc.y() * iz + m.cy - m.v),
                        m.stereo() ? m.weight * (u - m.bf * iz - m.u_right) : 0.0);
      Eigen::Matrix<double, 3, 6> J;
      if (ji) {
        Eigen::Matrix3d dproj;  // rows u, v, u_r; columns x, y, z of p_c
        dproj << m.fx * iz, 0, -m.fx * pc.x() * iz2, 0, m.fy * iz, -m.fy * pc.y() * iz2, m.fx * iz,
            0, -m.fx * pc.x() * iz2 + m.bf * iz2;
        if (!m.stereo()) dproj.row(2).setZero();
        Eigen::Matrix<double, 3, 6> dpc;
        dpc.leftCols<3>().setIdentity();
        dpc.rightCols<3>() = -skew(pc);
        J = m.weight * dproj * dpc;
      }
      const double s = e.squaredNorm(), a = a_[i];
      if (robust_ && s > a * a) {
        // rows g(s) e with g = sqrt(rho(s) / s), rho(s) = 2 a sqrt(s) - a^2.
        const double sq = std::sqrt(s);
        const double g = std::sqrt((2 * a * sq - a * a) / s);
        if (ji) {
          // d g / d s = (a^2 - a sqrt(s)) / (s^2 g); d(g e) = g J + e (dg/ds) 2 e^T J.
          const double dg = (a * a - a * sq) / (s * s * g);
          J = g * J + (2 * dg) * e * (e.transpose() * J);
        }
        e *= g;
      }
      ri[0] = e[0], ri[1] = e[1], ri[2] = e[2];
      if (ji) {
        Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> out(ji);
        out.leftCols<6>() = J;
        out.col(6).setZero();
      }
    }
    return true;
  }

 private:
  std::vector<Vec3> p_;
  std::vector<optim_detail::RgbdMeasurement> m_;
  std::vector<double> a_;
  bool robust_;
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

  Eigen::Matrix<double, 7, 1> x;  // [qx qy qz qw tx ty tz] of T_cw
  x.head<4>() = T_cw_init.rotation().coeffs();
  x.tail<3>() = T_cw_init.translation();
  auto pose_of = [&] { return SE3(Eigen::Quaterniond(x[3], x[0], x[1], x[2]), x.tail<3>()); };
  auto threshold = [&](const PoseObservation& o) {
    return o.u_right >= 0 ? opt.chi2_stereo : opt.chi2_mono;
  };

  for (int round = 0; round < opt.rounds; ++round) {
    int n_in = 0;
    for (uint8_t f : res.inlier) n_in += f;
    if (n_in < opt.min_inliers) break;
    ceres::Problem::Options popt;
    popt.manifold_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(popt);
    problem.AddParameterBlock(x.data(), 7, new LeftSe3Manifold);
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
    problem.AddResidualBlock(new PoseBatchResidual(std::move(pts), std::move(meas),
                                                   std::move(huber_a), round < opt.robust_rounds),
                             nullptr, x.data());
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    so.max_num_iterations = opt.iterations_per_round;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.converged = true;
    const SE3 T = pose_of();
    // Re-classify every observation, the current outliers too: they may come back.
    for (size_t i = 0; i < obs.size(); ++i) {
      res.chi2[i] = observation_chi2(T, obs[i], cam);
      res.inlier[i] = res.chi2[i] <= threshold(obs[i]) ? 1 : 0;
    }
  }
  if (res.converged) {
    res.T_cw = pose_of();
  } else {
    for (size_t i = 0; i < obs.size(); ++i) res.chi2[i] = observation_chi2(res.T_cw, obs[i], cam);
  }
  res.n_inliers = 0;
  for (uint8_t f : res.inlier) res.n_inliers += f;
  return res;
}

}  // namespace motionslam

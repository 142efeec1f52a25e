// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/bundle_adjuster.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "motionslam/core/error.h"
#include "rgbd_residual.h"

namespace motionslam {
namespace {

// A pose is one parameter block of 7 numbers, T_cw as quaternion (x y z w) and translation, on
// a 6-dimensional manifold: Plus(x, delta) = (exp(phi) R, exp(phi) t + rho) for delta = [rho;
// phi], the left perturbation the pose optimiser uses too. The residual below gives its Jacobian
// with respect to delta at delta = 0 directly (in the first six of the seven ambient columns),
// and PlusJacobian is [I6; 0], so that Ceres' product of the two is that exact tangent Jacobian:
// no automatic differentiation, and one 6-wide camera block per pose in the Schur complement.
class Se3LeftManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Vec3> rho(delta), phi(delta + 3);
    const Eigen::Quaterniond dq(so3_exp(phi));
    const Eigen::Map<const Eigen::Quaterniond> q(x);
    const Eigen::Map<const Vec3> t(x + 4);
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
  // y = Plus(x, delta) solved for delta (the log of y x^-1 in the same split).
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
    const Eigen::Map<const Vec3> ty(y + 4), tx(x + 4);
    const Eigen::Quaterniond dq = qy * qx.conjugate();
    Eigen::Map<Vec3> rho(y_minus_x), phi(y_minus_x + 3);
    rho = ty - dq * tx;
    phi = so3_log(dq.toRotationMatrix());
    return true;
  }
  bool MinusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    J.leftCols<6>().setIdentity();
    return true;
  }
};

// The RGB-D reprojection residual (three rows: u, v and the virtual right coordinate, the third
// zero without depth) of a world point under a pose block of Se3LeftManifold, with its analytic
// Jacobians: d p_c / d rho = I, d p_c / d phi = -[p_c]x, d p_c / d p_w = R.
class BaCost final : public ceres::SizedCostFunction<3, 7, 3> {
 public:
  explicit BaCost(const optim_detail::RgbdMeasurement& m) : m_(m) {}
  bool Evaluate(const double* const* params, double* r, double** jac) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(params[0]);
    const Eigen::Map<const Vec3> t(params[0] + 4), p(params[1]);
    const Mat3 R = q.toRotationMatrix();
    const Vec3 pc = R * p + t;
    const bool stereo = m_.stereo();
    if (pc.z() <= 1e-6) {  // behind the camera: a large constant, no gradient
      r[0] = r[1] = 1e3;
      r[2] = stereo ? 1e3 : 0.0;
      if (jac && jac[0]) std::fill(jac[0], jac[0] + 21, 0.0);
      if (jac && jac[1]) std::fill(jac[1], jac[1] + 9, 0.0);
      return true;
    }
    const double iz = 1.0 / pc.z();
    const double up = m_.fx * pc.x() * iz + m_.cx;
    r[0] = m_.weight * (up - m_.u);
    r[1] = m_.weight * (m_.fy * pc.y() * iz + m_.cy - m_.v);
    r[2] = stereo ? m_.weight * (up - m_.bf * iz - m_.u_right) : 0.0;
    if (!jac) return true;
    // d r / d p_c (whitened).
    Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
    const double w = m_.weight, iz2 = iz * iz;
    D(0, 0) = w * m_.fx * iz;
    D(0, 2) = -w * m_.fx * pc.x() * iz2;
    D(1, 1) = w * m_.fy * iz;
    D(1, 2) = -w * m_.fy * pc.y() * iz2;
    if (stereo) {
      D(2, 0) = D(0, 0);
      D(2, 2) = D(0, 2) + w * m_.bf * iz2;
    }
    if (jac[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> J(jac[0]);
      J.leftCols<3>() = D;
      J.block<3, 3>(0, 3) = -D * skew(pc);
      J.col(6).setZero();
    }
    if (jac[1]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Jp(jac[1]);
      Jp = D * R;
    }
    return true;
  }

 private:
  optim_detail::RgbdMeasurement m_;
};

class AbortCallback : public ceres::IterationCallback {
 public:
  explicit AbortCallback(const std::atomic<bool>* flag) : flag_(flag) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return flag_ && flag_->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* flag_;
};

double pixel_error2(const BundleProblem& p, const BundleProblem::Observation& o) {
  const Vec3 pc = p.poses[o.pose].T_cw * p.points[o.point];
  if (pc.z() <= 1e-6) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d uv = p.camera.project(pc);
  return (uv - o.uv).squaredNorm();
}

double rmse(const BundleProblem& p, const std::vector<uint8_t>& use) {
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < p.observations.size(); ++i) {
    if (!use[i]) continue;
    const double e = pixel_error2(p, p.observations[i]);
    if (!std::isfinite(e)) continue;
    s += e;
    ++n;
  }
  return n ? std::sqrt(s / n) : 0.0;
}

}  // namespace

void BundleProblem::validate() const {
  camera.validate();
  for (const auto& pose : poses)
    if (!pose.T_cw.is_finite()) throw Error("bundle adjustment: a pose is not finite");
  for (const auto& pt : points)
    if (!pt.allFinite()) throw Error("bundle adjustment: a point is not finite");
  for (const auto& o : observations) {
    if (o.pose < 0 || o.pose >= static_cast<int>(poses.size()) || o.point < 0 ||
        o.point >= static_cast<int>(points.size()))
      throw Error("bundle adjustment: an observation refers to a missing pose or point");
    if (!o.uv.allFinite() || !std::isfinite(o.u_right) || !(o.inv_sigma2 > 0))
      throw Error("bundle adjustment: an observation is not finite");
  }
}

void BundleOptions::validate() const {
  if (robust_iterations < 1 || refine_iterations < 0)
    throw Error("bundle adjustment: robust_iterations >= 1 and refine_iterations >= 0");
  if (!(chi2_mono > 0 && chi2_stereo > 0)) throw Error("bundle adjustment: chi2 must be > 0");
}

double bundle_chi2(const BundleProblem& p, const BundleProblem::Observation& o) {
  const Vec3 pc = p.poses[o.pose].T_cw * p.points[o.point];
  if (pc.z() <= 1e-6) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d uv = p.camera.project(pc);
  double e2 = (uv - o.uv).squaredNorm();
  if (o.u_right >= 0) {
    const double ur = uv.x() - p.camera.bf / pc.z();
    e2 += (ur - o.u_right) * (ur - o.u_right);
  }
  return e2 * o.inv_sigma2;
}

BundleResult bundle_adjust(BundleProblem& p, const BundleOptions& opt) {
  opt.validate();
  p.validate();
  BundleResult res;
  res.inlier.assign(p.observations.size(), 1);
  res.initial_rmse_px = rmse(p, res.inlier);
  if (p.observations.empty()) return res;

  // Parameter storage: quaternion (x y z w) then translation, per pose.
  std::vector<Eigen::Matrix<double, 7, 1>> x(p.poses.size());
  for (size_t i = 0; i < p.poses.size(); ++i) {
    x[i].head<4>() = p.poses[i].T_cw.rotation().coeffs();
    x[i].tail<3>() = p.poses[i].T_cw.translation();
  }

  auto threshold = [&](const BundleProblem::Observation& o) {
    return o.u_right >= 0 ? opt.chi2_stereo : opt.chi2_mono;
  };
  auto write_back = [&] {
    for (size_t i = 0; i < p.poses.size(); ++i)
      if (!p.poses[i].fixed)
        p.poses[i].T_cw =
            SE3(Eigen::Quaterniond(x[i][3], x[i][0], x[i][1], x[i][2]), x[i].tail<3>());
  };
  // One problem for both passes: the second switches the loss off and removes the outliers.
  ceres::Problem::Options popt;
  popt.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  popt.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  popt.enable_fast_removal = true;
  ceres::Problem problem(popt);
  Se3LeftManifold manifold;
  std::vector<std::unique_ptr<ceres::LossFunctionWrapper>> losses;
  std::vector<ceres::ResidualBlockId> blocks(p.observations.size(), nullptr);
  std::vector<uint8_t> used_pose(p.poses.size(), 0);
  for (size_t i = 0; i < p.observations.size(); ++i) {
    const auto& o = p.observations[i];
    const optim_detail::RgbdMeasurement m(o.uv.x(), o.uv.y(), o.u_right, o.inv_sigma2, p.camera);
    if (!used_pose[o.pose]) {
      problem.AddParameterBlock(x[o.pose].data(), 7, &manifold);
      used_pose[o.pose] = 1;
    }
    losses.push_back(std::make_unique<ceres::LossFunctionWrapper>(
        new ceres::HuberLoss(std::sqrt(threshold(o))), ceres::TAKE_OWNERSHIP));
    blocks[i] = problem.AddResidualBlock(new BaCost(m), losses.back().get(), x[o.pose].data(),
                                         p.points[o.point].data());
  }
  ceres::ParameterBlockOrdering ordering;  // points first: they are eliminated (Schur)
  for (Vec3& pt : p.points)
    if (problem.HasParameterBlock(pt.data())) ordering.AddElementToGroup(pt.data(), 0);
  for (size_t i = 0; i < p.poses.size(); ++i) {
    if (!used_pose[i]) continue;
    ordering.AddElementToGroup(x[i].data(), 1);
    if (p.poses[i].fixed) problem.SetParameterBlockConstant(x[i].data());
  }
  int budget = opt.max_iterations;  // < 0: none
  auto solve = [&](int iterations) {
    if (problem.NumResidualBlocks() == 0) return;
    if (budget >= 0 && budget < iterations) {
      iterations = budget;
      res.aborted = true;
    }
    if (iterations <= 0) return;
    if (budget >= 0) budget -= iterations;
    ceres::Solver::Options so;
    // The reduced camera system is small (6 per free keyframe of the window) and dense.
    so.linear_solver_type = ceres::DENSE_SCHUR;
    so.linear_solver_ordering = std::make_shared<ceres::ParameterBlockOrdering>(ordering);
    so.max_num_iterations = iterations;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    AbortCallback cb(opt.abort);
    so.callbacks.push_back(&cb);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.iterations += static_cast<int>(summary.iterations.size());
    if (summary.termination_type == ceres::USER_FAILURE) res.aborted = true;
    write_back();
  };
  auto classify = [&] {
    for (size_t i = 0; i < p.observations.size(); ++i) {
      const auto& o = p.observations[i];
      res.inlier[i] = bundle_chi2(p, o) <= threshold(o) ? 1 : 0;
    }
  };

  const std::vector<uint8_t> start_set = res.inlier;
  solve(opt.robust_iterations);
  if (!res.aborted && opt.refine_iterations > 0) {
    classify();
    for (size_t i = 0; i < p.observations.size(); ++i) {
      if (!res.inlier[i]) problem.RemoveResidualBlock(blocks[i]);
      losses[i]->Reset(nullptr, ceres::TAKE_OWNERSHIP);
    }
    solve(opt.refine_iterations);
  }
  classify();
  res.final_rmse_px = rmse(p, start_set);
  return res;
}

}  // namespace motionslam

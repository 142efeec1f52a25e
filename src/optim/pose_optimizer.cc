// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/pose_optimizer.h"

#include <ceres/ceres.h>

#include <cmath>
#include <limits>

#include "motionslam/core/error.h"
#include "rgbd_residual.h"

namespace motionslam {
namespace {

// Residual of one observation with a fixed world point; parameters: rotation (Eigen quaternion
// x y z w) and translation of T_cw.
struct PoseResidual {
  PoseResidual(const PoseObservation& o, const PinholeRgbd& c)
      : p(o.p_w), m(o.uv.x(), o.uv.y(), o.u_right, o.inv_sigma2, c) {}

  template <typename T>
  bool operator()(const T* const q_raw, const T* const t_raw, T* r) const {
    const T pw[3] = {T(p.x()), T(p.y()), T(p.z())};
    m.residual(q_raw, t_raw, pw, r);
    return true;
  }

  Vec3 p;
  optim_detail::RgbdMeasurement m;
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

  Eigen::Quaterniond q = T_cw_init.rotation();
  Vec3 t = T_cw_init.translation();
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
    problem.AddParameterBlock(q.coeffs().data(), 4, new ceres::EigenQuaternionManifold);
    problem.AddParameterBlock(t.data(), 3);
    for (size_t i = 0; i < obs.size(); ++i) {
      if (!res.inlier[i]) continue;
      const PoseObservation& o = obs[i];
      ceres::LossFunction* loss =
          round < opt.robust_rounds ? new ceres::HuberLoss(std::sqrt(threshold(o))) : nullptr;
      ceres::CostFunction* cost =
          o.u_right >= 0
              ? static_cast<ceres::CostFunction*>(
                    new ceres::AutoDiffCostFunction<PoseResidual, 3, 4, 3>(
                        new PoseResidual(o, cam)))
              : new ceres::AutoDiffCostFunction<PoseResidual, 2, 4, 3>(new PoseResidual(o, cam));
      problem.AddResidualBlock(cost, loss, q.coeffs().data(), t.data());
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = opt.iterations_per_round;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.converged = true;
    const SE3 T(q, t);
    // Re-classify every observation, the current outliers too: they may come back.
    for (size_t i = 0; i < obs.size(); ++i) {
      res.chi2[i] = observation_chi2(T, obs[i], cam);
      res.inlier[i] = res.chi2[i] <= threshold(obs[i]) ? 1 : 0;
    }
  }
  if (res.converged) {
    res.T_cw = SE3(q, t);
  } else {
    for (size_t i = 0; i < obs.size(); ++i) res.chi2[i] = observation_chi2(res.T_cw, obs[i], cam);
  }
  res.n_inliers = 0;
  for (uint8_t f : res.inlier) res.n_inliers += f;
  return res;
}

}  // namespace motionslam

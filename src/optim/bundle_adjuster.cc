// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/bundle_adjuster.h"

#include <ceres/ceres.h>

#include <cmath>
#include <limits>

#include "motionslam/core/error.h"
#include "rgbd_residual.h"

namespace motionslam {
namespace {

// Pose as rotation (quaternion x y z w, 3-dim tangent) and translation blocks, a point block,
// and always three residuals (the third is zero without depth): every block is 3 x 3, so Ceres
// uses its specialised Schur eliminator (3, 3, 3) instead of the dynamic one.
struct BaResidual {
  explicit BaResidual(const optim_detail::RgbdMeasurement& meas) : m(meas) {}
  template <typename T>
  bool operator()(const T* const q, const T* const t, const T* const p, T* r) const {
    m.residual(q, t, p, r);
    if (!m.stereo()) r[2] = T(0);
    return true;
  }
  optim_detail::RgbdMeasurement m;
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
  auto solve = [&](bool robust, int iterations) {
    ceres::Problem::Options popt;
    popt.manifold_ownership = ceres::TAKE_OWNERSHIP;
    popt.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(popt);
    std::vector<uint8_t> used_pose(p.poses.size(), 0);
    for (size_t i = 0; i < p.observations.size(); ++i) {
      if (!res.inlier[i]) continue;
      const auto& o = p.observations[i];
      const optim_detail::RgbdMeasurement m(o.uv.x(), o.uv.y(), o.u_right, o.inv_sigma2, p.camera);
      ceres::CostFunction* cost =
          new ceres::AutoDiffCostFunction<BaResidual, 3, 4, 3, 3>(new BaResidual(m));
      ceres::LossFunction* loss = robust ? new ceres::HuberLoss(std::sqrt(threshold(o))) : nullptr;
      if (!used_pose[o.pose]) {
        problem.AddParameterBlock(x[o.pose].data(), 4, new ceres::EigenQuaternionManifold);
        used_pose[o.pose] = 1;
      }
      problem.AddResidualBlock(cost, loss, x[o.pose].data(), x[o.pose].data() + 4,
                               p.points[o.point].data());
    }
    if (problem.NumResidualBlocks() == 0) return;
    for (size_t i = 0; i < p.poses.size(); ++i) {
      if (!used_pose[i] || !p.poses[i].fixed) continue;
      problem.SetParameterBlockConstant(x[i].data());
      problem.SetParameterBlockConstant(x[i].data() + 4);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_SCHUR;
    so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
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
  solve(true, opt.robust_iterations);
  if (!res.aborted && opt.refine_iterations > 0) {
    classify();
    solve(false, opt.refine_iterations);
  }
  classify();
  res.final_rmse_px = rmse(p, start_set);
  return res;
}

}  // namespace motionslam

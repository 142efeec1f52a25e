// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/optim/pose_graph.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

#include "motionslam/core/error.h"

namespace motionslam {
namespace {

// Parameters per node: quaternion (x, y, z, w; Eigen order) and translation of T_cw.
struct RelativePoseResidual {
  RelativePoseResidual(const SE3& T_ij, double w) : w_(w) {
    const SE3 inv = T_ij.inverse();
    q_inv_ = inv.rotation();
    t_inv_ = inv.translation();
  }

  template <typename T>
  bool operator()(const T* qi, const T* ti, const T* qj, const T* tj, T* r) const {
    using Q = Eigen::Quaternion<T>;
    using V = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Q> Qi(qi), Qj(qj);
    const Eigen::Map<const V> Ti(ti), Tj(tj);
    // T_jw^-1 = (Qj^-1, -Qj^-1 tj); T_iw * T_jw^-1 = (Qi Qj^-1, ti - Qi Qj^-1 tj).
    const Q Qij = Qi * Qj.conjugate();
    const V tij = Ti - Qij * Tj;
    // Error = T_ij_meas^-1 * (Qij, tij).
    const Q Qm = q_inv_.cast<T>();
    const Q Qe = Qm * Qij;
    const V te = Qm * tij + t_inv_.cast<T>();
    // Rotation part as twice the quaternion's vector part (~ rotation vector for small errors).
    const T sign = Qe.w() < T(0) ? T(-1) : T(1);
    r[0] = T(w_) * te.x();
    r[1] = T(w_) * te.y();
    r[2] = T(w_) * te.z();
    r[3] = T(2.0 * w_) * sign * Qe.x();
    r[4] = T(2.0 * w_) * sign * Qe.y();
    r[5] = T(2.0 * w_) * sign * Qe.z();
    return true;
  }

  double w_;
  Eigen::Quaterniond q_inv_;
  Vec3 t_inv_;
};

}  // namespace

void PoseGraph::validate() const {
  for (size_t k = 0; k < nodes.size(); ++k)
    if (!nodes[k].T_cw.is_finite()) throw Error(cat("pose graph: node ", k, " is not finite"));
  for (size_t k = 0; k < edges.size(); ++k) {
    const Edge& e = edges[k];
    const int n = static_cast<int>(nodes.size());
    if (e.i < 0 || e.j < 0 || e.i >= n || e.j >= n || e.i == e.j)
      throw Error(cat("pose graph: edge ", k, " joins nodes ", e.i, " and ", e.j, " of ", n));
    if (!e.T_ij.is_finite() || !(e.weight > 0) || !std::isfinite(e.weight))
      throw Error(cat("pose graph: edge ", k, " has a non-finite measurement or weight <= 0"));
  }
}

void PoseGraphOptions::validate() const {
  if (max_iterations < 1) throw Error("pose graph: max_iterations must be >= 1");
}

PoseGraphResult optimize_pose_graph(PoseGraph& g, const PoseGraphOptions& opt) {
  g.validate();
  opt.validate();
  PoseGraphResult res;
  if (g.nodes.empty() || g.edges.empty()) {
    res.usable = true;
    return res;
  }
  std::vector<double> params(g.nodes.size() * 7);
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    const Eigen::Quaterniond& q = g.nodes[k].T_cw.rotation();
    const Vec3& t = g.nodes[k].T_cw.translation();
    double* p = &params[7 * k];
    p[0] = q.x(), p[1] = q.y(), p[2] = q.z(), p[3] = q.w();
    p[4] = t.x(), p[5] = t.y(), p[6] = t.z();
  }
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::EigenQuaternionManifold quat;
  std::vector<uint8_t> used(g.nodes.size(), 0);
  for (const auto& e : g.edges) {
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseResidual, 6, 4, 3, 4, 3>(
        new RelativePoseResidual(e.T_ij, e.weight));
    problem.AddResidualBlock(cost, nullptr, &params[7 * e.i], &params[7 * e.i + 4],
                             &params[7 * e.j], &params[7 * e.j + 4]);
    used[e.i] = used[e.j] = 1;
  }
  bool any_free = false;
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    if (!used[k]) continue;
    problem.SetManifold(&params[7 * k], &quat);
    if (g.nodes[k].fixed) {
      problem.SetParameterBlockConstant(&params[7 * k]);
      problem.SetParameterBlockConstant(&params[7 * k + 4]);
    } else {
      any_free = true;
    }
  }
  if (!any_free) {
    res.usable = true;
    return res;
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = opt.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  res.initial_cost = sum.initial_cost;
  res.final_cost = sum.final_cost;
  res.iterations = static_cast<int>(sum.iterations.size());
  res.usable = sum.IsSolutionUsable();
  if (!res.usable) return res;
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    if (g.nodes[k].fixed || !used[k]) continue;
    const double* p = &params[7 * k];
    const SE3 T(Eigen::Quaterniond(p[3], p[0], p[1], p[2]), Vec3(p[4], p[5], p[6]));
    if (T.is_finite()) g.nodes[k].T_cw = T;
  }
  return res;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Pose-only optimisation of one RGB-D frame (ORB-SLAM's motion-only bundle adjustment) with
/// Ceres: the camera pose T_cw that minimises the reprojection error of known world points, with
/// the virtual-stereo right coordinate u_r = u - bf / z as a third residual where depth exists.
/// Huber loss at the chi-square thresholds (5.991 for 2 residuals, 7.815 for 3, 95 %), several
/// rounds that re-classify every observation as inlier or outlier; the outliers of the last round
/// are the frame's **position outliers**.

#include <cstdint>
#include <vector>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"

namespace motionslam {

struct PoseObservation {
  Vec3 p_w;                 ///< world point (m)
  Eigen::Vector2d uv;       ///< observed undistorted pixel (level-0 pixels)
  double u_right = -1.0;    ///< observed virtual right coordinate (px); < 0: no depth
  double inv_sigma2 = 1.0;  ///< 1 / sigma^2 of the keypoint's level (sigma = scale^level px)
};

struct PoseOptimizerOptions {
  int rounds = 4;                 ///< re-classification rounds
  int iterations_per_round = 10;  ///< Levenberg-Marquardt iterations per round
  double chi2_mono = 5.991;       ///< 2 residuals, 95 %
  double chi2_stereo = 7.815;     ///< 3 residuals, 95 %
  int robust_rounds = 3;  ///< rounds with the Huber loss; later rounds are plain least squares
  int min_inliers = 3;    ///< fewer inliers than this: the pose is not changed
  void validate() const;
};

struct PoseOptimizationResult {
  SE3 T_cw;                     ///< optimised world-to-camera pose
  std::vector<uint8_t> inlier;  ///< per observation: 1 inlier, 0 outlier (position outlier)
  std::vector<double> chi2;     ///< per observation, at the final pose (whitened squared error)
  int n_inliers = 0;
  bool converged = false;  ///< false when there were too few inliers to optimise
};

/// Optimises T_cw from `T_cw_init`. Observations whose point is behind the camera count as
/// outliers. Deterministic (single-threaded Ceres).
PoseOptimizationResult optimize_pose(const SE3& T_cw_init, const std::vector<PoseObservation>& obs,
                                     const PinholeRgbd& cam, const PoseOptimizerOptions& opt = {});

/// Whitened squared reprojection error of one observation at pose T_cw (inf when behind).
double observation_chi2(const SE3& T_cw, const PoseObservation& o, const PinholeRgbd& cam);

}  // namespace motionslam

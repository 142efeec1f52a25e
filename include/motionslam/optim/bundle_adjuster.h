// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Bundle adjustment of keyframe poses and world points with Ceres (sparse Schur on
/// SuiteSparse): the RGB-D reprojection residual (u, v and the virtual right coordinate where
/// the keypoint had depth), Huber loss at the chi-square thresholds, some keyframes held fixed.
/// ORB-SLAM's local BA schedule: a robust pass, then observations above the thresholds (or
/// behind the camera) are dropped and a second, plain pass refines the rest. The outliers of the
/// end state are reported so the caller can erase those observations from the map.

#include <atomic>
#include <cstdint>
#include <vector>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"

namespace motionslam {

struct BundleProblem {
  PinholeRgbd camera;
  struct Pose {
    SE3 T_cw;            ///< world-to-camera
    bool fixed = false;  ///< held constant (keyframes outside the local window)
  };
  struct Observation {
    int pose = 0;             ///< index into poses
    int point = 0;            ///< index into points
    Eigen::Vector2d uv;       ///< undistorted pixel
    double u_right = -1;      ///< virtual right coordinate (px), < 0: no depth
    double inv_sigma2 = 1.0;  ///< 1 / sigma^2 of the keypoint's level
  };
  std::vector<Pose> poses;
  std::vector<Vec3> points;  ///< world, metres
  std::vector<Observation> observations;
  /// Throws Error for indices out of range or non-finite values.
  void validate() const;
};

struct BundleOptions {
  int robust_iterations = 5;   ///< first pass, Huber loss
  int refine_iterations = 10;  ///< second pass, outliers dropped, no robust loss (0: skip)
  double chi2_mono = 5.991;
  double chi2_stereo = 7.815;
  /// Checked between iterations: set it to stop early (a new keyframe arrived). May be null.
  const std::atomic<bool>* abort = nullptr;
  /// >= 0: stop after this many iterations over both passes, as if aborted (the deterministic
  /// stand-in for `abort`: mapping's cost model says when the new keyframe arrived). < 0: none.
  int max_iterations = -1;
  void validate() const;
};

struct BundleResult {
  std::vector<uint8_t> inlier;  ///< per observation at the end
  double initial_rmse_px = 0;   ///< unweighted reprojection RMSE (u, v), inliers at the start
  double final_rmse_px = 0;     ///< the same observations at the end
  bool aborted = false;
  int iterations = 0;
};

/// Optimises `p.poses` (those not fixed) and `p.points` in place.
BundleResult bundle_adjust(BundleProblem& p, const BundleOptions& opt = {});

/// Whitened squared error of one observation (inf when the point is behind the camera).
double bundle_chi2(const BundleProblem& p, const BundleProblem::Observation& o);

}  // namespace motionslam

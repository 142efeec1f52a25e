// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Trajectory accuracy: timestamp association, Horn/Umeyama alignment, absolute trajectory error
/// (ATE) and relative pose error (RPE). The numbers equal evo's (1.38) for the same conventions;
/// docs/evaluation.md lists where evo and the TUM scripts differ and which one each option follows.
/// Translations in metres, rotations in degrees.

#include <string>
#include <utility>
#include <vector>

#include "motionslam/core/se3.h"
#include "motionslam/io/trajectory.h"

namespace motionslam {

/// How poses of the ground truth and the estimate are paired by timestamp.
enum class AssociationMethod {
  /// evo: each pose of the trajectory with fewer poses is paired with the nearest-in-time pose of
  /// the other when |dt| <= max_diff (a pose of the longer one may be used twice).
  Nearest,
  /// TUM associate.py: one-to-one, greedily by smallest |dt| < max_diff.
  Unique,
};

/// Index pairs (ground truth, estimate), in time order.
using PosePairs = std::vector<std::pair<size_t, size_t>>;
PosePairs associate_trajectories(const std::vector<double>& gt_stamps,
                                 const std::vector<double>& est_stamps, double max_diff,
                                 AssociationMethod method);

enum class Alignment { None, SE3, Sim3 };

/// A similarity transform p -> s * R * p + t (s = 1 for rigid alignment).
struct Similarity {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double s = 1.0;
  Vec3 apply(const Vec3& p) const { return s * (R * p) + t; }
  /// Applies to a pose: rotation R * R_p, translation s R t_p + t.
  SE3 apply(const SE3& T) const;
};

/// Least-squares alignment of `src` onto `dst` (Umeyama 1991; Horn's closed form for the
/// rotation), with or without scale. Throws Error for fewer than 3 points or degenerate input.
Similarity umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale);

/// Summary of a set of errors. std is the population standard deviation (as numpy and evo).
struct ErrorStats {
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0, sse = 0;
  size_t count = 0;
  static ErrorStats of(std::vector<double> errors);
};

enum class DeltaUnit { Seconds, Frames };

struct TrajectoryEvalOptions {
  double max_diff = 0.02;  ///< s, association window (TUM's default; evo's is 0.01)
  AssociationMethod association = AssociationMethod::Nearest;
  Alignment alignment = Alignment::SE3;
  double delta = 1.0;  ///< RPE step, in delta_unit
  DeltaUnit delta_unit = DeltaUnit::Seconds;
  /// Frames only: every pair (i, i + delta) instead of evo's consecutive non-overlapping pairs
  /// (0, d), (d, 2d), ... Seconds always use every pair, as TUM's evaluate_rpe.py does.
  bool all_pairs = false;
  void validate() const;  ///< Throws Error for non-positive max_diff / delta or fractional frames.
};

struct AteResult {
  ErrorStats trans;            ///< m, |p_gt - align(p_est)|
  ErrorStats rot_deg;          ///< deg, angle of R_gt^T * align(R_est)
  std::vector<double> errors;  ///< per associated pose, m
};

struct RpeResult {
  ErrorStats trans;    ///< m per delta
  ErrorStats rot_deg;  ///< deg per delta
  size_t pairs = 0;
};

struct TrajectoryEvaluation {
  PosePairs pairs;  ///< associated (gt index, estimate index)
  Similarity alignment;
  AteResult ate;
  RpeResult rpe;
  size_t gt_poses = 0, est_poses = 0;
  TrajectoryEvalOptions options;
};

/// ATE and RPE of `est` against `gt`. Throws Error when fewer than 3 poses associate (ATE) or no
/// RPE pair exists.
TrajectoryEvaluation evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                                         const TrajectoryEvalOptions& opt = {});

/// RPE alone, over already associated and aligned poses (gt[k] pairs with est[k]).
RpeResult relative_pose_error(const std::vector<double>& stamps, const std::vector<SE3>& gt,
                              const std::vector<SE3>& est, const TrajectoryEvalOptions& opt);

/// The evaluation as JSON: ate.{rmse,mean,median,std,min,max,sse,count} (m), ate_rot (deg),
/// rpe.trans.* (m per delta), rpe.rot.* (deg per delta), rpe.delta, rpe.delta_unit, rpe.pairs,
/// alignment, association.
std::string to_json(const TrajectoryEvaluation& e);

const char* to_string(AssociationMethod m);
const char* to_string(Alignment a);
const char* to_string(DeltaUnit u);

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include <cmath>
#include <string>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"
#include "motionslam/plane/plane_segmenter.h"

namespace motionslam {
namespace {

void check(double v, double lo, double hi, const char* key) {
  if (!(v >= lo && v <= hi))
    throw Error(cat("plane options: ", key, " = ", format_number(v), " is outside [",
                    format_number(lo), ", ", format_number(hi), "]"));
}

}  // namespace

const char* to_string(PlaneLabel label) {
  switch (label) {
    case PlaneLabel::Ground:
      return "ground";
    case PlaneLabel::Wall:
      return "wall";
    case PlaneLabel::Horizontal:
      return "horizontal";
    case PlaneLabel::Unlabelled:
      break;
  }
  return "unlabelled";
}

void PlaneOptions::validate() const {
  check(distance_threshold_m, 1e-5, 10, "Planes.DistanceThreshold");
  check(max_planes, 1, 1000, "Planes.MaxPlanes");
  check(min_inliers, 3, 1e8, "Planes.MinInliers");
  check(max_iterations, 1, 1e6, "Planes.MaxIterations");
  check(probability, 0.5, 0.999999, "Planes.Probability");
  check(scoring_points, 0, 1e8, "Planes.ScoringPoints");
  if (scoring_points > 0 && scoring_points < 3)
    throw Error("plane options: Planes.ScoringPoints must be 0 (all) or at least 3");
  check(sample_radius_m, 0, 1000, "Planes.SampleRadius");
  check(cluster_tolerance_m, 1e-4, 1000, "Planes.ClusterTolerance");
  check(merge_angle_deg, 0, 90, "Planes.MergeAngleDeg");
  check(merge_distance_m, 0, 100, "Planes.MergeDistance");
  if (!up.allFinite()) throw Error("plane options: Planes.Up must be finite (0,0,0 = estimate)");
  if (!up_hint.allFinite())
    throw Error("plane options: Planes.UpHint must be finite (0,0,0 = none)");
  check(up_hint_tolerance_deg, 0, 90, "Planes.UpHintToleranceDeg");
  check(angle_tolerance_deg, 0, 45, "Planes.AngleToleranceDeg");
  check(ground_min_fraction, 0, 1, "Planes.GroundMinFraction");
}

PlaneOptions PlaneOptions::from_settings(const Settings& s) {
  PlaneOptions o;
  o.distance_threshold_m = s.get_real("Planes.DistanceThreshold");
  o.max_planes = s.get_int("Planes.MaxPlanes");
  o.min_inliers = s.get_int("Planes.MinInliers");
  o.max_iterations = s.get_int("Planes.MaxIterations");
  o.probability = s.get_real("Planes.Probability");
  o.scoring_points = s.get_int("Planes.ScoringPoints");
  o.sample_radius_m = s.get_real("Planes.SampleRadius");
  o.cluster_tolerance_m = s.get_real("Planes.ClusterTolerance");
  o.merge_angle_deg = s.get_real("Planes.MergeAngleDeg");
  o.merge_distance_m = s.get_real("Planes.MergeDistance");
  const std::vector<double> up = s.get_reals("Planes.Up");
  if (up.size() != 3)
    throw Error(cat(s.source(), ": Planes.Up needs 3 values (x,y,z), got ", up.size()));
  o.up = Eigen::Vector3d(up[0], up[1], up[2]).cast<float>();
  const std::vector<double> hint = s.get_reals("Planes.UpHint");
  if (hint.size() != 3)
    throw Error(cat(s.source(), ": Planes.UpHint needs 3 values (x,y,z), got ", hint.size()));
  o.up_hint = Eigen::Vector3d(hint[0], hint[1], hint[2]).cast<float>();
  o.up_hint_tolerance_deg = s.get_real("Planes.UpHintToleranceDeg");
  o.angle_tolerance_deg = s.get_real("Planes.AngleToleranceDeg");
  o.ground_min_fraction = s.get_real("Planes.GroundMinFraction");
  o.model = s.get_string("Planes.Model") == "axis" ? PlaneModel::Axis : PlaneModel::Any;
  o.seed = static_cast<uint32_t>(s.get_real("System.Seed"));  // [0, 2^32 - 1]
  o.validate();
  return o;
}

void ObstacleOptions::validate() const {
  check(min_range_m, 0, 1000, "Planes.Obstacle.MinRange");
  check(length_m, min_range_m, 1000, "Planes.Obstacle.Length (at least MinRange)");
  check(half_width_m, 0, 1000, "Planes.Obstacle.HalfWidth");
  check(min_height_m, -1000, 1000, "Planes.Obstacle.MinHeight");
  check(max_height_m, min_height_m, 1000, "Planes.Obstacle.MaxHeight (at least MinHeight)");
  check(min_points, 1, 1e8, "Planes.Obstacle.MinPoints");
}

ObstacleOptions ObstacleOptions::from_settings(const Settings& s) {
  ObstacleOptions o;
  o.min_range_m = s.get_real("Planes.Obstacle.MinRange");
  o.length_m = s.get_real("Planes.Obstacle.Length");
  o.half_width_m = s.get_real("Planes.Obstacle.HalfWidth");
  o.min_height_m = s.get_real("Planes.Obstacle.MinHeight");
  o.max_height_m = s.get_real("Planes.Obstacle.MaxHeight");
  o.min_points = s.get_int("Planes.Obstacle.MinPoints");
  o.count_plane_points = s.get_bool("Planes.Obstacle.CountPlanes");
  o.validate();
  return o;
}

}  // namespace motionslam

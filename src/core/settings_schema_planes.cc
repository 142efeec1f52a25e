// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of Planes.*: multi-plane RANSAC segmentation (plane/plane_segmenter.h).
#include "settings_schema_parts.h"

namespace motionslam {
using schema_detail::kInf;
using schema_detail::number;

std::vector<KeySpec> schema_part_planes() {
  using K = ValueKind;
  KeySpec model{"Planes.Model",
                K::String,
                "any",
                false,
                -kInf,
                kInf,
                {"any", "axis"},
                "any: planes of every orientation; axis: with Planes.Up known, only horizontal "
                "and vertical planes (PCL perpendicular / parallel plane models)"};
  KeySpec static_labels{"Planes.StaticLabels",
                        K::String,
                        "ground,wall,horizontal",
                        false,
                        -kInf,
                        kInf,
                        {},
                        "labels of the map planes that are static structure, comma-separated: "
                        "ground, wall, horizontal, unlabelled; or none"};
  KeySpec exclusion{"Planes.MobileExclusion",
                    K::String,
                    "ids",
                    false,
                    -kInf,
                    kInf,
                    {"none", "ids", "planes"},
                    "what the mobile-object tracker ignores: ids = seeds matched to map points of "
                    "static planes; planes = also seeds within MobileObjects.StaticPlaneTolerance "
                    "of a static plane's (unbounded) equation; none = nothing"};
  return {
      number("Planes.Enabled", K::Bool, "1", 0, 1,
             "1: the System segments the map's planes after map updates (own thread; in order "
             "when System.Deterministic is 1)"),
      number("Planes.EveryKeyFrames", K::Int, "1", 1, 1000000,
             "segment after every N-th keyframe that local mapping processed"),
      number("Planes.MinInterval", K::Real, "0", 0, 1e6,
             "and at least this much sequence time after the previous segmentation (s)"),
      static_labels,
      exclusion,
      number("Planes.DistanceThreshold", K::Real, "0.03", 1e-5, 10,
             "RANSAC inlier distance to a plane (m)"),
      number("Planes.MaxPlanes", K::Int, "20", 1, 1000, "most planes per segmentation"),
      number("Planes.MinInliers", K::Int, "100", 3, 100000000, "fewest points of a plane"),
      number("Planes.MaxIterations", K::Int, "100", 1, 1000000, "RANSAC hypotheses per plane"),
      number("Planes.Probability", K::Real, "0.99", 0.5, 0.999999,
             "RANSAC confidence that stops the hypotheses early"),
      number("Planes.ScoringPoints", K::Int, "1000", 0, 100000000,
             "RANSAC scores hypotheses on this many random points of the remaining ones (0 = all)"),
      number("Planes.SampleRadius", K::Real, "0.5", 0, 1000,
             "2nd and 3rd sample point within this distance of the first (m; 0 = anywhere)"),
      number("Planes.ClusterTolerance", K::Real, "0.2", 1e-4, 1000,
             "inliers closer than this form one connected plane (m)"),
      number("Planes.MergeAngleDeg", K::Real, "5", 0, 90,
             "touching planes whose normals differ less are merged (deg)"),
      number("Planes.MergeDistance", K::Real, "0.05", 0, 100,
             "...and whose offsets differ less (m)"),
      number("Planes.Up", K::RealList, "0,0,0", -1e6, 1e6,
             "up direction x,y,z in the cloud's frame; 0,0,0 = estimate from the planes"),
      number("Planes.UpHint", K::RealList, "0,0,0", -1e6, 1e6,
             "rough up x,y,z that the estimate refines (maps in a level first camera frame: "
             "0,-1,0); 0,0,0 = none"),
      number("Planes.UpHintToleranceDeg", K::Real, "30", 0, 90,
             "the estimated up is a plane normal within this of Planes.UpHint (deg)"),
      number("Planes.AngleToleranceDeg", K::Real, "10", 0, 45,
             "normal within this of up: horizontal; of perpendicular to up: wall (deg)"),
      number("Planes.GroundMinFraction", K::Real, "0.25", 0, 1,
             "ground candidates have at least this fraction of the largest horizontal plane"),
      model,
      number("Planes.Obstacle.MinRange", K::Real, "0.05", 0, 1000,
             "obstacle corridor starts this far ahead of the robot (m)"),
      number("Planes.Obstacle.Length", K::Real, "1.0", 0, 1000,
             "obstacle corridor ends this far ahead of the robot (m)"),
      number("Planes.Obstacle.HalfWidth", K::Real, "0.2", 0, 1000,
             "obstacle corridor half width (m)"),
      number("Planes.Obstacle.MinHeight", K::Real, "0.05", -1000, 1000,
             "obstacle corridor bottom above the robot's ground (m)"),
      number("Planes.Obstacle.MaxHeight", K::Real, "0.5", -1000, 1000,
             "obstacle corridor top above the robot's ground (m)"),
      number("Planes.Obstacle.MinPoints", K::Int, "5", 1, 100000000,
             "this many points in the corridor block the way"),
      number("Planes.Obstacle.CountPlanes", K::Bool, "1", 0, 1,
             "1: points of non-ground planes (walls) count as obstacles too; 0: only non-planar"),
  };
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of Tracking.* and Mapping.*: the tracker and the local mapper.
#include "settings_schema_parts.h"

namespace motionslam {

std::vector<KeySpec> schema_part_tracking() {
  using K = ValueKind;
  using schema_detail::number;
  return {
      number("Tracking.MinInitPoints", K::Int, "0", 0, 100000,
             "static keypoints with depth the first frame needs to start the map (0: "
             "Tracking.MinInitFraction x ORBextractor.nFeatures; else at least 10)"),
      number("Tracking.MinInitFraction", K::Real, "0.5", 0.01, 1,
             "with Tracking.MinInitPoints 0: the fraction of ORBextractor.nFeatures that the "
             "first frame needs as static keypoints with depth"),
      number("Tracking.MinInliers", K::Int, "30", 6, 100000,
             "local-map inliers for a frame to count as tracked"),
      number("Tracking.MinInliersAfterReloc", K::Int, "50", 6, 100000,
             "the same, for one second after a relocalisation"),
      number("Tracking.LocalKeyFrames", K::Int, "80", 1, 10000,
             "keyframes in the local map that each frame is tracked against"),
      number("Tracking.MaxFramesBetweenKeyFrames", K::Int, "0", 0, 100000,
             "a keyframe at least this often when tracking is weak (frames; 0: Camera.fps)"),
      number("Tracking.RefRatio", K::Real, "0.75", 0.1, 1.0,
             "a keyframe when the frame tracks fewer than this x the reference keyframe's "
             "points while local mapping is busy (ORB-SLAM's RGB-D ratio)"),
      number("Tracking.RefRatioIdle", K::Real, "0.9", 0.1, 1.0,
             "the same while local mapping is idle (the keyframe costs no waiting mapping work)"),
      number("Tracking.ClosePointsPerKeyFrame", K::Int, "100", 0, 100000,
             "new map points from depth a keyframe creates at least (nearest first)"),
      number("Tracking.VisualOdometryPoints", K::Int, "100", 0, 100000,
             "temporary points from the last frame's depth for the motion-model search"),
      number("Tracking.MovingCluster.Enabled", K::Bool, "1", 0, 1,
             "1: a compact group of points in front of the scene that moves is not the world"),
      number("Tracking.MovingCluster.MinFraction", K::Real, "0.15", 0.01, 1.0,
             "the group holds at least this fraction of the frame's inliers"),
      number("Tracking.MovingCluster.ForegroundRatio", K::Real, "0.6", 0.05, 1.0,
             "the group's median depth is at most this times the rest's"),
      number("Tracking.MovingCluster.MisfitChi2", K::Real, "1.5", 0.01, 1000.0,
             "the group's median chi-square under the rest's pose is at least this"),
      number("Tracking.MovingCluster.MisfitRatio", K::Real, "3", 1.0, 1000.0,
             "... and this many times the group's own and the rest's"),
      number("Mapping.CovisibleKeyFrames", K::Int, "10", 1, 100,
             "neighbours searched for new points (triangulation) and fusion"),
      number("Mapping.LocalBundleAdjustment", K::Bool, "1", 0, 1,
             "1: local bundle adjustment after each keyframe"),
      number("Mapping.KeyFrameCulling", K::Bool, "1", 0, 1,
             "1: cull keyframes whose points others see (the 90 % rule)"),
      number("Mapping.RedundantRatio", K::Real, "0.9", 0.1, 1.0,
             "fraction of a keyframe's points seen by 3 others that makes it redundant"),
      number("Mapping.ModelledTime", K::Bool, "1", 0, 1,
             "deterministic runs: each keyframe's mapping takes the frame time the cost model "
             "gives it, as with a mapping thread at the sequence's frame rate (0: mapped at once, "
             "the mapper always idle)"),
      number("Mapping.ModelSpeed", K::Real, "1", 0.01, 100,
             "speed of this machine against the cost model's reference machine (2: mapping "
             "takes half the modelled time)"),
  };
}

}  // namespace motionslam

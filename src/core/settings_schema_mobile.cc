// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of MobileObjects.*: the mobile-object tracker (motion/mobile_tracker.h).
#include "settings_schema_parts.h"

namespace motionslam {
using schema_detail::kInf;
using schema_detail::number;

std::vector<KeySpec> schema_part_mobile() {
  using K = ValueKind;
  return {
      number("MobileObjects.Enabled", K::Bool, "1", 0, 1,
             "1: follow tracking's rejected keypoints and report mobile objects"),
      KeySpec{
          "MobileObjects.Sources",
          K::String,
          "rotation,position,dynamic",
          false,
          -kInf,
          kInf,
          {},
          "candidate sources, comma-separated: rotation, position (tracking outliers), "
          "dynamic (filters; the tracker skips them, so without this a filtered person is never "
          "a mobile object), unmatched (no map point); or rot_pos, pos, all"},
      number("MobileObjects.DescriptorThreshold", K::Int, "50", 0, 256,
             "Hamming distance of a candidate match (50: low / strict, 100: high / lax)"),
      number("MobileObjects.Ratio", K::Real, "0.9", 0.01, 1,
             "best match distance below this times the second best"),
      number("MobileObjects.SearchRadius", K::Real, "8", 0.1, 1000,
             "search window half-size around the constant-velocity prediction (px at level 0)"),
      number("MobileObjects.InitialRadius", K::Real, "24", 0.1, 1000,
             "the same for a candidate without a velocity yet (px at level 0)"),
      number("MobileObjects.SeenWindow", K::Int, "8", 2, 32,
             "interview: frames looked back for MinSeen"),
      number("MobileObjects.MinSeen", K::Int, "6", 2, 32,
             "interview: matched in at least this many of the last SeenWindow frames"),
      number("MobileObjects.MaxMisses", K::Int, "3", 1, 1000,
             "a candidate is dropped after this many unmatched frames in a row"),
      number("MobileObjects.VelocityWindow", K::Real, "2.0", 0.01, 100,
             "history of a candidate used for its velocity line fit (s)"),
      number("MobileObjects.MaxHistory", K::Int, "64", 2, 10000, "observations kept per candidate"),
      number("MobileObjects.DepthSigma", K::RealList, "0.0012,0.0019,0.4", 0, 100,
             "depth noise a,b,c of sigma(z) = a + b (z - c)^2 (m; Kinect model)"),
      number("MobileObjects.PixelSigma", K::Real, "1.0", 1e-3, 100,
             "keypoint position noise at level 0 (px)"),
      number("MobileObjects.PositionSigmaFloor", K::Real, "0.002", 0, 10,
             "position noise added on every axis (m; camera pose noise)"),
      number("MobileObjects.SpeedSigmas", K::Real, "5", 0, 1000,
             "interview: velocity must be this many sigmas of its noise (depth, pixels) from 0"),
      number("MobileObjects.MinSpeed", K::Real, "0.003", 0, 100,
             "interview: and at least this speed (m/s)"),
      number("MobileObjects.MaxSpeed", K::Real, "5", 0.001, 1000,
             "interview: faster is aliasing (m/s)"),
      number("MobileObjects.ConsistencySigmas", K::Real, "4", 0.01, 1000,
             "interview: velocities of the two halves of the history differ by at most this "
             "many sigmas"),
      number("MobileObjects.MaxAngleDeg", K::Real, "45", 0.01, 180,
             "interview: and their directions by at most this (deg)"),
      number("MobileObjects.MaxResidualSigmas", K::Real, "4", 0.01, 1000,
             "interview: RMS of the line fit's normalised residuals at most this"),
      number("MobileObjects.GroupRadius", K::Real, "0.25", 1e-3, 100,
             "valid points closer than this may belong to one object (m; hash cell size)"),
      number("MobileObjects.GroupVelocity", K::Real, "0.05", 0, 100,
             "velocity difference of points of one object, absolute part (m/s)"),
      number("MobileObjects.GroupVelocityRel", K::Real, "0.3", 0, 100,
             "... plus this fraction of the faster point's speed"),
      number("MobileObjects.MinObjectPoints", K::Int, "3", 1, 100000,
             "fewest valid mobile points of an object"),
      number("MobileObjects.MinObjectFrames", K::Int, "5", 1, 100000,
             "an object is reported after this many observations in a row with significant "
             "motion (ReportSigmas)"),
      number("MobileObjects.ReportSigmas", K::Real, "4", 0, 1000,
             "an object is reported while its velocity relative to the static background (the "
             "apparent velocity that camera-pose errors give static map points there) exceeds "
             "this many standard errors (its points' noise, the measured static scatter)"),
      number("MobileObjects.RetireAfter", K::Real, "0.5", 0, 1000,
             "a reported object whose motion is not significant for this long is retired (s)"),
      number("MobileObjects.MaxControls", K::Int, "200", 0, 100000,
             "static map points followed to measure the apparent velocity of static points; "
             "0 = no camera-pose term"),
      number("MobileObjects.AssociationRadius", K::Real, "0.5", 1e-3, 100,
             "an object keeps its id within this distance of its predicted position (m)"),
      number("MobileObjects.DropAfter", K::Real, "1.0", 0, 1e6,
             "an object unseen this long is dropped (s)"),
      number("MobileObjects.MaxCandidates", K::Int, "1000", 1, 1000000,
             "live candidate mobile points at most (bounds the work per frame)"),
      number("MobileObjects.MaxNewPerFrame", K::Int, "300", 0, 1000000,
             "candidates started per frame at most"),
      number("MobileObjects.MarkDynamic", K::Bool, "0", 0, 1,
             "1: before tracking, keypoints of mobile points and inside predicted object boxes "
             "(at the object's depth) are dynamic: a moving object does not move the camera"),
      number("MobileObjects.BoxMargin", K::Real, "8", 0, 1000,
             "MarkDynamic: predicted object boxes grow by this (px)"),
      number("MobileObjects.BoxDepthMargin", K::Real, "0.15", 0, 100,
             "MarkDynamic: keypoints this far outside the object's depth range stay static (m)"),
      number("MobileObjects.StaticPlaneTolerance", K::Real, "0.03", 0, 10,
             "seeds this close to a static plane never start candidates (m)"),
      number("MobileObjects.EdgeGap", K::Real, "0.1", 0, 0.99,
             "depth edges: a keypoint whose patch reaches a surface nearer than its depth z by "
             "more than EdgeGap * z + 3 sqrt(2) sigma(z) is beyond an occluding edge (its image "
             "position follows the occluder) and is no mobile point; 0 = off"),
  };
}
}  // namespace motionslam

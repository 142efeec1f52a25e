// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of Filters.* (keypoint filters, filter/keypoint_filter.h) and Perception.*
// (detector, segmenter, dense flow, perception/perception.h).
#include "settings_schema_parts.h"

namespace motionslam {
using schema_detail::kInf;
using schema_detail::number;

std::vector<KeySpec> schema_part_filters() {
  using K = ValueKind;
  auto text = [](const std::string& key, const std::string& def, std::vector<std::string> choices,
                 const std::string& doc) {
    return KeySpec{key, K::String, def, false, -kInf, kInf, std::move(choices), doc};
  };
  return {
      KeySpec{"Filters.Type",
              K::StringList,
              "none",
              false,
              -kInf,
              kInf,
              {"none", "semantic", "bbox", "bbox_reduction", "flow_median", "flow_rigid",
               "epipolar", "combined", "oracle"},
              "keypoint filter; several (a,b) form a chain: a keypoint is dynamic when any says "
              "so, and the first that says so is recorded"},
      number("Filters.BboxReduction.ThresholdPx", K::Int, "2", 0, 1000,
             "bbox_reduction: a pixel in a dynamic box is dynamic within this L1 distance of a "
             "pixel segmented as the box's class (px)"),
      number("Filters.FlowMedian.DeltaPx", K::Real, "2", 0, 1000,
             "flow_median: a keypoint in a dynamic box is dynamic when a flow component differs "
             "from the image median by more than this (px)"),
      number("Filters.FlowRigid.ThresholdPx", K::Real, "1.5", 0, 1000,
             "flow_rigid: base threshold on |measured - rigid flow| (px)"),
      number("Filters.FlowRigid.DepthSigmas", K::Real, "3", 0, 1000,
             "flow_rigid: plus this many standard deviations of the rigid flow's error from "
             "depth noise"),
      number("Filters.FlowRigid.DepthNoise", K::Real, "1", 0, 100,
             "flow_rigid: scale of the depth noise model sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m"),
      number("Filters.FlowRigid.RelativeError", K::Real, "0", 0, 10,
             "flow_rigid: tolerance added per pixel of a static point's predicted image motion "
             "(the flow errs more over larger motions, e.g. with frames dropped in between)"),
      number("Filters.FlowRigid.Refine", K::Bool, "0", 0, 1,
             "flow_rigid: 1: refine the predicted camera motion on the flow of the keypoints "
             "outside dynamic boxes (robust Gauss-Newton); without a prediction it always does"),
      number(
          "Filters.Epipolar.ThresholdPx", K::Real, "1", 0, 1000,
          "epipolar: a tracked keypoint farther than this from its epipolar line is dynamic (px)"),
      number("Filters.Epipolar.RansacPx", K::Real, "0.7", 0.01, 100,
             "epipolar: RANSAC inlier distance when fitting F (px)"),
      number("Filters.Epipolar.LkWindow", K::Int, "9", 5, 101,
             "epipolar: pyramidal Lucas-Kanade window (px)"),
      number("Filters.Epipolar.LkLevels", K::Int, "1", 0, 8,
             "epipolar: Lucas-Kanade pyramid levels above the image (tracks start at the motion "
             "model's prediction; without one two levels more)"),
      number("Filters.Epipolar.LkIterations", K::Int, "10", 1, 100,
             "epipolar: Lucas-Kanade iterations per pyramid level (at most; 0.05 px stops)"),
      number("Filters.Epipolar.VoteFraction", K::Real, "0.3", 0, 1,
             "object vote: an object or segment with at least this fraction of its tracked "
             "keypoints dynamic is dynamic as a whole (1 = no vote)"),
      number("Filters.Epipolar.VoteMinPoints", K::Int, "3", 1, 100000,
             "object vote: ...and at least this many dynamic keypoints"),
      text("Filters.Combined.Geometric", "flow_rigid", {"flow_rigid", "epipolar"},
           "combined: the geometric evidence next to bbox_reduction"),
      number("Filters.Combined.ClusterRadiusPx", K::Real, "30", 0, 1000,
             "combined: a geometric verdict outside dynamic regions needs support within this "
             "radius (px)"),
      number("Filters.Combined.ClusterMinPoints", K::Int, "3", 1, 1000,
             "combined: ...from at least this many geometric verdicts (itself included)"),
      number("Filters.Combined.DepthMarginM", K::Real, "0.4", 0, 100,
             "combined: a geometric verdict alone in a dynamic box counts within this depth of "
             "the box's object (median depth of its bbox_reduction keypoints) (m; 0 = always)"),
      number("Filters.Floor.CellFraction", K::Real, "0.25", 0, 1,
             "in each cell of an 8 x 6 grid at least this fraction of the keypoints stays static "
             "(marginal geometric verdicts taken back, weakest first; 0: none)"),
      number("Filters.Floor.MarginalScore", K::Real, "2", 1, 1000,
             "a geometric verdict whose residual is below this times its threshold is marginal"),
      number("Filters.Floor.MinStatic", K::Int, "150", 0, 100000,
             "at least this many keypoints of a frame stay static (any geometric verdict taken "
             "back, weakest first; detector and segmenter verdicts never)"),
      number("Filters.Refill.MinFraction", K::Real, "0.2", 0, 1,
             "when the filters leave at least this fraction of a frame's keypoints dynamic, "
             "ORB features are extracted again outside them, so that the tracker gets its "
             "whole budget of keypoints on the rest of the image (0: never)"),
      number("Filters.Refill.RadiusPx", K::Real, "16", 0, 1000,
             "refill: no new feature within this of a dynamic keypoint (or half its patch, if "
             "larger) (px)"),
      number("Filters.Combined.OcclusionPx", K::Real, "32", 0, 1000,
             "combined: outside dynamic boxes, a geometric verdict within this distance of a "
             "bbox_reduction keypoint more than DepthMarginM nearer is flow bleeding across an "
             "occlusion edge and does not count (px; 0 = no test)"),
      // ---- perception ----
      text("Perception.ModelDir", "", {},
           "folder relative model paths resolve against; $MOTIONSLAM_MODELS overrides it"),
      text("Perception.DataDir", "", {},
           "folder of file/sim sources and ground truth (rgbd_slam: the sequence folder)"),
      number("Perception.EveryNth", K::Int, "1", 1, 1000,
             "run detector and segmenter every k-th frame (the others reuse the last output)"),
      number("Perception.Threaded", K::Bool, "1", 0, 1,
             "1: the segmenter runs beside the detector on a second thread"),
      number("Perception.Async", K::Bool, "1", 0, 1,
             "1: the networks (darknet, onnx) run on their own thread and never hold up "
             "tracking; each frame takes the newest result, carried to it by the optical flow "
             "(inline with System.Deterministic: 1)"),
      number("Perception.MaxAgeS", K::Real, "0.5", 0, 100,
             "with Perception.Async: a result inferred on a frame older than this is not used (s)"),
      number("Perception.AsyncNice", K::Int, "10", 0, 19,
             "with Perception.Async: the inference thread's nice value, so that tracking gets the "
             "CPU first on a loaded machine (0: the process's)"),
      text("Perception.Detector.Type", "none", {"none", "darknet", "onnx", "file", "sim"},
           "object detector"),
      text("Perception.Detector.Model", "", {}, "darknet .weights or .onnx file"),
      text("Perception.Detector.Config", "", {}, "darknet .cfg file"),
      text("Perception.Detector.Classes", "", {}, "class names file, one per line"),
      text("Perception.Detector.File", "", {},
           "file: detections 'timestamp class confidence u0 v0 u1 v1' (relative to DataDir)"),
      number("Perception.Detector.InputSize", K::Int, "320", 32, 4096,
             "network input width = height (px, multiple of 32)"),
      number("Perception.Detector.Confidence", K::Real, "0.3", 0, 1, "minimum detection score"),
      number("Perception.Detector.Nms", K::Real, "0.45", 0, 1, "non-maximum suppression IoU"),
      KeySpec{"Perception.Detector.DynamicClasses",
              K::StringList,
              "person",
              false,
              -kInf,
              kInf,
              {},
              "classes that are potentially dynamic (e.g. person,dog,car)"},
      text("Perception.Segmenter.Type", "none", {"none", "onnx", "file", "sim"},
           "semantic segmenter"),
      text("Perception.Segmenter.Model", "", {}, ".onnx file (scores 1xCxHxW or 1xHxWxC)"),
      text("Perception.Segmenter.Classes", "", {},
           "class names file ('name' or 'index name' per line); names matching "
           "Detector.DynamicClasses are dynamic"),
      text("Perception.Segmenter.Dir", "", {},
           "file: folder of <timestamp>.png class-index masks (relative to DataDir)"),
      number("Perception.Segmenter.InputSize", K::Int, "257", 16, 4096,
             "network input width = height (px)"),
      number("Perception.Segmenter.Mean", K::RealList, "127.5,127.5,127.5", -1e4, 1e4,
             "subtracted per channel (network channel order)"),
      number("Perception.Segmenter.Scale", K::RealList, "0.00784313725490196", -1e4, 1e4,
             "then multiplied (one value, or three per channel, e.g. 1/std)"),
      number("Perception.Segmenter.SwapRB", K::Bool, "1", 0, 1, "1: the network takes RGB"),
      number("Perception.Segmenter.DynamicClassIds", K::RealList, "15", 0, 255,
             "class indices that are potentially dynamic (VOC person = 15)"),
      text("Perception.Flow.Type", "none",
           {"none", "dis_ultrafast", "dis_fast", "dis_medium", "farneback", "file"},
           "dense optical flow"),
      text("Perception.Flow.Dir", "", {},
           "file: folder of <timestamp>.flo, flow from that frame to the previous one"),
  };
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of System.LoopClosing and Loop.*: place recognition and loop closing.
#include "settings_schema_parts.h"

namespace motionslam {

std::vector<KeySpec> schema_part_loop() {
  using K = ValueKind;
  using schema_detail::kInf;
  using schema_detail::number;
  return {
      number("System.LoopClosing", K::Bool, "1", 0, 1,
             "1: detect and close loops (the keyframe database serves relocalisation either way)"),
      KeySpec{"Loop.Vocabulary",
              K::String,
              "",
              false,
              0,
              0,
              {},
              "ORB vocabulary file (apps/train_vocabulary); relative paths from the settings "
              "file's folder; empty: orb_vocabulary.msv next to the settings file, else the "
              "one shipped in config/"},
      KeySpec{"Loop.Database",
              K::String,
              "bow",
              false,
              -kInf,
              kInf,
              {"bow", "lsh"},
              "place recognition for loops and relocalisation: bow = the vocabulary's inverted "
              "index; lsh = FLANN LSH over keyframe descriptors with descriptor voting (not "
              "reproducible: refused with System.Deterministic 1); docs/loop/README.md compares "
              "them"},
      number("Loop.Consistency", K::Int, "3", 1, 100,
             "consecutive keyframes whose loop candidates must agree on a place"),
      number("Loop.MinKeyFrames", K::Int, "10", 1, 100000,
             "keyframes in the map, and since the last loop, before a loop is searched"),
      number("Loop.RansacIterations", K::Int, "300", 1, 100000,
             "3D-3D RANSAC iterations of the loop verification"),
      number("Loop.MinInliers", K::Int, "20", 3, 100000, "RANSAC inliers a loop candidate needs"),
      number("Loop.MinMatches", K::Int, "40", 3, 100000,
             "pose inliers after the projection search that accept a loop"),
      number("Loop.ConfirmKeyFrames", K::Int, "2", 1, 100,
             "consecutive keyframes that must find the loop's points where the first one's "
             "correction puts them before the loop is closed (1: the verifying one alone)"),
      number("Loop.CovisibilityEdges", K::Int, "100", 1, 100000,
             "covisibility weight (shared points) of the essential graph's edges"),
      number("Loop.GlobalBA", K::Bool, "0", 0, 1,
             "1: a global bundle adjustment of every keyframe and point after each loop's pose "
             "graph (its own thread; in order in deterministic runs)"),
      number("Loop.GlobalBAIterations", K::Int, "10", 1, 1000,
             "iterations of each of the global bundle adjustment's two passes"),
  };
}

}  // namespace motionslam

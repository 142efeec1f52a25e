// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Pose-graph optimisation with Ceres: keyframe poses T_cw as nodes, relative-pose measurements
/// T_ij = T_iw * T_jw^-1 (the pose of camera j in camera i) as edges, rigid (no scale: RGB-D).
/// The residual of an edge is log(T_ij_meas^-1 * T_iw * T_jw^-1) (translation in m, rotation
/// in rad), weighted by the edge's weight; some nodes are held fixed. Used for loop correction
/// over the essential graph (spanning tree, strong covisibility, loop edges).

#include <cstdint>
#include <vector>

#include "motionslam/core/se3.h"

namespace motionslam {

struct PoseGraph {
  struct Node {
    SE3 T_cw;            ///< world-to-camera, optimised in place
    bool fixed = false;  ///< held constant
  };
  struct Edge {
    int i = 0, j = 0;   ///< node indices
    SE3 T_ij;           ///< measured pose of camera j in camera i (T_iw * T_jw^-1)
    double weight = 1;  ///< > 0, scales the residual
  };
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  /// Throws Error for indices out of range, i == j, non-finite poses or weights <= 0.
  void validate() const;
};

struct PoseGraphOptions {
  int max_iterations = 20;
  void validate() const;
};

struct PoseGraphResult {
  double initial_cost = 0, final_cost = 0;  ///< Ceres costs (0.5 * sum of squared residuals)
  int iterations = 0;
  bool usable = false;  ///< the solver ended with a usable solution
};

/// Optimises the free nodes of `g` in place. Deterministic (one thread).
PoseGraphResult optimize_pose_graph(PoseGraph& g, const PoseGraphOptions& opt = {});

}  // namespace motionslam

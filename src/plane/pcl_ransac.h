// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// One RANSAC plane hypothesis search with PCL's sample consensus, seeded.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "motionslam/plane/plane_segmenter.h"

namespace motionslam::plane_detail {

enum class RansacModel { Plane, Horizontal, Vertical };

struct RansacPlane {
  bool found = false;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0f;
  size_t inliers = 0;  ///< among the scored points
};

struct RansacParams {
  RansacModel model = RansacModel::Plane;
  Eigen::Vector3f axis = Eigen::Vector3f::UnitZ();  ///< up, for Horizontal and Vertical
  double eps_angle_rad = 0.0;                       ///< Horizontal / Vertical tolerance
  double threshold_m = 0.03;
  int max_iterations = 200;
  double probability = 0.99;
  double sample_radius_m = 0.0;  ///< 0: global sampling
  uint32_t seed = 0;
};

/// Silences PCL's console (process-wide, once): RANSAC reports every degenerate sample triple it
/// skips as an error, which is routine here.
void quiet_pcl();

/// RANSAC (pcl::RandomSampleConsensus) over points[idx] (at least 3) with the PCL model of
/// `params.model` (SampleConsensusModelPlane / PerpendicularPlane / ParallelPlane).
RansacPlane ransac_plane(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& idx,
                         const RansacParams& params);

}  // namespace motionslam::plane_detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The follower's obstacle rule: whether the corridor ahead of a ground robot whose camera SLAM
/// tracks is blocked by map points that the current frame confirms, leaving out the mobile
/// objects it follows or passes (slam_node's FOLLOW_TARGET.obstacle_ahead; no LCM here).

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"
#include "motionslam/plane/plane_segmenter.h"

namespace motionslam {

/// T_wr from T_wc for a level camera `height_m` above the ground looking along the robot's x
/// (robot frame: x forward, y left, z up, origin on the ground under the camera).
Eigen::Isometry3f robot_pose_from_camera(const SE3& T_wc, double height_m);

struct ObstacleAheadOptions {
  ObstacleOptions corridor;      ///< Planes.Obstacle.*: the corridor and its point count
  double camera_height_m = 0.2;  ///< Lcm.Slam.CameraHeightM: camera above the ground (m)
  /// Lcm.Slam.MobileClearanceM: corridor points within this horizontal distance (m) of a mobile
  /// object do not count, nor do points farther ahead than the followed target less it.
  double mobile_clearance_m = 0.4;
  /// Lcm.Slam.ObstacleDepthMinM: the depth camera's minimum range (camera z, m): a point nearer
  /// with no depth reading around it still counts, a farther one does not.
  double depth_min_m = 0.5;
};

/// What the rule looks at, from one tracked frame.
struct ObstacleAheadInput {
  const std::vector<Eigen::Vector3f>* points = nullptr;  ///< map points (world), as segmented
  const PlaneSegmentation* segmentation = nullptr;       ///< their planes (ground left out)
  SE3 T_wc;                                              ///< the frame's camera pose
  std::vector<Vec3> mobile_w;  ///< positions of the frame's mobile objects (world, m)
  /// The frame's raw depth (CV_16UC1, camera.depth_factor units per metre); empty: no check.
  cv::Mat depth;
  PinholeRgbd camera;  ///< of the depth image
  /// Robot-frame x (m) of the followed target; +infinity without one.
  double target_x_m = std::numeric_limits<double>::infinity();
};

/// True when at least corridor.min_points corridor points count: points of the corridor
/// (find_obstacles) except those near a mobile object or beyond the target, and those the
/// depth image does not confirm: it sees through them (the nearest reading within 2 pixels more
/// than 0.15 m + 5 % behind), reads nothing around them (unless nearer than depth_min_m), or
/// they lie outside the view or within 0.1 m of the camera.
bool obstacle_ahead(const ObstacleAheadInput& in, const ObstacleAheadOptions& o);

}  // namespace motionslam

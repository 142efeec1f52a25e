// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The browser viewer of a robot run over LCM (program viewer --lcm-url): subscribes to the
/// pipeline's channels and keeps a viewer::Scene that a viewer::Server pushes to browsers, so a
/// run on the robot is watched from another computer.
///
///   SLAM_POSE        the camera pose (world frame of the map) and trajectory; a new map_id
///                    starts the scene again; STATE_INPUT_STALE shows in the status line
///   SLAM_MAP_POINTS  the map points (ids: their index in the newest request)
///   SLAM_PLANES      planes (box from their inliers in the request they answer), and the points
///                    coloured by plane label as in map.ply
///   MOBILE_OBJECTS   mobile objects (position, velocity; a 0.3 m box: the message has no extent)
///   FOLLOW_TARGET    the target id and obstacle flags, in the status line
///   ODOMETRY         the robot's odometry pose, in the status line
/// Keyframes and the camera image are not on these channels (rgbd_slam --viewer shows them).
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "motionslam/lcm/nested_types.h"
#include "motionslam/lcm/node.h"
#include "motionslam/viewer/scene.h"
#include "motionslam_lcm/follow_target_t.hpp"
#include "motionslam_lcm/map_points_t.hpp"
#include "motionslam_lcm/odometry_t.hpp"
#include "motionslam_lcm/slam_pose_t.hpp"

namespace motionslam {
namespace lcmio {

class ViewerNode : public Node {
 public:
  /// `changed` is called after each message that changed the scene (e.g. Server::notify).
  ViewerNode(std::shared_ptr<::lcm::LCM> lcm, viewer::Scene& scene, std::function<void()> changed,
             Clock clock = steady_utime);
  /// Refreshes the status line (ages of the inputs, on this node's clock).
  void tick(int64_t now_utime) override;
  std::string summary() const;

 private:
  bool on_pose(const motionslam_lcm::slam_pose_t& m, int64_t recv);
  bool on_points(const motionslam_lcm::map_points_t& m, int64_t recv);
  bool on_planes(const motionslam_lcm::planes_t& m, int64_t recv);
  bool on_objects(const motionslam_lcm::mobile_objects_t& m, int64_t recv);
  bool on_target(const motionslam_lcm::follow_target_t& m, int64_t recv);
  bool on_odometry(const motionslam_lcm::odometry_t& m, int64_t recv);
  void publish_frame();
  std::string status_json() const;

  viewer::Scene& scene_;
  std::function<void()> changed_;
  viewer::FrameView frame_;
  int32_t map_id_ = -1;
  int8_t state_ = 0;
  std::deque<motionslam_lcm::map_points_t> requests_;  ///< the newest few, for SLAM_PLANES
  size_t n_points_ = 0, n_planes_ = 0;
  bool has_target_ = false, obstacle_ahead_ = false, obstacle_stale_ = false;
  int32_t target_id_ = -1;
  float odom_[3] = {0, 0, 0};
  int64_t last_pose_recv_ = -1, last_odom_recv_ = -1, now_ = 0;
  uint64_t poses_ = 0, maps_ = 0;
};

}  // namespace lcmio
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// mbot_sim's camera mode: renders the robot camera's RGB-D view of the simulated room (walls
/// and the walking target as a person, with the sim module) and makes RGBD_FRAME messages, so
/// that the loop closes through slam_node. The camera sits on the robot at `height_m`, looking
/// along the robot's x axis (camera frame: x right, y down, z forward).

#include <cstdint>
#include <memory>

#include "motionslam/control/mbot_sim.h"
#include "motionslam/lcm/mbot_sim_node.h"
#include "motionslam_lcm/rgbd_frame_t.hpp"

namespace motionslam::lcmio {

struct CameraPerceptionOptions {
  double height_m = 0.2;  ///< camera height above the floor
  bool compress = true;   ///< JPEG colour and PNG-16 depth (else raw BGR8 and raw u16)
  int jpeg_quality = 90;  ///< [1, 100]
  uint64_t seed = 1;      ///< sensor noise
};

class CameraPerception {
 public:
  /// Builds the rendered world from the simulated one (room size, target path and speed).
  CameraPerception(const control::MbotSimOptions& sim, const CameraPerceptionOptions& o);
  ~CameraPerception();
  CameraPerception(CameraPerception&&) noexcept;
  CameraPerception& operator=(CameraPerception&&) noexcept;

  /// The robot camera's view at the simulation's current time and pose.
  motionslam_lcm::rgbd_frame_t render(const control::MbotSim& sim, int64_t utime);
  /// A hook for MbotSimNode that renders and publishes RGBD_FRAME.
  MbotSimNode::PerceptionHook hook();
  int64_t frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionslam::lcmio

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// The inside of sim::World (internal to sim): geometry, textures, object motion models.

#include <limits>
#include <memory>
#include <vector>

#include "cutout.h"
#include "motionslam/sim/background.h"
#include "motionslam/sim/world.h"
#include "polyline.h"
#include "scene.h"

namespace motionslam::sim::detail {

/// One moving object: its motion model and its geometry.
struct SimObject {
  ObjectSpec spec;
  int id = 0;
  Polyline path;               // motion waypoints
  Vec3 cross_origin{0, 0, 0};  // crossing: position at cross_time
  Vec3 cross_dir{1, 0, 0};     // crossing: unit direction of motion
  double cross_time = 0;       // crossing
  int pusher = 0;              // pushed_box: index of the pushing person
  double s_contact = std::numeric_limits<double>::infinity();  // pushed_box: pusher's distance
  double s_release = std::numeric_limits<double>::infinity();  // ... at contact and release
  double push_t0 = std::numeric_limits<double>::infinity();    // person: arms forward from
  double push_t1 = -std::numeric_limits<double>::infinity();   // ... until
  std::vector<std::unique_ptr<Texture>> textures;
  std::vector<Part> parts;   // person: torso neck head arm_l arm_r leg_l leg_r; box: one
  std::vector<Vec3> joints;  // person: where each part hangs from, body frame
  std::shared_ptr<const Cutout> cutout;  // cutout: drawn as a billboard, no parts
};

/// A cut-out placed at one time (its billboard turns to face each camera).
struct PosedCutout {
  const Cutout* cutout = nullptr;
  SE3 T_wo;  // bottom centre, z up
  uint8_t instance = 0;
};

struct WorldImpl {
  Scenario scenario;
  std::vector<std::unique_ptr<Texture>> textures;
  Part static_part;  // room and furniture, instance 0
  std::vector<SimObject> objects;
  Polyline camera_path;  // robot
  Mat3 camera_base_R = Mat3::Identity();
  Vec3 light_w{0.35, 0.55, 0.76};                // unit direction towards the light
  std::shared_ptr<const Background> background;  // a real background: the camera path

  /// Distance travelled by object i at t (waypoints, linear; 0 otherwise).
  double travelled(const SimObject& o, double t) const;
  ObjectState state(const SimObject& o, double t) const;
  SE3 camera_pose(double t) const;
  /// The background's camera at time t (frame poses, interpolated between frames).
  SE3 background_pose(double t) const;
  /// Every part placed at time t: the static scene first, then the objects in id order.
  void posed_parts(double t, std::vector<PosedPart>& out) const;
  /// Every cut-out placed at time t, in id order.
  void posed_cutouts(double t, std::vector<PosedCutout>& out) const;
};

}  // namespace motionslam::sim::detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A synthetic world: a textured room with furniture, moving objects (people walking, boxes,
/// a box pushed by a person, people cut out of real images) and the scenario's camera path, all
/// queryable at any time t (seconds since the first frame). World frame: z up, floor at z = 0,
/// metres. With a background (scenario.h) there is no room: the camera path is the background's
/// ground truth (sim::Background), and the objects are composited into its real frames. Render
/// it with sim::Renderer (renderer.h). Files are read only for what the scenario names (the
/// background's lists and ground truth, cut-out images), all in the constructor.

#include <memory>
#include <string>
#include <vector>

#include "motionslam/core/se3.h"
#include "motionslam/sim/scenario.h"

namespace motionslam::sim {

namespace detail {
struct WorldImpl;
}

/// State of one moving object at one time.
struct ObjectState {
  int id = 0;              ///< 1..N, the value of its pixels in instance masks
  std::string kind;        ///< person | box | pushed_box
  std::string class_name;  ///< semantic class (e.g. person, box, chair)
  /// Body pose T_wo: origin at the centre of the object's bottom (a person: on the floor between
  /// the feet), x forward (direction of walking), z up.
  SE3 T_wo;
  Vec3 velocity_w{0, 0, 0};  ///< linear velocity of the body origin, world frame (m/s)
  double yaw_rate = 0;       ///< rad/s about world z
  bool moving = false;       ///< speed or yaw rate non-zero
};

class Background;

class World {
 public:
  /// Builds the room, furniture, textures and objects of a scenario (validated here; the
  /// camera path must stay inside the room over the scenario's frames), or opens its background
  /// and cut-outs. Throws Error naming the key (and the file). Takes about 0.1-0.3 s (textures;
  /// a background: reading a few of its depth images); then everything is const and thread-safe.
  explicit World(Scenario scenario);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  const Scenario& scenario() const;
  /// Number of moving objects (ids 1..N).
  int num_objects() const;
  /// State of object `id` (1..N) at time t.
  ObjectState object_state(int id, double t) const;
  /// States of all objects at time t, in id order.
  std::vector<ObjectState> object_states(double t) const;
  /// T_wc of the scenario's camera path at time t (camera frame: x right, y down, z forward).
  SE3 camera_pose(double t) const;
  /// Time of frame i (s since frame 0): i / fps rounded to whole microseconds, as written; with
  /// a moving background, its timestamp minus the first one's.
  double frame_time(int i) const;
  /// The real background, or nullptr (a synthetic room).
  const Background* background() const;

  /// Internal geometry, for the renderer.
  const detail::WorldImpl& impl() const { return *impl_; }

 private:
  std::unique_ptr<detail::WorldImpl> impl_;
};

/// Camera rotation R_wc looking along `forward` (world) with the image's up towards world +z.
Mat3 look_rotation(const Vec3& forward);

}  // namespace motionslam::sim

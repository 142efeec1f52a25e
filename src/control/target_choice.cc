// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/control/target_choice.h"

#include <cmath>

namespace motionslam::control {

int TargetChooser::choose(const std::vector<TargetCandidate>& objects, const Vec3& camera_w) {
  int best = -1;
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].id == current_) return static_cast<int>(i);
  double best_d = 0;
  for (size_t i = 0; i < objects.size(); ++i) {
    const TargetCandidate& o = objects[i];
    if (o.velocity_w.norm() < min_speed_mps_) continue;
    const double d = (o.position_w - camera_w).norm();
    if (best < 0 || o.n_points > objects[best].n_points ||
        (o.n_points == objects[best].n_points && d < best_d)) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  current_ = best >= 0 ? objects[best].id : -1;
  return best;
}

FollowTarget target_in_robot_frame(const TargetCandidate& c, const Eigen::Isometry3f& T_rw) {
  const Eigen::Vector3f pw = c.position_w.cast<float>(), vw = c.velocity_w.cast<float>();
  const Eigen::Vector3f pr = T_rw * pw, vr = T_rw.linear() * vw;
  FollowTarget t;
  t.has_target = true;
  t.target_id = c.id;
  t.x = pr.x(), t.y = pr.y(), t.angle = std::atan2(pr.y(), pr.x());
  t.vx = vr.x(), t.vy = vr.y();
  return t;
}

}  // namespace motionslam::control

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Object motion and camera paths: velocities are the derivatives of the poses, the pushed box
// waits for its push, the loop closes, the robot camera is planar at 0.2 m, crossings cross.
#include <gtest/gtest.h>

#include <cmath>

#include "motionslam/core/error.h"
#include "motionslam/sim/world.h"
#include "sim_test_util.h"

namespace motionslam::sim {
namespace {
using testing::scenario_file;

double deg(double rad) {
  return rad * 180 / M_PI;
}

TEST(World, VelocitiesAreDerivativesOfPoses) {
  for (const char* name : {"walking_xyz", "walking_static", "box_push", "box_cross"}) {
    SCOPED_TRACE(name);
    const World w(load_scenario(scenario_file(name)));
    const double h = 1e-4;
    int samples = 0, off = 0;
    for (double t = 0.013; t < 10; t += 0.05) {
      for (int id = 1; id <= w.num_objects(); ++id) {
        const Vec3 fd = (w.object_state(id, t + h).T_wo.translation() -
                         w.object_state(id, t - h).T_wo.translation()) /
                        (2 * h);
        const Vec3 v = w.object_state(id, t).velocity_w;
        ++samples;
        off += (fd - v).norm() > 1e-3;
      }
    }
    // Only samples within 0.1 mm of a corner or a start/stop can disagree.
    EXPECT_LE(off, samples / 100 + 1) << off << " of " << samples;
  }
}

TEST(World, PeopleTurnSmoothlyAndStayOnTheFloor) {
  const World w(load_scenario(scenario_file("walking_static")));
  for (int id = 1; id <= w.num_objects(); ++id) {
    double prev_yaw = 0;
    for (int i = 0; i < 300; ++i) {
      const ObjectState st = w.object_state(id, w.frame_time(i));
      EXPECT_NEAR(st.T_wo.translation().z(), 0.0, 1e-12);
      const Vec3 x = st.T_wo.rotation() * Vec3::UnitX();
      EXPECT_NEAR(x.z(), 0.0, 1e-12);
      const double yaw = std::atan2(x.y(), x.x());
      if (i > 0) {
        EXPECT_LT(std::abs(std::remainder(yaw - prev_yaw, 2 * M_PI)), 40 * M_PI / 180) << i;
      }
      prev_yaw = yaw;
      if (st.moving) {
        EXPECT_NEAR(st.velocity_w.norm(), w.scenario().objects[id - 1].speed_mps, 1e-9);
      }
    }
  }
}

TEST(World, PushedBoxWaitsForThePushThenMovesAndStops) {
  const World w(load_scenario(scenario_file("box_push")));
  ASSERT_EQ(w.object_state(2, 0).kind, "pushed_box");
  const Vec3 p0 = w.object_state(2, 0).T_wo.translation();
  double t_start = -1, t_stop = -1;
  for (int i = 0; i < w.scenario().frames; ++i) {
    const double t = w.frame_time(i);
    const ObjectState b = w.object_state(2, t);
    if (t_start < 0 && b.moving) t_start = t;
    if (t_start >= 0 && t_stop < 0 && !b.moving) t_stop = t;
    if (t_start < 0) {
      EXPECT_EQ(b.T_wo.translation(), p0) << t;
    }
  }
  EXPECT_GT(t_start, 1.0);  // static for a while first
  EXPECT_LT(t_start, 3.0);
  EXPECT_GT(t_stop, t_start + 2.0);
  const Vec3 p_end = w.object_state(2, w.frame_time(w.scenario().frames - 1)).T_wo.translation();
  EXPECT_NEAR((p_end - p0).norm(), w.scenario().objects[1].push_distance_m, 0.01);
  // When it moves, it moves with the person.
  const double t_mid = 0.5 * (t_start + t_stop);
  EXPECT_NEAR((w.object_state(2, t_mid).velocity_w - w.object_state(1, t_mid).velocity_w).norm(), 0,
              1e-12);
}

TEST(World, LoopReturnsToItsStart) {
  const World w(load_scenario(scenario_file("loop")));
  const int n = w.scenario().frames;
  const SE3 a = w.camera_pose(0), b = w.camera_pose(w.frame_time(n - 1));
  EXPECT_LT((a.translation() - b.translation()).norm(), 0.03);
  EXPECT_LT(deg((a.inverse() * b).angle()), 1.0);
  double length = 0, max_rot = 0;
  for (int i = 1; i < n; ++i) {
    const SE3 p = w.camera_pose(w.frame_time(i - 1)), q = w.camera_pose(w.frame_time(i));
    length += (q.translation() - p.translation()).norm();
    max_rot = std::max(max_rot, deg((a.inverse() * q).angle()));
  }
  EXPECT_GT(length, 5.0);
  EXPECT_GT(max_rot, 170.0);  // it went all the way round
}

TEST(World, RobotFollowCameraIsPlanarAtTwentyCentimetres) {
  const World w(load_scenario(scenario_file("robot_follow")));
  const double pitch = w.scenario().camera_path.pitch_deg * M_PI / 180;
  double moved = 0;
  Vec3 prev = w.camera_pose(0).translation();
  for (int i = 0; i < w.scenario().frames; ++i) {
    const double t = w.frame_time(i);
    const SE3 T = w.camera_pose(t);
    EXPECT_NEAR(T.translation().z(), 0.2, 1e-12);
    const Mat3 R = T.rotation_matrix();
    EXPECT_NEAR(R.col(0).z(), 0.0, 1e-12);              // no roll: image x horizontal
    EXPECT_NEAR(R.col(2).z(), std::sin(pitch), 1e-12);  // constant pitch
    moved += (T.translation() - prev).norm();
    prev = T.translation();
    // The person stays ahead, in view, about distance_m away.
    const Vec3 p = T.inverse() * (w.object_state(1, t).T_wo.translation() + Vec3(0, 0, 0.5));
    EXPECT_GT(p.z(), 0.5);
    EXPECT_LT(std::abs(p.x() / p.z()), 0.6);
  }
  EXPECT_GT(moved, 5.0);
}

TEST(World, CrossingBoxCrossesTheOpticalAxisAtItsDistance) {
  const World w(load_scenario(scenario_file("box_cross"),
                              {"objects.0.distance_m=3", "objects.0.speed_mps=0.2"}));
  const double tc = w.frame_time(w.scenario().frames - 1) / 2;
  const SE3 T_cw = w.camera_pose(0).inverse();
  const ObjectState s = w.object_state(1, tc);
  const Vec3 c = T_cw * s.T_wo.translation();
  EXPECT_NEAR(c.x(), 0, 1e-9);
  EXPECT_NEAR(c.z(), 3.0, 1e-9);
  const Vec3 v_c = T_cw.rotation() * s.velocity_w;
  EXPECT_NEAR(v_c.x(), 0.2, 1e-12);  // left to right: along the camera's +x
  EXPECT_NEAR(v_c.z(), 0.0, 1e-12);
}

TEST(World, TumLikeCameraPaths) {
  const World xyz(load_scenario(scenario_file("walking_xyz")));
  const World rpy(load_scenario(scenario_file("walking_rpy")));
  const World hs(load_scenario(scenario_file("walking_halfsphere")));
  const auto& hp = hs.scenario().camera_path;
  const Vec3 centre = hp.position - hp.radius_m * (hp.look_at - hp.position).normalized();
  double xyz_span = 0, rpy_rot = 0;
  for (int i = 0; i < 300; ++i) {
    const double t = xyz.frame_time(i);
    const SE3 a = xyz.camera_pose(t), b = rpy.camera_pose(t), c = hs.camera_pose(t);
    EXPECT_LT(deg((xyz.camera_pose(0).inverse() * a).angle()), 1e-9);  // xyz: no rotation
    xyz_span = std::max(xyz_span, (a.translation() - xyz.camera_pose(0).translation()).norm());
    EXPECT_LT((b.translation() - rpy.camera_pose(0).translation()).norm(),
              1e-12);  // rpy: no motion
    rpy_rot = std::max(rpy_rot, deg((rpy.camera_pose(0).inverse() * b).angle()));
    EXPECT_NEAR((c.translation() - centre).norm(), hp.radius_m, 1e-9);  // on the sphere
    const Vec3 to_target = (hp.look_at - c.translation()).normalized();
    EXPECT_NEAR(to_target.dot(c.rotation_matrix().col(2)), 1.0, 1e-9);  // looking at the target
  }
  EXPECT_GT(xyz_span, 0.2);
  EXPECT_GT(rpy_rot, 15.0);
}

TEST(World, ObjectsAreQueryableAtAnyTime) {
  Scenario s = testing::empty_room();
  ObjectSpec o = testing::static_box(Vec3(0, 0, 0), Vec3(0.3, 0.3, 0.3));
  o.motion = "linear";
  o.velocity = Vec3(0.1, 0, 0);
  o.start_time_s = 1.0;
  o.duration_s = 2.0;
  s.objects.push_back(o);
  const World w(s);
  EXPECT_EQ(w.object_state(1, -5).T_wo.translation(), Vec3(0, 0, 0));
  EXPECT_FALSE(w.object_state(1, 0.5).moving);
  EXPECT_TRUE(w.object_state(1, 2.0).moving);
  EXPECT_NEAR(w.object_state(1, 2.0).T_wo.translation().x(), 0.1, 1e-12);
  EXPECT_NEAR(w.object_state(1, 100).T_wo.translation().x(), 0.2, 1e-12);
  EXPECT_FALSE(w.object_state(1, 100).moving);
  EXPECT_THROW(w.object_state(2, 0), Error);
  EXPECT_EQ(w.object_states(1.5).size(), 1u);
}

TEST(World, CameraLeavingTheRoomIsAnError) {
  Scenario s = testing::empty_room(Vec3(-2.5, 0, 1.4));
  s.camera_path.type = "xyz";
  s.camera_path.amplitude_m = Vec3(0, 0, 1.0);  // forward and back by 1 m: out through the wall
  s.camera_path.look_at = Vec3(-4, 0, 1.4);
  s.frames = 300;
  try {
    World w(s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("leaves the room"), std::string::npos) << e.what();
  }
}

TEST(World, FrameTimesAreWholeMicroseconds) {
  const World w(load_scenario(scenario_file("walking_xyz")));
  EXPECT_EQ(w.frame_time(0), 0.0);
  EXPECT_EQ(w.frame_time(1), 0.033333);
  EXPECT_EQ(w.frame_time(2), 0.066667);
  EXPECT_EQ(w.frame_time(30), 1.0);
}

}  // namespace
}  // namespace motionslam::sim

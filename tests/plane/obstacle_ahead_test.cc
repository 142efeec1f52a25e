// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The follower's obstacle rule without LCM (plane/obstacle_ahead.h): a block of map points in
// the corridor 0.6 m ahead of a robot whose camera is 0.2 m up, and what makes it no obstacle:
// a mobile object there, the followed target nearer, a depth image that sees through it or reads
// nothing (beyond the camera's minimum range).
#include "motionslam/plane/obstacle_ahead.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace motionslam {
namespace {

// Camera at the world origin looking along +z (x right, y down), 0.2 m above the ground; ten
// points 0.6 m ahead, 0.1 m above the ground (camera y = +0.1), within 5 cm of the centre line.
struct Scene {
  std::vector<Eigen::Vector3f> points;
  PlaneSegmentation segmentation;  // no planes: every point is non-planar
  ObstacleAheadInput in;
  ObstacleAheadOptions o;
  Scene() {
    for (int i = 0; i < 10; ++i)
      points.emplace_back(-0.05f + 0.01f * float(i), 0.1f, 0.6f + 0.005f * float(i));
    in.points = &points;
    in.segmentation = &segmentation;
    in.camera.fx = in.camera.fy = 100;
    in.camera.cx = 32, in.camera.cy = 24;
    in.camera.width = 64, in.camera.height = 48;
    in.camera.depth_factor = 1000;
    o.corridor.min_points = 5;
  }
  /// A depth image reading `z_m` everywhere (0: no reading).
  void depth(double z_m) {
    in.depth = cv::Mat(48, 64, CV_16UC1, cv::Scalar(std::lround(z_m * 1000)));
  }
};

TEST(ObstacleAhead, RobotFrameFromTheCamera) {
  const Eigen::Isometry3f T_wr = robot_pose_from_camera(SE3(), 0.2);
  // The robot's origin is on the ground under the camera, its x along the camera's z, z up.
  EXPECT_NEAR((T_wr.translation() - Eigen::Vector3f(0, 0.2f, 0)).norm(), 0, 1e-6);
  EXPECT_NEAR((T_wr.linear() * Eigen::Vector3f::UnitX() - Eigen::Vector3f::UnitZ()).norm(), 0,
              1e-6);
  EXPECT_NEAR((T_wr.linear() * Eigen::Vector3f::UnitZ() + Eigen::Vector3f::UnitY()).norm(), 0,
              1e-6);
  EXPECT_NEAR((T_wr.linear() * Eigen::Vector3f::UnitY() + Eigen::Vector3f::UnitX()).norm(), 0,
              1e-6);
}

TEST(ObstacleAhead, PointsInTheCorridorBlockTheWay) {
  Scene s;
  EXPECT_TRUE(obstacle_ahead(s.in, s.o));  // no depth image: nothing to check against
  s.o.corridor.min_points = 11;            // more than there are
  EXPECT_FALSE(obstacle_ahead(s.in, s.o));
  s.o.corridor.min_points = 5;
  ObstacleAheadInput none = s.in;
  none.points = nullptr;
  EXPECT_FALSE(obstacle_ahead(none, s.o));
}

TEST(ObstacleAhead, AMobileObjectThereIsNoObstacleOneBesideIs) {
  Scene s;
  s.in.mobile_w = {Vec3(0.0, -0.5, 0.62)};  // up on its body, over the points
  EXPECT_FALSE(obstacle_ahead(s.in, s.o));
  s.in.mobile_w = {Vec3(0.5, -0.5, 0.62)};  // 0.5 m to the side: beyond the clearance
  EXPECT_TRUE(obstacle_ahead(s.in, s.o));
  s.o.mobile_clearance_m = 0;  // no clearance: the object's own points count again
  s.in.mobile_w = {Vec3(0.0, -0.5, 0.62)};
  EXPECT_TRUE(obstacle_ahead(s.in, s.o));
}

TEST(ObstacleAhead, NothingBeyondTheFollowedTarget) {
  Scene s;
  s.in.target_x_m = 0.9;  // the points (0.6 m) lie beyond target - clearance (0.5 m)
  EXPECT_FALSE(obstacle_ahead(s.in, s.o));
  s.in.target_x_m = 1.2;  // 0.6 < 0.8: in the way to the target
  EXPECT_TRUE(obstacle_ahead(s.in, s.o));
}

TEST(ObstacleAhead, TheDepthImageMustConfirmThePoints) {
  Scene s;
  s.depth(0.6);  // reads the points
  EXPECT_TRUE(obstacle_ahead(s.in, s.o));
  s.depth(2.0);  // sees through them: left where someone stood
  EXPECT_FALSE(obstacle_ahead(s.in, s.o));
  s.depth(0.0);  // reads nothing; the points lie beyond the camera's 0.5 m minimum range
  EXPECT_FALSE(obstacle_ahead(s.in, s.o));
  s.o.depth_min_m = 0.7;  // a camera that cannot read at 0.6 m: they count
  EXPECT_TRUE(obstacle_ahead(s.in, s.o));
  // Within 0.1 m of the camera the frame cannot confirm a point: no obstacle with a depth image.
  for (auto& p : s.points) p.z() = 0.08f;
  s.depth(0.08);
  EXPECT_FALSE(obstacle_ahead(s.in, s.o));
  s.in.depth = cv::Mat();
  EXPECT_TRUE(obstacle_ahead(s.in, s.o));
}

}  // namespace
}  // namespace motionslam

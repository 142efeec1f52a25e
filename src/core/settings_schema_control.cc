// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of Control.*, MBot.* and Lcm.*: follow controller, simulated robot, LCM nodes.
#include "settings_schema_parts.h"

namespace motionslam {
using schema_detail::kInf;
using schema_detail::number;

std::vector<KeySpec> schema_part_control() {
  using K = ValueKind;
  return {
      // ---- Control.*: the MBot follow controller (control/follow_controller.h) ----
      number("Control.RateHz", K::Real, "50", 1, 1000,
             "motor commands published per second (the controller's step rate)"),
      number("Control.WatchdogS", K::Real, "0.5", 0.01, 60,
             "motors stop when FOLLOW_TARGET (or odometry, if required) is older than this (s)"),
      number("Control.RequireOdometry", K::Bool, "1", 0, 1,
             "1: stale or missing odometry also trips the watchdog"),
      KeySpec{"Control.OdometrySource",
              K::String,
              "encoders",
              false,
              -kInf,
              kInf,
              {"encoders", "odometry"},
              "robot motion between targets from MBOT_ENCODERS (integrated here) or ODOMETRY"},
      number("Control.FollowDistanceM", K::Real, "0.8", 0.05, 10,
             "distance to keep to the target (m)"),
      number("Control.MaxLinearSpeed", K::Real, "0.5", 0.01, 10, "forward speed limit (m/s)"),
      number("Control.MaxAngularSpeed", K::Real, "2.0", 0.01, 50, "turn rate limit (rad/s)"),
      number("Control.MaxLinearAccel", K::Real, "1.0", 0.01, 100,
             "forward acceleration limit (m/s^2); a watchdog stop ignores it"),
      number("Control.MaxAngularAccel", K::Real, "6.0", 0.01, 1000,
             "angular acceleration limit (rad/s^2); a watchdog stop ignores it"),
      number("Control.AllowReverse", K::Bool, "1", 0, 1,
             "1: back off when the target is closer than the follow distance"),
      number("Control.ExploreSpeed", K::Real, "0.2", 0, 10,
             "Explore: open-loop forward speed while the way is clear (m/s)"),
      number("Control.ExploreTurnRate", K::Real, "1.0", 0.01, 50,
             "Explore: right-turn rate while the way is blocked (rad/s)"),
      number("Control.HeadingKp", K::Real, "2.5", 0, 1000, "heading PD: proportional gain (1/s)"),
      number("Control.HeadingKd", K::Real, "0.05", 0, 1000, "heading PD: derivative gain (-)"),
      number("Control.DistanceKp", K::Real, "1.2", 0, 1000, "distance PD: proportional gain (1/s)"),
      number("Control.DistanceKd", K::Real, "0.05", 0, 1000, "distance PD: derivative gain (-)"),
      number("Control.DerivativeFilter", K::Real, "0.3", 0, 1,
             "low-pass weight of a new error derivative sample (1: no filtering)"),
      number("Control.HeadingEpsilonRad", K::Real, "0.02", 0, 3.2,
             "heading error below which the heading loop rests (rad)"),
      number("Control.DistanceEpsilonM", K::Real, "0.02", 0, 10,
             "distance error below which the distance loop rests (m)"),
      number("Control.UseTargetVelocity", K::Bool, "1", 0, 1,
             "1: predict the target between messages from its velocity and feed its speed "
             "along the line of sight forward"),
      number("Control.TargetLostHoldS", K::Real, "2.0", 0, 60,
             "Follow keeps the last target this long after messages without target (s; "
             "a target seen in every few frames only must not send the robot exploring)"),
      number("Control.SearchS", K::Real, "6.0", 0, 600,
             "a target lost for longer than Control.TargetLostHoldS is searched for this long "
             "first: the robot turns on the spot towards the side of its last predicted bearing, "
             "then explores (s; 0: explore at once, as the report's Algorithm 2)"),
      number("Control.SearchTurnRate", K::Real, "0.6", 0.001, 100, "Search turn rate (rad/s)"),
      number("Control.FollowStopsAtObstacle", K::Bool, "1", 0, 1,
             "1: no forward motion in Follow while obstacle_ahead is raised"),
      // ---- MBot.*: the robot and the simulated world (control/mbot_sim.h) ----
      number("MBot.WheelBaseM", K::Real, "0.16", 0.01, 10, "distance between the wheels (m)"),
      number("MBot.WheelRadiusM", K::Real, "0.042", 0.001, 2, "wheel radius (m)"),
      number("MBot.EncoderTicksPerRev", K::Real, "1440", 1, 1e7,
             "encoder ticks per wheel revolution (after the gearbox)"),
      number("MBot.MotorLagS", K::Real, "0.1", 0, 10,
             "simulated motor time constant: first-order lag of each wheel's speed (s)"),
      number("MBot.MaxWheelSpeed", K::Real, "1.0", 0.01, 20, "simulated wheel speed limit (m/s)"),
      number("MBot.CommandTimeoutS", K::Real, "0.5", 0.01, 60,
             "the simulated robot stops when its last motor command is older than this (s)"),
      number("MBot.RobotRadiusM", K::Real, "0.1", 0.01, 5, "radius of the robot's footprint (m)"),
      number("MBot.RoomSizeM", K::RealList, "6,5", 0.2, 1000,
             "simulated room: length along world x, width along world y (m); centred at 0"),
      number("MBot.StartPose", K::RealList, "0,0,0", -1000, 1000,
             "robot start pose in the room: x (m), y (m), theta (rad, CCW from world x)"),
      number("MBot.TargetPath", K::RealList, "2,-1.5,2,1.5,-2,1.5,-2,-1.5", -1000, 1000,
             "target waypoints x0,y0,x1,y1,... in the room (m); empty: no target"),
      number("MBot.TargetSpeed", K::Real, "0.3", 0, 10, "target walking speed (m/s)"),
      number("MBot.TargetStartS", K::Real, "1.0", 0, 1e6,
             "the target stands at its first waypoint until this time (s)"),
      number("MBot.TargetLoop", K::Bool, "1", 0, 1,
             "1: closed path (last waypoint back to the first) walked again and again; 0: the "
             "target stops at the last waypoint"),
      number("MBot.PerceptionRateHz", K::Real, "15", 0.1, 1000,
             "oracle perception: FOLLOW_TARGET messages per second"),
      number("MBot.PerceptionRangeM", K::Real, "4", 0.1, 1000,
             "oracle perception: the target is seen up to this distance (m)"),
      number("MBot.PerceptionFovRad", K::Real, "1.5", 0.01, 6.2832,
             "oracle perception: full horizontal field of view (rad)"),
      number("MBot.PerceptionNoiseM", K::Real, "0", 0, 10,
             "oracle perception: standard deviation of the target position noise (m)"),
      number("MBot.CorridorLengthM", K::Real, "0.35", 0.01, 100,
             "obstacle_ahead: a wall within this distance ahead of the footprint's front (m)"),
      number("MBot.CorridorHalfWidthM", K::Real, "0.13", 0.01, 100,
             "obstacle_ahead: half width of the corridor ahead (m)"),
      number("MBot.SimRateHz", K::Real, "200", 10, 100000, "simulation steps per second"),
      number("MBot.OdometryRateHz", K::Real, "50", 0.1, 10000,
             "ODOMETRY and MBOT_ENCODERS messages per second"),
      number("MBot.Seed", K::Int, "1", 0, 4294967295.0, "seed of the perception noise"),
      // ---- Lcm.*: LCM nodes ----
      KeySpec{"Lcm.Url",
              K::String,
              "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304",
              false,
              -kInf,
              kInf,
              {},
              "LCM provider URL (--lcm-url overrides it)"},
      // camera_driver (lcm/camera_driver_node.h)
      number("Lcm.Camera.Compress", K::Bool, "1", 0, 1,
             "1: JPEG colour and PNG-16 depth in RGBD_FRAME; 0: raw BGR8 and u16 (1.5 MB a "
             "640x480 frame)"),
      number("Lcm.Camera.JpegQuality", K::Int, "90", 1, 100, "JPEG quality of the colour image"),
      number("Lcm.Camera.RawDepth", K::Bool, "0", 0, 1,
             "1: with compression, depth raw u16 all the same (no PNG work on the latency path; "
             "0.6 MB a 640x480 depth image)"),
      number("Lcm.Camera.MaxDepthLagS", K::Real, "0.05", 1e-6, 1e6,
             "depth captured more than this before or after the colour is flagged stale (s)"),
      number("Lcm.Camera.DropRepeated", K::Bool, "0", 0, 1,
             "1: frames with repeated or stale depth are counted but not published"),
      // plane_node (lcm/plane_node.h)
      number("Lcm.Planes.MaxPoints", K::Int, "1000000", 1, 1e9,
             "SLAM_MAP_POINTS requests with more points are refused (counted as malformed)"),
      // slam_node (lcm/slam_node.h)
      number("Lcm.Slam.MapRequestTimeoutS", K::Real, "2.0", 0.01, 1e6,
             "a SLAM_MAP_POINTS request unanswered this long no longer blocks the next (s)"),
      number("Lcm.Slam.MapPointsMinIntervalS", K::Real, "0.5", 0, 1e6,
             "at least this long between two SLAM_MAP_POINTS requests (s)"),
      number("Lcm.Slam.CameraHeightM", K::Real, "0.2", 0, 100,
             "camera height above the ground; the robot frame (x forward, y left, z up) sits on "
             "the ground under a level camera looking along x (m)"),
      number("Lcm.Slam.InputStaleS", K::Real, "0.5", 0.01, 1e6,
             "no RGBD_FRAME for this long: SLAM_POSE says STATE_INPUT_STALE, every 0.5 s (s)"),
      number("Lcm.Slam.ObstacleMaxAgeS", K::Real, "5.0", 0.01, 1e6,
             "obstacle_ahead is computed from SLAM_PLANES answers at most this old (s)"),
      number("Lcm.Slam.TargetMinSpeed", K::Real, "0.15", 0, 100,
             "a mobile object becomes the FOLLOW_TARGET target only when moving at least this "
             "fast; the current target is kept while reported (m/s; 0: any)"),
      number("Lcm.Slam.NewMapAfterLostS", K::Real, "1.0", 0, 1e6,
             "tracking lost this long (frame timestamps) without relocalising: slam_node drops "
             "the map and starts a new one, whose first camera is the new world frame "
             "(SLAM_POSE map_id counts up; s; 0: never)"),
      number("Lcm.Slam.ObstacleDepthMinM", K::Real, "0.5", 0, 100,
             "the depth camera's minimum range: a corridor point nearer than this with no depth "
             "reading around its pixel still blocks the way; a farther one without any reading "
             "does not (m)"),
      number("Lcm.Slam.MobileClearanceM", K::Real, "0.4", 0, 100,
             "map points closer than this (horizontally) to a reported mobile object do not "
             "block the way: the followed person is not an obstacle, nor the ghost points it "
             "leaves in the map while it is tracked (m; 0: every point counts)"),
  };
}

}  // namespace motionslam

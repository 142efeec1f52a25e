// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The full camera loop as separate processes over udpm://, inside a private network namespace
// that scripts/run_pipeline.sh --netns creates (loopback only, multicast routed to it; nothing
// leaves the test): mbot_sim --perception camera renders the robot camera's RGB-D view (a person
// walking a loop in a walled room) and publishes RGBD_FRAME -> slam_node tracks it, finds the
// person as a mobile object and publishes FOLLOW_TARGET in the robot frame -> mbot_follower ->
// MBOT_MOTOR_COMMAND -> mbot_sim. A short run (ctest; CI time): after the simulated seconds the
// robot must be within 0.5 m of its following distance. scripts/run_pipeline.sh --sim-camera
// --sim-duration 60 runs the long version. Skipped where unshare is not permitted.
// Opt-in and run alone (RUN_SERIAL): the loop runs in real time and its outcome depends on the
// machine's load (see the MOTIONSLAM_CAMERA_LOOP_TEST option in tests/lcm/CMakeLists.txt).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>

#include "test_support.h"

namespace {

using motionslam::testing::binary_dir;
using motionslam::testing::last_number_after;
using motionslam::testing::read_file;
using motionslam::testing::scratch_dir;
using motionslam::testing::source_dir;
using motionslam::testing::unshare_net_cmd;

/// The number after "label " on the last line that has it; NaN when none.
double value(const std::string& text, const std::string& label) {
  return last_number_after(text, "(^|\\n)" + label + " ", std::nan(""));
}

TEST(LcmCameraLoop, SimulatedCameraThroughSlamToMotors) {
  if (std::system((unshare_net_cmd() + " true >/dev/null 2>&1").c_str()) != 0)
    MOTIONSLAM_SKIP("unshare -n is not permitted here");
  const std::string dir = scratch_dir("lcm_camera_loop");
  const std::string bin = binary_dir() + "/bin", out = dir + "/out";
  const double follow_m = 0.8, sim_s = 30;
  // The person starts 1.6 m ahead of the robot and walks a 2.6 m x 2 m loop at 0.3 m/s; the
  // camera renders at 30 Hz (at 15 Hz the mobile-object tracker found the person in 2-10 % of
  // the frames; at 30 Hz slam_node, dropping some, had a target in 55-83 % of those it tracked).
  const std::string scene =
      " --set MBot.StartPose=-2,-0.5,0 --set MBot.TargetPath=-0.4,-0.5,2.2,-0.5,2.2,1.5,-0.4,1.5"
      " --set MBot.TargetStartS=0 --set MBot.PerceptionRateHz=30";
  const std::string cmd =
      "cd '" + dir + "' && timeout 200 '" + source_dir() + "/scripts/run_pipeline.sh' --netns" +
      " --no-log --sim-camera --sim-duration " + std::to_string(sim_s) + " --bin '" + bin +
      "' --out '" + out + "' --set Control.FollowDistanceM=" + std::to_string(follow_m) +
      " --set Planes.UpHint=0,-1,0" + scene + " > result.txt 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string result = read_file(dir + "/result.txt");
  std::printf("%s", result.c_str());
  for (const char* n : {"slam_node", "plane_node", "mbot_follower", "mbot_sim"})
    std::printf("--- %s.log\n%s", n, read_file(out + "/" + n + ".log").c_str());
  ASSERT_EQ(rc, 0);
  for (const char* n : {"slam_node", "plane_node", "mbot_follower"}) {
    EXPECT_EQ(value(result, std::string("alive ") + n), 1) << n;
    EXPECT_EQ(value(result, std::string("rc ") + n), 0) << n;
  }
  EXPECT_EQ(value(result, "rc mbot_sim"), 0);
  const double d = value(result, "target_distance");
  const double mean10 = value(result, "target_distance_mean10");
  std::printf("final distance %.3f m (mean of the last 10 s %.3f m), following distance %.2f m\n",
              d, mean10, follow_m);
  EXPECT_LE(std::fabs(d - follow_m), 0.5);
  EXPECT_LE(std::fabs(mean10 - follow_m), 0.5);
}

}  // namespace

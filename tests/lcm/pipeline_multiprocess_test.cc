// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The whole pipeline as separate processes over udpm://, inside a private network namespace that
// scripts/run_pipeline.sh --netns creates (loopback only, multicast routed to it; no packet leaves
// the test): camera_driver (a synthetic static_room sequence of 60 frames, replayed at 7.5 Hz so
// that a loaded machine keeps up; --preload: the files are read and decoded before the first
// frame, so that the driver does not compete with slam_node for the CPU) -> slam_node -> plane_node
// -> mbot_follower -> mbot_sim, with lcm-logger recording and pipeline_probe listening. Asserts
// poses for >= 95 % of the frames, planes answered, motor commands issued, every program alive at
// the end and a clean exit. The same across three simulated hosts (run_pipeline.sh --hosts).
// Skipped where unshare is not permitted (failed with CI=true).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include "test_support.h"

namespace {

using motionslam::testing::binary_dir;
using motionslam::testing::last_number_after;
using motionslam::testing::read_file;
using motionslam::testing::scratch_dir;
using motionslam::testing::source_dir;
using motionslam::testing::unshare_net_cmd;
using motionslam::testing::write_file;

/// The number after "label " on the last line that has it; -1e9 when none.
double value(const std::string& text, const std::string& label) {
  return last_number_after(text, "(^|\\n)" + label + " ", -1e9);
}

// Runs the pipeline through scripts/run_pipeline.sh `mode` (--netns or --hosts) with LCM `url`
// and checks everything the header says.
void run_and_check(const std::string& name, const std::string& mode, const std::string& url) {
  const std::string dir = scratch_dir(name);
  const std::string bin = binary_dir() + "/bin";
  const std::string seq = dir + "/seq", out = dir + "/out";
  ASSERT_EQ(std::system(("'" + bin + "/make_sequence' --scenario static_room --frames 60 --out '" +
                         seq + "' > '" + dir + "/make_sequence.log' 2>&1")
                            .c_str()),
            0)
      << read_file(dir + "/make_sequence.log");
  const std::string probe = "'" + binary_dir() + "/tests/lcm_pipeline_probe' --lcm-url '" + url +
                            "' > '" + out + "/probe.txt'";
  const std::string cmd = "cd '" + dir + "' && timeout 150 '" + source_dir() +
                          "/scripts/run_pipeline.sh' " + mode + " --bin '" + bin +
                          "' --sequence '" + seq + "' --rate 0.25 --preload --out '" + out +
                          "' --set Planes.UpHint=0,-1,0 --also \"" + probe + "\" > result.txt 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string result = read_file(dir + "/result.txt");
  const std::string p = read_file(out + "/probe.txt");
  std::printf("%s--- probe\n%s", result.c_str(), p.c_str());
  for (const char* n : {"camera_driver", "slam_node", "plane_node", "mbot_follower", "mbot_sim"})
    std::printf("--- %s.log\n%s", n, read_file(out + "/" + n + ".log").c_str());
  ASSERT_EQ(rc, 0);
  for (const char* n : {"slam_node", "plane_node", "mbot_follower", "mbot_sim", "lcm-logger"}) {
    EXPECT_EQ(value(result, std::string("alive ") + n), 1) << n;  // alive at the end
    EXPECT_EQ(value(result, std::string("rc ") + n), 0) << n;     // clean exit on SIGTERM
  }
  EXPECT_EQ(value(result, "rc camera_driver"), 0);
  const double frames = value(p, "frames");
  EXPECT_EQ(frames, 60);
  EXPECT_GE(value(p, "frames_with_pose"), 0.95 * 60);
  EXPECT_GE(value(p, "planes_answers"), 1);
  EXPECT_EQ(value(p, "planes_answers"), value(p, "map_requests"));  // every request answered
  EXPECT_GE(value(p, "targets"), 0.95 * 60);
  EXPECT_GT(value(p, "motor_commands"), 50);
  EXPECT_GT(value(p, "moving_commands"), 0);  // Explore: the robot was driven
  EXPECT_EQ(value(p, "malformed"), 0);
  // The recording was closed and renamed; nothing half-written is left.
  EXPECT_TRUE(std::filesystem::exists(out + "/pipeline.lcmlog"));
  EXPECT_FALSE(std::filesystem::exists(out + "/pipeline.lcmlog.part"));
  std::printf("latency frame -> pose: median %.1f ms (p90 %.1f); tracking median %.1f ms\n",
              value(p, "pose_latency_median_ms"), value(p, "pose_latency_p90_ms"),
              value(p, "tracking_median_ms"));
  std::filesystem::remove(out + "/pipeline.lcmlog");  // 30 MB
}

TEST(LcmPipeline, CameraToMotorsInAPrivateNetworkNamespace) {
  if (std::system((unshare_net_cmd() + " true >/dev/null 2>&1").c_str()) != 0)
    MOTIONSLAM_SKIP("unshare -n is not permitted here");
  if (std::system("command -v lcm-logger >/dev/null 2>&1") != 0)
    MOTIONSLAM_SKIP("lcm-logger (liblcm-bin) is not installed");
  run_and_check("lcm_pipeline", "--netns", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304");
}

// The robot's three computers (issue 20): camera_driver on `pi`, slam_node and plane_node on
// `laptop`, mbot_follower and mbot_sim on `mbot`, each its own network namespace joined by a
// bridge (MTU 1500: every frame crosses in IP fragments), multicast with ttl=1; the probe
// listens on the laptop. All of it inside one private namespace (run_pipeline.sh --hosts).
TEST(LcmPipeline, CameraToMotorsAcrossThreeHosts) {
  if (getuid() != 0) MOTIONSLAM_SKIP("--hosts needs root (veth pairs, a bridge, nsenter)");
  if (std::system("unshare -n true >/dev/null 2>&1") != 0)
    MOTIONSLAM_SKIP("unshare -n is not permitted here");
  if (std::system("command -v lcm-logger >/dev/null 2>&1") != 0)
    MOTIONSLAM_SKIP("lcm-logger (liblcm-bin) is not installed");
  run_and_check("lcm_three_hosts", "--hosts",
                "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304");
}

// A fault on the three hosts (issue 20): slam_node on the laptop is killed (SIGKILL) 6 s into a
// 16 s replay and a new one started 3 s later. The follower's watchdog must stop the motors
// within 0.6 s (every command from then until the restart has zero speed), and the new
// slam_node must track (poses again) and the robot be driven again.
TEST(LcmPipeline, SlamNodeKilledAndRestartedAcrossThreeHosts) {
  if (getuid() != 0) MOTIONSLAM_SKIP("--hosts needs root (veth pairs, a bridge, nsenter)");
  if (std::system("unshare -n true >/dev/null 2>&1") != 0)
    MOTIONSLAM_SKIP("unshare -n is not permitted here");
  const std::string dir = scratch_dir("lcm_three_hosts_kill");
  const std::string bin = binary_dir() + "/bin";
  const std::string seq = dir + "/seq", out = dir + "/out";
  const std::string url = "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304";
  ASSERT_EQ(std::system(("'" + bin + "/make_sequence' --scenario static_room --frames 120 --out '" +
                         seq + "' > '" + dir + "/make_sequence.log' 2>&1")
                            .c_str()),
            0);
  write_file(dir + "/fault.sh", "sleep 6\nkill -KILL $(cat '" + out +
                                    "/slam_node.pid')\necho kill $(date +%s%6N) > '" + out +
                                    "/faults.txt'\nsleep 3\necho restart $(date +%s%6N) >> '" +
                                    out + "/faults.txt'\nexec '" + bin + "/slam_node' --lcm-url '" +
                                    url + "' --settings '" + seq +
                                    "/settings.yaml' --set Planes.UpHint=0,-1,0\n");
  const std::string probe = "'" + binary_dir() + "/tests/lcm_pipeline_probe' --lcm-url '" + url +
                            "' --events '" + out + "/events.txt' > '" + out + "/probe.txt'";
  const std::string cmd = "cd '" + dir + "' && timeout 150 '" + source_dir() +
                          "/scripts/run_pipeline.sh' --hosts --no-log --bin '" + bin +
                          "' --sequence '" + seq + "' --rate 0.25 --preload --out '" + out +
                          "' --set Planes.UpHint=0,-1,0 --also \"" + probe + "\" --also \"sh '" +
                          dir + "/fault.sh'\" > result.txt 2>&1";
  std::system(cmd.c_str());  // non-zero: the first slam_node died, as it should
  const std::string result = read_file(dir + "/result.txt");
  std::printf("%s--- faults\n%s", result.c_str(), read_file(out + "/faults.txt").c_str());
  EXPECT_EQ(value(result, "alive also2"), 1) << "the restarted slam_node";
  EXPECT_EQ(value(result, "alive mbot_follower"), 1);
  EXPECT_EQ(value(result, "alive mbot_sim"), 1);
  const double t_kill = value(read_file(out + "/faults.txt"), "kill");
  const double t_restart = value(read_file(out + "/faults.txt"), "restart");
  ASSERT_GT(t_kill, 0);
  ASSERT_GT(t_restart, t_kill);
  std::istringstream ev(read_file(out + "/events.txt"));
  std::string kind;
  double t = 0;
  int before_moving = 0, stopped = 0, moving_after_stop = 0, poses_after = 0, moving_after = 0;
  double last_moving_after_kill = t_kill;
  for (std::string line; std::getline(ev, line);) {
    std::istringstream ls(line);
    int a = 0;
    ls >> kind >> t >> a;
    if (kind == "motor") {
      if (t < t_kill) before_moving += a;
      if (t >= t_kill && t < t_restart && a) last_moving_after_kill = t;
      if (t > t_kill + 0.6e6 && t < t_restart) a ? ++moving_after_stop : ++stopped;
      if (t > t_restart) moving_after += a;
    } else if (kind == "pose" && t > t_restart) {
      ++poses_after;
    }
  }
  std::printf(
      "motors stopped %.3f s after the kill; %d zero commands until the restart; %d poses "
      "and %d moving commands after it\n",
      (last_moving_after_kill - t_kill) * 1e-6, stopped, poses_after, moving_after);
  EXPECT_GT(before_moving, 0);
  EXPECT_EQ(moving_after_stop, 0) << "motors still driven more than 0.6 s after slam_node died";
  EXPECT_GT(stopped, 20);  // the follower keeps commanding (zero) at its rate
  EXPECT_GE(poses_after, 10);
  EXPECT_GT(moving_after, 0);
}

}  // namespace

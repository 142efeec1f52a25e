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
#include <vector>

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

// One event of pipeline_probe --events: kind, wall-clock receive time (us), two values.
struct Event {
  std::string kind;
  double t = 0;
  int a = 0, b = 0;
};

// A fault on the three hosts during a 16 s replay of 120 frames at 7.5 Hz: `script` runs on the
// laptop beside the pipeline (@OUT@, @BIN@, @URL@, @SEQ@ replaced; @SETS@ by `sets`) and writes
// "fault T" and "repair T" (wall clock, us: `date +%s%6N`) to @OUT@/faults.txt.
struct FaultRun {
  std::string result;                // run_pipeline.sh's output
  double t_fault = 0, t_repair = 0;  // wall clock, us
  std::vector<Event> events;
};
FaultRun run_fault(const std::string& name, std::string script, const std::string& sets) {
  FaultRun r;
  const std::string dir = scratch_dir(name);
  const std::string bin = binary_dir() + "/bin";
  const std::string seq = dir + "/seq", out = dir + "/out";
  const std::string url = "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304";
  if (std::system(("'" + bin + "/make_sequence' --scenario static_room --frames 120 --out '" + seq +
                   "' > '" + dir + "/make_sequence.log' 2>&1")
                      .c_str()) != 0) {
    ADD_FAILURE() << read_file(dir + "/make_sequence.log");
    return r;
  }
  for (const auto& [key, v] : std::vector<std::pair<std::string, std::string>>{
           {"@OUT@", out}, {"@BIN@", bin}, {"@URL@", url}, {"@SEQ@", seq}, {"@SETS@", sets}})
    for (size_t at; (at = script.find(key)) != std::string::npos;)
      script.replace(at, key.size(), v);
  write_file(dir + "/fault.sh", script);
  const std::string probe = "'" + binary_dir() + "/tests/lcm_pipeline_probe' --lcm-url '" + url +
                            "' --events '" + out + "/events.txt' > '" + out + "/probe.txt'";
  const std::string cmd = "cd '" + dir + "' && timeout 150 '" + source_dir() +
                          "/scripts/run_pipeline.sh' --hosts --no-log --bin '" + bin +
                          "' --sequence '" + seq + "' --rate 0.25 --preload --out '" + out + "' " +
                          sets + " --also \"" + probe + "\" --also \"sh '" + dir +
                          "/fault.sh'\" > result.txt 2>&1";
  std::system(cmd.c_str());  // non-zero when a program died, as some faults make it
  r.result = read_file(dir + "/result.txt");
  const std::string faults = read_file(out + "/faults.txt");
  std::printf("%s--- faults\n%s", r.result.c_str(), faults.c_str());
  r.t_fault = value(faults, "fault");
  r.t_repair = value(faults, "repair");
  std::istringstream ev(read_file(out + "/events.txt"));
  for (std::string line; std::getline(ev, line);) {
    std::istringstream ls(line);
    Event e;
    ls >> e.kind >> e.t >> e.a >> e.b;
    r.events.push_back(e);
  }
  return r;
}

// The fault script that kills `program` 6 s in and starts it again `restart_s` later.
std::string kill_and_restart(const std::string& program, int restart_s) {
  return "sleep 6\nkill -KILL $(cat '@OUT@/" + program +
         ".pid')\necho fault $(date +%s%6N) > '@OUT@/faults.txt'\nsleep " +
         std::to_string(restart_s) +
         "\necho repair $(date +%s%6N) >> '@OUT@/faults.txt'\nexec '@BIN@/" + program +
         "' --lcm-url '@URL@' --settings '@SEQ@/settings.yaml' @SETS@\n";
}

#define MOTIONSLAM_SKIP_UNLESS_HOSTS()                                                        \
  do {                                                                                        \
    if (getuid() != 0) MOTIONSLAM_SKIP("--hosts needs root (veth pairs, a bridge, nsenter)"); \
    if (std::system("unshare -n true >/dev/null 2>&1") != 0)                                  \
      MOTIONSLAM_SKIP("unshare -n is not permitted here");                                    \
  } while (0)

// slam_node killed and restarted 3 s later (issue 20): the follower's watchdog must stop the
// motors within 0.6 s (every command from then until the restart has zero speed), and the new
// slam_node must track (poses again) and the robot be driven again.
TEST(LcmPipeline, SlamNodeKilledAndRestartedAcrossThreeHosts) {
  MOTIONSLAM_SKIP_UNLESS_HOSTS();
  const FaultRun r = run_fault("lcm_three_hosts_kill", kill_and_restart("slam_node", 3),
                               "--set Planes.UpHint=0,-1,0");
  EXPECT_EQ(value(r.result, "alive also2"), 1) << "the restarted slam_node";
  EXPECT_EQ(value(r.result, "alive mbot_follower"), 1);
  EXPECT_EQ(value(r.result, "alive mbot_sim"), 1);
  ASSERT_GT(r.t_fault, 0);
  ASSERT_GT(r.t_repair, r.t_fault);
  int before_moving = 0, stopped = 0, moving_after_stop = 0, poses_after = 0, moving_after = 0;
  double last_moving_after_kill = r.t_fault;
  for (const Event& e : r.events) {
    if (e.kind == "motor") {
      if (e.t < r.t_fault) before_moving += e.a;
      if (e.t >= r.t_fault && e.t < r.t_repair && e.a) last_moving_after_kill = e.t;
      if (e.t > r.t_fault + 0.6e6 && e.t < r.t_repair) e.a ? ++moving_after_stop : ++stopped;
      if (e.t > r.t_repair) moving_after += e.a;
    } else if (e.kind == "pose" && e.t > r.t_repair) {
      ++poses_after;
    }
  }
  std::printf(
      "motors stopped %.3f s after the kill; %d zero commands until the restart; %d poses "
      "and %d moving commands after it\n",
      (last_moving_after_kill - r.t_fault) * 1e-6, stopped, poses_after, moving_after);
  EXPECT_GT(before_moving, 0);
  EXPECT_EQ(moving_after_stop, 0) << "motors still driven more than 0.6 s after slam_node died";
  EXPECT_GT(stopped, 20);  // the follower keeps commanding (zero) at its rate
  EXPECT_GE(poses_after, 10);
  EXPECT_GT(moving_after, 0);
}

// plane_node killed and restarted 4 s later (issue 20): slam_node keeps tracking, and once its
// last planes answer is older than Lcm.Slam.ObstacleMaxAgeS (1.5 s here) every FOLLOW_TARGET says
// the obstacle information is stale -- never a false "clear" -- until the new plane_node answers.
TEST(LcmPipeline, PlaneNodeKilledAndRestartedAcrossThreeHosts) {
  MOTIONSLAM_SKIP_UNLESS_HOSTS();
  const FaultRun r = run_fault("lcm_three_hosts_planes", kill_and_restart("plane_node", 4),
                               "--set Planes.UpHint=0,-1,0 --set Lcm.Slam.ObstacleMaxAgeS=1.5");
  EXPECT_EQ(value(r.result, "alive slam_node"), 1);
  EXPECT_EQ(value(r.result, "alive also2"), 1) << "the restarted plane_node";
  ASSERT_GT(r.t_fault, 0);
  ASSERT_GT(r.t_repair, r.t_fault);
  int fresh_before = 0, poses_down = 0, stale_down = 0, false_clear = 0, planes_after = 0,
      fresh_after = 0;
  for (const Event& e : r.events) {
    if (e.kind == "pose" && e.t > r.t_fault && e.t < r.t_repair && (e.a == 1 || e.a == 3))
      ++poses_down;
    if (e.kind == "planes" && e.t > r.t_repair) ++planes_after;
    if (e.kind != "target") continue;
    if (e.t < r.t_fault) fresh_before += e.a == 0;
    // The last answer came at the kill at the latest; allow 0.3 s for messages in flight.
    if (e.t > r.t_fault + 1.8e6 && e.t < r.t_repair) e.a ? ++stale_down : ++false_clear;
    if (e.t > r.t_repair) fresh_after += e.a == 0;
  }
  std::printf(
      "plane_node down: %d poses, %d targets stale, %d not; after the restart %d answers, "
      "%d fresh targets\n",
      poses_down, stale_down, false_clear, planes_after, fresh_after);
  EXPECT_GT(fresh_before, 0);
  EXPECT_GE(poses_down, 10) << "slam_node keeps tracking without plane_node";
  EXPECT_GT(stale_down, 5);
  EXPECT_EQ(false_clear, 0) << "obstacle information not marked stale";
  EXPECT_GE(planes_after, 1);
  EXPECT_GT(fresh_after, 0);
}

// The pi's link down for 3 s (issue 20): its veth end on the bridge goes down 6 s into the
// replay. slam_node must say the input is stale on SLAM_POSE (within InputStaleS 0.5 s plus a
// report period), the follower's watchdog stop the motors within 0.6 s, and when the link comes
// back frames flow again and tracking resumes or relocalises within 30 frames (4 s at 7.5 Hz).
TEST(LcmPipeline, CameraLinkDownForThreeSecondsAcrossThreeHosts) {
  MOTIONSLAM_SKIP_UNLESS_HOSTS();
  const std::string script =
      "sleep 6\nnsenter -t $(cat '@OUT@/outer.pid') -n ip link set v-pi down\n"
      "echo fault $(date +%s%6N) > '@OUT@/faults.txt'\nsleep 3\n"
      "nsenter -t $(cat '@OUT@/outer.pid') -n ip link set v-pi up\n"
      "echo repair $(date +%s%6N) >> '@OUT@/faults.txt'\nsleep 30\n";
  const FaultRun r = run_fault("lcm_three_hosts_link", script, "--set Planes.UpHint=0,-1,0");
  for (const char* n : {"slam_node", "plane_node", "mbot_follower", "mbot_sim"})
    EXPECT_EQ(value(r.result, std::string("alive ") + n), 1) << n;
  ASSERT_GT(r.t_fault, 0);
  ASSERT_GT(r.t_repair, r.t_fault);
  double first_stale = -1, first_tracked_after = -1;
  int moving_while_down = 0, stopped = 0;
  for (const Event& e : r.events) {
    if (e.kind == "pose" && e.a == 4 && e.t > r.t_fault && first_stale < 0) first_stale = e.t;
    if (e.kind == "pose" && (e.a == 1 || e.a == 3) && e.t > r.t_repair && first_tracked_after < 0)
      first_tracked_after = e.t;
    if (e.kind == "motor" && e.t > r.t_fault + 0.6e6 && e.t < r.t_repair)
      e.a ? ++moving_while_down : ++stopped;
  }
  std::printf(
      "link down: input stale on SLAM_POSE after %.2f s, %d zero and %d moving commands; "
      "tracking again %.2f s after the link came back\n",
      (first_stale - r.t_fault) * 1e-6, stopped, moving_while_down,
      (first_tracked_after - r.t_repair) * 1e-6);
  ASSERT_GT(first_stale, 0) << "no STATE_INPUT_STALE while the camera's link was down";
  EXPECT_LT(first_stale - r.t_fault, 1.2e6);
  EXPECT_EQ(moving_while_down, 0);
  EXPECT_GT(stopped, 20);
  ASSERT_GT(first_tracked_after, 0) << "tracking did not resume";
  EXPECT_LT(first_tracked_after - r.t_repair, 30 / 7.5 * 1e6);
}

}  // namespace

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The whole pipeline as separate processes over udpm://, inside a private network namespace that
// scripts/run_pipeline.sh --netns creates (loopback only, multicast routed to it; no packet leaves
// the test): camera_driver (a synthetic static_room sequence of 60 frames, replayed at 7.5 Hz so
// that a loaded machine keeps up; --preload: the files are read and decoded before the first
// frame, so that the driver does not compete with slam_node for the CPU) -> slam_node -> plane_node
// -> mbot_follower -> mbot_sim, with lcm-logger recording and pipeline_probe listening. Asserts
// poses for >= 95 % of the frames, planes answered, motor commands issued, every program alive at
// the end and a clean exit; the recording converts to MCAP (scripts/lcm_to_mcap.py) and reads
// back equal. The same across three simulated hosts (run_pipeline.sh --hosts), the same follow
// targets on one host and on three, and faults on the three hosts: slam_node or plane_node
// killed and restarted, the camera's link down, a flood from a fourth host, the camera's clock
// 2 s ahead. Skipped where unshare is not permitted (failed with CI=true).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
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
// With `mcap`, the recording is converted with scripts/lcm_to_mcap.py and the MCAP checked
// against it (tests/lcm/check_mcap.py: another reader of each format).
void run_and_check(const std::string& name, const std::string& mode, const std::string& url,
                   bool mcap = false) {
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
  if (mcap) {
    const std::string py = binary_dir() + "/venv/bin/python3";
    if (!std::filesystem::exists(py)) {
      MOTIONSLAM_SKIP(
          "no Python venv with mcap and lcm in the build folder (scripts/setup_deps.sh)");
    } else {
      const std::string log = out + "/pipeline.lcmlog", mc = out + "/pipeline.mcap";
      const std::string conv = "'" + py + "' '" + source_dir() + "/scripts/lcm_to_mcap.py' '" +
                               log + "' '" + mc + "' > '" + dir + "/mcap.txt' 2>&1 && '" + py +
                               "' '" + source_dir() + "/tests/lcm/check_mcap.py' '" + log + "' '" +
                               mc + "' >> '" + dir + "/mcap.txt' 2>&1";
      const int mrc = std::system(conv.c_str());
      const std::string text = read_file(dir + "/mcap.txt");
      std::printf("--- lcm_to_mcap\n%s", text.c_str());
      EXPECT_EQ(mrc, 0);
      EXPECT_GE(value(text, "topic SLAM_POSE/pose"), 0.95 * 60);
      EXPECT_EQ(value(text, "topic RGBD_FRAME/color"), 60);
      EXPECT_GT(value(text, "mcap_check ok"), 60 * 3);
      EXPECT_EQ(text.find("skipped"), std::string::npos) << "messages the converter could not read";
      std::filesystem::remove(mc);
    }
  }
  std::filesystem::remove(out + "/pipeline.lcmlog");  // 30 MB
}

TEST(LcmPipeline, CameraToMotorsInAPrivateNetworkNamespace) {
  if (std::system((unshare_net_cmd() + " true >/dev/null 2>&1").c_str()) != 0)
    MOTIONSLAM_SKIP("unshare -n is not permitted here");
  if (std::system("command -v lcm-logger >/dev/null 2>&1") != 0)
    MOTIONSLAM_SKIP("lcm-logger (liblcm-bin) is not installed");
  run_and_check("lcm_pipeline", "--netns", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304",
                true);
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

// One event of pipeline_probe --events: kind, wall-clock receive time (us), two values, and the
// rest of the line (targets: has_target id x y utime).
struct Event {
  std::string kind;
  double t = 0;
  int a = 0, b = 0;
  std::string rest;
};

std::vector<Event> read_events(const std::string& path) {
  std::vector<Event> events;
  std::istringstream ev(read_file(path));
  for (std::string line; std::getline(ev, line);) {
    std::istringstream ls(line);
    Event e;
    ls >> e.kind >> e.t >> e.a >> e.b;
    std::getline(ls >> std::ws, e.rest);
    events.push_back(e);
  }
  return events;
}

// A fault on the three hosts during a replay of `frames` frames at 7.5 Hz (120: 16 s): `script`
// runs on `script_host` (laptop, or guest: a fourth computer with nothing else on it) beside the
// pipeline (@OUT@, @BIN@, @TESTS@, @URL@, @SEQ@ replaced; @SETS@ by `sets`) and writes "fault T"
// and "repair T" (wall clock, us: `date +%s%6N`) to @OUT@/faults.txt.
struct FaultRun {
  std::string result;                // run_pipeline.sh's output
  std::string out;                   // its output folder (logs, faults.txt)
  std::string probe;                 // pipeline_probe's output
  double t_fault = 0, t_repair = 0;  // wall clock, us
  std::vector<Event> events;
};
FaultRun run_fault(const std::string& name, std::string script, const std::string& sets,
                   int frames = 120, const std::string& script_host = "laptop") {
  FaultRun r;
  const std::string dir = scratch_dir(name);
  const std::string bin = binary_dir() + "/bin";
  const std::string seq = dir + "/seq", out = dir + "/out";
  r.out = out;
  const std::string url = "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304";
  if (std::system(("'" + bin + "/make_sequence' --scenario static_room --frames " +
                   std::to_string(frames) + " --out '" + seq + "' > '" + dir +
                   "/make_sequence.log' 2>&1")
                      .c_str()) != 0) {
    ADD_FAILURE() << read_file(dir + "/make_sequence.log");
    return r;
  }
  for (const auto& [key, v] :
       std::vector<std::pair<std::string, std::string>>{{"@OUT@", out},
                                                        {"@BIN@", bin},
                                                        {"@TESTS@", binary_dir() + "/tests"},
                                                        {"@URL@", url},
                                                        {"@SEQ@", seq},
                                                        {"@SETS@", sets}})
    for (size_t at; (at = script.find(key)) != std::string::npos;)
      script.replace(at, key.size(), v);
  write_file(dir + "/fault.sh", script);
  const std::string probe = "'" + binary_dir() + "/tests/lcm_pipeline_probe' --lcm-url '" + url +
                            "' --events '" + out + "/events.txt' > '" + out + "/probe.txt'";
  const std::string cmd = "cd '" + dir + "' && timeout 150 '" + source_dir() +
                          "/scripts/run_pipeline.sh' --hosts --no-log --bin '" + bin +
                          "' --sequence '" + seq + "' --rate 0.25 --preload --out '" + out + "' " +
                          sets + " --also \"" + probe + "\" --also-on " + script_host + " \"sh '" +
                          dir + "/fault.sh'\" > result.txt 2>&1";
  std::system(cmd.c_str());  // non-zero when a program died, as some faults make it
  r.result = read_file(dir + "/result.txt");
  r.probe = read_file(out + "/probe.txt");
  const std::string faults = read_file(out + "/faults.txt");
  std::printf("%s--- faults\n%s", r.result.c_str(), faults.c_str());
  r.t_fault = value(faults, "fault");
  r.t_repair = value(faults, "repair");
  r.events = read_events(out + "/events.txt");
  return r;
}

// The fault script that kills `program` `kill_s` seconds in and starts it again `restart_s` later.
std::string kill_and_restart(const std::string& program, int restart_s, int kill_s = 6) {
  return "sleep " + std::to_string(kill_s) + "\nkill -KILL $(cat '@OUT@/" + program +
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
  // Killed 8 s in: slam_node must have had an answer before (its first map request waits for
  // keyframes; under a loaded machine the first answer came after 6 s once).
  const FaultRun r = run_fault("lcm_three_hosts_planes", kill_and_restart("plane_node", 4, 8),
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

/// From a node's log: the malformed count of `channel` on the last stats line that names it
/// ("CHANNEL N received (M malformed)"; 0 when it says no malformed, -1 when never named).
long long malformed_on(const std::string& log, const std::string& channel) {
  const std::regex re(channel + " ([0-9]+) received( \\(([0-9]+) malformed\\))?");
  long long n = -1;
  for (std::sregex_iterator it(log.begin(), log.end(), re), end; it != end; ++it)
    n = (*it)[3].matched ? std::stoll((*it)[3]) : 0;
  return n;
}

// A fourth computer (guest) floods every channel for 10 s, 5 s into a 24 s replay (issue 20):
// random, truncated, trailing, wrong-type and huge-length messages at 100 Hz a channel, 2 MiB
// messages 4 times a second, forged LCM fragments and non-LCM datagrams (tests/lcm/flood.cc, never
// a valid message). Every node must count what it refused on each channel it listens to, stay
// alive and exit cleanly, keep its memory bounded (resident size sampled every 0.5 s), and the
// pipeline must track after the flood.
TEST(LcmPipeline, FloodFromAFourthHost) {
  MOTIONSLAM_SKIP_UNLESS_HOSTS();
  const char* programs[] = {"camera_driver", "slam_node", "plane_node", "mbot_follower",
                            "mbot_sim"};
  // The sampler ends with the script ($$ in the subshell is the script's PID), however the
  // script ends (SIGTERM from run_pipeline.sh at the end of the run).
  std::string sample = "while kill -0 $$ 2>/dev/null; do t=$(date +%s%6N); for p in";
  for (const char* p : programs) sample += std::string(" ") + p;
  sample +=
      "; do awk -v p=$p -v t=$t '/^VmRSS/ {print \"rss\", t, p, $2}' /proc/$(cat '@OUT@/'$p.pid)/"
      "status; done >> '@OUT@/rss.txt' 2>/dev/null; sleep 0.5; done";
  const std::string script =
      "(" + sample +
      ") &\nsampler=$!\ntrap 'kill $sampler $! 2>/dev/null; exit 0' TERM INT\nsleep 5\n"
      "echo fault $(date +%s%6N) > '@OUT@/faults.txt'\n"
      "'@TESTS@/lcm_flood' --lcm-url '@URL@' --duration 10 --seed 3 "
      "> '@OUT@/flood.txt' 2>&1\n"
      "echo repair $(date +%s%6N) >> '@OUT@/faults.txt'\nsleep 60 & wait\n";
  const FaultRun r =
      run_fault("lcm_three_hosts_flood", script, "--set Planes.UpHint=0,-1,0", 180, "guest");
  const std::string flood = read_file(r.out + "/flood.txt");
  std::printf("--- flood\n%s", flood.c_str());
  for (const char* n : {"slam_node", "plane_node", "mbot_follower", "mbot_sim"}) {
    EXPECT_EQ(value(r.result, std::string("alive ") + n), 1) << n;
    EXPECT_EQ(value(r.result, std::string("rc ") + n), 0) << n;
  }
  EXPECT_EQ(value(r.result, "rc camera_driver"), 0);
  ASSERT_GT(r.t_fault, 0);
  ASSERT_GT(r.t_repair, r.t_fault);
  EXPECT_GT(value(flood, "flood_total"), 5000);
  EXPECT_EQ(value(flood, "flood_publish_failed"), 0);
  // Each node counted the flood on every channel it listens to.
  const std::vector<std::pair<std::string, std::vector<std::string>>> listens = {
      {"slam_node", {"RGBD_FRAME", "SLAM_PLANES"}},
      {"plane_node", {"SLAM_MAP_POINTS"}},
      {"mbot_follower", {"FOLLOW_TARGET", "MBOT_ENCODERS"}},
      {"mbot_sim", {"MBOT_MOTOR_COMMAND"}}};
  for (const auto& [node, chans] : listens) {
    const std::string log = read_file(r.out + "/" + node + ".log");
    for (const std::string& ch : chans) {
      const long long bad = malformed_on(log, ch), sent = value(flood, "flood_channel " + ch);
      std::printf("%s: %s %lld of %lld flood messages counted malformed\n", node.c_str(),
                  ch.c_str(), bad, sent);
      EXPECT_GT(sent, 0) << ch;
      EXPECT_GE(bad, sent / 2) << node << " " << ch << ": the flood was not counted";
    }
  }
  // Memory: the peak during the flood and 5 s after, against the last sample before it.
  std::map<std::string, double> before, peak;
  std::istringstream rss(read_file(r.out + "/rss.txt"));
  for (std::string line; std::getline(rss, line);) {
    std::istringstream ls(line);
    std::string tag, prog;
    double t = 0, kb = 0;
    if (!(ls >> tag >> t >> prog >> kb)) continue;
    if (t < r.t_fault) before[prog] = kb;
    if (t >= r.t_fault && t < r.t_repair + 5e6) peak[prog] = std::max(peak[prog], kb);
  }
  for (const char* p : programs) {
    std::printf("%s: resident %.1f MiB before the flood, peak %.1f MiB during it\n", p,
                before[p] / 1024, peak[p] / 1024);
    ASSERT_GT(before[p], 0) << p << ": no memory sample before the flood";
    EXPECT_LT(peak[p] - before[p], 64 * 1024) << p << ": memory grew by over 64 MiB";
  }
  int poses_during = 0, poses_after = 0;
  for (const Event& e : r.events)
    if (e.kind == "pose" && (e.a == 1 || e.a == 3)) {
      if (e.t > r.t_fault && e.t < r.t_repair) ++poses_during;
      if (e.t > r.t_repair) ++poses_after;
    }
  std::printf("tracked poses: %d during the flood (10 s), %d after it\n", poses_during,
              poses_after);
  EXPECT_GE(poses_after, 30);
}

// The pi's clock 2 s ahead of the others (issue 20): camera_driver runs under faketime, so every
// RGBD_FRAME's utime is 2 s in the laptop's future. Nothing may take that for staleness: no
// STATE_INPUT_STALE and no watchdog trip while frames flow, tracking as usual, and latencies
// measured with the receiver's clock (frame arrival to pose, matched by seq) never negative;
// the utime-based latency shows the offset (about -2 s), proving the clock was off.
TEST(LcmPipeline, CameraClockTwoSecondsAheadAcrossThreeHosts) {
  MOTIONSLAM_SKIP_UNLESS_HOSTS();
  if (std::system("command -v faketime >/dev/null 2>&1") != 0)
    MOTIONSLAM_SKIP("faketime (Debian package faketime) is not installed");
  const FaultRun r = run_fault("lcm_three_hosts_clock",
                               "trap 'kill $! 2>/dev/null; exit 0' TERM INT\nsleep 60 & wait\n",
                               "--camera-clock-offset 2 --set Planes.UpHint=0,-1,0");
  const std::string& p = r.probe;
  std::printf("--- probe\n%s", p.c_str());
  for (const char* n : {"camera_driver", "slam_node", "plane_node", "mbot_follower", "mbot_sim"})
    EXPECT_EQ(value(r.result, std::string("rc ") + n), 0) << n;
  EXPECT_EQ(value(p, "frames"), 120);
  EXPECT_GE(value(p, "frames_with_pose"), 0.95 * 120);
  const double ahead = value(p, "camera_clock_ahead_ms");
  std::printf(
      "camera clock ahead by %.1f ms (frame utime minus arrival); utime-based frame -> "
      "pose latency %.1f ms, local %.1f ms (min %.1f)\n",
      ahead, value(p, "pose_latency_median_ms"), value(p, "pose_latency_local_median_ms"),
      value(p, "pose_latency_local_min_ms"));
  EXPECT_GT(ahead, 1800);
  EXPECT_LT(ahead, 2050);
  EXPECT_GE(value(p, "poses_matched_local"), 0.95 * 120);
  EXPECT_GE(value(p, "pose_latency_local_min_ms"), 0);
  EXPECT_GE(value(p, "targets_matched_local"), 0.9 * 120);
  EXPECT_GE(value(p, "target_latency_local_min_ms"), 0);
  // While frames flow (up to the last tracked pose): no stale input, no watchdog trip.
  double last_tracked = 0;
  for (const Event& e : r.events)
    if (e.kind == "pose" && (e.a == 1 || e.a == 3)) last_tracked = std::max(last_tracked, e.t);
  ASSERT_GT(last_tracked, 0);
  int stale = 0;
  for (const Event& e : r.events) stale += e.kind == "pose" && e.a == 4 && e.t < last_tracked;
  const std::string follower = read_file(r.out + "/mbot_follower.log");
  const std::regex trip("watchdog stop at ([0-9]+)");
  int trips = 0;
  for (std::sregex_iterator it(follower.begin(), follower.end(), trip), end; it != end; ++it)
    trips += std::stod((*it)[1]) < last_tracked;
  std::printf("while frames flowed: %d input-stale reports, %d watchdog trips\n", stale, trips);
  EXPECT_EQ(stale, 0);
  EXPECT_EQ(trips, 0);
}

// The same follow result on one host and on three (issue 20's done-when): robot_follow (a ground
// robot's camera behind a walking person), 90 frames replayed at a tenth of their speed so that
// deterministic SLAM (System.Deterministic=1, flow_rigid as run_pipeline --sim-camera sets it)
// never drops a frame, stamped with the sequence's own times (--sequence-stamps: velocities at
// their true scale), once in one namespace and once across the three hosts, the probe on the
// mbot. Every frame must have a pose, and the FOLLOW_TARGETs the follower got -- frame by frame,
// whether there is a target, its id and its position in the robot frame -- must agree within
// 0.1 m.
struct FollowRun {
  std::string probe, result;
  std::vector<Event> targets;
};
FollowRun follow_run(const std::string& name, const std::string& mode, const std::string& url) {
  FollowRun r;
  const std::string dir = scratch_dir(name);
  const std::string bin = binary_dir() + "/bin";
  const std::string seq = dir + "/seq", out = dir + "/out";
  if (std::system(("'" + bin +
                   "/make_sequence' --scenario robot_follow --frames 90 --quiet --out '" + seq +
                   "' > '" + dir + "/make_sequence.log' 2>&1")
                      .c_str()) != 0) {
    ADD_FAILURE() << read_file(dir + "/make_sequence.log");
    return r;
  }
  const std::string probe = "'" + binary_dir() + "/tests/lcm_pipeline_probe' --lcm-url '" + url +
                            "' --events '" + out + "/events.txt' > '" + out + "/probe.txt'";
  const std::string where = mode == "--hosts" ? "--also-on mbot" : "--also";
  const std::string cmd =
      "cd '" + dir + "' && timeout 150 '" + source_dir() + "/scripts/run_pipeline.sh' " + mode +
      " --no-log --bin '" + bin + "' --sequence '" + seq + "' --rate 0.1 --preload --out '" + out +
      "' --sequence-stamps --set System.Deterministic=1 --set Filters.Type=flow_rigid --set "
      "Perception.Flow.Type=dis_ultrafast --set Filters.FlowRigid.Refine=1 --set "
      "Filters.FlowRigid.RelativeError=0.1 --set Planes.UpHint=0,-1,0 " +
      where + " \"" + probe + "\" > result.txt 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << mode;
  r.result = read_file(dir + "/result.txt");
  r.probe = read_file(out + "/probe.txt");
  std::printf("%s%s--- probe\n%s--- slam_node\n%s", mode.c_str(), r.result.c_str(), r.probe.c_str(),
              read_file(out + "/slam_node.log").c_str());
  for (const Event& e : read_events(out + "/events.txt"))
    if (e.kind == "target") r.targets.push_back(e);
  return r;
}

TEST(LcmPipeline, SameFollowResultOnOneAndThreeHosts) {
  MOTIONSLAM_SKIP_UNLESS_HOSTS();
  const FollowRun one = follow_run("lcm_follow_one_host", "--netns",
                                   "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304");
  const FollowRun three = follow_run("lcm_follow_three_hosts", "--hosts",
                                     "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304");
  for (const FollowRun* r : {&one, &three}) {
    EXPECT_EQ(value(r->probe, "frames"), 90);
    EXPECT_GE(value(r->probe, "frames_with_pose"), 0.95 * 90);
  }
  ASSERT_EQ(one.targets.size(), three.targets.size());
  int with_target = 0, differ = 0;
  double worst = 0;
  for (size_t i = 0; i < one.targets.size(); ++i) {
    std::istringstream a(one.targets[i].rest), b(three.targets[i].rest);
    int has_a = 0, has_b = 0, id_a = 0, id_b = 0;
    double xa = 0, ya = 0, xb = 0, yb = 0;
    a >> has_a >> id_a >> xa >> ya;
    b >> has_b >> id_b >> xb >> yb;
    with_target += has_a;
    if (has_a != has_b || id_a != id_b) {
      ++differ;
      continue;
    }
    if (has_a) worst = std::max(worst, std::hypot(xa - xb, ya - yb));
  }
  std::printf(
      "follow targets: %zu frames, %d with a target, %d differ in target or id; largest "
      "position difference %.4f m; frame -> target on the mbot, three hosts: median %.1f ms (p95 "
      "%.1f), one host %.1f ms (p95 %.1f)\n",
      one.targets.size(), with_target, differ, worst,
      value(three.probe, "target_latency_local_median_ms"),
      value(three.probe, "target_latency_local_p95_ms"),
      value(one.probe, "target_latency_local_median_ms"),
      value(one.probe, "target_latency_local_p95_ms"));
  EXPECT_GE(with_target, 45) << "the person was not followed";
  EXPECT_EQ(differ, 0);
  EXPECT_LE(worst, 0.1);
}

}  // namespace

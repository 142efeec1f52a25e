// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// plane_node under a burst over udpm://, as a separate process inside a private network namespace
// the test creates (unshare -n; loopback only, multicast routed to it): pipeline_probe publishes
// 1,000 SLAM_MAP_POINTS of 2,000 points (24 kB each) as fast as it can. UDP drops what the receive
// buffer cannot hold; plane_node must stay alive, keep its memory bounded, answer the newest
// request it received, and exit cleanly on SIGTERM. Skipped where unshare is not permitted.
#include <gtest/gtest.h>
#include <unistd.h>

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
using motionslam::testing::unshare_net_cmd;
using motionslam::testing::write_file;

/// The number after `label` (then spaces or a colon) on its last occurrence; -1e9 when none.
double value(const std::string& text, const std::string& label) {
  return last_number_after(text, label + "[: \\t]+", -1e9);
}

TEST(LcmPlaneNodeBurst, ThousandRequestsOverUdpInAPrivateNamespace) {
  if (std::system((unshare_net_cmd() + " true >/dev/null 2>&1").c_str()) != 0)
    MOTIONSLAM_SKIP("unshare -n is not permitted here");
  const std::string dir = scratch_dir("lcm_plane_burst");
  write_file(
      dir + "/run.sh",
      R"SH(set -u
[ "$(ip -o link | wc -l)" = 1 ] || { echo "not in a private namespace"; exit 3; }
ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 4
")SH" + binary_dir() +
          R"SH(/bin/plane_node" --set Planes.Up=0,0,1 > plane.log 2>&1 &
PN=$!
sleep 0.5
echo "before $(grep VmHWM /proc/$PN/status)"
")SH" + binary_dir() +
          R"SH(/tests/lcm_pipeline_probe" --burst 1000 --points 2000 --duration 5 > probe.txt 2>&1
echo "after $(grep VmHWM /proc/$PN/status)"
if kill -0 $PN 2>/dev/null; then echo "alive 1"; else echo "alive 0"; fi
kill -TERM $PN; wait $PN
echo "rc $?"
)SH");
  const std::string cmd =
      "cd '" + dir + "' && timeout 60 " + unshare_net_cmd() + " sh run.sh > result.txt 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string result = read_file(dir + "/result.txt");
  const std::string probe = read_file(dir + "/probe.txt");
  const std::string plane = read_file(dir + "/plane.log");
  std::printf("%s--- probe\n%s--- plane.log\n%s", result.c_str(), probe.c_str(), plane.c_str());
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(value(result, "alive"), 1);
  EXPECT_EQ(value(result, "rc"), 0);
  EXPECT_EQ(value(probe, "burst_sent"), 1000);
  const double taken = value(plane, "requests"), answered = value(plane, "answered");
  EXPECT_GE(taken, 1);
  EXPECT_GE(answered, 1);
  EXPECT_LE(answered, taken);
  // The newest request plane_node received was answered, and the probe saw that answer last.
  const double newest = value(plane, "newest seq");
  EXPECT_EQ(value(plane, "last seq"), newest);
  EXPECT_EQ(value(probe, "planes_last_seq"), newest);
  EXPECT_GE(newest, 1);
  EXPECT_EQ(value(plane, "malformed"), -1e9);  // no "(N malformed)" in its counters
  // Bounded: the burst is 24 MB; plane_node's peak resident memory grows far less.
  const double before = value(result, "before VmHWM"), after = value(result, "after VmHWM");
  EXPECT_GT(before, 0);
  EXPECT_LT(after - before, 48 * 1024) << "kB";
}

}  // namespace

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// mbot_sim (oracle) <-> mbot_follower as two processes over udpm://, inside a private network
// namespace that the test creates (unshare -n; only loopback, multicast routed to it), so no
// packet leaves the test. Skipped where unshare is not permitted.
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

double number_after(const std::string& text, const std::string& label) {
  return last_number_after(text, label + " ", -1e9);
}

TEST(LcmMultiprocess, SimAndFollowerInAPrivateNetworkNamespace) {
  if (std::system((unshare_net_cmd() + " true >/dev/null 2>&1").c_str()) != 0)
    MOTIONSLAM_SKIP("unshare -n is not permitted here");
  const std::string dir = scratch_dir("lcm_multiprocess");
  const std::string bin = binary_dir() + "/bin";
  // The script refuses to run unless it sees a fresh namespace (loopback only).
  write_file(dir + "/run.sh", R"SH(set -u
[ "$(ip -o link | wc -l)" = 1 ] || { echo "not in a private namespace"; exit 3; }
ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 4
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
")SH" + bin + R"SH(/mbot_follower" --lcm-url "$URL" > follower.log 2>&1 &
FOL=$!
")SH" + bin + R"SH(/mbot_sim" --lcm-url "$URL" --duration 16 --speed 2 > sim.log 2>&1
echo "sim_rc $?"
if kill -0 $FOL 2>/dev/null; then echo "follower_alive 1"; else echo "follower_alive 0"; fi
kill -TERM $FOL; wait $FOL
echo "follower_rc $?"
)SH");
  const std::string cmd =
      "cd '" + dir + "' && timeout 60 " + unshare_net_cmd() + " sh run.sh > result.txt 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string result = read_file(dir + "/result.txt");
  const std::string sim = read_file(dir + "/sim.log");
  const std::string fol = read_file(dir + "/follower.log");
  std::printf("%s--- sim.log\n%s--- follower.log\n%s", result.c_str(), sim.c_str(), fol.c_str());
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(number_after(result, "sim_rc"), 0);
  EXPECT_EQ(number_after(result, "follower_alive"), 1);  // alive at the end
  EXPECT_EQ(number_after(result, "follower_rc"), 0);     // clean exit on SIGTERM
  EXPECT_GT(number_after(sim, "commands"), 200);         // 16 s at ~25 commands per sim second
  EXPECT_EQ(number_after(sim, "wall contacts"), 0);
  const double d = number_after(sim, "mean of last 10 s");
  EXPECT_NEAR(d, 0.8, 0.4);
  EXPECT_NE(fol.find("mbot_follower: follow"), std::string::npos);
}

}  // namespace

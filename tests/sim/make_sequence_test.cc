// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The make_sequence program: success, --help, --list, and every kind of bad input ends with a
// non-zero exit status and one clear line on stderr.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim_test_util.h"
#include "test_support.h"

namespace motionslam::sim {
namespace {
namespace fs = std::filesystem;
using motionslam::testing::binary_dir;
using motionslam::testing::read_file;
using motionslam::testing::scratch_dir;
using motionslam::testing::write_file;

struct Outcome {
  int status = -1;
  std::string out, err;
};

Outcome make_sequence(const std::string& args) {
  static int n = 0;
  const std::string dir = scratch_dir("sim_make_sequence_run" + std::to_string(n++));
  const std::string exe = binary_dir() + "/bin/make_sequence";
  const std::string cmd = "'" + exe + "' " + args + " > '" + dir + "/out' 2> '" + dir + "/err'";
  const int rc = std::system(cmd.c_str());
  Outcome r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(dir + "/out");
  r.err = read_file(dir + "/err");
  return r;
}

int lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

class MakeSequence : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(binary_dir() + "/bin/make_sequence"))
      MOTIONSLAM_SKIP("make_sequence is not built (MOTIONSLAM_BUILD_APPS=OFF)");
  }
};

TEST_F(MakeSequence, WritesASequence) {
  const std::string out = scratch_dir("sim_make_sequence_ok") + "/seq";
  const Outcome r = make_sequence("--scenario box_push --out '" + out +
                                  "' --frames 3 --seed 4 --set perception.miss_prob=0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out + "/summary.json"));
  EXPECT_NE(r.out.find("frame 3/3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dynamic pixels"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames/s"), std::string::npos) << r.out;
  const std::string used = read_file(out + "/scenario.yaml");
  EXPECT_NE(used.find("frames: 3\n"), std::string::npos);
  EXPECT_NE(used.find("seed: 4\n"), std::string::npos);
  EXPECT_NE(used.find("miss_prob: 0\n"), std::string::npos);
}

TEST_F(MakeSequence, HelpAndList) {
  const Outcome h = make_sequence("--help");
  EXPECT_EQ(h.status, 0);
  for (const char* w :
       {"--scenario", "--out", "--frames", "--seed", "--set", "--list", "summary.json"})
    EXPECT_NE(h.out.find(w), std::string::npos) << w;
  const Outcome l = make_sequence("--list");
  EXPECT_EQ(l.status, 0);
  for (const char* name : {"static_room", "walking_xyz", "walking_static", "walking_rpy",
                           "walking_halfsphere", "box_push", "loop", "robot_follow"})
    EXPECT_NE(l.out.find(name), std::string::npos) << name;
  EXPECT_EQ(l.out.find("invalid"), std::string::npos) << l.out;
}

TEST_F(MakeSequence, BadInputIsOneLineAndNonZero) {
  const std::string dir = scratch_dir("sim_make_sequence_bad");
  write_file(dir + "/typo.yaml",
             "%YAML:1.0\nframes: 3\ncamera_path:\n  type: still\n  postion: [0, 0, 1]\n");
  write_file(dir + "/a_file", "x");
  const std::string out = "--out '" + dir + "/seq'";
  struct Case {
    std::string args, must_say;
    int status;
  };
  const std::vector<Case> cases = {
      {"--scenario '" + dir + "/missing.yaml' " + out, dir + "/missing.yaml", 1},
      {"--scenario no_such_scenario " + out, "no_such_scenario", 1},
      {"--scenario '" + dir + "/typo.yaml' " + out, "camera_path.postion", 1},
      {"--scenario '" + dir + "/typo.yaml' " + out, "did you mean position", 1},
      {"--scenario walking_xyz --set fps=500 " + out, "[1, 120]", 1},
      {"--scenario kitchen_walking --set background.sequence=" + dir + "/none " + out,
       "background.sequence", 1},
      {"--scenario kitchen_walking --set camera_path.type=still " + out, "camera_path", 1},
      {"--scenario walking_xyz --set objects.7.speed_mps=1 " + out, "out of range", 1},
      {"--scenario walking_xyz --frames 0 " + out, "--frames", 2},
      {"--scenario walking_xyz --frames ten " + out, "--frames", 2},
      {"--scenario walking_xyz --seed -3 " + out, "--seed", 2},
      {"--scenario walking_xyz --out '" + dir + "/a_file/seq' --frames 1", dir + "/a_file/seq", 1},
      {"--scenario walking_xyz", "--out", 2},
      {"--out x", "--scenario", 2},
      {"--scenario walking_xyz " + out + " --fast", "--fast", 2},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome r = make_sequence(c.args);
    EXPECT_EQ(r.status, c.status) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.must_say), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("make_sequence: ", 0), 0u) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/seq/summary.json"));
}

}  // namespace
}  // namespace motionslam::sim

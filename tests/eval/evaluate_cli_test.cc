// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The evaluate program end to end: results files, and bad input gives one clear line and a
// non-zero exit without leaving output behind.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {
namespace fs = std::filesystem;
using testing::binary_dir;
using testing::read_file;
using testing::scratch_dir;
using testing::write_file;

struct RunResult {
  int code;
  std::string output;
};

RunResult run(const std::string& args) {
  const std::string cmd = binary_dir() + "/bin/evaluate " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string traj(int n, double offset) {
  std::string s;
  for (int i = 0; i < n; ++i) s += cat(1.0 + i * 0.1, " ", i * 0.01 + offset, " 0 0 0 0 0 1\n");
  return s;
}

TEST(EvaluateCli, WritesJsonAndPlot) {
  const std::string d = scratch_dir("evaluate_ok");
  write_file(d + "/gt.txt", traj(40, 0));
  write_file(d + "/est.txt", traj(40, 0.005));
  const RunResult r = run(cat("--gt ", d, "/gt.txt --est ", d, "/est.txt --align none --json ", d,
                              "/r.json --plot ", d, "/r.png"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ATE translation"), std::string::npos) << r.output;
  const std::string json = read_file(d + "/r.json");
  EXPECT_NE(json.find("\"ate\": {\"rmse\": 0.00499999"), std::string::npos) << json;
  EXPECT_GT(fs::file_size(d + "/r.png"), 1000u);
}

TEST(EvaluateCli, BadInputIsOneClearLineAndNonZeroExit) {
  const std::string d = scratch_dir("evaluate_bad");
  write_file(d + "/gt.txt", traj(40, 0));
  write_file(d + "/nan.txt", traj(5, 0) + "9.0 nan 0 0 0 0 0 1\n");
  write_file(d + "/far.txt", "500 0 0 0 0 0 0 1\n501 0 0 0 0 0 0 1\n502 0 0 0 0 0 0 1\n");
  struct Case {
    std::string args, expect;
  } cases[] = {
      {cat("--gt ", d, "/gt.txt --est ", d, "/nan.txt --json ", d, "/out.json"),
       "nan.txt:6: field 2"},
      {cat("--gt ", d, "/gt.txt --est ", d, "/missing.txt --json ", d, "/out.json"), "missing.txt"},
      {cat("--gt ", d, "/gt.txt --est ", d, "/far.txt --json ", d, "/out.json"), "only 0 poses"},
      {cat("--gt ", d, "/gt.txt"), "--est is required"},
      {cat("--gt ", d, "/gt.txt --est ", d, "/gt.txt --align affine"), "not one of se3|sim3|none"},
      {cat("--gt ", d, "/gt.txt --est ", d, "/gt.txt --delta-unit frames --delta 1.5"),
       "whole number"},
      {"--bogus", "unknown option --bogus"},
  };
  for (const auto& c : cases) {
    const RunResult r = run(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find("evaluate: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  EXPECT_FALSE(fs::exists(d + "/out.json"));
}

}  // namespace
}  // namespace motionslam

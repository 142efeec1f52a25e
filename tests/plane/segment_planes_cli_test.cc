// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// segment_planes end to end: the printed table, the JSON (time_ms, planes with normal, d, label,
// inliers, inlier_indices), the labelled PLY, and bad input as one clear line with a non-zero exit.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "motionslam/core/error.h"
#include "motionslam/io/ply.h"
#include "plane_scenes.h"
#include "test_support.h"

namespace motionslam {
namespace {
namespace fs = std::filesystem;
using V = Eigen::Vector3f;

struct RunResult {
  int code;
  std::string output;
};

RunResult run(const std::string& args) {
  const std::string cmd = testing::binary_dir() + "/bin/segment_planes " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Floor (z = 0) and a wall (x = 2), with a few outliers.
std::string write_corner(const std::string& dir) {
  Rng rng(1);
  testing::SyntheticCloud c;
  c.add_rectangle(V(0, 0, 0), V::UnitX(), V::UnitY(), 2.0f, 2.0f, 3000, 0.005f, rng);
  c.add_rectangle(V(2, 0, 1), V::UnitY(), V::UnitZ(), 2.0f, 1.0f, 1500, 0.005f, rng);
  c.add_outliers(V(-2, -2, 0.1f), V(2, 2, 2), 200, rng);
  PointCloud cloud;
  cloud.xyz = c.points;
  const std::string path = dir + "/corner.ply";
  write_ply(path, cloud);
  return path;
}

TEST(SegmentPlanesCli, PrintsAndWritesJsonAndPly) {
  const std::string d = testing::scratch_dir("segment_planes_ok");
  const std::string in = write_corner(d);
  const RunResult r = run(cat(in, " --up 0,0,1 --json ", d, "/planes.json --ply ", d, "/out.ply"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 planes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ground"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wall"), std::string::npos) << r.output;
  const std::string json = testing::read_file(d + "/planes.json");
  for (const char* key :
       {"\"time_ms\": ", "\"planes\": [", "\"normal\": [", "\"d\": ", "\"label\": \"ground\"",
        "\"label\": \"wall\"", "\"inliers\": ", "\"inlier_indices\": [0,"})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json.substr(0, 400);
  const PointCloud out = read_ply(d + "/out.ply");
  ASSERT_EQ(out.size(), 4700u);
  ASSERT_EQ(out.label.size(), out.size());
  EXPECT_EQ(out.label[0], 0);     // a floor point, in the largest plane
  EXPECT_EQ(out.label[3000], 1);  // a wall point
  // Without --up the direction is estimated (the floor is the largest plane).
  const RunResult e = run(in);
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_NE(e.output.find("(estimated)"), std::string::npos) << e.output;
  EXPECT_NE(e.output.find("ground"), std::string::npos) << e.output;
}

TEST(SegmentPlanesCli, BadInputIsOneClearLineAndNonZeroExit) {
  const std::string d = testing::scratch_dir("segment_planes_bad");
  testing::write_file(d + "/bad.ply", "ply\nformat ascii 1.0\nelement vertex 2\nend_header\n");
  testing::write_file(d + "/empty.ply",
                      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float "
                      "y\nproperty float z\nend_header\n");
  const std::string in = write_corner(d);
  struct Case {
    std::string args, expect;
    int code;
  };
  const Case cases[] = {
      {d + "/missing.ply", "missing.ply", 1},
      {d + "/bad.ply", "bad.ply", 1},
      {in + " --up 0,0", "--up", 2},
      {in + " --up 0,0,0", "--up", 2},
      {in + " --set Planes.DistanceThreshold=-1", "Planes.DistanceThreshold", 1},
      {in + " --json " + d + "/no/such/dir/x.json", "x.json", 1},
      {"", "IN.ply", 2},
  };
  for (const Case& c : cases) {
    const RunResult r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find("segment_planes: error: "), std::string::npos) << r.output;
  }
  // An empty cloud is not an error: no planes.
  const RunResult e = run(d + "/empty.ply --json " + d + "/e.json");
  EXPECT_EQ(e.code, 0) << e.output;
  EXPECT_NE(testing::read_file(d + "/e.json").find("\"planes\": []"), std::string::npos);
}

}  // namespace
}  // namespace motionslam

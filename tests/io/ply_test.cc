// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/ply.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::read_file;
using testing::scratch_dir;
using testing::write_file;

TEST(Ply, BinaryRoundTripWithColourAndLabel) {
  PointCloud c;
  for (int i = 0; i < 1000; ++i) {
    c.xyz.emplace_back(i * 0.01f, -i * 0.5f, std::sin(float(i)));
    c.rgb.push_back({uint8_t(i), uint8_t(2 * i), uint8_t(255 - i % 256)});
    c.label.push_back(i % 4 - 1);
  }
  const std::string d = scratch_dir("ply_roundtrip");
  write_ply(d + "/m.ply", c, "map of a test");
  const PointCloud back = read_ply(d + "/m.ply");
  ASSERT_EQ(back.size(), c.size());
  EXPECT_EQ(back.xyz, c.xyz);
  EXPECT_EQ(back.rgb, c.rgb);
  EXPECT_EQ(back.label, c.label);
  PointCloud bare;
  bare.xyz = c.xyz;
  write_ply(d + "/b.ply", bare);
  EXPECT_TRUE(read_ply(d + "/b.ply").rgb.empty());
  bare.label = {1, 2};
  EXPECT_THROW(write_ply(d + "/c.ply", bare), Error);
  EXPECT_FALSE(std::filesystem::exists(d + "/c.ply"));
}

TEST(Ply, ReadsAsciiWithDoublesAndOtherElements) {
  const std::string d = scratch_dir("ply_ascii");
  write_file(
      d + "/a.ply",
      "ply\nformat ascii 1.0\ncomment from a tool\nelement vertex 3\nproperty double x\n"
      "property double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 255 0 0\n1.5 2 3 0 255 0\n-1 nan 2 0 0 255\n3 0 1 2\n");
  const PointCloud c = read_ply(d + "/a.ply");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FLOAT_EQ(c.xyz[1].x(), 1.5f);
  EXPECT_TRUE(std::isnan(c.xyz[2].y()));
  EXPECT_EQ(c.rgb[2](2), 255);
}

TEST(Ply, BadFilesNameTheProblem) {
  const std::string d = scratch_dir("ply_bad");
  struct Case {
    std::string content, expect;
  } cases[] = {
      {"hello\n", "not a PLY file"},
      {"ply\nformat binary_big_endian 1.0\nelement vertex 1\nend_header\n",
       "unsupported PLY format"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
       "no x, y and z"},
      {"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty "
       "float z\n"
       "end_header\n1 2 3\n",
       "file ends after 1 of 2 vertices"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty "
       "float z\n"
       "end_header\n1 2 x\n",
       "'x' is not a number"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n",
       "header announces 1000000000 vertices"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n",
       "unknown property type"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no end_header"},
      // Values that do not fit their type (the fuzzer's first PLY finding: a colour of 29810
      // converted to uchar, undefined behaviour).
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty "
       "float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
       "1 2 3 29810 0 0\n",
       "vertex 0: red 29810 is outside [0, 255]"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
       "property double z\nend_header\n1e300 2 3\n",
       "vertex 0: x 1e+300 is outside"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty "
       "float z\nproperty int label\nend_header\n1 2 3 5e9\n",
       "vertex 0: label 5e+09 is outside"},
  };
  for (const auto& c : cases) {
    write_file(d + "/x.ply", c.content);
    const std::string msg = error_of([&] { read_ply(d + "/x.ply"); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.content << "\n-> " << msg;
    EXPECT_NE(msg.find("x.ply"), std::string::npos) << msg;
  }
  // A truncated binary file.
  PointCloud p;
  p.xyz.assign(100, Eigen::Vector3f(1, 2, 3));
  write_ply(d + "/t.ply", p);
  std::string bytes = read_file(d + "/t.ply");
  write_file(d + "/t.ply", bytes.substr(0, bytes.size() - 10));
  EXPECT_NE(error_of([&] { read_ply(d + "/t.ply"); }).find("truncated"), std::string::npos);
  EXPECT_NE(error_of([&] { read_ply(d + "/none.ply"); }).find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/trajectory.h"

#include <gtest/gtest.h>

#include <cstring>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::read_file;
using testing::scratch_dir;
using testing::write_file;

TEST(TumTrajectory, RoundTripIsBitExact) {
  Rng rng(3);
  Trajectory t;
  double stamp = 1305031102.175304;
  for (int i = 0; i < 500; ++i) {
    stamp += rng.uniform(0.01, 0.05);
    Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    t.push_back(stamp, SE3(q, Vec3(rng.normal(), rng.normal(), rng.normal()) * 3.0));
  }
  const std::string dir = scratch_dir("traj_roundtrip");
  write_tum_trajectory(dir + "/t.txt", t, "test trajectory\nsecond comment line");
  const Trajectory back = read_tum_trajectory(dir + "/t.txt");
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(std::memcmp(&back.stamps[i], &t.stamps[i], sizeof(double)), 0) << i;
    EXPECT_EQ(back.poses[i].translation(), t.poses[i].translation()) << i;
    EXPECT_EQ(back.poses[i].rotation().coeffs(), t.poses[i].rotation().coeffs()) << i;
  }
  EXPECT_EQ(read_file(dir + "/t.txt").substr(0, 18), "# test trajectory\n");
}

TEST(TumTrajectory, ReadsTumFilesWithCommentsAndSeparators) {
  const std::string dir = scratch_dir("traj_read");
  write_file(dir + "/gt.txt",
             "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
             "1.0 0 0 0 0 0 0 1\n\n1.5,1,2,3,0,0,0,2   # unnormalised quaternion is normalised\n"
             "2.0\t1\t2\t3\t0\t0\t0.7071068\t0.7071068\r\n");
  EXPECT_NE(error_of([&] { read_tum_trajectory(dir + "/gt.txt"); }).find("far from unit"),
            std::string::npos);
  write_file(dir + "/gt.txt",
             "# ground truth trajectory\n1.0 0 0 0 0 0 0 1\n\n1.5,1,2,3,0,0,0,1.02\n"
             "2.0\t1\t2\t3\t0\t0\t0.7071068\t0.7071068\r\n");
  const Trajectory t = read_tum_trajectory(dir + "/gt.txt");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.stamps[1], 1.5);
  EXPECT_NEAR(t.poses[1].rotation().norm(), 1.0, 1e-15);
  EXPECT_NEAR(t.poses[2].angle(), M_PI / 2, 1e-6);
}

TEST(TumTrajectory, BadInputNamesFileAndLine) {
  const std::string dir = scratch_dir("traj_bad");
  struct Case {
    const char* content;
    const char* expect;
  } cases[] = {
      {"", "no poses"},
      {"# only a comment\n", "no poses"},
      {"1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", "t.txt:2: expected 8 numbers"},
      {"1 0 0 0 0 0 0 1\n2 0 nan 0 0 0 0 1\n", "t.txt:2: field 3 'nan' is not a finite number"},
      {"1 0 0 0 0 0 0 1\n2 0 x 0 0 0 0 1\n", "t.txt:2: field 3 'x'"},
      {"1 0 0 0 0 0 0 0\n", "t.txt:1: quaternion has zero length"},
      {"1 0 0 0 0 0 0 1\n3 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n", "t.txt:3: timestamp 2 is earlier"},
      {"1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "t.txt:2: duplicate timestamp 1 (also on line 1)"},
      {"1 0 0 0 0 0 0 1\n2 0 0 0 inf 0 0 1\n", "not a finite number"},
  };
  for (const auto& c : cases) {
    write_file(dir + "/t.txt", c.content);
    const std::string msg = error_of([&] { read_tum_trajectory(dir + "/t.txt"); });
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "content: " << c.content << "\nmsg: " << msg;
  }
  EXPECT_NE(error_of([&] { read_tum_trajectory(dir + "/missing.txt"); }).find("missing.txt"),
            std::string::npos);
}

TEST(TumTrajectory, OptionsForUnsortedAndDuplicates) {
  const std::string dir = scratch_dir("traj_options");
  write_file(dir + "/t.txt",
             "3 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n2 3 0 0 0 0 0 1\n");
  TrajectoryReadOptions opt;
  opt.allow_unsorted = true;
  EXPECT_NE(error_of([&] { read_tum_trajectory(dir + "/t.txt", opt); }).find("duplicate"),
            std::string::npos);
  std::vector<std::string> warnings;
  opt.allow_duplicates = true;
  opt.warnings = &warnings;
  const Trajectory t = read_tum_trajectory(dir + "/t.txt", opt);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t.stamps, (std::vector<double>{1, 2, 2, 3}));
  EXPECT_EQ(t.poses[1].translation().x(), 2);  // stable: file order kept for equal stamps
  EXPECT_EQ(t.poses[2].translation().x(), 3);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("t.txt:4"), std::string::npos) << warnings[0];
}

TEST(TumTrajectory, NonFinitePoseWritesNothing) {
  const std::string dir = scratch_dir("traj_nan");
  Trajectory good;
  good.push_back(1.0, SE3());
  write_tum_trajectory(dir + "/t.txt", good);
  const std::string before = read_file(dir + "/t.txt");
  Trajectory bad = good;
  bad.push_back(2.0, SE3(Eigen::Quaterniond::Identity(), Vec3(0, std::nan(""), 0)));
  const std::string msg = error_of([&] { write_tum_trajectory(dir + "/t.txt", bad); });
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
  EXPECT_EQ(read_file(dir + "/t.txt"), before);
}

}  // namespace
}  // namespace motionslam

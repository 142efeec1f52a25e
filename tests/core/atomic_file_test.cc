// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {
namespace fs = std::filesystem;
using testing::read_file;
using testing::scratch_dir;

size_t files_in(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, WritesAndReplaces) {
  const std::string dir = scratch_dir("atomic_write");
  write_text_atomically(dir + "/a.txt", "first");
  write_text_atomically(dir + "/a.txt", "second");
  EXPECT_EQ(read_file(dir + "/a.txt"), "second");
  EXPECT_EQ(files_in(dir), 1u);  // no temporary left
}

TEST(AtomicFile, FailureLeavesTargetAndNoTemporary) {
  const std::string dir = scratch_dir("atomic_fail");
  write_text_atomically(dir + "/a.txt", "keep me");
  EXPECT_THROW(write_atomically(dir + "/a.txt",
                                [](const std::string& tmp) {
                                  write_text_atomically(tmp, "half");
                                  throw Error("simulated failure");
                                }),
               Error);
  EXPECT_EQ(read_file(dir + "/a.txt"), "keep me");
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(AtomicFile, MissingFolderIsAClearError) {
  const std::string dir = scratch_dir("atomic_missing");
  try {
    write_text_atomically(dir + "/no/such/folder/a.txt", "x");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.txt"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, ImagesKeepTheirFormat) {
  const std::string dir = scratch_dir("atomic_image");
  cv::Mat img(4, 5, CV_16UC1, cv::Scalar(1234));
  write_image_atomically(dir + "/d.png", img);
  const cv::Mat back = cv::imread(dir + "/d.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(back.at<uint16_t>(2, 3), 1234);
  EXPECT_THROW(write_image_atomically(dir + "/d.unknownext", img), Error);
  EXPECT_EQ(files_in(dir), 1u);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/flow_file.h"

#include <gtest/gtest.h>

#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::read_file;
using testing::scratch_dir;
using testing::write_file;

TEST(FloFile, RoundTripAndUnknownFlow) {
  cv::Mat flow(48, 64, CV_32FC2);
  for (int r = 0; r < flow.rows; ++r)
    for (int c = 0; c < flow.cols; ++c) flow.at<cv::Vec2f>(r, c) = {c * 0.25f - 3, -r * 0.5f};
  flow.at<cv::Vec2f>(5, 7) = {std::nanf(""), std::nanf("")};
  const std::string d = scratch_dir("flo_roundtrip");
  write_flo(d + "/f.flo", flow);
  EXPECT_EQ(read_file(d + "/f.flo").size(), 12u + 48 * 64 * 8);
  EXPECT_EQ(read_file(d + "/f.flo").substr(0, 4), "PIEH");
  const cv::Mat back = read_flo(d + "/f.flo");
  ASSERT_EQ(back.type(), CV_32FC2);
  ASSERT_EQ(back.size(), flow.size());
  EXPECT_EQ(back.at<cv::Vec2f>(10, 20), flow.at<cv::Vec2f>(10, 20));
  EXPECT_TRUE(std::isnan(back.at<cv::Vec2f>(5, 7)[0]));
}

TEST(FloFile, BadFiles) {
  const std::string d = scratch_dir("flo_bad");
  cv::Mat flow(4, 5, CV_32FC2, cv::Scalar(1, 2));
  write_flo(d + "/ok.flo", flow);
  const std::string good = read_file(d + "/ok.flo");
  write_file(d + "/short.flo", good.substr(0, good.size() - 8));
  EXPECT_NE(error_of([&] { read_flo(d + "/short.flo"); }).find("truncated"), std::string::npos);
  write_file(d + "/long.flo", good + "xx");
  EXPECT_NE(error_of([&] { read_flo(d + "/long.flo"); }).find("trailing data"), std::string::npos);
  write_file(d + "/tag.flo", "ABCD" + good.substr(4));
  EXPECT_NE(error_of([&] { read_flo(d + "/tag.flo"); }).find("not a Middlebury"),
            std::string::npos);
  std::string huge = good;
  const int32_t big = 2000000;
  std::memcpy(huge.data() + 4, &big, 4);
  write_file(d + "/huge.flo", huge);
  EXPECT_NE(error_of([&] { read_flo(d + "/huge.flo"); }).find("implausible flow size"),
            std::string::npos);
  write_file(d + "/tiny.flo", "PIE");
  EXPECT_NE(error_of([&] { read_flo(d + "/tiny.flo"); }).find("12-byte header"), std::string::npos);
  EXPECT_THROW(write_flo(d + "/x.flo", cv::Mat(3, 3, CV_32FC1)), Error);
}

}  // namespace
}  // namespace motionslam

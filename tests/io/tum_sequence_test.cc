// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/tum_sequence.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {
namespace fs = std::filesystem;
using testing::error_of;
using testing::scratch_dir;
using testing::shared_dir;
using testing::write_file;

// A small sequence folder: n frames, colour 64x48 PNG, depth uint16 = 5000 * (1 + i) (i m).
struct TinySequence {
  std::string dir;
  explicit TinySequence(const std::string& name, int n = 4, bool with_assoc = false) {
    dir = scratch_dir(name);
    fs::create_directories(dir + "/rgb");
    fs::create_directories(dir + "/depth");
    std::string rgb = "# colour images\n# timestamp filename\n", depth = "# depth\n", assoc, gt;
    for (int i = 0; i < n; ++i) {
      const double tr = 10.0 + i / 30.0, td = tr + 0.004;
      const std::string rn = cat("rgb/", i, ".png"), dn = cat("depth/", i, ".png");
      cv::imwrite(dir + "/" + rn, cv::Mat(48, 64, CV_8UC3, cv::Scalar(i, 2 * i, 3 * i)));
      cv::imwrite(dir + "/" + dn, cv::Mat(48, 64, CV_16UC1, cv::Scalar(5000 * (1 + i))));
      rgb += cat(tr, " ", rn, "\n");
      depth += cat(td, " ", dn, "\n");
      assoc += cat(tr, " ", rn, " ", td, " ", dn, "\n");
      gt += cat(tr, " ", i, " 0 0 0 0 0 1\n");
    }
    write_file(dir + "/rgb.txt", rgb);
    write_file(dir + "/depth.txt", depth);
    write_file(dir + "/groundtruth.txt", gt);
    if (with_assoc) write_file(dir + "/associations.txt", assoc);
  }
};

TEST(TumSequence, AssociatesByTimestampAndLoads) {
  TinySequence s("seq_basic");
  const TumSequence seq = TumSequence::open(s.dir);
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_EQ(seq.association_source(), "timestamps");
  EXPECT_NEAR(seq.entry(2).t_depth - seq.entry(2).t_rgb, 0.004, 1e-9);
  const RgbdImage img = seq.load(2);
  EXPECT_EQ(img.color.type(), CV_8UC3);
  EXPECT_EQ(img.depth_m.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(img.depth_m.at<float>(10, 10), 3.0f);
  EXPECT_EQ(img.color.at<cv::Vec3b>(0, 0)[2], 6);
  ASSERT_TRUE(seq.has_groundtruth());
  EXPECT_EQ(seq.groundtruth().size(), 4u);
}

TEST(TumSequence, AssociationIsOneToOneLikeTheTumTools) {
  // Two colour stamps compete for one depth stamp: the closer one wins, the other stays unpaired.
  const std::vector<double> rgb = {1.000, 1.010, 1.100};
  const std::vector<double> depth = {1.008, 1.095, 1.300};
  const auto pairs = associate_unique(rgb, depth, 0.02);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], (std::pair<size_t, size_t>{1, 0}));
  EXPECT_EQ(pairs[1], (std::pair<size_t, size_t>{2, 1}));
  EXPECT_TRUE(associate_unique(rgb, depth, 0.001).empty());
}

TEST(TumSequence, UsesAssociationsFileWhenPresent) {
  TinySequence s("seq_assoc", 3, true);
  const TumSequence seq = TumSequence::open(s.dir);
  EXPECT_NE(seq.association_source().find("associations.txt"), std::string::npos);
  EXPECT_EQ(seq.size(), 3u);
  TumSequenceOptions opt;
  opt.associations = "none";
  EXPECT_EQ(TumSequence::open(s.dir, opt).association_source(), "timestamps");
  opt.associations = "associations.txt";  // relative to the sequence folder
  EXPECT_EQ(TumSequence::open(s.dir, opt).size(), 3u);
  opt.associations = "nope.txt";
  EXPECT_NE(error_of([&] { TumSequence::open(s.dir, opt); }).find("nope.txt"), std::string::npos);
}

TEST(TumSequence, ListErrorsNameFileAndLine) {
  TinySequence s("seq_lists");
  struct Case {
    const char* rgb_txt;
    const char* expect;
  } cases[] = {
      {"10.0 rgb/0.png\n10.0 rgb/1.png\n", "rgb.txt:2: duplicate timestamp 10"},
      {"10.1 rgb/0.png\n10.0 rgb/1.png\n", "rgb.txt:2: timestamp 10 is earlier"},
      {"# c\n10.0 rgb/0.png extra\n", "rgb.txt:2: expected 'timestamp filename'"},
      {"ten rgb/0.png\n", "rgb.txt:1: 'ten' is not a timestamp"},
      {"10.0 rgb/missing.png\n", "rgb.txt:1: image file"},
      {"# nothing\n", "rgb.txt: lists no images"},
      {"50.0 rgb/0.png\n", "no colour image has a depth image within 0.02 s"},
  };
  for (const auto& c : cases) {
    write_file(s.dir + "/rgb.txt", c.rgb_txt);
    const std::string msg = error_of([&] { TumSequence::open(s.dir); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.rgb_txt << " -> " << msg;
  }
  fs::remove(s.dir + "/depth.txt");
  EXPECT_NE(error_of([&] { TumSequence::open(s.dir); }).find("depth.txt"), std::string::npos);
  EXPECT_NE(error_of([&] { TumSequence::open(s.dir + "/nowhere"); }).find("does not exist"),
            std::string::npos);
}

TEST(TumSequence, AssociationFileErrors) {
  TinySequence s("seq_assoc_bad", 2, true);
  write_file(s.dir + "/associations.txt",
             "10 rgb/0.png 10 depth/0.png\n9 rgb/1.png 9 depth/1.png\n");
  EXPECT_NE(error_of([&] {
              TumSequence::open(s.dir);
            }).find("associations.txt:2: timestamp 9 is earlier"),
            std::string::npos);
  write_file(s.dir + "/associations.txt", "10 rgb/0.png 10\n");
  EXPECT_NE(error_of([&] { TumSequence::open(s.dir); }).find("associations.txt:1: expected"),
            std::string::npos);
}

TEST(TumSequence, ImageErrorsNameTheFile) {
  TinySequence s("seq_images");
  const TumSequence seq = TumSequence::open(s.dir);
  // 8-bit depth
  cv::imwrite(s.dir + "/depth/1.png", cv::Mat(48, 64, CV_8UC1, cv::Scalar(7)));
  std::string msg = error_of([&] { seq.load(1); });
  EXPECT_NE(msg.find("depth/1.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("8-bit"), std::string::npos) << msg;
  // size mismatch
  cv::imwrite(s.dir + "/depth/2.png", cv::Mat(24, 32, CV_16UC1, cv::Scalar(7)));
  msg = error_of([&] { seq.load(2); });
  EXPECT_NE(msg.find("depth/2.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("32x24"), std::string::npos) << msg;
  // corrupt colour
  write_file(s.dir + "/rgb/3.png", "\x89PNG\r\n\x1a\n garbage that is not a png");
  msg = error_of([&] { seq.load(3); });
  EXPECT_NE(msg.find("rgb/3.png"), std::string::npos) << msg;
  // vanished after open
  fs::remove(s.dir + "/rgb/0.png");
  EXPECT_NE(error_of([&] { seq.load(0); }).find("rgb/0.png"), std::string::npos);
  EXPECT_THROW(seq.load(99), Error);
}

TEST(TumSequence, ExpectedSizeAndFactor) {
  TinySequence s("seq_size");
  TumSequenceOptions opt;
  opt.expected_width = 640;
  opt.expected_height = 480;
  const TumSequence seq = TumSequence::open(s.dir, opt);
  const std::string msg = error_of([&] { seq.load(0); });
  EXPECT_NE(msg.find("64x48 but the settings say 640x480"), std::string::npos) << msg;
  opt = {};
  opt.depth_factor = 1000;
  EXPECT_FLOAT_EQ(TumSequence::open(s.dir, opt).load(0).depth_m.at<float>(0, 0), 5.0f);
  opt.depth_factor = 0;
  EXPECT_THROW(TumSequence::open(s.dir, opt), Error);
}

TEST(TumSequence, JpegColourAndRealSevenScenes) {
  TinySequence s("seq_jpg", 2);
  cv::imwrite(s.dir + "/rgb/0.jpg", cv::Mat(48, 64, CV_8UC3, cv::Scalar(100, 50, 25)));
  write_file(s.dir + "/rgb.txt", "10.0 rgb/0.jpg\n");
  EXPECT_EQ(TumSequence::open(s.dir).load(0).color.type(), CV_8UC3);

  const std::string shared = shared_dir();
  if (shared.empty()) MOTIONSLAM_SKIP("../shared is absent: real 7-Scenes frames not checked");
  TumSequenceOptions opt;
  opt.depth_factor = 1000;
  opt.expected_width = 640;
  opt.expected_height = 480;
  const TumSequence seq = TumSequence::open(shared + "/data/sevenscenes_redkitchen", opt);
  EXPECT_EQ(seq.size(), 300u);
  ASSERT_TRUE(seq.has_groundtruth());
  EXPECT_EQ(seq.groundtruth().size(), 300u);
  const RgbdImage img = seq.load(0);
  cv::Mat valid = img.depth_m > 0;
  EXPECT_GT(cv::countNonZero(valid), 640 * 480 / 2);
  double lo, hi;
  cv::minMaxLoc(img.depth_m, &lo, &hi, nullptr, nullptr, valid);
  EXPECT_GT(lo, 0.2);  // metres: a kitchen seen by a Kinect
  EXPECT_LT(hi, 8.0);
}

TEST(TumSequence, RawNoReadingCodeIsNoDepth) {
  // Raw 7-Scenes frames write 65535 for "no reading": 65.5 m at DepthMapFactor 1000.
  const std::string dir = scratch_dir("tum_depth_65535");
  cv::Mat raw(4, 4, CV_16UC1, cv::Scalar(1500));
  raw.at<uint16_t>(1, 2) = 65535;
  raw.at<uint16_t>(2, 1) = 65534;
  cv::imwrite(dir + "/d.png", raw);
  const cv::Mat d = read_depth_image(dir + "/d.png", 1000.0);
  EXPECT_FLOAT_EQ(d.at<float>(0, 0), 1.5f);
  EXPECT_EQ(d.at<float>(1, 2), 0.0f);
  EXPECT_FLOAT_EQ(d.at<float>(2, 1), 65.534f);  // a reading (Camera.MaxDepthM cuts it later)
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Composites over a real background (sim/background.h): the z-test both ways (an object in front
// of the real depth is written into depth and mask, one behind a real surface is hidden in both),
// holes in the real depth, ground-truth boxes = mask bounds, the camera and timestamps of the
// background (moving and still), up and floor estimated from the depth, cut-outs with their
// relief, determinism, and clear errors for bad keys and files. The backgrounds are tiny
// sequences written here; the last tests use the real 7-Scenes frames of ../shared when present.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/error.h"
#include "motionslam/io/trajectory.h"
#include "motionslam/sim/background.h"
#include "motionslam/sim/perception_sim.h"
#include "motionslam/sim/sequence_writer.h"
#include "motionslam/sim/world.h"
#include "sim_test_util.h"
#include "test_support.h"

namespace motionslam::sim {
namespace {
namespace fs = std::filesystem;
using motionslam::testing::error_of;
using motionslam::testing::read_file;
using motionslam::testing::scratch_dir;
using motionslam::testing::shared_dir;
using motionslam::testing::write_file;

constexpr int kW = 64, kH = 48;
constexpr double kF = 60, kCx = 32, kCy = 24;

std::string stamp(int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", 1.0 + i / 30.0);
  return buf;
}

/// A small TUM-layout background: `depth_m(u, v, i)` (0 = no reading), a colour pattern, and
/// camera poses T_bc(i) (default: looking along +z, y down, moving 1 cm per frame along x).
struct FakeBackground {
  int w = kW, h = kH, frames = 4;
  double fx = kF, cx = kCx, cy = kCy;
  std::function<float(int, int, int)> depth_m = [](int, int, int) { return 2.0f; };
  std::function<SE3(int)> pose = [](int i) { return SE3(Mat3::Identity(), Vec3(0.01 * i, 0, 0)); };

  static cv::Vec3b color(int u, int v, int i) {
    return cv::Vec3b(static_cast<uint8_t>(u * 4), static_cast<uint8_t>(v * 5),
                     static_cast<uint8_t>(100 + i));
  }
  void write(const std::string& dir) const {
    std::ostringstream rgb, depth, assoc, gt;
    for (int i = 0; i < frames; ++i) {
      cv::Mat c(h, w, CV_8UC3), d(h, w, CV_16UC1);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          c.at<cv::Vec3b>(v, u) = color(u, v, i);
          d.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(depth_m(u, v, i) * 1000));
        }
      fs::create_directories(dir + "/rgb");
      fs::create_directories(dir + "/depth");
      cv::imwrite(dir + "/rgb/" + stamp(i) + ".png", c);
      cv::imwrite(dir + "/depth/" + stamp(i) + ".png", d);
      rgb << stamp(i) << " rgb/" << stamp(i) << ".png\n";
      depth << stamp(i) << " depth/" << stamp(i) << ".png\n";
      assoc << stamp(i) << " rgb/" << stamp(i) << ".png " << stamp(i) << " depth/" << stamp(i)
            << ".png\n";
      const std::string p = format_tum_pose(0.0, pose(i));
      gt << stamp(i) << p.substr(p.find(' ')) << "\n";
    }
    write_file(dir + "/rgb.txt", rgb.str());
    write_file(dir + "/depth.txt", depth.str());
    write_file(dir + "/associations.txt", assoc.str());
    write_file(dir + "/groundtruth.txt", gt.str());
  }
};

/// A scenario over `bg_dir` (FakeBackground's camera) with exact depth and noiseless perception.
/// Its world: up = -y of the background, the camera 1 m above the floor, x along +z, so the
/// camera is at (0, ~0, 1) looking along +x, level.
Scenario composite_scenario(const std::string& bg_dir, int frames) {
  Scenario s = testing::empty_room();
  s.name = "composite";
  s.frames = frames;
  s.camera.fx = s.camera.fy = kF;
  s.camera.cx = kCx;
  s.camera.cy = kCy;
  s.camera.width = kW;
  s.camera.height = kH;
  s.camera.depth_factor = 1000;
  s.background.sequence = bg_dir;
  s.background.up = Vec3(0, -1, 0);
  s.background.camera_height_m = 1.0;
  return s;
}

/// A box 0.2 deep, `width` wide and 0.4 high whose front face is at x = front_x (centred on the
/// optical axis of the composite_scenario camera).
ObjectSpec box_at(double front_x, double width = 0.4) {
  return testing::static_box(Vec3(front_x + 0.1, 0, 0.8), Vec3(0.2, width, 0.4));
}

cv::Mat read(const std::string& path) {
  return cv::imread(path, cv::IMREAD_UNCHANGED);
}

std::vector<std::vector<std::string>> rows_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line, x;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    rows.emplace_back();
    while (ss >> x) rows.back().push_back(x);
  }
  return rows;
}

class Composite : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = scratch_dir(std::string("sim_composite_") +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    bg_ = root_ + "/bg";
  }
  // Writes the scenario's sequence and returns its folder.
  std::string write(const Scenario& s) {
    const std::string out = root_ + "/out";
    write_sequence(s, out);
    return out;
  }
  std::string root_, bg_;
};

TEST_F(Composite, ObjectInFrontIsWrittenIntoDepthAndMask) {
  FakeBackground().write(bg_);
  Scenario s = composite_scenario(bg_, 2);
  s.objects.push_back(box_at(1.4));
  const std::string out = write(s);
  const std::string ts = stamp(0);
  const cv::Mat mask = read(out + "/gt/masks/" + ts + ".png");
  const cv::Mat depth = read(out + "/depth/" + ts + ".png");
  const cv::Mat rgb = read(out + "/rgb/" + ts + ".png");
  ASSERT_EQ(mask.type(), CV_8UC1);
  ASSERT_EQ(depth.type(), CV_16UC1);
  int object_px = 0;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const bool inside = u >= 25 && u <= 39 && v >= 17 && v <= 31;  // 1 px inside the face
      const bool outside = u < 22 || u > 42 || v < 14 || v > 34;
      if (inside) {
        EXPECT_EQ(mask.at<uint8_t>(v, u), 1) << u << " " << v;
        EXPECT_NEAR(depth.at<uint16_t>(v, u), 1400, 1) << u << " " << v;
      }
      if (outside) {
        EXPECT_EQ(mask.at<uint8_t>(v, u), 0) << u << " " << v;
        EXPECT_EQ(depth.at<uint16_t>(v, u), 2000) << u << " " << v;
        EXPECT_EQ(rgb.at<cv::Vec3b>(v, u), FakeBackground::color(u, v, 0)) << u << " " << v;
      }
      object_px += mask.at<uint8_t>(v, u) == 1;
    }
  EXPECT_GT(object_px, 15 * 15);
}

TEST_F(Composite, ObjectBehindARealSurfaceIsHiddenInBoth) {
  FakeBackground().write(bg_);
  Scenario s = composite_scenario(bg_, 2);
  s.objects.push_back(box_at(2.5, 1.0));  // behind the wall at 2 m
  const std::string out = write(s);
  for (int i = 0; i < 2; ++i) {
    const std::string ts = stamp(i);
    EXPECT_EQ(cv::countNonZero(read(out + "/gt/masks/" + ts + ".png")), 0);
    EXPECT_EQ(cv::norm(read(out + "/depth/" + ts + ".png"), read(bg_ + "/depth/" + ts + ".png"),
                       cv::NORM_INF),
              0);
    EXPECT_EQ(cv::norm(read(out + "/rgb/" + ts + ".png"), read(bg_ + "/rgb/" + ts + ".png"),
                       cv::NORM_INF),
              0);
  }
  EXPECT_EQ(rows_of(out + "/gt/boxes.txt").size(), 0u);
  EXPECT_EQ(rows_of(out + "/gt/objects.txt").size(), 2u);  // its pose is still there
}

TEST_F(Composite, RealForegroundOccludesTheObject) {
  FakeBackground b;
  b.depth_m = [](int u, int v, int) { return u < 32 && v >= 8 && v < 40 ? 0.8f : 2.0f; };
  b.write(bg_);
  Scenario s = composite_scenario(bg_, 1);
  s.objects.push_back(box_at(1.4));
  const std::string out = write(s);
  const cv::Mat mask = read(out + "/gt/masks/" + stamp(0) + ".png");
  const cv::Mat depth = read(out + "/depth/" + stamp(0) + ".png");
  for (int v = 17; v <= 31; ++v) {
    for (int u = 25; u < 32; ++u) {  // the box behind the real block at 0.8 m
      EXPECT_EQ(mask.at<uint8_t>(v, u), 0);
      EXPECT_EQ(depth.at<uint16_t>(v, u), 800);
    }
    for (int u = 32; u <= 39; ++u) {  // the box in front of the wall
      EXPECT_EQ(mask.at<uint8_t>(v, u), 1);
      EXPECT_NEAR(depth.at<uint16_t>(v, u), 1400, 1);
    }
  }
}

TEST_F(Composite, SmallHolesInTheRealDepthOccludeLargeOnesDoNot) {
  FakeBackground b;  // a wall at 2 m with a 3x3 hole, and no readings at all for u >= 40
  b.depth_m = [](int u, int v, int) {
    return (u >= 30 && u <= 32 && v >= 22 && v <= 24) || u >= 40 ? 0.0f : 2.0f;
  };
  b.write(bg_);
  Scenario s = composite_scenario(bg_, 1);
  s.objects.push_back(box_at(2.8, 2.0));  // behind the wall, wider than the view's right half
  auto mask_of = [&](int hole_fill_px) {
    s.background.hole_fill_px = hole_fill_px;
    return read(write(s) + "/gt/masks/" + stamp(0) + ".png");
  };
  const cv::Mat strict = mask_of(0), filled = mask_of(8);
  for (int v = 22; v <= 24; ++v)
    for (int u = 30; u <= 32; ++u) {
      EXPECT_EQ(strict.at<uint8_t>(v, u), 1) << "no reading: the object wins";
      EXPECT_EQ(filled.at<uint8_t>(v, u), 0) << "a hole in a nearer surface hides it";
    }
  for (int v = 21; v <= 27; ++v) {  // the box, 2.8 m away, covers about u 11..53, v 20..28
    for (int u = 40; u <= 47; ++u) EXPECT_EQ(filled.at<uint8_t>(v, u), 0) << u;  // 8 px of u = 39
    for (int u = 48; u <= 52; ++u) EXPECT_EQ(filled.at<uint8_t>(v, u), 1) << u;  // farther
    for (int u = 40; u <= 52; ++u) EXPECT_EQ(strict.at<uint8_t>(v, u), 1) << u;
  }
}

TEST_F(Composite, GroundTruthBoxesMatchTheMasks) {
  FakeBackground b;
  b.depth_m = [](int u, int v, int) { return u < 28 && v < 30 ? 1.2f : 2.0f; };
  b.write(bg_);
  Scenario s = composite_scenario(bg_, 4);
  s.objects.push_back(box_at(1.4));
  ObjectSpec mover = box_at(1.6, 0.3);
  mover.motion = "linear";
  mover.position = Vec3(1.7, 0.5, 0.7);
  mover.velocity = Vec3(0, -3.0, 0);  // 10 cm per frame to the right
  s.objects.push_back(mover);
  const std::string out = write(s);
  std::map<std::string, std::vector<std::vector<std::string>>> boxes;
  for (const auto& r : rows_of(out + "/gt/boxes.txt")) boxes[r[0]].push_back(r);
  int seen = 0;
  for (int i = 0; i < 4; ++i) {
    const auto truth = instance_boxes(read(out + "/gt/masks/" + stamp(i) + ".png"));
    const auto& rows = boxes[stamp(i)];
    ASSERT_EQ(rows.size(), truth.size()) << i;
    for (size_t k = 0; k < truth.size(); ++k) {
      const InstanceBox& t = truth[k];
      EXPECT_EQ(rows[k],
                (std::vector<std::string>{stamp(i), std::to_string(t.id), std::to_string(t.u0),
                                          std::to_string(t.v0), std::to_string(t.u1),
                                          std::to_string(t.v1), std::to_string(t.visible_pixels)}));
      seen += t.id == 2;
    }
  }
  EXPECT_GE(seen, 2);
}

TEST_F(Composite, MovingCameraIsTheBackgroundsGroundTruthAndTimestamps) {
  FakeBackground().write(bg_);
  Scenario s = composite_scenario(bg_, 3);
  s.background.first = 1;
  s.objects.push_back(box_at(1.4));
  const std::string out = write(s);
  const Trajectory gt = read_tum_trajectory(out + "/groundtruth.txt");
  const Trajectory real = read_tum_trajectory(bg_ + "/groundtruth.txt");
  ASSERT_EQ(gt.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(gt.stamps[i], real.stamps[i + 1]);
    EXPECT_LT((gt.poses[i].translation() - real.poses[i + 1].translation()).norm(), 1e-12);
    EXPECT_LT(gt.poses[i].rotation().angularDistance(real.poses[i + 1].rotation()), 1e-12);
    EXPECT_TRUE(fs::is_regular_file(out + "/rgb/" + stamp(static_cast<int>(i) + 1) + ".png"));
  }
  // Object poses are in the background's world frame too: the box's centre, seen from the first
  // camera, is 1.5 m ahead on the optical axis.
  const auto rows = rows_of(out + "/gt/objects.txt");
  ASSERT_FALSE(rows.empty());
  const Vec3 p_b(std::stod(rows[0][2]), std::stod(rows[0][3]), std::stod(rows[0][4]));
  const Vec3 p_c = gt.poses[0].inverse() * p_b;
  EXPECT_NEAR(p_c.z(), 1.5, 0.02);
  EXPECT_NEAR(p_c.y(), 0.2, 0.02);  // its bottom is 0.2 m below the optical axis
}

TEST_F(Composite, StillCameraRepeatsOneFrameAndItsPose) {
  FakeBackground().write(bg_);
  Scenario s = composite_scenario(bg_, 5);
  s.background.still_frame = 2;
  ObjectSpec mover = box_at(1.4);
  mover.motion = "linear";
  mover.velocity = Vec3(0, -0.6, 0);
  s.objects.push_back(mover);
  const std::string out = write(s);
  const Trajectory gt = read_tum_trajectory(out + "/groundtruth.txt");
  const Trajectory real = read_tum_trajectory(bg_ + "/groundtruth.txt");
  ASSERT_EQ(gt.size(), 5u);
  const cv::Mat real_rgb = read(bg_ + "/rgb/" + stamp(2) + ".png");
  const cv::Mat real_depth = read(bg_ + "/depth/" + stamp(2) + ".png");
  for (int i = 0; i < 5; ++i) {
    const std::string ts = frame_timestamp_text(s, i);
    EXPECT_NEAR(gt.stamps[static_cast<size_t>(i)], s.t0 + i / s.fps, 1e-6);
    EXPECT_LT((gt.poses[static_cast<size_t>(i)].translation() - real.poses[2].translation()).norm(),
              1e-12);
    EXPECT_LT(gt.poses[static_cast<size_t>(i)].rotation().angularDistance(real.poses[2].rotation()),
              1e-12);
    const cv::Mat mask = read(out + "/gt/masks/" + ts + ".png");
    const cv::Mat rgb = read(out + "/rgb/" + ts + ".png");
    const cv::Mat depth = read(out + "/depth/" + ts + ".png");
    ASSERT_FALSE(mask.empty()) << ts;
    EXPECT_GT(cv::countNonZero(mask), 100);
    for (int v = 0; v < kH; ++v)
      for (int u = 0; u < kW; ++u)
        if (!mask.at<uint8_t>(v, u)) {
          ASSERT_EQ(rgb.at<cv::Vec3b>(v, u), real_rgb.at<cv::Vec3b>(v, u)) << ts;
          ASSERT_EQ(depth.at<uint16_t>(v, u), real_depth.at<uint16_t>(v, u)) << ts;
        }
  }
  const std::string summary = read_file(out + "/summary.json");
  EXPECT_NE(summary.find("\"path\": \"background_still\""), std::string::npos) << summary;
}

TEST_F(Composite, UpAndFloorAreEstimatedFromTheRealDepth) {
  // A camera 1.3 m above a floor (background frame: y down), looking 30 degrees down, a wall
  // 4 m ahead above the horizon.
  FakeBackground b;
  b.w = 160, b.h = 120, b.fx = 150, b.cx = 80, b.cy = 60;
  const Mat3 R = Eigen::AngleAxisd(-30 * M_PI / 180, Vec3::UnitX()).toRotationMatrix();
  b.pose = [R](int i) { return SE3(R, Vec3(0.02 * i, 0, 0)); };
  b.depth_m = [R, b](int u, int v, int) {
    const Vec3 d = R * Vec3((u - b.cx) / b.fx, (v - b.cy) / b.fx, 1);
    return static_cast<float>(d.y() > 0.05 ? 1.3 / d.y() : 4.0 / d.z());
  };
  b.write(bg_);
  Scenario s = composite_scenario(bg_, 3);
  s.camera.width = 160, s.camera.height = 120, s.camera.fx = s.camera.fy = 150;
  s.camera.cx = 80, s.camera.cy = 60;
  s.background.up = Vec3::Zero();
  s.background.camera_height_m = -1;
  const Background bg(s);
  EXPECT_EQ(bg.up_source(), "surfaces");
  EXPECT_EQ(bg.floor_source(), "seen");
  EXPECT_LT(std::acos(std::min(1.0, bg.up_b().dot(Vec3(0, -1, 0)))) * 180 / M_PI, 1.0);
  EXPECT_NEAR(bg.camera_height_m(), 1.3, 0.03);
  // The scenario's world: the first camera 1.3 m above its floor, looking level along +x.
  const SE3 T = bg.T_wc(0);
  EXPECT_NEAR(T.translation().z(), 1.3, 0.03);
  const Vec3 f = T.rotation_matrix().col(2);
  EXPECT_NEAR(f.y(), 0, 1e-6);
  EXPECT_NEAR(std::asin(f.z()) * 180 / M_PI, -30, 1.0);
}

// A source image for cut-outs (40x40, fx = fy = 40): a person rectangle u 10..29, v 5..34 in
// red, its left 8 columns 1.0 m away, the rest 1.1 m; the mask (0 = person) is dilated 2 px
// into a green background 3 m away.
void write_cutout_source(const std::string& dir, bool blank = false) {
  cv::Mat c(40, 40, CV_8UC3, cv::Scalar(0, 255, 0)), d(40, 40, CV_16UC1, cv::Scalar(15000));
  cv::Mat m(40, 40, CV_8UC1, cv::Scalar(1));
  m(cv::Rect(8, 3, 24, 34)).setTo(0);
  c(cv::Rect(10, 5, 20, 30)).setTo(blank ? cv::Scalar(0, 0, 0) : cv::Scalar(0, 0, 200));
  d(cv::Rect(10, 5, 8, 30)).setTo(5000);
  d(cv::Rect(18, 5, 12, 30)).setTo(5500);
  fs::create_directories(dir);
  cv::imwrite(dir + "/rgb.png", c);
  cv::imwrite(dir + "/depth.png", d);
  cv::imwrite(dir + "/mask.png", m);
}

ObjectSpec cutout_at(const std::string& dir, const Vec3& position) {
  ObjectSpec o;
  o.kind = "cutout";
  o.class_name = "person";
  o.motion = "static";
  o.position = position;
  o.cutout.image = dir + "/rgb.png";
  o.cutout.depth = dir + "/depth.png";
  o.cutout.mask = dir + "/mask.png";
  o.cutout.fx = o.cutout.fy = 40;
  o.cutout.cx = o.cutout.cy = 20;
  return o;
}

TEST_F(Composite, CutoutKeepsItsColourAndDepthReliefAndDropsTheMaskBorder) {
  FakeBackground().write(bg_);
  write_cutout_source(root_ + "/src");
  Scenario s = composite_scenario(bg_, 1);
  s.objects.push_back(cutout_at(root_ + "/src", Vec3(1.5, 0, 0.5)));
  const std::string out = write(s);
  const cv::Mat rgb = read(out + "/rgb/" + stamp(0) + ".png");
  const cv::Mat mask = read(out + "/gt/masks/" + stamp(0) + ".png");
  const cv::Mat depth = read(out + "/depth/" + stamp(0) + ".png");
  int red = 0, near_u_max = -1, far_u_min = kW;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const cv::Vec3b p = rgb.at<cv::Vec3b>(v, u);
      EXPECT_NE(p, cv::Vec3b(0, 255, 0)) << "the mask's border (background) is not cut out";
      if (p != cv::Vec3b(0, 0, 200)) continue;
      ++red;
      EXPECT_EQ(mask.at<uint8_t>(v, u), 1);
      // The median depth (1.1 m) lies on the billboard's plane, 1.5 m ahead; the nearer part is
      // 0.1 m in front of it.
      const int z = depth.at<uint16_t>(v, u);
      EXPECT_TRUE(std::abs(z - 1500) <= 1 || std::abs(z - 1400) <= 1) << z;
      if (std::abs(z - 1400) <= 1) near_u_max = std::max(near_u_max, u);
      if (std::abs(z - 1500) <= 1) far_u_min = std::min(far_u_min, u);
    }
  // 20 x 30 pixels of 1.1 / 40 m each, 1.5 m away at f = 60: about 22 x 33 pixels.
  EXPECT_NEAR(red, 22 * 33, 80);
  EXPECT_EQ(cv::countNonZero(mask), red);
  EXPECT_LT(near_u_max, far_u_min) << "its left part (nearer) stays on the left";
}

TEST_F(Composite, OutputIsDeterministicForASeed) {
  FakeBackground b;
  b.depth_m = [](int u, int v, int) { return u > 50 && v > 30 ? 0.0f : 1.8f + 0.01f * u; };
  b.write(bg_);
  write_cutout_source(root_ + "/src");
  Scenario s = composite_scenario(bg_, 3);
  s.seed = 7;
  s.sensor.depth_noise = 1;
  s.sensor.edge_dropout = 0.3;
  s.sensor.color_noise = 2;
  s.perception = PerceptionSpec();
  s.objects.push_back(box_at(1.2, 0.3));
  s.objects.push_back(cutout_at(root_ + "/src", Vec3(1.6, 0.3, 0.4)));
  s.objects.back().motion = "linear";
  s.objects.back().velocity = Vec3(0, -1, 0);
  auto files = [&](const std::string& out) {
    write_sequence(s, out);
    std::map<std::string, std::string> f;
    for (const auto& e : fs::recursive_directory_iterator(out))
      if (e.is_regular_file() && e.path().filename() != "summary.json")
        f[fs::relative(e.path(), out).string()] = read_file(e.path().string());
    return f;
  };
  const auto a = files(root_ + "/a"), b2 = files(root_ + "/b");
  EXPECT_GT(a.size(), 20u);
  EXPECT_TRUE(a == b2);
  s.seed = 8;
  const auto c = files(root_ + "/c");
  EXPECT_NE(a.at("depth/" + stamp(0) + ".png"), c.at("depth/" + stamp(0) + ".png"));
}

// ---- errors ----

std::string yaml_over(const std::string& bg, const std::string& extra) {
  return "%YAML:1.0\nframes: 2\ncamera:\n  fx: 60\n  fy: 60\n  cx: 32\n  cy: 24\n  width: 64\n"
         "  height: 48\nbackground:\n  sequence: \"" +
         bg + "\"\n" + extra;
}

std::string world_error(const std::string& yaml) {
  return error_of([&] { World w(parse_scenario(yaml, "test.yaml")); });
}

TEST_F(Composite, BadBackgroundKeysAndFilesAreClearErrors) {
  FakeBackground().write(bg_);
  auto has = [](const std::string& err, const std::string& what) {
    return err.find(what) != std::string::npos;
  };
  std::string e = world_error(yaml_over(bg_ + "/nope", ""));
  EXPECT_TRUE(has(e, bg_ + "/nope") && has(e, "background.sequence")) << e;
  e = world_error(yaml_over(bg_, "  first: 3\n"));  // frames 3..4 of 0..3
  EXPECT_TRUE(has(e, "background.first") && has(e, "4 frames")) << e;
  e = world_error(yaml_over(bg_, "  still_frame: 4\n"));
  EXPECT_TRUE(has(e, "background.still_frame") && has(e, "4 frames")) << e;
  e = world_error(yaml_over(bg_, "").replace(yaml_over(bg_, "").find("width: 64"), 9, "width: 80"));
  EXPECT_TRUE(has(e, "rgb/" + stamp(0) + ".png") && has(e, "64x48") && has(e, "80x48")) << e;
  e = error_of([&] { parse_scenario(yaml_over(bg_, "camera_path:\n  type: still\n"), "t"); });
  EXPECT_TRUE(has(e, "camera_path") && has(e, "background")) << e;
  e = error_of([&] { parse_scenario("%YAML:1.0\nbackground:\n  first: 2\n", "t"); });
  EXPECT_TRUE(has(e, "background.sequence") && has(e, "required")) << e;
  e = error_of([&] { parse_scenario(yaml_over(bg_, "sensor:\n  motion_blur_samples: 4\n"), "t"); });
  EXPECT_TRUE(has(e, "sensor.motion_blur_samples")) << e;
  e = error_of([&] {
    parse_scenario(yaml_over(bg_,
                             "objects:\n  - kind: cutout\n    motion: static\n    cutout:\n"
                             "      mask: m.png\n"),
                   "t");
  });
  EXPECT_TRUE(has(e, "objects[0].cutout.image") && has(e, "required")) << e;
  fs::remove(bg_ + "/groundtruth.txt");
  e = world_error(yaml_over(bg_, ""));
  EXPECT_TRUE(has(e, bg_ + "/groundtruth.txt")) << e;
}

TEST_F(Composite, UnreadableImagesAreNamedAndLeaveNoSummary) {
  FakeBackground().write(bg_);
  const std::string out = root_ + "/out";
  Scenario s = composite_scenario(bg_, 4);
  write_file(bg_ + "/rgb/" + stamp(0) + ".png", "not a png");
  // Frame 0 is read before anything is written: no output folder at all.
  EXPECT_NE(error_of([&] { write_sequence(s, out); }).find("rgb/" + stamp(0) + ".png"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  // Frame 2 fails after frames 0 and 1 are written: the folder has no summary.json.
  FakeBackground().write(bg_);
  write_file(bg_ + "/rgb/" + stamp(2) + ".png", "not a png either");
  EXPECT_NE(error_of([&] { write_sequence(s, out); }).find("rgb/" + stamp(2) + ".png"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/rgb"));
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
}

TEST_F(Composite, BadCutoutsAreClearErrors) {
  FakeBackground().write(bg_);
  Scenario s = composite_scenario(bg_, 1);
  write_cutout_source(root_ + "/src");
  s.objects.push_back(cutout_at(root_ + "/src", Vec3(1.5, 0, 0.5)));
  s.objects[0].cutout.component = 1;
  std::string e = error_of([&] { World w(s); });
  EXPECT_NE(e.find("objects[0].cutout.component"), std::string::npos) << e;
  EXPECT_NE(e.find("mask.png"), std::string::npos) << e;
  write_cutout_source(root_ + "/blank", /*blank=*/true);
  s.objects[0] = cutout_at(root_ + "/blank", Vec3(1.5, 0, 0.5));
  e = error_of([&] { World w(s); });
  EXPECT_NE(e.find("blanked"), std::string::npos) << e;
  EXPECT_NE(e.find(root_ + "/blank/rgb.png"), std::string::npos) << e;
  s.objects[0] = cutout_at(root_ + "/src", Vec3(1.5, 0, 0.5));
  s.objects[0].cutout.mask = root_ + "/src/rgb.png";  // 3 channels
  e = error_of([&] { World w(s); });
  EXPECT_NE(e.find("8-bit single-channel"), std::string::npos) << e;
}

// ---- the real data of ../shared ----

TEST(CompositeReal, BothKitchenSegmentsShareUpAndFloor) {
  if (shared_dir().empty()) MOTIONSLAM_SKIP("../shared is absent");
  double level[2];
  Vec3 up[2];
  int k = 0;
  for (const char* name : {"kitchen_walking", "kitchen_walking_b"}) {
    Scenario s = load_scenario(testing::scenario_file(name));
    s.frames = 2;
    const Background bg(s);
    EXPECT_EQ(bg.up_source(), "surfaces") << name;
    EXPECT_EQ(bg.floor_source(), "seen") << name;
    EXPECT_GT(bg.camera_height_m(), 1.2) << name;
    EXPECT_LT(bg.camera_height_m(), 1.7) << name;
    up[k] = bg.up_b();
    level[k++] = bg.T_bw().translation().dot(bg.up_b());
  }
  EXPECT_LT(std::acos(std::min(1.0, up[0].dot(up[1]))) * 180 / M_PI, 1.0);
  EXPECT_NEAR(level[0], level[1], 0.05);
}

TEST(CompositeReal, KitchenWalkingWritesTheRealGroundTruthAndACutout) {
  if (shared_dir().empty()) MOTIONSLAM_SKIP("../shared is absent");
  Scenario s = load_scenario(testing::scenario_file("kitchen_walking_still"));
  s.frames = 2;
  const std::string out = scratch_dir("sim_composite_real") + "/seq";
  const SequenceSummary sum = write_sequence(s, out);
  EXPECT_EQ(sum.camera_path, "background_still");
  EXPECT_EQ(sum.background.first_index, 264);
  ASSERT_EQ(sum.objects.size(), 1u);
  EXPECT_EQ(sum.objects[0].visible_frame_fraction, 1.0);
  EXPECT_GT(sum.person_pixel_fraction.min, 0.05);
  const Trajectory gt = read_tum_trajectory(out + "/groundtruth.txt");
  const Trajectory real = read_tum_trajectory(s.background.sequence + "/groundtruth.txt");
  EXPECT_LT((gt.poses[1].translation() - real.poses[264].translation()).norm(), 1e-9);
  // The second TUM frame of ../shared has its people blanked out: a clear error.
  s.objects[0].cutout.image =
      shared_dir() + "/data/tum_walking_xyz_2frames/rgb/1341846316.570121.png";
  s.objects[0].cutout.depth =
      shared_dir() + "/data/tum_walking_xyz_2frames/depth/1341846316.570146.png";
  s.objects[0].cutout.mask =
      shared_dir() + "/data/tum_walking_xyz_2frames/mask/1341846316.570121.png";
  const std::string e = error_of([&] { World w(s); });
  EXPECT_NE(e.find("blanked"), std::string::npos) << e;
}

}  // namespace
}  // namespace motionslam::sim

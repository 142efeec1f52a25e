// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Written sequences: the layout other modules parse, ground truth that agrees with itself
// (boxes = mask bounds, velocities = pose differences, groundtruth.txt = the camera path), the
// settings and scenario files beside it, and byte-identical output for the same seed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/camera.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/io/trajectory.h"
#include "motionslam/io/tum_sequence.h"
#include "motionslam/sim/sequence_writer.h"
#include "motionslam/sim/world.h"
#include "sim_test_util.h"
#include "test_support.h"

namespace motionslam::sim {
namespace {
namespace fs = std::filesystem;
using motionslam::testing::read_file;
using motionslam::testing::scratch_dir;
using motionslam::testing::write_file;

// Whitespace-separated fields of each non-comment line.
std::vector<std::vector<std::string>> rows_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<std::string> f;
    std::string x;
    while (ss >> x) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

// Every file below `dir`, relative path -> bytes.
std::map<std::string, std::string> files_of(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[fs::relative(e.path(), dir).string()] = read_file(e.path().string());
  return out;
}

// summary.json without the lines that hold timings.
std::string summary_without_timings(const std::string& dir) {
  std::istringstream in(read_file(dir + "/summary.json"));
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("_ms") == std::string::npos && line.find("_fps") == std::string::npos)
      out += line + "\n";
  return out;
}

Scenario short_scenario(const std::string& name, int frames) {
  Scenario s = load_scenario(testing::scenario_file(name));
  s.frames = frames;
  return s;
}

class Sequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("sim_sequence_a"));
    summary_ = new SequenceSummary(write_sequence(short_scenario("walking_xyz", 12), *dir_));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete summary_;
  }
  static std::string* dir_;
  static SequenceSummary* summary_;
};
std::string* Sequence::dir_ = nullptr;
SequenceSummary* Sequence::summary_ = nullptr;

TEST_F(Sequence, LayoutAndTimestamps) {
  const std::string& d = *dir_;
  for (const char* f :
       {"rgb.txt", "depth.txt", "associations.txt", "groundtruth.txt", "settings.yaml",
        "scenario.yaml", "summary.json", "gt/instances.txt", "gt/boxes.txt", "gt/objects.txt",
        "perception/classes.txt", "perception/detections.txt"})
    EXPECT_TRUE(fs::is_regular_file(d + "/" + f)) << f;
  const auto rgb = rows_of(d + "/rgb.txt"), depth = rows_of(d + "/depth.txt");
  const auto assoc = rows_of(d + "/associations.txt"), gt = rows_of(d + "/groundtruth.txt");
  ASSERT_EQ(rgb.size(), 12u);
  ASSERT_EQ(depth.size(), 12u);
  ASSERT_EQ(assoc.size(), 12u);
  ASSERT_EQ(gt.size(), 12u);
  EXPECT_EQ(rgb[0][0], "1700000000.000000");
  EXPECT_EQ(rgb[1][0], "1700000000.033333");
  EXPECT_EQ(rgb[2][0], "1700000000.066667");
  for (size_t i = 0; i < 12; ++i) {
    const std::string& ts = rgb[i][0];
    EXPECT_EQ(rgb[i][1], "rgb/" + ts + ".png");
    EXPECT_EQ(depth[i][0], ts);
    EXPECT_EQ(depth[i][1], "depth/" + ts + ".png");
    EXPECT_EQ(assoc[i],
              (std::vector<std::string>{ts, "rgb/" + ts + ".png", ts, "depth/" + ts + ".png"}));
    EXPECT_EQ(gt[i][0], ts);
    for (const char* f : {"rgb/", "depth/", "gt/masks/", "perception/segmentation/"})
      EXPECT_TRUE(fs::is_regular_file(d + "/" + f + ts + ".png")) << f << ts;
    const cv::Mat c = cv::imread(d + "/rgb/" + ts + ".png", cv::IMREAD_UNCHANGED);
    const cv::Mat z = cv::imread(d + "/depth/" + ts + ".png", cv::IMREAD_UNCHANGED);
    const cv::Mat m = cv::imread(d + "/gt/masks/" + ts + ".png", cv::IMREAD_UNCHANGED);
    EXPECT_EQ(c.type(), CV_8UC3);
    EXPECT_EQ(z.type(), CV_16UC1);
    EXPECT_EQ(m.type(), CV_8UC1);
    EXPECT_EQ(c.size(), cv::Size(640, 480));
  }
  EXPECT_EQ(read_file(d + "/gt/instances.txt"),
            "# id class kind\n1 person person\n2 person person\n");
  EXPECT_EQ(read_file(d + "/perception/classes.txt"), "0 background\n1 person\n");
  // No temporary files are left behind.
  for (const auto& [name, bytes] : files_of(d))
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
}

TEST_F(Sequence, ReadsBackWithTheTumSequenceReader) {
  TumSequenceOptions opt;
  opt.expected_width = 640;
  opt.expected_height = 480;
  const TumSequence seq = TumSequence::open(*dir_, opt);
  ASSERT_EQ(seq.size(), 12u);
  EXPECT_TRUE(seq.has_groundtruth());
  EXPECT_EQ(seq.groundtruth().size(), 12u);
  const RgbdImage im = seq.load(5);
  EXPECT_DOUBLE_EQ(im.timestamp, seq.groundtruth().stamps[5]);
  const cv::Mat raw = cv::imread(seq.entry(5).depth_path, cv::IMREAD_UNCHANGED);
  EXPECT_NEAR(im.depth_m.at<float>(240, 320), raw.at<uint16_t>(240, 320) / 5000.0, 1e-6);
}

TEST_F(Sequence, GroundTruthTrajectoryIsTheCameraPath) {
  const Trajectory traj = read_tum_trajectory(*dir_ + "/groundtruth.txt");
  ASSERT_EQ(traj.size(), 12u);
  const World w(short_scenario("walking_xyz", 12));
  for (size_t i = 0; i < traj.size(); ++i) {
    EXPECT_DOUBLE_EQ(traj.stamps[i], 1700000000.0 + w.frame_time(static_cast<int>(i)));
    const SE3 T = w.camera_pose(w.frame_time(static_cast<int>(i)));
    EXPECT_LT((traj.poses[i].translation() - T.translation()).norm(), 1e-12);
    EXPECT_LT((traj.poses[i].inverse() * T).angle(), 1e-12);
  }
  EXPECT_NEAR(
      summary_->camera_path_length_m,
      [&] {
        double len = 0;
        for (size_t i = 1; i < traj.size(); ++i)
          len += (traj.poses[i].translation() - traj.poses[i - 1].translation()).norm();
        return len;
      }(),
      1e-9);
}

TEST_F(Sequence, SettingsLoadAndMatchTheCamera) {
  const Settings st = Settings::load(*dir_ + "/settings.yaml");
  const PinholeRgbd c = PinholeRgbd::from_settings(st);
  const PinholeRgbd ref = short_scenario("walking_xyz", 12).pinhole();
  EXPECT_EQ(c.fx, ref.fx);
  EXPECT_EQ(c.cy, ref.cy);
  EXPECT_EQ(c.width, ref.width);
  EXPECT_EQ(c.bf, ref.bf);
  EXPECT_EQ(c.depth_factor, ref.depth_factor);
  EXPECT_EQ(c.th_depth_m, ref.th_depth_m);
  EXPECT_EQ(st.get_int("ORBextractor.nFeatures"), 1000);
}

TEST_F(Sequence, BoxesAreTheBoundsOfTheMaskPixels) {
  std::map<std::string, std::vector<std::vector<std::string>>> by_ts;
  for (const auto& r : rows_of(*dir_ + "/gt/boxes.txt")) by_ts[r[0]].push_back(r);
  int boxes = 0;
  for (const auto& r : rows_of(*dir_ + "/rgb.txt")) {
    const std::string& ts = r[0];
    const cv::Mat m = cv::imread(*dir_ + "/gt/masks/" + ts + ".png", cv::IMREAD_UNCHANGED);
    std::map<int, std::array<int, 5>> truth;  // u0 v0 u1 v1 n
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u) {
        const int id = m.at<uint8_t>(v, u);
        if (!id) continue;
        auto it = truth.find(id);
        if (it == truth.end()) it = truth.emplace(id, std::array<int, 5>{u, v, u, v, 0}).first;
        auto& b = it->second;
        b[0] = std::min(b[0], u), b[1] = std::min(b[1], v), b[2] = std::max(b[2], u),
        b[3] = std::max(b[3], v);
        ++b[4];
      }
    const auto& rows = by_ts[ts];
    ASSERT_EQ(rows.size(), truth.size()) << ts;
    for (const auto& row : rows) {
      ASSERT_EQ(row.size(), 7u);
      const auto& b = truth.at(std::stoi(row[1]));
      for (int k = 0; k < 5; ++k) EXPECT_EQ(std::stoi(row[2 + k]), b[k]) << ts << " id " << row[1];
      ++boxes;
    }
  }
  EXPECT_GT(boxes, 12);
}

TEST_F(Sequence, VelocitiesAreFiniteDifferencesOfPoses) {
  std::map<int, std::vector<std::array<double, 11>>> by_id;  // t, tx ty tz, qx qy qz qw, vx vy vz
  for (const auto& r : rows_of(*dir_ + "/gt/objects.txt")) {
    ASSERT_EQ(r.size(), 12u);
    std::array<double, 11> v{};
    v[0] = std::stod(r[0]);
    for (int k = 0; k < 10; ++k) v[1 + k] = std::stod(r[2 + k]);
    by_id[std::stoi(r[1])].push_back(v);
  }
  ASSERT_EQ(by_id.size(), 2u);
  for (const auto& [id, rows] : by_id) {
    ASSERT_EQ(rows.size(), 12u);
    for (size_t i = 1; i + 1 < rows.size(); ++i) {
      const double dt = rows[i + 1][0] - rows[i - 1][0];
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR((rows[i + 1][1 + k] - rows[i - 1][1 + k]) / dt, rows[i][8 + k], 1e-4)
            << id << " " << i;
      const double qn =
          std::hypot(std::hypot(rows[i][4], rows[i][5]), std::hypot(rows[i][6], rows[i][7]));
      EXPECT_NEAR(qn, 1.0, 1e-12);
    }
  }
}

TEST_F(Sequence, SimulatedPerceptionIsConsistent) {
  const auto dets = rows_of(*dir_ + "/perception/detections.txt");
  const auto boxes = rows_of(*dir_ + "/gt/boxes.txt");
  EXPECT_LE(dets.size(), boxes.size());
  EXPECT_GT(dets.size(), boxes.size() / 2);
  for (const auto& d : dets) {
    ASSERT_EQ(d.size(), 7u);
    EXPECT_EQ(d[1], "person");
    EXPECT_GE(std::stod(d[2]), 0.6);
    EXPECT_LE(std::stod(d[2]), 0.95);
  }
  // Segmentation (contour_px 3 by default) lies inside the people's masks.
  for (const auto& r : rows_of(*dir_ + "/rgb.txt")) {
    const cv::Mat m = cv::imread(*dir_ + "/gt/masks/" + r[0] + ".png", cv::IMREAD_UNCHANGED);
    const cv::Mat s =
        cv::imread(*dir_ + "/perception/segmentation/" + r[0] + ".png", cv::IMREAD_UNCHANGED);
    ASSERT_EQ(s.type(), CV_8UC1);
    EXPECT_EQ(cv::countNonZero(s > 1), 0);
    EXPECT_EQ(cv::countNonZero((s > 0) & (m == 0)), 0);
    EXPECT_LT(cv::countNonZero(s), cv::countNonZero(m) + 1);
  }
}

TEST_F(Sequence, SummaryDescribesTheSequence) {
  const SequenceSummary& s = *summary_;
  EXPECT_EQ(s.frames, 12);
  EXPECT_NEAR(s.duration_s, 11 / 30.0, 1e-6);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_NEAR(s.objects[0].mean_speed_mps, 0.9, 1e-9);
  EXPECT_GT(s.person_pixel_fraction.mean, 0.05);
  EXPECT_EQ(s.person_pixel_fraction.mean, s.dynamic_pixel_fraction.mean);
  EXPECT_GT(s.render_ms, 0);
  const std::string json = read_file(*dir_ + "/summary.json");
  for (const char* key :
       {"\"frames\": 12", "\"duration_s\"", "\"path_length_m\"", "\"max_rotation_deg\"",
        "\"mean_speed_mps\"", "\"dynamic_pixel_fraction\"", "\"render_ms\"", "\"total_fps\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(SequenceDeterminism, SameSeedSameBytesOtherSeedDiffers) {
  Scenario s = short_scenario("box_push", 6);
  s.sensor.color_noise = 2;
  s.perception.false_positives_per_frame = 0.5;
  const std::string a = scratch_dir("sim_det_a"), b = scratch_dir("sim_det_b"),
                    c = scratch_dir("sim_det_c");
  write_sequence(s, a);
  write_sequence(s, b);
  Scenario other = s;
  other.seed = 99;
  write_sequence(other, c);
  const auto fa = files_of(a), fb = files_of(b), fc = files_of(c);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_EQ(fa.size(), 4u * 6 + 12);
  for (const auto& [name, bytes] : fa) {
    if (name == "summary.json") continue;
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs between two runs with the same seed";
  }
  EXPECT_EQ(summary_without_timings(a), summary_without_timings(b));
  int differ = 0;
  for (const auto& [name, bytes] : fa)
    if (name.rfind("rgb/", 0) == 0 || name.rfind("depth/", 0) == 0 ||
        name == "perception/detections.txt")
      differ += bytes != fc.at(name);
  EXPECT_EQ(differ, 2 * 6 + 1);
  // The scenario.yaml written beside a sequence reproduces it.
  const std::string d = scratch_dir("sim_det_d");
  write_sequence(load_scenario(a + "/scenario.yaml"), d);
  for (const auto& [name, bytes] : files_of(d))
    if (name != "summary.json") {
      EXPECT_TRUE(bytes == fa.at(name)) << name;
    }
}

TEST(SequenceOutput, ReplacesAnEarlierSequenceAndRefusesOtherFolders) {
  const std::string dir = scratch_dir("sim_out_replace");
  write_sequence(short_scenario("static_room", 4), dir);
  write_file(dir + "/notes.txt", "mine");
  write_sequence(short_scenario("static_room", 2), dir);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/rgb"), fs::directory_iterator()), 2);
  EXPECT_EQ(rows_of(dir + "/rgb.txt").size(), 2u);
  EXPECT_EQ(read_file(dir + "/notes.txt"), "mine");  // not ours: left alone

  const std::string other = scratch_dir("sim_out_other");
  write_file(other + "/thesis.tex", "precious");
  try {
    write_sequence(short_scenario("static_room", 2), other);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("refusing"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(other + "/thesis.tex"), "precious");

  const std::string blocked = scratch_dir("sim_out_blocked");
  write_file(blocked + "/file", "x");
  EXPECT_THROW(write_sequence(short_scenario("static_room", 1), blocked + "/file/seq"), Error);
}

}  // namespace
}  // namespace motionslam::sim

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Mobile objects on real frames: the real-background composites of ../shared's 7-Scenes kitchen
// (config/scenarios/kitchen_box_cross*.yaml), a textured box crossing a still camera, tracked by
// the System in deterministic mode with the scenario's settings. The box must be reported, with
// its velocity, under one id, and nothing else may be reported: before the depth-edge test and
// the significance test against the static background, every crossing at 1 m gave 1-4 phantoms
// (T-junctions at the box's edges; static points moved by the pose's drift). Ground truth: each
// frame's instance mask and depth, back-projected with the true camera pose (every 4th pixel),
// as scripts/mobile_eval.py objects scores it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "motionslam/io/tum_sequence.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/sequence_writer.h"
#include "motionslam/system/sequence_run.h"
#include "test_support.h"

namespace motionslam {
namespace {
namespace fs = std::filesystem;

constexpr double kNear = 0.35;  // a report within this of a mover's visible surface is near it

struct Outcome {
  int reports_near_box = 0;
  std::set<uint64_t> box_ids, false_ids;
  int id_switches = 0;
  double median_velocity_error = 1e9;
  double max_camera_drift_m = 0;  // the still camera's largest distance from its first pose
};

// Runs the scenario with `overrides` and scores every reported object against object 1.
Outcome run_crossing(const std::string& scenario, const std::vector<std::string>& overrides) {
  const std::string dir = testing::scratch_dir("mobile_real_" + scenario);
  sim::write_sequence(sim::load_scenario(sim::resolve_scenario_path(scenario), overrides), dir);
  Settings s = Settings::load(dir + "/settings.yaml");
  s.set("System.Deterministic", "1");
  TumSequenceOptions so;
  so.depth_factor = s.get_real("DepthMapFactor");
  const TumSequence seq = TumSequence::open(dir, so);
  System slam(s);
  std::vector<std::vector<MobileObject>> reports(seq.size());
  SequenceRunOptions ro;
  std::vector<Vec3> centres;
  ro.on_frame = [&](size_t i, size_t, const TrackResult& r) {
    reports[i] = r.mobile_objects;
    if (r.has_pose) centres.push_back(r.T_wc.translation());
  };
  const SequenceRunReport rep = run_sequence(slam, seq, ro);
  EXPECT_TRUE(rep.error.empty()) << rep.error;
  EXPECT_EQ(rep.tracked, seq.size());

  const double fx = s.get_real("Camera.fx"), fy = s.get_real("Camera.fy");
  const double cx = s.get_real("Camera.cx"), cy = s.get_real("Camera.cy");
  const Trajectory& gt = seq.groundtruth();
  EXPECT_EQ(gt.size(), seq.size());
  const SE3 T_c0w = gt.poses.at(0).inverse();
  // Velocity of the box (world of the simulator = ground truth's) per timestamp.
  std::map<long long, Vec3> box_velocity;
  {
    std::FILE* f = std::fopen((dir + "/gt/objects.txt").c_str(), "r");
    EXPECT_NE(f, nullptr);
    char line[512];
    while (f && std::fgets(line, sizeof line, f)) {
      double t, v[11];
      int id;
      if (line[0] == '#' ||
          std::sscanf(line, "%lf %d %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &t, &id, &v[0], &v[1],
                      &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9]) != 12)
        continue;
      if (id == 1) box_velocity[std::llround(t * 1e6)] = Vec3(v[7], v[8], v[9]);
    }
    if (f) std::fclose(f);
  }
  Outcome out;
  for (const Vec3& c : centres)
    out.max_camera_drift_m = std::max(out.max_camera_drift_m, (c - centres.front()).norm());
  std::map<uint64_t, std::pair<int, int>> per_id;  // id -> (reports, near the box)
  std::vector<double> velocity_errors;
  uint64_t last_box_id = 0;
  for (size_t i = 0; i < seq.size(); ++i) {
    if (reports[i].empty()) continue;
    const RgbdImage img = seq.load(i);
    const fs::path rgb(seq.entry(i).rgb_path);
    const cv::Mat mask =
        cv::imread(dir + "/gt/masks/" + rgb.filename().string(), cv::IMREAD_UNCHANGED);
    EXPECT_FALSE(mask.empty()) << "frame " << i;
    if (mask.empty()) continue;
    const SE3 T_c0c = T_c0w * gt.poses[i];
    std::vector<Vec3> surface;
    for (int v = 0; v < mask.rows; v += 4)
      for (int u = 0; u < mask.cols; u += 4) {
        const float z = img.depth_m.at<float>(v, u);
        if (mask.at<uint8_t>(v, u) != 1 || !(z > 0)) continue;
        surface.push_back(T_c0c * Vec3((u - cx) * z / fx, (v - cy) * z / fy, z));
      }
    const MobileObject* largest_near = nullptr;
    for (const MobileObject& o : reports[i]) {
      double nearest = 1e9;
      for (const Vec3& p : surface) nearest = std::min(nearest, (p - o.position_w).norm());
      auto& e = per_id[o.id];
      ++e.first;
      if (nearest > kNear) continue;
      ++e.second;
      if (!largest_near || o.n_points > largest_near->n_points) largest_near = &o;
      auto it = box_velocity.find(std::llround(seq.entry(i).t_rgb * 1e6));
      if (it != box_velocity.end() && it->second.norm() > 0) {
        const Vec3 v_true = T_c0w.rotation_matrix() * it->second;
        velocity_errors.push_back((o.velocity_w - v_true).norm() / v_true.norm());
      }
    }
    if (largest_near) {
      ++out.reports_near_box;
      if (last_box_id != 0 && largest_near->id != last_box_id) ++out.id_switches;
      last_box_id = largest_near->id;
    }
  }
  for (const auto& [id, e] : per_id)
    (e.second >= std::min(10, e.first) ? out.box_ids : out.false_ids).insert(id);
  if (!velocity_errors.empty()) {
    std::nth_element(velocity_errors.begin(), velocity_errors.begin() + velocity_errors.size() / 2,
                     velocity_errors.end());
    out.median_velocity_error = velocity_errors[velocity_errors.size() / 2];
  }
  std::printf(
      "%s %s: %d frames report the box, ids near it %zu, false ids %zu, %d switches, "
      "median velocity error %.3f, camera drift %.4f m\n",
      scenario.c_str(), overrides.empty() ? "" : overrides[0].c_str(), out.reports_near_box,
      out.box_ids.size(), out.false_ids.size(), out.id_switches, out.median_velocity_error,
      out.max_camera_drift_m);
  fs::remove_all(dir);
  return out;
}

void expect_clean(const Outcome& o) {
  EXPECT_GE(o.reports_near_box, 20);
  EXPECT_TRUE(o.false_ids.empty()) << o.false_ids.size() << " false objects";
  EXPECT_LE(o.id_switches, 1);
  EXPECT_LE(o.median_velocity_error, 0.1);
}

TEST(MobileReal, BoxCrossingAStillCameraAtOneMetreIsTheOnlyObject) {
  if (testing::shared_dir().empty()) MOTIONSLAM_SKIP("../shared (7-Scenes frames) missing");
  // 10 cm/s and 25 cm/s at 1 m: the speeds that gave one to four phantoms each.
  expect_clean(run_crossing("kitchen_box_cross", {"objects.0.speed_mps=0.1", "frames=150"}));
  expect_clean(run_crossing("kitchen_box_cross", {"objects.0.speed_mps=0.25", "frames=150"}));
}

TEST(MobileReal, BoxCrossingAStillCameraFarAwayIsOneObject) {
  if (testing::shared_dir().empty()) MOTIONSLAM_SKIP("../shared (7-Scenes frames) missing");
  // 5 cm/s at 2.5 m: its sparse points gave three ids at once before groups were merged.
  expect_clean(run_crossing("kitchen_box_cross_far", {"objects.0.speed_mps=0.05", "frames=150"}));
}

TEST(MobileReal, LargeBoxOnATableDoesNotDragTheStillCamera) {
  if (testing::shared_dir().empty()) MOTIONSLAM_SKIP("../shared (7-Scenes frames) missing");
  // The Fig. 3 case on the real background: a 0.45 x 0.5 m box face at 1 m, ~30 % of the view,
  // at 5 cm/s. Its keypoints and the table's link into one receding group; before its core was
  // tested the camera followed the box 16 cm (and five background groups were reported).
  const Outcome o = run_crossing("kitchen_box_cross", {"objects.0.speed_mps=0.05", "frames=150",
                                                       "objects.0.size=[0.45,0.3,0.5]"});
  EXPECT_LT(o.max_camera_drift_m, 0.01);
  expect_clean(o);
}

}  // namespace
}  // namespace motionslam

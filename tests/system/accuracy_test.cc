// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Tracking accuracy on the synthetic static scenes, through the sequence files as rgbd_slam
// reads them: ATE RMSE <= 0.01 m and no lost frame (issue 3's bar, without loop closing); and
// loop closing on a drifting lap (loop_drift), with the default settings, halves the ATE.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "motionslam/eval/trajectory_eval.h"
#include "motionslam/io/tum_sequence.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/sequence_writer.h"
#include "motionslam/system/sequence_run.h"
#include "test_support.h"

namespace motionslam {
namespace {

std::string write_scenario(const std::string& scenario) {
  const std::string dir = testing::scratch_dir("accuracy_" + scenario);
  std::filesystem::remove_all(dir);
  sim::write_sequence(sim::load_scenario(sim::resolve_scenario_path(scenario)), dir);
  return dir;
}

struct RunResult {
  double ate_m = 0;
  size_t keyframes = 0, loops = 0;
};

// A deterministic run of the sequence in dir with its settings.yaml and `overrides`; every frame
// must be tracked.
RunResult run_deterministic(const std::string& dir,
                            const std::vector<std::pair<std::string, std::string>>& overrides) {
  const TumSequence seq = TumSequence::open(dir);
  Settings s = Settings::load(dir + "/settings.yaml");
  s.set("System.Deterministic", "1");
  for (const auto& [k, v] : overrides) s.set(k, v);
  System slam(s);
  const SequenceRunReport rep = run_sequence(slam, seq);
  RunResult r;
  EXPECT_TRUE(rep.error.empty()) << rep.error;
  EXPECT_EQ(rep.tracked, seq.size());
  EXPECT_EQ(rep.lost, 0u);
  const TrajectoryEvaluation ev = evaluate_trajectory(seq.groundtruth(), slam.camera_trajectory());
  r.ate_m = ev.ate.trans.rmse;
  r.keyframes = rep.keyframes_inserted;
  r.loops = slam.loop_stats().loops.size();
  std::printf("%s: ATE RMSE %.4f m over %zu poses, %zu keyframes inserted, %zu loops\n",
              dir.c_str(), r.ate_m, ev.pairs.size(), r.keyframes, r.loops);
  return r;
}

void expect_accurate(const std::string& scenario, double max_ate_m) {
  const std::string dir = write_scenario(scenario);
  EXPECT_LE(run_deterministic(dir, {}).ate_m, max_ate_m) << scenario;
  std::filesystem::remove_all(dir);
}

TEST(Accuracy, StaticRoom) {
  expect_accurate("static_room", 0.01);
}

TEST(Accuracy, Loop) {
  expect_accurate("loop", 0.01);
}

// One 40 s lap with noisy sensors (tracking alone drifts by centimetres), default settings (the
// moving-foreground test on): closing the loop at the start must at least halve the ATE. With a
// moving-foreground false positive in its last quarter (a near group the drifted map disagrees
// with) the loop closed on a wrong correction before the loop closer checked its corrections
// against the point pairs and waited for a second keyframe (0.062 m with against 0.025 m without).
TEST(Accuracy, LoopDriftClosingHalvesTheError) {
  const std::string dir = write_scenario("loop_drift");
  const RunResult with = run_deterministic(dir, {});
  const RunResult without = run_deterministic(dir, {{"System.LoopClosing", "0"}});
  EXPECT_GE(with.loops, 1u);
  EXPECT_EQ(without.loops, 0u);
  EXPECT_LE(with.ate_m, 0.5 * without.ate_m)
      << "with loop closing " << with.ate_m << " m, without " << without.ate_m << " m";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace motionslam

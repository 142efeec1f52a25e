// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Tracking accuracy on the synthetic static scenes, through the sequence files as rgbd_slam
// reads them: ATE RMSE <= 0.01 m and no lost frame (issue 3's bar, without loop closing).
#include <gtest/gtest.h>

#include <filesystem>

#include "motionslam/eval/trajectory_eval.h"
#include "motionslam/io/tum_sequence.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/sequence_writer.h"
#include "motionslam/system/sequence_run.h"
#include "test_support.h"

namespace motionslam {
namespace {

void expect_accurate(const std::string& scenario, double max_ate_m) {
  const std::string dir = testing::scratch_dir("accuracy_" + scenario);
  std::filesystem::remove_all(dir);
  sim::write_sequence(sim::load_scenario(sim::resolve_scenario_path(scenario)), dir);
  const TumSequence seq = TumSequence::open(dir);
  Settings s = Settings::load(dir + "/settings.yaml");
  s.set("System.Deterministic", "1");
  System slam(s);
  const SequenceRunReport rep = run_sequence(slam, seq);
  ASSERT_TRUE(rep.error.empty()) << rep.error;
  EXPECT_EQ(rep.tracked, seq.size());
  EXPECT_EQ(rep.lost, 0u);
  const TrajectoryEvaluation ev = evaluate_trajectory(seq.groundtruth(), slam.camera_trajectory());
  EXPECT_LE(ev.ate.trans.rmse, max_ate_m) << scenario;
  std::printf("%s: ATE RMSE %.4f m over %zu poses, %zu keyframes inserted\n", scenario.c_str(),
              ev.ate.trans.rmse, ev.pairs.size(), rep.keyframes_inserted);
  std::filesystem::remove_all(dir);
}

TEST(Accuracy, StaticRoom) {
  expect_accurate("static_room", 0.01);
}

TEST(Accuracy, Loop) {
  expect_accurate("loop", 0.01);
}

}  // namespace
}  // namespace motionslam

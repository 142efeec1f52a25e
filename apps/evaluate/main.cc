// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// evaluate: ATE / RPE of a TUM trajectory against ground truth (the same numbers as evo).
#include <cstdio>
#include <iostream>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/eval/trajectory_eval.h"
#include "motionslam/eval/trajectory_plot.h"

using namespace motionslam;

namespace {
void print_stats(const char* name, const char* unit, const ErrorStats& s) {
  std::printf("%-22s %10.6f %10.6f %10.6f %10.6f %10.6f %10.6f  %s\n", name, s.rmse, s.mean,
              s.median, s.std, s.min, s.max, unit);
}
}  // namespace

int main(int argc, char** argv) {
  return run_main("evaluate", [&]() {
    ArgParser args(
        "evaluate", "--gt GT.txt --est EST.txt [options]",
        "Absolute trajectory error (ATE) and relative pose error (RPE) of an estimated\n"
        "trajectory against ground truth, both in the TUM format (timestamp tx ty tz qx\n"
        "qy qz qw). Same numbers as evo for the same conventions (docs/evaluation.md).");
    args.option("gt", "FILE", "ground-truth trajectory (TUM format)");
    args.option("est", "FILE", "estimated trajectory (TUM format)");
    args.option("max-diff", "SEC", "association window", "0.02");
    args.option("association", "nearest|unique",
                "nearest: evo's (each pose of the shorter trajectory to the nearest pose of the "
                "other); unique: TUM associate.py's one-to-one greedy",
                "nearest");
    args.option("align", "se3|sim3|none", "Umeyama alignment of the estimate", "se3");
    args.option("delta", "D", "RPE step", "1");
    args.option("delta-unit", "s|frames", "unit of --delta (s: TUM --fixed_delta; frames: evo)",
                "s");
    args.flag("all-pairs", "frames: every pair (i, i+D) instead of evo's non-overlapping pairs");
    args.flag("unsorted", "accept trajectory files whose timestamps are not in order");
    args.flag("allow-duplicates",
              "accept equal timestamps in the estimate too (ground truth always may have them, "
              "with a warning: real TUM mocap files do)");
    args.option("json", "FILE", "write the results as JSON");
    args.option("plot", "FILE.png", "write a plot (top view and x/y/z against time)");
    if (!args.parse(argc, argv)) return 0;

    TrajectoryEvalOptions opt;
    opt.max_diff = args.get_double("max-diff", 1e-9, 1e6);
    opt.association = args.get_choice("association", {"nearest", "unique"}) == "unique"
                          ? AssociationMethod::Unique
                          : AssociationMethod::Nearest;
    const std::string align = args.get_choice("align", {"se3", "sim3", "none"});
    opt.alignment = align == "se3"    ? Alignment::SE3
                    : align == "sim3" ? Alignment::Sim3
                                      : Alignment::None;
    opt.delta = args.get_double("delta", 1e-9, 1e9);
    opt.delta_unit = args.get_choice("delta-unit", {"s", "frames"}) == "s" ? DeltaUnit::Seconds
                                                                           : DeltaUnit::Frames;
    opt.all_pairs = args.has("all-pairs");
    opt.validate();

    TrajectoryReadOptions ropt;
    ropt.allow_unsorted = args.has("unsorted");
    const std::string gt_path = args.require("gt"), est_path = args.require("est");
    std::vector<std::string> warnings;
    TrajectoryReadOptions gt_opt = ropt;
    gt_opt.allow_duplicates = true;
    gt_opt.warnings = &warnings;
    ropt.allow_duplicates = args.has("allow-duplicates");
    ropt.warnings = &warnings;
    const Trajectory gt = read_tum_trajectory(gt_path, gt_opt);
    const Trajectory est = read_tum_trajectory(est_path, ropt);
    for (const auto& w : warnings) std::cerr << "evaluate: warning: " << w << "\n";
    const TrajectoryEvaluation ev = evaluate_trajectory(gt, est, opt);

    std::printf(
        "ground truth %s: %zu poses; estimate %s: %zu poses; associated %zu (%s, max diff %g s)\n",
        gt_path.c_str(), gt.size(), est_path.c_str(), est.size(), ev.pairs.size(),
        to_string(opt.association), opt.max_diff);
    std::printf("alignment %s, scale %.6f\n\n", to_string(opt.alignment), ev.alignment.s);
    std::printf("%-22s %10s %10s %10s %10s %10s %10s\n", "", "rmse", "mean", "median", "std", "min",
                "max");
    print_stats("ATE translation", "m", ev.ate.trans);
    print_stats("ATE rotation", "deg", ev.ate.rot_deg);
    char label[64];
    std::snprintf(label, sizeof label, "RPE trans per %g %s", opt.delta, to_string(opt.delta_unit));
    print_stats(label, "m", ev.rpe.trans);
    std::snprintf(label, sizeof label, "RPE rot per %g %s", opt.delta, to_string(opt.delta_unit));
    print_stats(label, "deg", ev.rpe.rot_deg);
    std::printf("(RPE over %zu pairs)\n", ev.rpe.pairs);

    if (args.has("json")) write_text_atomically(args.get("json"), to_json(ev));
    if (args.has("plot")) write_trajectory_plot(args.get("plot"), gt, est, ev, est_path);
    return 0;
  });
}

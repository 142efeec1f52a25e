// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A PNG plot of an evaluated trajectory: top view (x-y, metres) of the ground truth and the
/// aligned estimate, and x, y, z against time; the ATE RMSE in the title.

#include <string>

#include "motionslam/eval/trajectory_eval.h"

namespace motionslam {

/// Draws `ev` (from evaluate_trajectory on gt/est) to a PNG file, atomically. Throws Error when
/// the file cannot be written.
void write_trajectory_plot(const std::string& png_path, const Trajectory& gt, const Trajectory& est,
                           const TrajectoryEvaluation& ev, const std::string& title = "");

}  // namespace motionslam

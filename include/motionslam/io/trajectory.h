// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Trajectories in the TUM format: one pose per line, `timestamp tx ty tz qx qy qz qw`
/// (seconds; metres; unit quaternion of the rotation), camera-to-world (T_wc). '#' starts a
/// comment.

#include <string>
#include <vector>

#include "motionslam/core/se3.h"

namespace motionslam {

/// Timestamped poses, in increasing time order.
struct Trajectory {
  std::vector<double> stamps;  ///< seconds
  std::vector<SE3> poses;      ///< T_wc

  size_t size() const { return stamps.size(); }
  bool empty() const { return stamps.empty(); }
  void push_back(double t, const SE3& T) {
    stamps.push_back(t);
    poses.push_back(T);
  }
};

struct TrajectoryReadOptions {
  /// Accept timestamps out of order (they are sorted, stably).
  bool allow_unsorted = false;
  /// Accept equal timestamps and keep every pose, in file order (as evo does). Real TUM ground
  /// truth has them (fr2/desk: two mocap poses stamped 1311868229.5760). Each one is reported in
  /// `warnings` when given.
  bool allow_duplicates = false;
  std::vector<std::string>* warnings = nullptr;
};

/// Reads a TUM trajectory. Throws Error naming file and line for: a missing/unreadable file, a
/// line without 8 numbers, a non-finite value, a zero or far-from-unit quaternion, an unsorted or
/// duplicate timestamp (unless allowed), and an empty file. Quaternions are normalised.
Trajectory read_tum_trajectory(const std::string& path, const TrajectoryReadOptions& opt = {});

/// Writes a TUM trajectory atomically (temporary file + rename). Numbers are written with the
/// shortest text that reads back to the same double, so read(write(x)) == x exactly. Throws Error
/// when a pose is not finite (nothing is written then).
void write_tum_trajectory(const std::string& path, const Trajectory& traj,
                          const std::string& header_comment = "");

/// The TUM line of one pose (no newline), at full precision.
std::string format_tum_pose(double t, const SE3& T);

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// TUM trajectories ("t tx ty tz qx qy qz qw" lines); the first byte picks the read options.
#include "fuzz_support.h"
#include "motionslam/core/error.h"
#include "motionslam/io/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam;
  if (size == 0) return 0;
  TrajectoryReadOptions o;
  o.allow_unsorted = data[0] & 1;
  o.allow_duplicates = data[0] & 2;
  const std::string path = fuzz::write("trajectory.txt", data + 1, size - 1);
  try {
    const Trajectory t = read_tum_trajectory(path, o);
    (void)t.empty();
  } catch (const Error&) {
  }
  return 0;
}

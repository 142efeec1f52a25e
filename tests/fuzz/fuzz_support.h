// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Shared by the libFuzzer targets: the readers take paths, so each input is written to a file in
// a folder of this process's own (below $TMPDIR, removed at exit) and read back from there.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace motionslam::fuzz {

/// A folder that exists for this process's lifetime.
const std::string& scratch();
/// Writes `size` bytes to scratch()/name and returns the path.
std::string write(const std::string& name, const uint8_t* data, size_t size);
/// `data` split at each "\n---\n" into at most `max_parts` parts (the last one keeps the rest).
std::vector<std::string> split(const uint8_t* data, size_t size, size_t max_parts);

}  // namespace motionslam::fuzz

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Helpers shared by the perception sources: files indexed by the timestamp in their name, and
// names files.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace motionslam::perception_detail {

/// Files DIR/<timestamp>.<ext>, found by the nearest timestamp within 0.5 ms.
class StampedFiles {
 public:
  StampedFiles() = default;
  /// Throws Error naming `what` (the settings key) when the folder is missing or has no file.
  StampedFiles(const std::string& dir, const std::string& ext, const std::string& what);
  /// Path of the file for `t`, or "" when there is none.
  std::string find(double t) const;
  size_t size() const { return files_.size(); }

 private:
  std::map<double, std::string> files_;
};

/// One name per non-empty line. Throws Error naming `what` when the file cannot be read.
std::vector<std::string> read_names(const std::string& path, const std::string& what);

}  // namespace motionslam::perception_detail

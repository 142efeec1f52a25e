// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "sources.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam::perception_detail {
namespace fs = std::filesystem;

StampedFiles::StampedFiles(const std::string& dir, const std::string& ext,
                           const std::string& what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(cat(what, ": folder ", dir, " does not exist"));
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ext) continue;
    double t = 0;
    if (parse_number(e.path().stem().string(), t)) files_[t] = e.path().string();
  }
  if (files_.empty()) throw Error(cat(what, ": folder ", dir, " has no <timestamp>", ext, " file"));
}

std::string StampedFiles::find(double t) const {
  auto it = files_.lower_bound(t - 5e-4);
  if (it == files_.end() || std::abs(it->first - t) > 5e-4) return "";
  return it->second;
}

std::vector<std::string> read_names(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error(cat(what, ": cannot read the names file ", path));
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) names.push_back(line);
  }
  if (names.empty()) throw Error(cat(what, ": names file ", path, " is empty"));
  return names;
}

}  // namespace motionslam::perception_detail

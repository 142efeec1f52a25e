// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Line-oriented text files with '#' comments, as the TUM tools write them (internal to io).

#include <string>
#include <vector>

namespace motionslam::io_detail {

struct TextLine {
  int number = 0;                   ///< 1-based line number in the file
  std::vector<std::string> fields;  ///< whitespace- (or comma-) separated fields, comment removed
};

/// Reads every non-empty, non-comment line. Throws Error when the file cannot be read.
std::vector<TextLine> read_text_lines(const std::string& path);

}  // namespace motionslam::io_detail

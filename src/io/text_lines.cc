// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "text_lines.h"

#include <fstream>
#include <sstream>

#include "motionslam/core/error.h"
#include "motionslam/core/file_limits.h"

namespace motionslam::io_detail {

std::vector<TextLine> read_text_lines(const std::string& path) {
  checked_file_size(path, uint64_t(1) << 30, "file");
  std::ifstream in(path);
  if (!in) throw Error::at(path, 0, "cannot open for reading");
  std::vector<TextLine> lines;
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto hash = raw.find('#');
    if (hash != std::string::npos) raw.resize(hash);
    for (char& c : raw)
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    std::istringstream ss(raw);
    TextLine line;
    line.number = number;
    std::string field;
    while (ss >> field) line.fields.push_back(field);
    if (!line.fields.empty()) lines.push_back(std::move(line));
  }
  if (in.bad()) throw Error::at(path, number, "read error");
  return lines;
}

}  // namespace motionslam::io_detail

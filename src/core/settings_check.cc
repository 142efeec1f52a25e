// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/settings_check.h"

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"

namespace motionslam {

std::vector<std::string> settings_warnings(const Settings& s) {
  std::vector<std::string> known;
  for (const KeySpec& k : settings_schema()) known.push_back(k.key);
  std::vector<std::string> out;
  for (const std::string& key : s.ignored_keys()) {
    const size_t dot = key.find('.');
    const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
    if (!(section.empty() || section == "Camera" || section == "ORBextractor")) continue;
    out.push_back(cat(s.source(), ": unknown key ", key, " is ignored and its default used",
                      did_you_mean(key, known)));
  }
  return out;
}

std::string settings_warnings_as_comments(const Settings& s) {
  std::string out;
  for (const std::string& w : settings_warnings(s)) out += cat("# warning: ", w, "\n");
  return out;
}

}  // namespace motionslam

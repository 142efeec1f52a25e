// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/settings_reference.h"

#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"

namespace motionslam {
namespace {

/// Keys of ORB-SLAM2's RGB-D settings files (Examples/RGB-D/TUM*.yaml), which we read with the
/// same name and meaning; Camera.width/height come from ORB-SLAM3's files.
const std::set<std::string>& orbslam2_keys() {
  static const std::set<std::string> keys = {"Camera.fx",
                                             "Camera.fy",
                                             "Camera.cx",
                                             "Camera.cy",
                                             "Camera.k1",
                                             "Camera.k2",
                                             "Camera.p1",
                                             "Camera.p2",
                                             "Camera.k3",
                                             "Camera.fps",
                                             "Camera.bf",
                                             "Camera.RGB",
                                             "ThDepth",
                                             "DepthMapFactor",
                                             "ORBextractor.nFeatures",
                                             "ORBextractor.scaleFactor",
                                             "ORBextractor.nLevels",
                                             "ORBextractor.iniThFAST",
                                             "ORBextractor.minThFAST"};
  return keys;
}

const char* kind_name(ValueKind k) {
  switch (k) {
    case ValueKind::Int:
      return "int";
    case ValueKind::Real:
      return "real";
    case ValueKind::Bool:
      return "bool";
    case ValueKind::String:
      return "string";
    case ValueKind::RealList:
      return "real list";
    case ValueKind::StringList:
      return "string list";
  }
  return "?";
}

/// A table cell: "|" escaped, no line breaks.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string range_of(const KeySpec& k) {
  if (k.kind == ValueKind::Bool) return "0, 1";
  if (!k.choices.empty()) {
    std::string s;
    for (const auto& c : k.choices) s += (s.empty() ? "" : ", ") + c;
    return s;
  }
  if (k.kind == ValueKind::String || k.kind == ValueKind::StringList) return "";
  const bool lo = std::isfinite(k.min), hi = std::isfinite(k.max);
  if (!lo && !hi) return "any";
  if (!hi) return ">= " + format_number(k.min);
  if (!lo) return "<= " + format_number(k.max);
  return format_number(k.min) + " .. " + format_number(k.max);
}

std::string section_of(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}

}  // namespace

std::string settings_reference_markdown() {
  std::ostringstream os;
  const auto& schema = settings_schema();
  os << "# Settings reference\n\n"
        "Every key motionslam reads, from its schema (`src/core/settings_schema*.cc`): "
     << schema.size()
     << " keys. This page is the output of `build/bin/rgbd_slam --print-settings`; ctest "
        "`core/settings_reference` fails when the two differ (regenerate it with "
        "`build/bin/rgbd_slam --print-settings > docs/settings.md`).\n\n"
        "Keys come from a settings file in ORB-SLAM2's format (OpenCV YAML, `%YAML:1.0`) and "
        "from `--set KEY=VALUE` on any program's command line, which wins. An unknown key in "
        "one of motionslam's own sections is an error; a misspelt key in ORB-SLAM2's sections "
        "(`Camera.*`, `ORBextractor.*`, `ThDepth`, `DepthMapFactor`) is a warning with a "
        "suggestion; other sections (ORB-SLAM2's `Viewer.*`) are ignored. Every run writes the "
        "settings it used to `settings_used.yaml`. Ranges are inclusive and hold for each item "
        "of a list; *required* keys have no default.\n";
  std::vector<std::string> order;
  for (const auto& k : schema) {
    const std::string s = section_of(k.key);
    bool seen = false;
    for (const auto& o : order) seen = seen || o == s;
    if (!seen) order.push_back(s);
  }
  for (const auto& sec : order) {
    os << "\n## " << (sec.empty() ? "Top-level keys" : sec + ".*") << "\n\n"
       << "| key | type | default | range | ORB-SLAM2 | meaning |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& k : schema) {
      if (section_of(k.key) != sec) continue;
      const bool orb = orbslam2_keys().count(k.key) > 0;
      const bool orb3 = k.key == "Camera.width" || k.key == "Camera.height";
      const std::string def =
          k.required ? "*required*"
                     : (k.default_value.empty() ? "\"\"" : "`" + k.default_value + "`");
      os << "| `" << k.key << "` | " << kind_name(k.kind) << " | " << cell(def) << " | "
         << cell(range_of(k)) << " | "
         << (orb    ? "same key"
             : orb3 ? "ORB-SLAM3's key"
                    : "")
         << " | " << cell(k.doc) << " |\n";
    }
  }
  return os.str();
}

}  // namespace motionslam

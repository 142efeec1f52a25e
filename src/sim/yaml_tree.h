// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// A plain tree of the YAML a scenario file holds (internal to sim). cv::FileStorage reads the file;
// the tree keeps map order, rejects duplicate keys, and can be patched by dotted paths
// ("objects.0.speed_mps") before the scenario is parsed from it.

#include <string>
#include <utility>
#include <vector>

namespace motionslam::sim::detail {

struct YNode {
  enum class Type { Null, Number, String, Seq, Map };
  Type type = Type::Null;
  double number = 0.0;
  bool is_integer = false;
  std::string text;          ///< String value; for Number, the text it was given as (if known)
  std::vector<YNode> items;  ///< Seq
  std::vector<std::pair<std::string, YNode>> entries;  ///< Map, in file order

  bool is_map() const { return type == Type::Map; }
  bool is_seq() const { return type == Type::Seq; }
  /// Entry of a map, or nullptr.
  const YNode* find(const std::string& key) const;
  YNode* find(const std::string& key);
  /// Short description of the node for error messages ("a number", "a list", "'abc'").
  std::string describe() const;
};

/// Reads a YAML file (OpenCV FileStorage syntax, "%YAML:1.0" first line). Throws Error naming the
/// file for a missing or unreadable file, a syntax error or a duplicate key.
YNode read_yaml_file(const std::string& path);
/// Parses YAML text (with or without the "%YAML:1.0" line); `origin` names it in errors.
YNode parse_yaml_text(const std::string& text, const std::string& origin);
/// Parses the text of one value as YAML ("0.5", "[1, 2]", "left_to_right").
YNode parse_yaml_value(const std::string& text, const std::string& origin);

/// Replaces (or adds, for a map key) the node at a dotted path; numeric parts index sequences.
/// Throws Error (naming `origin`) for a path through a scalar or an index out of range.
void set_yaml_path(YNode& root, const std::string& dotted_path, const YNode& value,
                   const std::string& origin);

}  // namespace motionslam::sim::detail

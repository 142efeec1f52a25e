// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "yaml_tree.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam::sim::detail {
namespace {

YNode convert(const cv::FileNode& n, const std::string& origin, const std::string& path) {
  YNode out;
  if (n.isMap()) {
    out.type = YNode::Type::Map;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const cv::FileNode child = *it;
      const std::string key = child.name();
      const std::string child_path = path.empty() ? key : path + "." + key;
      if (out.find(key)) throw Error::at(origin, 0, cat("key ", child_path, " is given twice"));
      out.entries.emplace_back(key, convert(child, origin, child_path));
    }
  } else if (n.isSeq()) {
    out.type = YNode::Type::Seq;
    size_t i = 0;
    for (auto it = n.begin(); it != n.end(); ++it, ++i)
      out.items.push_back(convert(*it, origin, cat(path, "[", i, "]")));
  } else if (n.isInt()) {
    out.type = YNode::Type::Number;
    out.is_integer = true;
    out.number = static_cast<int>(n);
  } else if (n.isReal()) {
    out.type = YNode::Type::Number;
    out.number = static_cast<double>(n);
    out.is_integer = false;
  } else if (n.isString()) {
    // OpenCV keeps a trailing "# comment" as part of a plain string value; drop it.
    out.type = YNode::Type::String;
    out.text = static_cast<std::string>(n);
    for (size_t i = 1; i < out.text.size(); ++i)
      if (out.text[i] == '#' && (out.text[i - 1] == ' ' || out.text[i - 1] == '\t')) {
        out.text.erase(i);
        break;
      }
    out.text.erase(out.text.find_last_not_of(" \t") + 1);
  }
  return out;
}

std::string syntax_message(const cv::Exception& e) {
  // OpenCV puts "(line): what" in the function field of its parser errors.
  if (!e.func.empty() && e.func.front() == '(')
    return "YAML syntax error at line " + e.func.substr(1);
  return "YAML syntax error: " + e.msg;
}

YNode parse_storage(const std::string& text_or_path, int flags, const std::string& origin) {
  cv::FileStorage fs;
  try {
    if (!fs.open(text_or_path, flags)) throw Error::at(origin, 0, "cannot read the YAML file");
    return convert(fs.root(), origin, "");
  } catch (const cv::Exception& e) {
    throw Error::at(origin, 0, syntax_message(e));
  }
}

}  // namespace

const YNode* YNode::find(const std::string& key) const {
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

YNode* YNode::find(const std::string& key) {
  for (auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

std::string YNode::describe() const {
  switch (type) {
    case Type::Null:
      return "an empty value";
    case Type::Number:
      return cat("the number ", format_number(number));
    case Type::String:
      return cat("the text '", text, "'");
    case Type::Seq:
      return cat("a list of ", items.size(), " items");
    case Type::Map:
      return "a map";
  }
  return "?";
}

YNode read_yaml_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error::at(path, 0, "scenario file does not exist");
  if (!fs::is_regular_file(path, ec)) throw Error::at(path, 0, "scenario path is not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error::at(path, 0, "cannot open the scenario file for reading");
  std::string head;
  std::getline(in, head);
  if (head.rfind("%YAML", 0) != 0)
    throw Error::at(path, 1, "not an OpenCV YAML file (the first line must be %YAML:1.0)");
  return parse_storage(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML, path);
}

YNode parse_yaml_text(const std::string& text, const std::string& origin) {
  const std::string full = text.rfind("%YAML", 0) == 0 ? text : "%YAML:1.0\n" + text;
  return parse_storage(
      full, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML, origin);
}

YNode parse_yaml_value(const std::string& text, const std::string& origin) {
  if (text.find('\n') != std::string::npos)
    throw Error(cat(origin, ": a value must be on one line"));
  YNode doc = parse_yaml_text("v: " + text + "\n", origin);
  const YNode* v = doc.find("v");
  if (!v) throw Error(cat(origin, ": cannot parse value '", text, "'"));
  return *v;
}

void set_yaml_path(YNode& root, const std::string& dotted_path, const YNode& value,
                   const std::string& origin) {
  if (dotted_path.empty()) throw Error(cat(origin, ": empty key"));
  std::vector<std::string> parts;
  std::stringstream ss(dotted_path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (part.empty()) throw Error(cat(origin, ": malformed key '", dotted_path, "'"));
    parts.push_back(part);
  }
  YNode* node = &root;
  std::string walked;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    const bool numeric = std::all_of(p.begin(), p.end(), [](char c) { return std::isdigit(c); });
    if (node->type == YNode::Type::Null) node->type = YNode::Type::Map;
    if (node->is_seq()) {
      if (!numeric)
        throw Error(cat(origin, ": ", walked, " is a list; index it with a number, not '", p, "'"));
      const size_t idx = std::stoul(p);
      if (idx >= node->items.size())
        throw Error(cat(origin, ": ", walked, " has ", node->items.size(), " items; index ", idx,
                        " is out of range"));
      node = &node->items[idx];
    } else if (node->is_map()) {
      YNode* child = node->find(p);
      if (!child) {
        node->entries.emplace_back(p, YNode{});
        child = &node->entries.back().second;
      }
      node = child;
    } else {
      throw Error(cat(origin, ": ", walked, " is a single value; it has no key '", p, "'"));
    }
    walked += (walked.empty() ? "" : ".") + p;
    if (last) *node = value;
  }
}

}  // namespace motionslam::sim::detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/settings.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include <opencv2/core.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/file_limits.h"
#include "motionslam/core/text.h"

namespace motionslam {
namespace {

std::string kind_name(ValueKind k) {
  switch (k) {
    case ValueKind::Int:
      return "an integer";
    case ValueKind::Real:
      return "a number";
    case ValueKind::Bool:
      return "0 or 1";
    case ValueKind::String:
      return "a string";
    case ValueKind::RealList:
      return "a list of numbers";
    case ValueKind::StringList:
      return "a list of strings";
  }
  return "?";
}

std::string range_text(const KeySpec& s) {
  if (s.kind == ValueKind::Bool) return "0 or 1";
  if (s.kind == ValueKind::String || s.kind == ValueKind::StringList) {
    if (s.choices.empty()) return "any text";
    std::string out = "one of";
    for (const auto& c : s.choices) out += " " + c;
    return out;
  }
  const std::string lo = std::isinf(s.min) ? "-inf" : format_number(s.min);
  const std::string hi = std::isinf(s.max) ? "inf" : format_number(s.max);
  return cat(s.kind == ValueKind::Int ? "an integer in [" : "a number in [", lo, ", ", hi, "]");
}

std::string section_of(const std::string& key) {
  return key.substr(0, key.find('.'));
}

bool is_own_section(const std::string& key) {
  const auto& s = own_sections();
  return std::find(s.begin(), s.end(), section_of(key)) != s.end();
}

std::string suggestion_for(const std::string& key) {
  std::vector<std::string> keys;
  for (const auto& s : settings_schema()) keys.push_back(s.key);
  return did_you_mean(key, keys);
}

Error key_error(const std::string& source, const std::string& key, const std::string& what) {
  return Error::at(source, 0, cat("key ", key, ": ", what));
}

// A number as written in YAML or --set, surrounding blanks allowed.
bool parse_double(std::string t, double& out) {
  t.erase(0, t.find_first_not_of(" \t"));
  t.erase(t.find_last_not_of(" \t") + 1);
  return parse_number(t, out);
}

std::vector<std::string> split_list(std::string text) {
  text.erase(0, text.find_first_not_of(" \t"));
  text.erase(text.find_last_not_of(" \t") + 1);
  if (!text.empty() && text.front() == '[' && text.back() == ']')
    text = text.substr(1, text.size() - 2);
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t\"'"));
    item.erase(item.find_last_not_of(" \t\"'") + 1);
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

// Reads one scalar node as text plus, when numeric, its value.
struct Scalar {
  bool is_number = false;
  bool is_integer = false;
  double number = 0.0;
  std::string text;
};

Scalar scalar_of(const cv::FileNode& n) {
  Scalar s;
  if (n.isInt()) {
    s.is_number = s.is_integer = true;
    s.number = static_cast<int>(n);
    s.text = format_number(s.number);
  } else if (n.isReal()) {
    s.is_number = true;
    s.number = static_cast<double>(n);
    s.is_integer = std::isfinite(s.number) && s.number == std::floor(s.number);
    s.text = format_number(s.number);
  } else if (n.isString()) {
    s.text = static_cast<std::string>(n);
  }
  return s;
}

void flatten(const cv::FileNode& node, const std::string& prefix,
             std::vector<std::pair<std::string, cv::FileNode>>& out) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const cv::FileNode child = *it;
    const std::string key = prefix.empty() ? child.name() : prefix + "." + child.name();
    if (child.isMap()) {
      flatten(child, key, out);
    } else {
      out.emplace_back(key, child);
    }
  }
}

}  // namespace

Settings::Settings() {
  for (const auto& spec : settings_schema()) {
    if (spec.required) continue;
    Value v;
    switch (spec.kind) {
      case ValueKind::Int:
      case ValueKind::Real:
      case ValueKind::Bool: {
        [[maybe_unused]] bool ok = parse_double(spec.default_value, v.number);
        break;
      }
      case ValueKind::String:
        v.text = spec.default_value;
        break;
      case ValueKind::RealList:
        for (const auto& item : split_list(spec.default_value)) {
          double d = 0;
          parse_double(item, d);
          v.numbers.push_back(d);
        }
        break;
      case ValueKind::StringList:
        v.texts = split_list(spec.default_value);
        break;
    }
    values_[spec.key] = v;
  }
}

void Settings::store(const KeySpec& spec, Value v, const std::string& origin) {
  auto check_number = [&](double d, const std::string& shown) {
    if (!std::isfinite(d) || d < spec.min || d > spec.max ||
        ((spec.kind == ValueKind::Int || spec.kind == ValueKind::Bool) && d != std::floor(d)))
      throw key_error(origin, spec.key, cat("value ", shown, " is not ", range_text(spec)));
  };
  auto check_choice = [&](const std::string& t) {
    if (!spec.choices.empty() &&
        std::find(spec.choices.begin(), spec.choices.end(), t) == spec.choices.end())
      throw key_error(origin, spec.key, cat("value '", t, "' is not ", range_text(spec)));
  };
  switch (spec.kind) {
    case ValueKind::Int:
    case ValueKind::Real:
      check_number(v.number, format_number(v.number));
      break;
    case ValueKind::Bool:
      if (v.number != 0.0 && v.number != 1.0)
        throw key_error(origin, spec.key, cat("value ", format_number(v.number), " is not 0 or 1"));
      break;
    case ValueKind::String:
      check_choice(v.text);
      break;
    case ValueKind::RealList:
      for (double d : v.numbers) check_number(d, format_number(d));
      break;
    case ValueKind::StringList:
      for (const auto& t : v.texts) check_choice(t);
      break;
  }
  v.given = true;
  values_[spec.key] = std::move(v);
}

Settings Settings::load(const std::string& path) {
  Settings s;
  s.source_ = path;
  checked_file_size(path, uint64_t(16) << 20, "settings file");
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_AUTO))
      throw Error::at(path, 0, "cannot open settings file");
  } catch (const cv::Exception& e) {
    throw Error::at(path, 0, cat("not a valid YAML settings file: ", e.err));
  }
  std::vector<std::pair<std::string, cv::FileNode>> entries;
  flatten(fs.root(), "", entries);
  for (const auto& [key, node] : entries) {
    const KeySpec* spec = find_key_spec(key);
    if (!spec) {
      if (is_own_section(key))
        throw Error::at(path, 0, cat("unknown key ", key, suggestion_for(key)));
      s.ignored_.push_back(key);
      continue;
    }
    Value v;
    const bool list_kind = spec->kind == ValueKind::RealList || spec->kind == ValueKind::StringList;
    const bool scalar = node.isInt() || node.isReal() || node.isString();
    if ((!list_kind && !scalar) || (list_kind && !scalar && !node.isSeq()))
      throw key_error(path, key, cat("expected ", kind_name(spec->kind)));
    if (list_kind) {
      std::vector<cv::FileNode> items;
      if (node.isSeq()) {
        for (auto it = node.begin(); it != node.end(); ++it) items.push_back(*it);
      } else {
        items.push_back(node);
      }
      for (const auto& item : items) {
        const Scalar sc = scalar_of(item);
        if (spec->kind == ValueKind::RealList) {
          if (!sc.is_number) throw key_error(path, key, "expected a list of numbers");
          v.numbers.push_back(sc.number);
        } else {
          if (sc.text.empty()) throw key_error(path, key, "expected a list of strings");
          v.texts.push_back(sc.text);
        }
      }
    } else {
      const Scalar sc = scalar_of(node);
      switch (spec->kind) {
        case ValueKind::Int:
        case ValueKind::Real:
          if (!sc.is_number)
            throw key_error(path, key, cat("value '", sc.text, "' is not ", kind_name(spec->kind)));
          v.number = sc.number;
          break;
        case ValueKind::Bool:
          if (sc.is_number) {
            v.number = sc.number;
          } else if (sc.text == "true" || sc.text == "false") {
            v.number = sc.text == "true" ? 1.0 : 0.0;
          } else {
            throw key_error(path, key, cat("value '", sc.text, "' is not 0 or 1"));
          }
          break;
        default:
          if (!node.isString()) throw key_error(path, key, "expected a string");
          v.text = sc.text;
          break;
      }
    }
    s.store(*spec, std::move(v), path);
  }
  return s;
}

void Settings::set(const std::string& key, const std::string& value_text) {
  const KeySpec* spec = find_key_spec(key);
  if (!spec) throw Error(cat("unknown settings key ", key, suggestion_for(key)));
  Value v;
  auto bad = [&]() {
    return Error(cat("setting ", key, ": value '", value_text, "' is not ", range_text(*spec)));
  };
  switch (spec->kind) {
    case ValueKind::Int:
    case ValueKind::Real:
      if (!parse_double(value_text, v.number)) throw bad();
      break;
    case ValueKind::Bool:
      if (value_text == "true" || value_text == "1") {
        v.number = 1;
      } else if (value_text == "false" || value_text == "0") {
        v.number = 0;
      } else {
        throw bad();
      }
      break;
    case ValueKind::String:
      v.text = value_text;
      break;
    case ValueKind::RealList:
      for (const auto& item : split_list(value_text)) {
        double d = 0;
        if (!parse_double(item, d)) throw bad();
        v.numbers.push_back(d);
      }
      break;
    case ValueKind::StringList:
      v.texts = split_list(value_text);
      break;
  }
  store(*spec, std::move(v), "--set " + key + "=" + value_text);
}

void Settings::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(cat("--set expects Key=Value, got '", assignment, "'"));
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

bool Settings::has(const std::string& key) const {
  auto it = values_.find(key);
  return it != values_.end() && it->second.given;
}

const Settings::Value& Settings::value_of(const std::string& key, ValueKind want) const {
  const KeySpec* spec = find_key_spec(key);
  if (!spec) throw Error(cat("internal: settings key ", key, " is not in the schema"));
  const bool compatible = spec->kind == want ||
                          (want == ValueKind::Real && spec->kind == ValueKind::Int) ||
                          (want == ValueKind::Int && spec->kind == ValueKind::Bool);
  if (!compatible) throw Error(cat("internal: settings key ", key, " read as the wrong type"));
  auto it = values_.find(key);
  if (it == values_.end())
    throw Error::at(source_, 0, cat("missing required key ", key, " (", spec->doc, ")"));
  return it->second;
}

int Settings::get_int(const std::string& key) const {
  return static_cast<int>(value_of(key, ValueKind::Int).number);
}
double Settings::get_real(const std::string& key) const {
  return value_of(key, ValueKind::Real).number;
}
bool Settings::get_bool(const std::string& key) const {
  return value_of(key, ValueKind::Bool).number != 0.0;
}
std::string Settings::get_string(const std::string& key) const {
  return value_of(key, ValueKind::String).text;
}
std::vector<double> Settings::get_reals(const std::string& key) const {
  return value_of(key, ValueKind::RealList).numbers;
}
std::vector<std::string> Settings::get_strings(const std::string& key) const {
  return value_of(key, ValueKind::StringList).texts;
}

std::string Settings::to_yaml() const {
  std::ostringstream os;
  os << "%YAML:1.0\n# effective settings (source: " << source_ << ")\n";
  for (const auto& spec : settings_schema()) {
    auto it = values_.find(spec.key);
    if (it == values_.end()) continue;
    const Value& v = it->second;
    os << spec.key << ": ";
    switch (spec.kind) {
      case ValueKind::Int:
      case ValueKind::Bool:
        os << static_cast<long long>(v.number);
        break;
      case ValueKind::Real: {
        std::string t = format_number(v.number);
        if (t.find_first_of(".eE") == std::string::npos) t += ".0";  // keep it a real in YAML
        os << t;
        break;
      }
      case ValueKind::String:
        os << '"' << v.text << '"';
        break;
      case ValueKind::RealList: {
        os << "[";
        for (size_t i = 0; i < v.numbers.size(); ++i)
          os << (i ? ", " : "") << format_number(v.numbers[i]);
        os << "]";
        break;
      }
      case ValueKind::StringList: {
        os << "[";
        for (size_t i = 0; i < v.texts.size(); ++i)
          os << (i ? ", " : "") << '"' << v.texts[i] << '"';
        os << "]";
        break;
      }
    }
    os << (v.given ? "" : "  # default") << "\n";
  }
  return os.str();
}

}  // namespace motionslam

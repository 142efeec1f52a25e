// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Settings: one YAML file in OpenCV FileStorage form. An ORB-SLAM2 settings file (Camera.*,
/// ThDepth, DepthMapFactor, ORBextractor.*) loads unchanged; the project's own sections (System,
/// Filters, Perception, MobileObjects, Planes, Lcm, Viz) get defaults. Every key the library reads
/// is declared once in settings_schema() with its type, default, range and meaning, so that
/// - a bad value anywhere, or an unknown key in one of our sections, is an Error naming the file,
///   the key, the value and what is allowed;
/// - a run can print the settings it really used (Settings::to_yaml()).
/// Keys are flat dotted names ("Camera.fx"), as in ORB-SLAM2; nested maps are flattened.

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace motionslam {

enum class ValueKind { Int, Real, Bool, String, RealList, StringList };

/// One settings key the library knows.
struct KeySpec {
  std::string key;            ///< full dotted name, e.g. "Camera.fx"
  ValueKind kind;             ///< type of the value
  std::string default_value;  ///< default in the text form `--set` takes; unused when required
  bool required = false;      ///< must be given (reading it otherwise is an Error)
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive (numbers, list items)
  double max = std::numeric_limits<double>::infinity();   ///< inclusive (numbers, list items)
  std::vector<std::string> choices;  ///< allowed values of a String key (empty: any)
  std::string doc;                   ///< one line, with units
};

/// Every key the library reads.
const std::vector<KeySpec>& settings_schema();
/// The spec of `key`, or nullptr.
const KeySpec* find_key_spec(const std::string& key);
/// Section names (text before the first dot) that belong to motionslam: unknown keys there are
/// errors. Keys of other sections that the schema does not list (e.g. ORB-SLAM2's Viewer.*) are
/// accepted and ignored.
const std::vector<std::string>& own_sections();

/// The effective settings of a run: schema defaults, overridden by a file, overridden by `set`.
class Settings {
 public:
  /// All defaults; source() is "<defaults>".
  Settings();
  /// Loads a settings file. Throws Error (naming the file and key) for an unreadable file, a
  /// value of the wrong type or out of range, or an unknown key in one of our sections.
  static Settings load(const std::string& path);

  /// Overrides one key from text (the `--set Key=Value` form; lists as "a,b,c"), validated.
  void set(const std::string& key, const std::string& value_text);
  /// Parses "Key=Value" and calls set().
  void set_assignment(const std::string& assignment);

  /// True when the key was given in the file or by set().
  bool has(const std::string& key) const;
  int get_int(const std::string& key) const;
  double get_real(const std::string& key) const;  ///< also reads Int keys
  bool get_bool(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  std::vector<double> get_reals(const std::string& key) const;
  std::vector<std::string> get_strings(const std::string& key) const;

  /// Where the values came from (file path or "<defaults>").
  const std::string& source() const { return source_; }
  /// Keys of foreign sections that were present but are not used (e.g. Viewer.*).
  const std::vector<std::string>& ignored_keys() const { return ignored_; }
  /// Every known key with its effective value (required keys that are missing are left out),
  /// as a `%YAML:1.0` document that load() reads back to the same settings.
  std::string to_yaml() const;

 private:
  struct Value {
    double number = 0.0;
    std::string text;
    std::vector<double> numbers;
    std::vector<std::string> texts;
    bool given = false;
  };
  const Value& value_of(const std::string& key, ValueKind want) const;
  /// Validates and stores a value; errors name `origin` (the file, or the --set assignment).
  void store(const KeySpec& spec, Value v, const std::string& origin);

  std::string source_ = "<defaults>";
  std::map<std::string, Value> values_;
  std::vector<std::string> ignored_;
};

}  // namespace motionslam

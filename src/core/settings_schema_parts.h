// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The settings table is split by section so that each module's keys live in one file:
// settings_schema_<part>.cc returns that part's keys; settings_schema() joins them.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "motionslam/core/settings.h"

namespace motionslam {
namespace schema_detail {
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A key with a default value in [lo, hi].
inline KeySpec number(const std::string& key, ValueKind kind, const std::string& def, double lo,
                      double hi, const std::string& doc) {
  return KeySpec{key, kind, def, false, lo, hi, {}, doc};
}
/// A real key that every settings file must give.
inline KeySpec required_real(const std::string& key, double lo, double hi, const std::string& doc) {
  return KeySpec{key, ValueKind::Real, "", true, lo, hi, {}, doc};
}
}  // namespace schema_detail

std::vector<KeySpec> schema_part_tracking();  ///< Tracking.*, Mapping.* (tracker, local mapper)
std::vector<KeySpec> schema_part_planes();    ///< Planes.*
std::vector<KeySpec> schema_part_control();   ///< Control.*, MBot.*, Lcm.*
std::vector<KeySpec> schema_part_filters();   ///< Filters.*, Perception.*
std::vector<KeySpec> schema_part_mobile();    ///< MobileObjects.*
std::vector<KeySpec> schema_part_loop();      ///< System.LoopClosing, Loop.*
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of Control.*, MBot.* and Lcm.*: follow controller, simulated robot, LCM nodes.
#include "settings_schema_parts.h"

namespace motionslam {

std::vector<KeySpec> schema_part_control() {
  return {};
}

}  // namespace motionslam

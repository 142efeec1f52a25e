// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of Tracking.* and Mapping.*: the tracker and the local mapper.
#include "settings_schema_parts.h"

namespace motionslam {

std::vector<KeySpec> schema_part_tracking() {
  return {};
}

}  // namespace motionslam

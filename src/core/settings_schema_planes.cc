// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings keys of Planes.*: multi-plane RANSAC segmentation.
#include "settings_schema_parts.h"

namespace motionslam {

std::vector<KeySpec> schema_part_planes() {
  return {};
}

}  // namespace motionslam

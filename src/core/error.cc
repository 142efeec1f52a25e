// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/error.h"

namespace motionslam {

Error Error::at(const std::string& file, int line, const std::string& message) {
  if (line > 0) return Error(cat(file, ":", line, ": ", message));
  return Error(cat(file, ": ", message));
}

}  // namespace motionslam

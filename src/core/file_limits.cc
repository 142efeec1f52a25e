// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/file_limits.h"

#include <filesystem>

#include "motionslam/core/error.h"

namespace motionslam {

uint64_t checked_file_size(const std::string& path, uint64_t max_bytes, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error::at(path, 0, cat(what, " does not exist or is not a regular file"));
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error::at(path, 0, cat("cannot read ", what, ": ", ec.message()));
  if (size > max_bytes)
    throw Error::at(path, 0,
                    cat(what, " is ", size, " bytes; the largest read is ", max_bytes, " bytes"));
  return size;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Every reader has a largest file it accepts, checked before anything is read, and says which
/// in its error. The limits (bytes): images 256 MiB (core/image_file.h), text lists and
/// trajectories 1 GiB, settings 16 MiB, PLY 4 GiB, .flo 1 GiB, map files 8 GiB.

#include <cstdint>
#include <string>

namespace motionslam {

/// The size of the regular file `path` (bytes). Throws Error naming `path` when it does not
/// exist ("<what> does not exist"), cannot be sized, or is larger than `max_bytes` ("<what> is N
/// bytes; the largest read is M bytes").
uint64_t checked_file_size(const std::string& path, uint64_t max_bytes, const std::string& what);

}  // namespace motionslam

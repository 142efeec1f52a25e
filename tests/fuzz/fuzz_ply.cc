// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// PLY point clouds, ASCII and binary little-endian.
#include "fuzz_support.h"
#include "motionslam/core/error.h"
#include "motionslam/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam;
  const std::string path = fuzz::write("cloud.ply", data, size);
  try {
    (void)read_ply(path).size();
  } catch (const Error&) {
  }
  return 0;
}

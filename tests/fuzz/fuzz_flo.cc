// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Middlebury .flo optical-flow files.
#include "fuzz_support.h"
#include "motionslam/core/error.h"
#include "motionslam/io/flow_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam;
  const std::string path = fuzz::write("flow.flo", data, size);
  try {
    (void)read_flo(path).total();
  } catch (const Error&) {
  }
  return 0;
}

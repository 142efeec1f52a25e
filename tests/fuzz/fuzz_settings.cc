// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Settings files (YAML text, ORB-SLAM2's form): loaded, validated and checked for misspelt keys.
#include "fuzz_support.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/settings_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam;
  const std::string path = fuzz::write("settings.yaml", data, size);
  try {
    const Settings s = Settings::load(path);
    (void)settings_warnings_as_comments(s);
  } catch (const Error&) {
  }
  return 0;
}

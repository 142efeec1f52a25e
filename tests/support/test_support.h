// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Helpers shared by the tests: where the source tree and ../shared are, scratch folders.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace motionslam::testing {

/// The project's source folder (from the environment ctest sets, else the compile-time path).
std::string source_dir();
/// The build folder.
std::string binary_dir();
/// ../shared (data and models), or "" when it is absent; tests that need it GTEST_SKIP().
std::string shared_dir();
/// A fresh, empty folder below the build folder for this test; removed by the next call with the
/// same name.
std::string scratch_dir(const std::string& name);
/// Whole file as bytes ("" when unreadable).
std::string read_file(const std::string& path);
/// The command prefix that runs a command in a fresh private network namespace ("unshare -n" as
/// root, else "unshare -rn"); the multi-process LCM tests use it.
std::string unshare_net_cmd();
/// The number (-?[0-9.]+) right after the last match of the regular expression `before` in
/// `text`; `none` when there is none.
double last_number_after(const std::string& text, const std::string& before, double none);
/// Writes bytes to a file (creating parent folders); throws on failure.
void write_file(const std::string& path, const std::string& content);
/// The message of the motionslam::Error that `f` throws, or "" when it throws none.
std::string error_of(const std::function<void()>& f);
/// True when the environment variable CI is "true" or "1" (CI systems set it; .ci/run does).
bool in_ci();
/// A PNG signature and IHDR chunk (CRC left 0) declaring a w x h image of `bits` per sample and
/// colour type `type` (0 grey, 2 RGB, ...), and nothing else: a decompression bomb's header.
std::vector<uint8_t> png_header_only(uint32_t w, uint32_t h, uint8_t bits, uint8_t type);
/// A few bytes of JPEG: SOI, a baseline frame header (SOF0) declaring w x h with `components`
/// (1 or 3), EOI.
std::vector<uint8_t> jpeg_header_only(int w, int h, int components);

}  // namespace motionslam::testing

/// Skips the test naming what is missing (`reason`, a string) -- except in CI (in_ci()), where a
/// test that cannot run fails instead: a CI run is never green with a test that did not run.
#define MOTIONSLAM_SKIP(reason)                                                                 \
  do {                                                                                          \
    if (::motionslam::testing::in_ci()) {                                                       \
      FAIL() << "CI=true: this test cannot run here and would have been skipped: " << (reason); \
    } else {                                                                                    \
      GTEST_SKIP() << (reason);                                                                 \
    }                                                                                           \
  } while (0)

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// MOTIONSLAM_SKIP (tests/support): with CI=true a test that cannot run fails, naming what was
// missing, instead of skipping; CI is read as "true" or "1" only.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "test_support.h"

namespace motionslam {
namespace {

void would_skip() {
  MOTIONSLAM_SKIP("unshare -n is not permitted here");
}

struct CiVariable {
  std::string before;
  bool had = false;
  CiVariable() {
    if (const char* v = std::getenv("CI")) had = true, before = v;
  }
  ~CiVariable() {
    if (had)
      setenv("CI", before.c_str(), 1);
    else
      unsetenv("CI");
  }
};

TEST(CiSkip, FailsInsteadOfSkippingInCi) {
  CiVariable keep;
  for (const char* v : {"true", "1"}) {
    setenv("CI", v, 1);
    EXPECT_TRUE(testing::in_ci());
    EXPECT_FATAL_FAILURE(would_skip(),
                         "CI=true: this test cannot run here and would have been skipped: "
                         "unshare -n is not permitted here");
  }
  for (const char* v : {"false", "0", ""}) {
    setenv("CI", v, 1);
    EXPECT_FALSE(testing::in_ci()) << v;
  }
  unsetenv("CI");
  EXPECT_FALSE(testing::in_ci());
}

}  // namespace
}  // namespace motionslam

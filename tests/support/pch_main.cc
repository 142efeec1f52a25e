// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The translation unit of the tests' precompiled-header owner (tests/CMakeLists.txt); gtest_main
// gives it a main with no tests. Never registered with ctest.

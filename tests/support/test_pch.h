// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Precompiled for every test (tests/CMakeLists.txt, MOTIONSLAM_TEST_PCH): the heavy headers most
// tests include. Only third-party and standard headers, so that no test sees project code it
// did not include itself.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

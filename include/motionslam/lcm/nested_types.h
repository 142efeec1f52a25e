// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The generated message types with nested structs (planes_t, mobile_objects_t): lcm-gen 1.3.1
/// compares a function pointer with void* in their hash code, which -Wpedantic reports; the
/// warning is silenced here, around these includes only.

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#endif
#include "motionslam_lcm/mobile_objects_t.hpp"
#include "motionslam_lcm/planes_t.hpp"
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

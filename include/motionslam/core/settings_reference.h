// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The settings reference, made from the schema (settings_schema()): `rgbd_slam --print-settings`
/// prints it and docs/settings.md is its output (a ctest checks that they agree).

#include <string>

namespace motionslam {

/// Every key of the schema as Markdown: one table per section (in the schema's order) with the
/// key, its type, default, range or choices, the ORB-SLAM2 (or ORB-SLAM3) key it is, if any, and
/// its one-line meaning with units.
std::string settings_reference_markdown();

}  // namespace motionslam

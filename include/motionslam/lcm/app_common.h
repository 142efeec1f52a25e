// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Command-line pieces every LCM program shares: --lcm-url, --settings FILE, --set KEY=VALUE,
/// --stats-interval S.

#include <string>

namespace motionslam {
class ArgParser;
class Settings;

namespace lcmio {

/// Declares --lcm-url, --settings, --set and --stats-interval.
void add_common_options(ArgParser& args);
/// Defaults, then --settings FILE, then each --set (errors name the file or the assignment).
Settings load_settings(const ArgParser& args);
/// --lcm-url if given, else the settings' Lcm.Url.
std::string lcm_url(const ArgParser& args, const Settings& s);

}  // namespace lcmio
}  // namespace motionslam

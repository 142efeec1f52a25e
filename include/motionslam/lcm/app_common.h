// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Command-line pieces every LCM program shares: --lcm-url, --settings FILE, --set KEY=VALUE,
/// --stats-interval S.

#include <string>

#include "motionslam/core/settings.h"

namespace motionslam {
class ArgParser;

namespace lcmio {

/// Declares --lcm-url, --settings, --set and --stats-interval.
void add_common_options(ArgParser& args);
/// Defaults, then --settings FILE, then each --set (errors name the file or the assignment).
Settings load_settings(const ArgParser& args);
/// --lcm-url if given, else the settings' Lcm.Url.
std::string lcm_url(const ArgParser& args, const Settings& s);

/// What every LCM program reads once its arguments are parsed.
struct CommonArgs {
  double duration_s = 0;        ///< --duration (declared by the program: its clock differs), s
  double stats_interval_s = 0;  ///< --stats-interval, s (0: counters at exit only)
  Settings settings;            ///< load_settings()
  std::string url;              ///< lcm_url()
};
/// --duration, --stats-interval, the settings and the URL, in that order (errors name the option,
/// file or key).
CommonArgs read_common(const ArgParser& args);

}  // namespace lcmio
}  // namespace motionslam

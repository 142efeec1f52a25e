// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/app_common.h"

#include <cstdio>

#include "motionslam/core/cli.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/settings_check.h"
#include "motionslam/lcm/node.h"

namespace motionslam::lcmio {

void add_common_options(ArgParser& args) {
  args.option(
      "lcm-url", "URL",
      "LCM provider (default: Lcm.Url of the settings, else " + std::string(kDefaultLcmUrl) + ")");
  args.option("settings", "FILE", "settings file (YAML, OpenCV FileStorage form)");
  args.repeated("set", "KEY=VALUE", "override one settings key");
  args.option("stats-interval", "S", "print the message counters every S seconds (0: at exit)",
              "0");
}

Settings load_settings(const ArgParser& args) {
  Settings s = args.has("settings") ? Settings::load(args.get("settings")) : Settings();
  for (const auto& kv : args.get_all("set")) s.set_assignment(kv);
  for (const std::string& w : settings_warnings(s))
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  return s;
}

std::string lcm_url(const ArgParser& args, const Settings& s) {
  if (args.has("lcm-url")) {
    const std::string u = args.get("lcm-url");
    if (u.empty()) throw UsageError("--lcm-url: empty URL");
    return u;
  }
  return s.get_string("Lcm.Url");
}

CommonArgs read_common(const ArgParser& args) {
  CommonArgs c;
  c.duration_s = args.get_double("duration", 0, 1e9);
  c.stats_interval_s = args.get_double("stats-interval", 0, 1e9);
  c.settings = load_settings(args);
  c.url = lcm_url(args, c.settings);
  return c;
}

}  // namespace motionslam::lcmio

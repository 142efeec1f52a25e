// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// mbot_follower: the MBot follow controller over LCM (Idle / Explore / Follow, PD loops, watchdog).
#include <cstdio>

#include "motionslam/core/cli.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/app_common.h"
#include "motionslam/lcm/follower_node.h"

using namespace motionslam;

int main(int argc, char** argv) {
  return run_main(
      "mbot_follower",
      [&]() {
        ArgParser args("mbot_follower", "[options]",
                       "Follow controller of an MBot (Algorithm 2 of the second source report).\n"
                       "In: FOLLOW_TARGET, MBOT_ENCODERS (or ODOMETRY, Control.OdometrySource).\n"
                       "Out: MBOT_MOTOR_COMMAND at Control.RateHz. Stationary until the first\n"
                       "FOLLOW_TARGET; the motors stop when the inputs are older than\n"
                       "Control.WatchdogS. Keys: Control.*, MBot.WheelBaseM/WheelRadiusM/\n"
                       "EncoderTicksPerRev (--set KEY=VALUE; see docs of settings_schema).");
        lcmio::add_common_options(args);
        args.option("duration", "S", "stop after S seconds (0: run until SIGINT/SIGTERM)", "0");
        if (!args.parse(argc, argv)) return 0;
        const lcmio::CommonArgs c = lcmio::read_common(args);
        const auto opt = lcmio::FollowerNodeOptions::from_settings(c.settings);

        lcmio::install_stop_signals();
        lcmio::FollowerNode node(lcmio::connect(c.url), opt);
        const auto report = [&] {
          const auto& st = node.controller().status();
          std::printf("mbot_follower: %s%s, v %.3f m/s, w %.3f rad/s, watchdog trips %llu; %s\n",
                      control::to_string(st.state), st.watchdog_stopped ? " (watchdog stop)" : "",
                      st.command.v, st.command.w,
                      static_cast<unsigned long long>(node.watchdog_trips()),
                      node.stats_line().c_str());
          std::fflush(stdout);
        };
        node.set_report(c.stats_interval_s, report);
        node.on_watchdog_trip([&](int64_t t) {
          std::printf(
              "mbot_follower: watchdog stop at %lld (trip %llu): inputs older than %.2f s\n",
              static_cast<long long>(t), static_cast<unsigned long long>(node.watchdog_trips()),
              opt.controller.watchdog_s);
          std::fflush(stdout);
        });
        std::printf("mbot_follower: %s, %.0f Hz, watchdog %.2f s, follow distance %.2f m\n",
                    c.url.c_str(), opt.controller.rate_hz, opt.controller.watchdog_s,
                    opt.controller.follow_distance_m);
        std::fflush(stdout);
        node.run(lcmio::stop_requested(), c.duration_s);
        report();
        return 0;
      },
      2);
}

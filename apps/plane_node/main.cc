// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// plane_node: planes of the map over LCM (SLAM_MAP_POINTS in, SLAM_PLANES out, newest only).
#include <cstdio>

#include "motionslam/core/cli.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/app_common.h"
#include "motionslam/lcm/plane_node.h"

using namespace motionslam;

int main(int argc, char** argv) {
  return run_main(
      "plane_node",
      [&]() {
        ArgParser args(
            "plane_node", "[options]",
            "Segments the planes of SLAM_MAP_POINTS requests (Planes.* keys) and answers\n"
            "SLAM_PLANES with the request's seq. Only the newest request is kept: one that a\n"
            "newer request replaced before it was segmented is dropped (counted), so a burst\n"
            "of any size costs one segmentation and bounded memory.");
        lcmio::add_common_options(args);
        args.option("duration", "S", "stop after S seconds (0: run until SIGINT/SIGTERM)", "0");
        if (!args.parse(argc, argv)) return 0;
        const lcmio::CommonArgs c = lcmio::read_common(args);
        const auto opt = lcmio::PlaneNodeOptions::from_settings(c.settings);

        lcmio::install_stop_signals();
        lcmio::PlaneNode node(lcmio::connect(c.url), opt);
        const auto report = [&] {
          std::printf("plane_node: %s\n", node.summary().c_str());
          std::fflush(stdout);
        };
        node.set_report(c.stats_interval_s, report);
        std::printf("plane_node: %s, up to %d planes, distance threshold %.3f m\n", c.url.c_str(),
                    opt.planes.max_planes, opt.planes.distance_threshold_m);
        std::fflush(stdout);
        node.run(lcmio::stop_requested(), c.duration_s);
        report();
        return 0;
      },
      2);
}

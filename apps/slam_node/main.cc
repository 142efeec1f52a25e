// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// slam_node: SLAM over LCM (RGBD_FRAME in; SLAM_POSE, FOLLOW_TARGET, SLAM_MAP_POINTS out).
#include <cstdio>

#include "motionslam/core/cli.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/app_common.h"
#include "motionslam/lcm/slam_node.h"

using namespace motionslam;

int main(int argc, char** argv) {
  return run_main(
      "slam_node",
      [&]() {
        ArgParser args(
            "slam_node", "[options]",
            "Runs SLAM on RGBD_FRAME on its own thread; when it falls behind it takes the\n"
            "newest frame and counts the dropped ones. Out: SLAM_POSE for every processed\n"
            "frame; MOBILE_OBJECTS (MobileObjects.*); FOLLOW_TARGET (robot frame; the same\n"
            "object while it is reported, else the one with the most points; obstacle_ahead\n"
            "from the latest SLAM_PLANES answer, Planes.Obstacle.*);\n"
            "SLAM_MAP_POINTS after keyframes, one request outstanding at a time\n"
            "(Lcm.Slam.*). The camera intrinsics come with the frames; --settings gives the\n"
            "rest (ORB, tracking, mapping; Camera.bf for the baseline).");
        lcmio::add_common_options(args);
        args.option("duration", "S", "stop after S seconds (0: run until SIGINT/SIGTERM)", "0");
        if (!args.parse(argc, argv)) return 0;
        const lcmio::CommonArgs c = lcmio::read_common(args);
        const auto opt = lcmio::SlamNodeOptions::from_settings(c.settings);

        lcmio::install_stop_signals();
        lcmio::SlamNode node(lcmio::connect(c.url), opt, lcmio::make_system_backend(c.settings));
        node.set_mobile_object_hook(lcmio::make_system_mobile_hook(opt.target_min_speed_mps));
        const auto report = [&] {
          std::printf("slam_node: %s\n", node.summary().c_str());
          std::fflush(stdout);
        };
        node.set_report(c.stats_interval_s, report);
        std::printf("slam_node: %s, map request timeout %.2f s, camera height %.2f m\n",
                    c.url.c_str(), opt.map_request_timeout_s, opt.camera_height_m);
        std::fflush(stdout);
        node.run(lcmio::stop_requested(), c.duration_s);
        report();
        return 0;
      },
      2);
}

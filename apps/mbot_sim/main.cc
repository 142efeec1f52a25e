// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// mbot_sim: a simulated MBot over LCM (differential drive, encoders, walls, a walking target).
#include <cstdio>
#include <memory>

#include "motionslam/core/cli.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/app_common.h"
#include "motionslam/lcm/camera_perception.h"
#include "motionslam/lcm/mbot_sim_node.h"

using namespace motionslam;

int main(int argc, char** argv) {
  return run_main(
      "mbot_sim",
      [&]() {
        ArgParser args(
            "mbot_sim", "[options]",
            "A simulated MBot in a walled room with a target walking a path (MBot.* keys).\n"
            "In: MBOT_MOTOR_COMMAND. Out: ODOMETRY, MBOT_ENCODERS and, with --perception\n"
            "oracle, FOLLOW_TARGET from the world; with --perception camera, RGBD_FRAME\n"
            "rendered from the robot's camera. Prints a summary (wall contacts, clearance,\n"
            "target distance) at exit.");
        lcmio::add_common_options(args);
        args.option("perception", "oracle|camera|none", "what the robot perceives", "oracle");
        args.option("duration", "S", "stop after S simulated seconds (0: run until SIGINT/SIGTERM)",
                    "0");
        args.option("speed", "X", "simulated seconds per real second", "1");
        args.option("camera-height", "M", "camera mode: camera height above the floor (m)", "0.2");
        args.flag("raw", "camera mode: raw BGR8 colour and u16 depth instead of JPEG / PNG-16");
        if (!args.parse(argc, argv)) return 0;
        const lcmio::CommonArgs c = lcmio::read_common(args);
        auto opt = lcmio::MbotSimNodeOptions::from_settings(c.settings);
        opt.perception = lcmio::parse_perception_mode(
            args.get_choice("perception", {"oracle", "camera", "none"}));
        opt.speed = args.get_double("speed", 1e-3, 1000);
        const double camera_height = args.get_double("camera-height", 0.02, 2.5);

        lcmio::install_stop_signals();
        lcmio::MbotSimNode node(lcmio::connect(c.url), opt);
        std::unique_ptr<lcmio::CameraPerception> camera;
        if (opt.perception == lcmio::PerceptionMode::Camera) {
          lcmio::CameraPerceptionOptions co;
          co.height_m = camera_height;
          co.compress = !args.has("raw");
          co.seed = opt.sim.seed;
          camera = std::make_unique<lcmio::CameraPerception>(opt.sim, co);
          node.set_perception_hook(camera->hook());
        }
        const auto report = [&] {
          std::printf("mbot_sim: %s; %s\n", node.summary().c_str(), node.stats_line().c_str());
          std::fflush(stdout);
        };
        node.set_report(c.stats_interval_s, report);
        std::printf("mbot_sim: %s, perception %s, room %.1f x %.1f m, speed x%g\n", c.url.c_str(),
                    args.get("perception").c_str(), opt.sim.room_x_m, opt.sim.room_y_m, opt.speed);
        std::fflush(stdout);
        node.run(lcmio::stop_requested(), c.duration_s);
        report();
        return 0;
      },
      2);
}

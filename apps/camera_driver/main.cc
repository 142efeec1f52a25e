// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// camera_driver: RGB-D frames on RGBD_FRAME, from a TUM-layout sequence or a live OpenNI2 camera.
#include <cstdio>
#include <memory>

#include "motionslam/core/camera.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/settings.h"
#include "motionslam/lcm/app_common.h"
#include "motionslam/lcm/camera_driver_node.h"

using namespace motionslam;

int main(int argc, char** argv) {
  return run_main(
      "camera_driver",
      [&]() {
        ArgParser args(
            "camera_driver", "[options] (SEQUENCE_DIR | --device)",
            "Publishes RGB-D frames on RGBD_FRAME (JPEG colour and PNG-16 depth unless --raw).\n"
            "From a TUM-layout folder (rgb.txt/depth.txt or associations.txt; Camera.* and\n"
            "DepthMapFactor from --settings, e.g. the settings.yaml of make_sequence), paced\n"
            "by its timestamps; or from the first OpenNI2 camera with --device. A depth image\n"
            "equal to the previous one (content hash, timestamp, device frame number) is\n"
            "flagged repeated, one lagging the colour by more than Lcm.Camera.MaxDepthLagS\n"
            "stale; both are counted and, with --drop-repeated, not published.");
        lcmio::add_common_options(args);
        args.positionals(1);
        args.flag("device", "live OpenNI2 RGB-D camera instead of a sequence");
        args.option("rate", "X", "replay speed factor of a sequence (2: twice as fast)", "1");
        args.flag("loop", "start the sequence over at its end (until SIGINT/SIGTERM)");
        args.flag("preload",
                  "read and decode the whole sequence before publishing (at most 4 GiB of\n"
                  "images), so that replaying costs per frame only what a live camera does");
        args.flag("raw", "raw BGR8 colour and u16 depth (Lcm.Camera.Compress=0)");
        args.flag("raw-depth", "JPEG colour but raw u16 depth (Lcm.Camera.RawDepth=1)");
        args.flag("reencode-depth",
                  "encode a sequence's depth again (PNG SUB filter, quicker to decode) instead\n"
                  "of sending its PNG files as they are");
        args.flag("drop-repeated", "do not publish frames with repeated or stale depth");
        args.option("max-frames", "N", "stop after publishing N frames (0: no limit)", "0");
        args.flag("sequence-stamps",
                  "stamp frames with the sequence's own timestamps, not the wall clock at\n"
                  "publishing (a replay at any --rate keeps the recording's times and speeds)");
        args.option("duration", "S", "stop after S seconds (0: no limit)", "0");
        if (!args.parse(argc, argv)) return 0;
        const bool device = args.has("device");
        if (device == !args.positional().empty())
          throw UsageError("give either a sequence folder or --device");
        const lcmio::CommonArgs c = lcmio::read_common(args);
        auto opt = lcmio::CameraDriverOptions::from_settings(c.settings);
        opt.rate = args.get_double("rate", 1e-3, 1000);
        opt.max_frames = args.get_int("max-frames", 0, 1LL << 40);
        if (args.has("raw")) opt.encoding.compress = false;
        if (args.has("raw-depth")) opt.encoding.raw_depth = true;
        if (args.has("drop-repeated")) opt.drop_suspect_depth = true;
        if (args.has("reencode-depth")) opt.encoding.pass_depth_png = false;
        opt.source_stamps = args.has("sequence-stamps");

        std::unique_ptr<lcmio::FrameSource> source;
        if (device) {
          if (args.has("loop") || args.has("rate") || args.has("preload") ||
              args.has("sequence-stamps"))
            throw UsageError(
                "--loop, --rate, --preload and --sequence-stamps apply to a sequence, not to "
                "--device");
          source = lcmio::open_openni2_source();
        } else if (args.has("preload")) {
          source = lcmio::preload_source(
              lcmio::open_tum_source(args.positional()[0], PinholeRgbd::from_settings(c.settings),
                                     false),
              args.has("loop"), size_t(4) << 30);
        } else {
          source = lcmio::open_tum_source(args.positional()[0],
                                          PinholeRgbd::from_settings(c.settings), args.has("loop"));
        }
        lcmio::install_stop_signals();
        lcmio::CameraDriverNode node(lcmio::connect(c.url), opt, std::move(source));
        const auto report = [&] {
          std::printf("camera_driver: %s\n", node.summary().c_str());
          std::fflush(stdout);
        };
        node.set_progress(c.stats_interval_s, report);
        std::printf("camera_driver: %s, %s, %s, rate x%g\n", c.url.c_str(),
                    node.source().describe().c_str(), opt.encoding.compress ? "JPEG/PNG-16" : "raw",
                    opt.rate);
        std::fflush(stdout);
        node.run(lcmio::stop_requested(), c.duration_s);
        report();
        return 0;
      },
      2);
}

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// viewer: the browser viewer outside rgbd_slam: a robot run live over LCM, a recorded run's
// viewer/ folder, or a generated map of a given size (to measure the page on large maps).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/lcm/node.h"
#include "motionslam/lcm/viewer_node.h"
#include "motionslam/viewer/scene.h"
#include "motionslam/viewer/server.h"

using namespace motionslam;
namespace fs = std::filesystem;

namespace {

// A room of `n_points` points on its walls and floor, seen by `n_keyframes` keyframes on a
// loop through it (the map's frame: y down, as a camera's).
void fill_synthetic(viewer::Scene& scene, size_t n_points, size_t n_keyframes) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  viewer::MapView m;
  for (size_t i = 0; i < n_points; ++i) {
    Eigen::Vector3f p(4 * u(rng), 1.2f * u(rng), 3 + 4 * u(rng));
    const int face = static_cast<int>(i % 5);
    if (face == 0) p.y() = 1.2f;  // floor
    if (face == 1) p.x() = -4;
    if (face == 2) p.x() = 4;
    if (face == 3) p.z() = -1;
    if (face == 4) p.z() = 7;
    m.point_ids.push_back(i + 1);
    m.point_xyz.push_back(p);
    const uint8_t g = static_cast<uint8_t>(90 + 40 * face);
    m.point_rgb.emplace_back(g, static_cast<uint8_t>(255 - g), 128);
  }
  std::vector<Eigen::Vector3f> traj;
  for (size_t k = 0; k < n_keyframes; ++k) {
    const double a = 2 * M_PI * k / std::max<size_t>(n_keyframes, 1);
    SE3 T(Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).toRotationMatrix(),
          Eigen::Vector3d(2.5 * std::sin(a), 0, 3 - 2.5 * std::cos(a)));
    m.keyframe_ids.push_back(k + 1);
    m.keyframe_T_wc.push_back(T);
    traj.push_back(T.translation().cast<float>());
  }
  scene.set_map(m);
  scene.set_trajectory(traj);
  viewer::FrameView f;
  f.index = n_keyframes ? n_keyframes - 1 : 0;
  f.has_pose = n_keyframes > 0;
  if (n_keyframes) f.T_wc = m.keyframe_T_wc.back();
  f.status_json =
      cat("{\"state\": \"synthetic\", \"frame\": ", f.index, ", \"frames\": ", n_keyframes,
          ", \"keyframes\": ", n_keyframes, ", \"points\": ", n_points, ", \"final\": true}");
  scene.set_frame(f);
}

}  // namespace

int main(int argc, char** argv) {
  return run_main("viewer", [&]() {
    ArgParser args("viewer", "(--lcm | --replay DIR | --synthetic-map POINTS) [options]",
                   "The motionslam browser viewer. --lcm shows a robot run live from its LCM\n"
                   "channels (SLAM_POSE, SLAM_MAP_POINTS, SLAM_PLANES, MOBILE_OBJECTS,\n"
                   "FOLLOW_TARGET, ODOMETRY). --replay serves a run's viewer/ folder (written\n"
                   "by every rgbd_slam run; it also opens straight from the file system).\n"
                   "--synthetic-map serves a generated map of POINTS points and --keyframes\n"
                   "keyframes, to measure the page on large maps. A run of rgbd_slam:\n"
                   "rgbd_slam --viewer PORT.");
    args.flag("lcm", "live from the LCM channels of a robot run");
    args.option("lcm-url", "URL", "with --lcm: the LCM provider", lcmio::kDefaultLcmUrl);
    args.option("duration", "S", "stop after S seconds (0: until Ctrl-C)", "0");
    args.option("replay", "DIR", "a recorded run's viewer folder (OUT/viewer of rgbd_slam)");
    args.option("synthetic-map", "POINTS", "serve a generated map of POINTS points");
    args.option("keyframes", "N", "with --synthetic-map: keyframes", "1000");
    args.option("port", "PORT", "TCP port (0: any free port; the URL is printed)", "7670");
    args.option("bind", "ADDRESS", "address to listen on", "127.0.0.1");
    if (!args.parse(argc, argv)) return 0;
    if (args.has("lcm") + args.has("replay") + args.has("synthetic-map") != 1)
      throw UsageError("give exactly one of --lcm, --replay DIR and --synthetic-map POINTS");
    const double duration_s = args.get_double("duration", 0, 1e9);
    viewer::Scene scene;
    viewer::ServerOptions so;
    so.bind = args.get("bind");
    so.port = static_cast<int>(args.get_int("port", 0, 65535));
    if (args.has("replay")) {
      so.document_root = args.get("replay");
      std::error_code ec;
      if (!fs::is_regular_file(fs::path(so.document_root) / "stream.js", ec))
        throw Error(cat(so.document_root, ": no stream.js (not a recorded viewer folder)"));
    } else if (args.has("synthetic-map")) {
      so.document_root = viewer::default_page_dir();
      fill_synthetic(scene, static_cast<size_t>(args.get_int("synthetic-map", 0, 100000000)),
                     static_cast<size_t>(args.get_int("keyframes", 0, 1000000)));
    }
    if (args.has("lcm")) so.document_root = viewer::default_page_dir();
    viewer::Server server(scene, so);
    server.notify();
    std::printf("viewer: %s\n", server.url().c_str());
    std::fflush(stdout);
    if (args.has("lcm")) {
      lcmio::install_stop_signals();
      lcmio::ViewerNode node(lcmio::connect(args.get("lcm-url")), scene,
                             [&server] { server.notify(); });
      node.run(lcmio::stop_requested(), 5, duration_s);
      std::printf("viewer: %s\n", node.summary().c_str());
      return 0;
    }
    wait_for_interrupt(duration_s);
    return 0;
  });
}

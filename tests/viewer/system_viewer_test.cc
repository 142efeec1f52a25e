// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// SystemViewer on a threaded System (mapping, planes and the viewer on their own threads, a
// browser stand-in connected over a real WebSocket): the final scene holds exactly the run's
// keyframes and map points, the replay folder is complete, frames are never waited for, and
// results are the same with the viewer as without (deterministic mode). Runs under TSan.
#include "motionslam/viewer/viewer.h"

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "motionslam/io/trajectory.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"
#include "test_support.h"

namespace motionslam {
namespace viewer {
namespace {

namespace fs = std::filesystem;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

std::vector<RgbdImage> render(const std::string& scenario, int frames) {
  sim::World world(sim::load_scenario(sim::resolve_scenario_path(scenario),
                                      {"frames=" + std::to_string(frames)}));
  sim::Renderer renderer(world);
  std::vector<RgbdImage> out;
  for (int i = 0; i < frames; ++i) {
    const double t = world.frame_time(i);
    out.push_back(
        renderer.render(world, t, world.camera_pose(t), static_cast<uint64_t>(i)).to_rgbd(t));
  }
  return out;
}

Settings settings(bool deterministic) {
  Settings s = Settings::load(testing::source_dir() + "/config/synthetic.yaml");
  s.set("System.Deterministic", deterministic ? "1" : "0");
  return s;
}

uint32_t u32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

// Reads updates until stopped, counting them (a browser that keeps up).
struct Browser {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  std::atomic<int> updates{0};
  std::thread reader;
  explicit Browser(int port) {
    beast::get_lowest_layer(ws).connect(
        tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
    ws.handshake("127.0.0.1", "/ws");
    reader = std::thread([this] {
      beast::flat_buffer b;
      beast::error_code ec;
      while (!ec) {
        ws.read(b, ec);
        if (!ec) ++updates;
        b.consume(b.size());
      }
    });
  }
  ~Browser() {
    beast::error_code ec;
    beast::get_lowest_layer(ws).socket().shutdown(tcp::socket::shutdown_both, ec);
    reader.join();
  }
};

TEST(SystemViewer, ThreadedRunEndsWithTheRunsMapAndACompleteReplay) {
  const std::vector<RgbdImage> frames = render("walking_xyz", 60);
  const std::string dir = testing::scratch_dir("system_viewer") + "/viewer";
  System slam(settings(false));
  ViewerOptions vo;
  vo.port = 0;
  vo.record_dir = dir;
  vo.map_interval_s = 0.01;  // snapshot often: more chances for a race to show
  SystemViewer view(slam, vo, frames.size());
  const int port = std::stoi(view.url().substr(view.url().rfind(':') + 1));
  Browser browser(port);
  for (size_t i = 0; i < frames.size(); ++i) {
    const TrackResult r = slam.track(frames[i]);
    view.frame(i, frames[i], r);
  }
  slam.shutdown();
  view.finish();
  const ViewerStats st = view.stats();
  EXPECT_EQ(st.frames_offered, frames.size());
  // Every frame was built or replaced by a newer one; the final state may build the last again.
  EXPECT_GE(st.frames_built + st.frames_replaced, frames.size());
  EXPECT_LE(st.frames_built + st.frames_replaced, frames.size() + 1);
  EXPECT_GT(st.map_snapshots, 0u);
  EXPECT_LT(st.offer_ms.median(), 5.0) << "frame() only copies";
  // The final scene is the final map.
  uint64_t since = 0;
  std::map<SectionType, std::string> secs;
  for (auto& [t, p] : decode_sections(view.scene().encode_since(since))) secs[t] = p;
  EXPECT_EQ(u32(secs.at(SectionType::KeyframesUpsert), 0), slam.keyframe_trajectory().size());
  EXPECT_EQ(u32(secs.at(SectionType::PointsUpsert), 0), slam.map_points().size());
  EXPECT_NE(secs.at(SectionType::Status).find("\"final\": true"), std::string::npos);
  // The replay folder: complete, no temporary folder left.
  for (const char* f : {"index.html", "viewer.js", "viewer.css", "stream.js", "three/three.min.js",
                        "three/OrbitControls.js"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / f)) << f;
  EXPECT_FALSE(fs::exists(dir + ".tmp"));
  std::ifstream js(fs::path(dir) / "stream.js");
  size_t lines = 0;
  for (std::string line; std::getline(js, line);) lines += line.size() > 2 && line[0] == '"';
  EXPECT_EQ(lines, st.recorded_updates);
  for (int i = 0; i < 100 && browser.updates == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GT(browser.updates.load(), 0);
}

TEST(SystemViewer, DeterministicTrajectoryIsTheSameWithTheViewer) {
  const std::vector<RgbdImage> frames = render("walking_xyz", 40);
  auto run = [&](bool with_viewer) {
    System slam(settings(true));
    std::unique_ptr<SystemViewer> view;
    if (with_viewer) {
      ViewerOptions vo;
      vo.port = 0;
      vo.map_interval_s = 0.01;
      view = std::make_unique<SystemViewer>(slam, vo, frames.size());
    }
    for (size_t i = 0; i < frames.size(); ++i) {
      const TrackResult r = slam.track(frames[i]);
      if (view) view->frame(i, frames[i], r);
    }
    slam.shutdown();
    if (view) view->finish();
    std::string text;
    const Trajectory t = slam.camera_trajectory();
    for (size_t i = 0; i < t.size(); ++i) text += format_tum_pose(t.stamps[i], t.poses[i]) + "\n";
    return text;
  };
  const std::string without = run(false), with = run(true);
  ASSERT_FALSE(without.empty());
  EXPECT_EQ(with, without);
}

}  // namespace
}  // namespace viewer
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Rendering speed of the synthetic worlds: time per 640x480 frame and frames/s, for the render
// alone (rasterise + shade + depth model) and with the PNG encoding a sequence writes, and their
// ratio measured in the same run. Run: build/bench/sim_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/timing.h"
#include "motionslam/sim/perception_sim.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"

namespace {
using namespace motionslam;

std::string scenario_path(const std::string& name) {
  const char* env = std::getenv("MOTIONSLAM_SOURCE_DIR");
  const std::string root = env && *env ? env : MOTIONSLAM_SOURCE_DIR;
  return root + "/config/scenarios/" + name + ".yaml";
}

const sim::World& world_of(const std::string& name) {
  static std::vector<std::pair<std::string, std::unique_ptr<sim::World>>> cache;
  for (const auto& [n, w] : cache)
    if (n == name) return *w;
  cache.emplace_back(name, std::make_unique<sim::World>(sim::load_scenario(scenario_path(name))));
  return *cache.back().second;
}

// Render alone (the Time column is the time per frame): frames of the scenario's own camera
// path, cycling through its first 90 frames.
void BM_Render(benchmark::State& state, const std::string& name) {
  const sim::World& world = world_of(name);
  sim::Renderer renderer(world);
  sim::RenderedFrame frame;
  int i = 0;
  for (auto _ : state) {
    const double t = world.frame_time(i % 90);
    renderer.render(world, t, world.camera_pose(t), static_cast<uint64_t>(i), frame);
    benchmark::DoNotOptimize(frame.color.data);
    ++i;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Render plus what a sequence frame costs besides: boxes, simulated perception and the PNG
// encoding of colour, depth, mask and segmentation (in memory; no disk), each timed, with the
// ratio of the extra work to the render measured in the same run.
void BM_RenderAndEncode(benchmark::State& state, const std::string& name) {
  const sim::World& world = world_of(name);
  sim::Renderer renderer(world);
  const sim::PerceptionSimulator perception(world);
  sim::RenderedFrame frame;
  std::vector<uchar> buf;
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, world.scenario().png_compression,
                                cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE};
  double render_ms = 0, rest_ms = 0;
  int i = 0;
  for (auto _ : state) {
    const double t = world.frame_time(i % 90);
    Stopwatch sw;
    renderer.render(world, t, world.camera_pose(t), static_cast<uint64_t>(i), frame);
    render_ms += sw.elapsed_ms();
    sw.restart();
    const auto boxes = sim::instance_boxes(frame.instances);
    const auto dets =
        perception.detect(boxes, frame.color.cols, frame.color.rows, static_cast<uint64_t>(i));
    const cv::Mat seg = perception.segment(frame.instances, boxes, static_cast<uint64_t>(i));
    for (const cv::Mat* m :
         std::initializer_list<const cv::Mat*>{&frame.color, &frame.depth, &frame.instances, &seg})
      cv::imencode(".png", *m, buf, png);
    rest_ms += sw.elapsed_ms();
    benchmark::DoNotOptimize(buf.data());
    benchmark::DoNotOptimize(dets.data());
    ++i;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["render_ms"] = render_ms / n;
  state.counters["perception_png_ms"] = rest_ms / n;
  state.counters["png_over_render"] = rest_ms / render_ms;
  state.counters["frames_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}

// World construction (textures): once per sequence.
void BM_BuildWorld(benchmark::State& state, const std::string& name) {
  const sim::Scenario s = sim::load_scenario(scenario_path(name));
  for (auto _ : state) {
    sim::World w(s);
    benchmark::DoNotOptimize(&w);
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_Render, static_room, std::string("static_room"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Render, walking_xyz, std::string("walking_xyz"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Render, walking_static, std::string("walking_static"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Render, robot_follow, std::string("robot_follow"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderAndEncode, walking_xyz, std::string("walking_xyz"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildWorld, walking_xyz, std::string("walking_xyz"))
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

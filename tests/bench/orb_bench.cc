// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// ORB extraction: motionslam's extractor against cv::ORB (same nFeatures, levels, scale factor)
// on real 7-Scenes frames. Compare the two in the same run; absolute times vary by machine.
#include <benchmark/benchmark.h>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/feature/orb_extractor.h"

namespace {

const cv::Mat& frame() {
  static const cv::Mat gray = [] {
    cv::Mat c = cv::imread(
        std::string(MOTIONSLAM_SHARED_DIR) + "/data/sevenscenes_redkitchen/rgb/1.000000.jpg",
        cv::IMREAD_GRAYSCALE);
    if (c.empty()) {  // no shared data: a synthetic texture
      c = cv::Mat(480, 640, CV_8U);
      cv::randu(c, 0, 255);
      cv::GaussianBlur(c, c, cv::Size(5, 5), 1.5);
    }
    return c;
  }();
  return gray;
}

void BM_MotionslamOrb(benchmark::State& state) {
  const motionslam::OrbExtractor orb;
  for (auto _ : state) benchmark::DoNotOptimize(orb.extract(frame()));
}
BENCHMARK(BM_MotionslamOrb)->Unit(benchmark::kMillisecond);

// Without the per-cell fallback (minThFAST = iniThFAST): what the fallback costs.
void BM_MotionslamOrbNoFallback(benchmark::State& state) {
  motionslam::OrbOptions o;
  o.min_th_fast = o.ini_th_fast;
  const motionslam::OrbExtractor orb(o);
  for (auto _ : state) benchmark::DoNotOptimize(orb.extract(frame()));
}
BENCHMARK(BM_MotionslamOrbNoFallback)->Unit(benchmark::kMillisecond);

void BM_OpenCvOrb(benchmark::State& state) {
  auto orb = cv::ORB::create(1000, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
  for (auto _ : state) {
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    orb->detectAndCompute(frame(), cv::noArray(), kps, desc);
    benchmark::DoNotOptimize(desc);
  }
}
BENCHMARK(BM_OpenCvOrb)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

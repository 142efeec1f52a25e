// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Wall-clock timing for logs and benchmarks (never for pass/fail in unit tests).

#include <chrono>
#include <string>
#include <vector>

namespace motionslam {

/// Measures elapsed steady-clock time since construction or the last restart().
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  /// Elapsed milliseconds.
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Samples of one timed quantity (ms) with order statistics.
class TimingStats {
 public:
  void add(double ms) { samples_.push_back(ms); }
  size_t count() const { return samples_.size(); }
  double total() const;
  double mean() const;
  double median() const { return percentile(50.0); }
  /// Linear-interpolated percentile, p in [0, 100]; 0 when empty.
  double percentile(double p) const;
  double max() const;
  const std::vector<double>& samples() const { return samples_; }

 private:
  std::vector<double> samples_;
};

/// {"count": N, "median": .., "mean": .., "p95": .., "max": ..} (ms; only the count when empty),
/// the form of timings.json's stages.
std::string to_json(const TimingStats& t);

}  // namespace motionslam

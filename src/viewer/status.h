// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// The viewer's status line (Status section, a JSON object) and the frame-rate meter behind it.
#include <chrono>
#include <deque>
#include <string>
#include <vector>

#include "motionslam/core/text.h"

namespace motionslam {
namespace viewer {

struct StatusLine {
  std::string state;
  size_t frame = 0, frames = 0;
  double fps = 0;
  int tracked = 0;
  size_t keyframes = 0, points = 0, loops = 0, objects = 0, replaced = 0;
  size_t object_ids = 0;  ///< distinct mobile-object ids reported so far (every frame counted)
  bool final = false;
  double timestamp = 0;
  std::vector<std::string> filters;  ///< FilterId names, by id

  std::string json() const {
    std::string names;
    for (const auto& f : filters) names += cat(names.empty() ? "" : ", ", "\"", f, "\"");
    return cat("{\"state\": \"", state, "\", \"frame\": ", frame, ", \"frames\": ", frames,
               ", \"fps\": ", fps, ", \"tracked\": ", tracked, ", \"keyframes\": ", keyframes,
               ", \"points\": ", points, ", \"loops\": ", loops, ", \"objects\": ", objects,
               ", \"object_ids\": ", object_ids, ", \"replaced\": ", replaced,
               ", \"final\": ", final ? "true" : "false",
               ", \"timestamp\": ", format_number(timestamp), ", \"filters\": [", names, "]}");
  }
};

/// Frames a second over the last two seconds of tick() calls.
class FpsMeter {
 public:
  void tick(std::chrono::steady_clock::time_point t) {
    ticks_.push_back(t);
    while (ticks_.size() > 2 && t - ticks_.front() > std::chrono::seconds(2)) ticks_.pop_front();
  }
  double fps() const {
    if (ticks_.size() < 2) return 0;
    const double s = std::chrono::duration<double>(ticks_.back() - ticks_.front()).count();
    return s > 0 ? (ticks_.size() - 1) / s : 0;
  }

 private:
  std::deque<std::chrono::steady_clock::time_point> ticks_;
};

}  // namespace viewer
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Threads that each repeat one step (a function that waits at most a short timeout for work,
/// e.g. a node's process_next(100)) until stopped: the decode and work threads of the LCM nodes.

#include <atomic>
#include <functional>
#include <thread>
#include <utility>
#include <vector>

namespace motionslam {

class PollingThreads {
 public:
  PollingThreads() = default;
  ~PollingThreads() { stop(); }
  PollingThreads(const PollingThreads&) = delete;
  PollingThreads& operator=(const PollingThreads&) = delete;

  /// Starts one thread per step, each calling its step until stop(); does nothing when they run
  /// already. A step must return within its own timeout when there is no work.
  void start(std::vector<std::function<void()>> steps) {
    if (running_.exchange(true)) return;
    stop_ = false;
    for (auto& step : steps)
      threads_.emplace_back([this, step = std::move(step)] {
        while (!stop_.load()) step();
      });
  }
  /// Raises the stop flag and joins every thread (each finishes its current step). Idempotent.
  void stop() {
    stop_ = true;
    for (auto& t : threads_) t.join();
    threads_.clear();
    running_ = false;
  }
  /// Stops the threads when it goes out of scope, however the scope ends (an exception too).
  class StopAtExit {
   public:
    explicit StopAtExit(PollingThreads& threads) : threads_(threads) {}
    ~StopAtExit() { threads_.stop(); }
    StopAtExit(const StopAtExit&) = delete;
    StopAtExit& operator=(const StopAtExit&) = delete;

   private:
    PollingThreads& threads_;
  };
  /// Between start() and stop(); safe to ask from the threads themselves.
  bool running() const { return running_.load(); }

 private:
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
};

}  // namespace motionslam

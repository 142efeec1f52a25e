// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Image files written by worker threads (internal to sim). Encoding PNGs costs several times
// more than rendering a frame, so the sequence writer hands each image to a small pool and goes
// on rendering. Every file is written atomically and its bytes depend only on its image, so the
// threads change the speed, never the output. The first error is kept and rethrown by the next
// submit() or by finish().

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

namespace motionslam::sim::detail {

class AsyncImageWriter {
 public:
  /// `threads` workers (at least 1); at most `max_queued` images wait at a time.
  explicit AsyncImageWriter(int threads, size_t max_queued = 16);
  /// Waits for the queued images; errors are dropped here (call finish() to see them).
  ~AsyncImageWriter();
  AsyncImageWriter(const AsyncImageWriter&) = delete;
  AsyncImageWriter& operator=(const AsyncImageWriter&) = delete;

  /// Queues `image` (shared, so the caller must not modify it afterwards: pass a fresh Mat or a
  /// clone) for writing to `path` with cv::imwrite `params`. Blocks while the queue is full.
  void submit(const std::string& path, cv::Mat image, const std::vector<int>& params);
  /// Waits until every queued image is written; rethrows the first error.
  void finish();

 private:
  struct Job {
    std::string path;
    cv::Mat image;
    std::vector<int> params;
  };
  void work();
  void rethrow_locked();

  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_, idle_;
  std::deque<Job> queue_;
  size_t max_queued_;
  int busy_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace motionslam::sim::detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "async_writer.h"

#include <algorithm>

#include "motionslam/core/atomic_file.h"

namespace motionslam::sim::detail {

AsyncImageWriter::AsyncImageWriter(int threads, size_t max_queued)
    : max_queued_(std::max<size_t>(1, max_queued)) {
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { work(); });
}

AsyncImageWriter::~AsyncImageWriter() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return (queue_.empty() && busy_ == 0) || error_; });
    stop_ = true;
    queue_.clear();
  }
  not_empty_.notify_all();
  for (auto& t : threads_) t.join();
}

void AsyncImageWriter::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void AsyncImageWriter::submit(const std::string& path, cv::Mat image,
                              const std::vector<int>& params) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [this] { return queue_.size() < max_queued_ || error_; });
    rethrow_locked();
    queue_.push_back({path, std::move(image), params});
  }
  not_empty_.notify_one();
}

void AsyncImageWriter::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return (queue_.empty() && busy_ == 0) || error_; });
  rethrow_locked();
}

void AsyncImageWriter::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      not_empty_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
    }
    not_full_.notify_one();
    std::exception_ptr err;
    try {
      write_image_atomically(job.path, job.image, job.params);
    } catch (...) {
      err = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
      if (err && !error_) error_ = err;
    }
    idle_.notify_all();
    if (err) not_full_.notify_all();
  }
}

}  // namespace motionslam::sim::detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A first-in first-out queue of work served by one named worker thread, or drained in order on
/// the caller's thread (deterministic runs): the loop that local mapping and loop closing share.

#include <pthread.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

namespace motionslam {

template <class T>
class WorkQueue {
 public:
  /// `process` handles one item, without the queue's lock. `on_take`, if set, runs under the
  /// lock as an item is taken (on the worker or in drain()), before `process`.
  explicit WorkQueue(std::function<void(T&)> process, std::function<void(T&)> on_take = {})
      : process_(std::move(process)), on_take_(std::move(on_take)) {}
  ~WorkQueue() { stop(); }
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  /// Appends an item and wakes the worker.
  void push(T item) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      queue_.push_back(std::move(item));
    }
    cv_.notify_one();
  }
  /// Nothing queued and no item being processed.
  bool idle() const {
    std::lock_guard<std::mutex> lk(mutex_);
    return queue_.empty() && !in_hand_;
  }
  /// Items queued (not counting one being processed).
  size_t size() const {
    std::lock_guard<std::mutex> lk(mutex_);
    return queue_.size();
  }
  bool running() const { return worker_.joinable(); }

  /// Starts the worker thread, named `name` in top, perf and gdb (at most 15 characters); does
  /// nothing when it runs already.
  void start(const std::string& name) {
    if (worker_.joinable()) return;
    stop_ = false;
    worker_ = std::thread([this, name] {
      pthread_setname_np(pthread_self(), name.c_str());
      run();
    });
  }
  /// The worker processes what is queued, then ends; returns when it has. Idempotent.
  void stop() {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
  }
  /// Processes every queued item in order on the calling thread (no worker running).
  void drain() {
    for (T item; take(item);) finish(item);
  }

 private:
  bool take(T& item) {
    std::lock_guard<std::mutex> lk(mutex_);
    if (queue_.empty()) return false;
    item = std::move(queue_.front());
    queue_.pop_front();
    in_hand_ = true;
    if (on_take_) on_take_(item);
    return true;
  }
  void finish(T& item) {
    process_(item);
    std::lock_guard<std::mutex> lk(mutex_);
    in_hand_ = false;
  }
  void run() {
    for (;;) {
      T item;
      {
        std::unique_lock<std::mutex> lk(mutex_);
        cv_.wait(lk, [&] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) {
          if (stop_) return;
          continue;
        }
        item = std::move(queue_.front());
        queue_.pop_front();
        in_hand_ = true;
        if (on_take_) on_take_(item);
      }
      finish(item);
    }
  }

  std::function<void(T&)> process_, on_take_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  bool in_hand_ = false;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace motionslam

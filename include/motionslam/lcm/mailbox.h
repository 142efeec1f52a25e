// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A one-slot, keep-only-the-newest mailbox between an LCM handler thread and a worker: the
/// handler never blocks and memory stays bounded under any burst; the worker gets the newest
/// item and the number of items it never saw.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

namespace motionslam::lcmio {

template <class T>
class LatestMailbox {
 public:
  /// Stores `v`, replacing an item not taken yet (counted in dropped()).
  void put(T v) {
    {
      std::lock_guard<std::mutex> lock(m_);
      if (slot_) ++dropped_;
      slot_ = std::move(v);
      ++put_;
    }
    cv_.notify_one();
  }
  /// The newest item, if any, emptying the slot.
  std::optional<T> take() {
    std::lock_guard<std::mutex> lock(m_);
    return take_locked();
  }
  /// Waits up to `timeout` for an item (or close()); the newest item, or nothing.
  template <class Rep, class Period>
  std::optional<T> wait_take(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait_for(lock, timeout, [&] { return slot_.has_value() || closed_; });
    return take_locked();
  }
  /// Wakes every waiter; later waits return at once.
  void close() {
    {
      std::lock_guard<std::mutex> lock(m_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(m_);
    return dropped_;
  }
  uint64_t put_count() const {
    std::lock_guard<std::mutex> lock(m_);
    return put_;
  }

 private:
  std::optional<T> take_locked() {
    std::optional<T> out = std::move(slot_);
    slot_.reset();
    return out;
  }
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::optional<T> slot_;
  uint64_t dropped_ = 0, put_ = 0;
  bool closed_ = false;
};

}  // namespace motionslam::lcmio

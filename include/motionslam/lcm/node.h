// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// What every LCM node shares: the connection, decoded subscriptions that count and skip
/// malformed or truncated messages (never crash), per-channel counters, a handle loop with a
/// fixed-rate tick and a stop flag (SIGINT/SIGTERM), and injectable clocks for tests.
/// Nodes are single-threaded: handlers and tick() run on the thread that calls handle()/run().
/// In-process tests share one `memq://` connection between nodes (memq delivers only within
/// one lcm::LCM instance).

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "motionslam/lcm/wire_check.h"

namespace motionslam::lcmio {

/// The default provider: multicast on the local host only (ttl=0), receive buffer raised for
/// image-sized messages.
inline constexpr const char* kDefaultLcmUrl =
    "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

/// Microseconds; the node's notion of "now".
using Clock = std::function<int64_t()>;
/// Monotonic clock (CLOCK_MONOTONIC, system-wide), microseconds: receive times, watchdogs.
int64_t steady_utime();
/// Wall clock, microseconds since the Unix epoch: the utime stamped into published messages.
int64_t wall_utime();

/// The process-wide stop flag, raised by SIGINT/SIGTERM after install_stop_signals().
std::atomic<bool>& stop_requested();
/// Installs SIGINT and SIGTERM handlers that raise stop_requested() (idempotent).
void install_stop_signals();

/// Opens an LCM connection; throws motionslam::Error naming the URL when it cannot.
std::shared_ptr<::lcm::LCM> connect(const std::string& url);

/// Counters of one subscribed channel.
struct ChannelStats {
  uint64_t received = 0;   ///< messages that arrived (good or not)
  uint64_t malformed = 0;  ///< refused: truncated, wrong type/fingerprint, trailing bytes,
                           ///< or content the handler rejected (e.g. non-finite numbers)
};

class Node {
 public:
  /// `clock`: receive times and ticks; `stamp`: utime of published messages.
  explicit Node(std::shared_ptr<::lcm::LCM> lcm, Clock clock = steady_utime,
                Clock stamp = wall_utime);
  virtual ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// Handles at most one message, waiting up to `timeout_ms` for it (0: only if one is
  /// pending). Returns 1 when one was dispatched, 0 on timeout, -1 on an LCM error.
  int handle(int timeout_ms);
  /// Handles messages until none is pending; returns how many.
  int drain();
  /// Calls tick() every 1/tick_hz seconds (on `clock`) and handles messages in between, until
  /// `stop` is raised or `duration_s` (> 0) has passed. After a stall the ticks resume at the
  /// rate instead of catching up in a burst.
  void run(const std::atomic<bool>& stop, double tick_hz, double duration_s = 0);
  /// Calls `fn` from run() every `interval_s` seconds on the clock (0: never); for logs.
  void set_report(double interval_s, std::function<void()> fn);
  /// The periodic work of the node (publishing at a fixed rate, stepping a simulation).
  virtual void tick(int64_t now_utime);

  /// Counters per subscribed channel.
  const std::map<std::string, ChannelStats>& stats() const { return stats_; }
  uint64_t malformed_total() const;
  uint64_t published() const { return published_; }
  /// "CHANNEL received/malformed ..." on one line, for logs.
  std::string stats_line() const;

  ::lcm::LCM& lcm() { return *lcm_; }
  int64_t now() const { return clock_(); }
  int64_t stamp() const { return stamp_(); }

 protected:
  /// Subscribes `handler` to `channel` with decoding done here: a message whose array lengths
  /// do not add up to its size (wire_check.h), or that does not decode to exactly its size, is
  /// counted as malformed and skipped; so is one whose handler returns
  /// false. `recv_utime` is `clock` at dispatch.
  template <class Msg>
  void subscribe(const std::string& channel,
                 std::function<bool(const Msg&, int64_t recv_utime)> handler);
  /// Encodes and publishes; counts it. Returns false when LCM refused it.
  template <class Msg>
  bool publish(const std::string& channel, const Msg& m);

 private:
  struct SubscriptionBase {
    virtual ~SubscriptionBase() = default;
    void on_message(const ::lcm::ReceiveBuffer* rbuf, const std::string& channel);
    virtual bool decode_and_handle(const void* data, int size, int64_t now) = 0;
    Node* node = nullptr;
    ChannelStats* stats = nullptr;
  };
  template <class Msg>
  struct Subscription : SubscriptionBase {
    std::function<bool(const Msg&, int64_t)> handler;
    bool decode_and_handle(const void* data, int size, int64_t now) override {
      Msg m;
      return decode_checked(data, size, m) && handler(m, now);
    }
  };
  void add_subscription(const std::string& channel, std::unique_ptr<SubscriptionBase> s);
  bool publish_bytes(const std::string& channel, const std::vector<uint8_t>& bytes);

  std::shared_ptr<::lcm::LCM> lcm_;
  Clock clock_, stamp_;
  std::map<std::string, ChannelStats> stats_;
  std::vector<std::unique_ptr<SubscriptionBase>> subs_;
  std::vector<::lcm::Subscription*> lcm_subs_;
  uint64_t published_ = 0;
  int64_t report_period_ = 0;
  std::function<void()> report_;
};

template <class Msg>
void Node::subscribe(const std::string& channel,
                     std::function<bool(const Msg&, int64_t recv_utime)> handler) {
  auto s = std::make_unique<Subscription<Msg>>();
  s->handler = std::move(handler);
  add_subscription(channel, std::move(s));
}

template <class Msg>
bool Node::publish(const std::string& channel, const Msg& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  if (m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size()))
    return false;
  return publish_bytes(channel, bytes);
}

}  // namespace motionslam::lcmio

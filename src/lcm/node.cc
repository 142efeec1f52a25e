// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/node.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <sstream>

#include "motionslam/core/error.h"

namespace motionslam::lcmio {

int64_t steady_utime() {
  using namespace std::chrono;
  return duration_cast<microseconds>(steady_clock::now().time_since_epoch()).count();
}

int64_t wall_utime() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

namespace {
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
extern "C" void on_stop_signal(int) {
  g_stop.store(true);
}
}  // namespace

std::atomic<bool>& stop_requested() {
  return g_stop;
}

void install_stop_signals() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::shared_ptr<::lcm::LCM> connect(const std::string& url) {
  auto lc = std::make_shared<::lcm::LCM>(url);
  if (!lc->good()) throw Error(cat("cannot open LCM provider '", url, "'"));
  return lc;
}

Node::Node(std::shared_ptr<::lcm::LCM> lcm, Clock clock, Clock stamp)
    : lcm_(std::move(lcm)), clock_(std::move(clock)), stamp_(std::move(stamp)) {
  if (!lcm_ || !lcm_->good()) throw Error("LCM node: no working LCM connection");
}

Node::~Node() {
  for (auto* s : lcm_subs_) lcm_->unsubscribe(s);
}

void Node::SubscriptionBase::on_message(const ::lcm::ReceiveBuffer* rbuf, const std::string&) {
  ++stats->received;
  bool ok = false;
  try {
    ok = rbuf->data_size <= static_cast<uint32_t>(INT32_MAX) &&
         decode_and_handle(rbuf->data, static_cast<int>(rbuf->data_size), node->now());
  } catch (const std::exception&) {
    ok = false;  // e.g. an absurd array length that cannot be allocated
  }
  if (!ok) ++stats->malformed;
}

void Node::add_subscription(const std::string& channel, std::unique_ptr<SubscriptionBase> s) {
  s->node = this;
  s->stats = &stats_[channel];
  lcm_subs_.push_back(lcm_->subscribe(channel, &SubscriptionBase::on_message, s.get()));
  subs_.push_back(std::move(s));
}

bool Node::publish_bytes(const std::string& channel, const std::vector<uint8_t>& bytes) {
  if (lcm_->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0) return false;
  ++published_;
  return true;
}

int Node::handle(int timeout_ms) {
  const int r = lcm_->handleTimeout(std::max(0, timeout_ms));
  return r < 0 ? -1 : (r > 0 ? 1 : 0);
}

int Node::drain() {
  int n = 0;
  while (lcm_->handleTimeout(0) > 0) ++n;
  return n;
}

void Node::tick(int64_t) {}

void Node::set_report(double interval_s, std::function<void()> fn) {
  report_period_ = interval_s > 0 ? static_cast<int64_t>(interval_s * 1e6) : 0;
  report_ = std::move(fn);
}

namespace {
constexpr int kMaxPendingPerWake = 256;
}  // namespace

void Node::run(const std::atomic<bool>& stop, double tick_hz, double duration_s) {
  if (!(tick_hz > 0)) throw Error(cat("Node::run: tick rate ", tick_hz, " Hz must be > 0"));
  const int64_t period = std::max<int64_t>(1, static_cast<int64_t>(1e6 / tick_hz));
  const int64_t start = now();
  const int64_t end = duration_s > 0 ? start + static_cast<int64_t>(duration_s * 1e6) : INT64_MAX;
  int64_t next = start;
  int64_t next_report = start + report_period_;
  while (!stop.load()) {
    int64_t t = now();
    if (t >= end) break;
    if (report_ && report_period_ > 0 && t >= next_report) {
      report_();
      next_report = t + report_period_;
    }
    if (t >= next) {
      tick(t);
      next += period;
      if (next <= t) next = t + period;  // stalled: resume the rate, no burst
    }
    t = now();
    // Wake at the next tick, and at least every 100 ms to see the stop flag.
    const int64_t wait_us = std::clamp<int64_t>(next - t, 0, 100000);
    errno = 0;
    const int r = handle(static_cast<int>((wait_us + 999) / 1000));
    if (r < 0) {
      // A signal (SIGINT/SIGTERM: the stop flag) interrupts the wait: not an error.
      if (stop.load() || errno == EINTR) continue;
      throw Error("LCM: handling messages failed (provider error)");
    }
    // Then whatever else is pending (bounded, so that a flood cannot starve the ticks): a slow
    // tick must not leave messages queued inside LCM, where they age and overflow.
    for (int k = 0; r > 0 && k < kMaxPendingPerWake && handle(0) > 0; ++k) {
    }
  }
}

uint64_t Node::malformed_total() const {
  uint64_t n = 0;
  for (const auto& [ch, s] : stats_) n += s.malformed;
  return n;
}

std::string Node::stats_line() const {
  std::ostringstream os;
  bool first = true;
  for (const auto& [ch, s] : stats_) {
    os << (first ? "" : ", ") << ch << " " << s.received << " received";
    if (s.malformed) os << " (" << s.malformed << " malformed)";
    first = false;
  }
  os << (first ? "" : "; ") << published_ << " published";
  return os.str();
}

}  // namespace motionslam::lcmio

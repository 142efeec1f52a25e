// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// In-process LCM helpers: a manual clock and a raw recorder of one channel (memq://).

#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

namespace motionslam::lcmio::testing {

/// A clock the test moves by hand (microseconds).
struct ManualClock {
  std::shared_ptr<int64_t> t = std::make_shared<int64_t>(1000000);
  int64_t operator()() const { return *t; }
  void advance_s(double s) { *t += static_cast<int64_t>(s * 1e6 + 0.5); }
  double seconds() const { return *t * 1e-6; }
};

/// Decodes everything published on one channel of a connection.
template <class Msg>
struct Recorder {
  std::vector<Msg> got;
  int undecodable = 0;
  Recorder(::lcm::LCM& lc, const std::string& channel) {
    lc.subscribe(channel, &Recorder::on, this);
  }
  void on(const ::lcm::ReceiveBuffer* rb, const std::string&) {
    Msg m;
    if (m.decode(rb->data, 0, static_cast<int>(rb->data_size)) == static_cast<int>(rb->data_size))
      got.push_back(m);
    else
      ++undecodable;
  }
};

/// Publishes raw bytes (garbage, truncated messages) on a channel.
inline void publish_bytes(::lcm::LCM& lc, const std::string& channel,
                          const std::vector<uint8_t>& b) {
  lc.publish(channel, b.data(), static_cast<unsigned>(b.size()));
}

/// The encoding of a message, cut to `keep` bytes (all when keep < 0).
template <class Msg>
std::vector<uint8_t> encoded(const Msg& m, int keep = -1) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  if (keep >= 0) b.resize(static_cast<size_t>(keep));
  return b;
}

}  // namespace motionslam::lcmio::testing

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// lcm_flood: a hostile computer on the robot's network, for the flood fault of the three-host
// pipeline test (issue 20). For --duration seconds it publishes, --rate-hz times a second on each
// of the pipeline's nine channels, a message that is never valid for that channel's type:
//   random     0-4000 random bytes
//   truncated  a valid message of the channel's type cut short
//   trailing   a valid message with 1-64 bytes more
//   wrongtype  a valid message of another channel's type
//   huge       a valid message with one 32-bit field set to 0x7fffffff, -1 or INT32_MIN (array
//              lengths declaring gigabytes); where that is still valid (types without arrays),
//              the message with 64 KiB of trailing bytes
// every 0.25 s a 2 MiB message with the right type fingerprint (fragmented by LCM), and at the
// same rate as the messages raw UDP datagrams that are not LCM at all or are forged LCM
// fragments (an unterminated channel name, a fragment 0 declaring 200 MiB that never completes,
// orphan fragments, a fragment beyond its message, too short, unknown magic), sent to the URL's
// multicast group with ttl 1. Every candidate is decoded here as the nodes decode it
// (wire_check.h, check_images for RGBD_FRAME): a valid one is never sent. Prints the counts sent
// per kind and per channel at the end.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "lcm_samples.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/lcm/node.h"
#include "motionslam/lcm/wire_check.h"
#include "motionslam_lcm/rgbd_frame_t.hpp"

using namespace motionslam;
using namespace motionslam::lcmio;

namespace {

template <class Msg>
bool valid_as(const std::vector<uint8_t>& b) {
  Msg m;
  return b.size() <= size_t(INT32_MAX) && decode_checked(b.data(), int(b.size()), m);
}

/// Whether a node subscribed to `channel` would accept `b` (decode_checked of the channel's
/// type; an RGBD_FRAME must also pass check_images, as slam_node asks).
bool valid_on(const std::string& channel, const std::vector<uint8_t>& b) {
  namespace ch = channels;
  if (channel == ch::kRgbdFrame) {
    motionslam_lcm::rgbd_frame_t f;
    return b.size() <= size_t(INT32_MAX) && decode_checked(b.data(), int(b.size()), f) &&
           check_images(f, nullptr);
  }
  if (channel == ch::kSlamPose) return valid_as<motionslam_lcm::slam_pose_t>(b);
  if (channel == ch::kSlamMapPoints) return valid_as<motionslam_lcm::map_points_t>(b);
  if (channel == ch::kSlamPlanes) return valid_as<motionslam_lcm::planes_t>(b);
  if (channel == ch::kMobileObjects) return valid_as<motionslam_lcm::mobile_objects_t>(b);
  if (channel == ch::kFollowTarget) return valid_as<motionslam_lcm::follow_target_t>(b);
  if (channel == ch::kMotorCommand) return valid_as<motionslam_lcm::mbot_motor_command_t>(b);
  if (channel == ch::kOdometry) return valid_as<motionslam_lcm::odometry_t>(b);
  if (channel == ch::kEncoders) return valid_as<motionslam_lcm::mbot_encoder_t>(b);
  throw Error(cat("lcm_flood: no type known for channel ", channel));
}

/// The raw datagrams: a UDP socket to the URL's multicast group, ttl 1.
class RawSender {
 public:
  explicit RawSender(const std::string& url) {
    std::smatch m;
    static const std::regex re(R"(^udpm://([0-9.]+):([0-9]+))");
    if (!std::regex_search(url, m, re))
      throw Error(cat("lcm_flood: --raw needs a udpm:// URL with group and port, not '", url, "'"));
    std::memset(&to_, 0, sizeof to_);
    to_.sin_family = AF_INET;
    to_.sin_port = htons(static_cast<uint16_t>(std::stoi(m[2])));
    if (inet_pton(AF_INET, m[1].str().c_str(), &to_.sin_addr) != 1)
      throw Error(cat("lcm_flood: bad multicast group in '", url, "'"));
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) throw Error("lcm_flood: cannot open a UDP socket");
    const unsigned char ttl = 1;
    setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  }
  ~RawSender() { close(fd_); }
  RawSender(const RawSender&) = delete;
  RawSender& operator=(const RawSender&) = delete;
  bool send(const std::vector<uint8_t>& b) {
    return sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to_),
                  sizeof to_) == static_cast<ssize_t>(b.size());
  }

 private:
  int fd_ = -1;
  sockaddr_in to_{};
};

void put32(std::vector<uint8_t>& b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<uint8_t>(v >> s));
}
void put16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v >> 8));
  b.push_back(static_cast<uint8_t>(v));
}

constexpr uint32_t kShortMagic = 0x4c433032;     // "LC02": a whole message in one datagram
constexpr uint32_t kFragmentMagic = 0x4c433033;  // "LC03": one fragment of a larger message

/// A forged fragment header (LCM's UDP multicast format, big endian).
std::vector<uint8_t> fragment(uint32_t seq, uint32_t msg_size, uint32_t offset, uint16_t no,
                              uint16_t count) {
  std::vector<uint8_t> b;
  put32(b, kFragmentMagic);
  put32(b, seq);
  put32(b, msg_size);
  put32(b, offset);
  put16(b, no);
  put16(b, count);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  return run_main(
      "lcm_flood",
      [&]() {
        ArgParser args("lcm_flood", "[options]",
                       "Floods every pipeline channel with messages that are never valid.");
        args.option("lcm-url", "URL", "LCM provider", kDefaultLcmUrl);
        args.option("duration", "S", "seconds to flood", "10");
        args.option("rate-hz", "R", "messages a second on each channel", "100");
        args.option("seed", "N", "random seed", "1");
        args.flag("no-raw", "no raw UDP datagrams (for memq:// or a unicast provider)");
        if (!args.parse(argc, argv)) return 0;
        const double duration = args.get_double("duration", 0, 3600);
        const double rate = args.get_double("rate-hz", 0.1, 10000);
        std::mt19937 rng(static_cast<uint32_t>(args.get_int("seed", 0, UINT32_MAX)));
        install_stop_signals();
        auto lc = connect(args.get("lcm-url"));
        std::unique_ptr<RawSender> raw;
        if (!args.has("no-raw")) raw = std::make_unique<RawSender>(args.get("lcm-url"));

        // The valid message of each channel's type (the RGB-D one raw).
        std::vector<testing::LcmSample> samples;
        for (auto& s : testing::lcm_samples())
          if (!s.channel.empty() && s.name != "rgbd_jpeg_png") samples.push_back(std::move(s));
        auto random_bytes = [&](size_t n) {
          std::vector<uint8_t> b(n);
          for (auto& x : b) x = static_cast<uint8_t>(rng());
          return b;
        };
        std::map<std::string, long long> sent_kind, sent_channel;
        long long refused_valid = 0, publish_failed = 0;
        auto publish = [&](const std::string& kind, const std::string& ch,
                           const std::vector<uint8_t>& b) {
          if (valid_on(ch, b)) {  // never a valid message (e.g. a motor command)
            ++refused_valid;
            return;
          }
          if (lc->publish(ch, b.data(), static_cast<unsigned>(b.size())) != 0) {
            ++publish_failed;
            return;
          }
          ++sent_kind[kind];
          ++sent_channel[ch];
        };
        auto send_raw = [&](const std::string& kind, const std::vector<uint8_t>& b) {
          if (raw->send(b)) ++sent_kind["raw_" + kind];
        };

        const auto start = std::chrono::steady_clock::now();
        const auto period = std::chrono::duration<double>(1.0 / rate);
        auto next = start;
        auto next_big = start;
        long long tick = 0;
        while (!stop_requested().load() &&
               std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration)) {
          for (size_t c = 0; c < samples.size(); ++c) {
            const testing::LcmSample& s = samples[c];
            std::vector<uint8_t> b;
            switch ((tick + static_cast<long long>(c)) % 5) {
              case 0:
                publish("random", s.channel, random_bytes(rng() % 4001));
                break;
              case 1:
                b.assign(s.bytes.begin(), s.bytes.begin() + rng() % s.bytes.size());
                publish("truncated", s.channel, b);
                break;
              case 2: {
                b = s.bytes;
                const auto tail = random_bytes(1 + rng() % 64);
                b.insert(b.end(), tail.begin(), tail.end());
                publish("trailing", s.channel, b);
                break;
              }
              case 3:
                publish("wrongtype", s.channel,
                        samples[(c + 1 + rng() % 7) % samples.size()].bytes);
                break;
              case 4: {
                b = s.bytes;
                const uint32_t values[] = {0x7fffffffu, 0xffffffffu, 0x80000000u};
                const size_t at = 8 + 4 * (rng() % ((b.size() - 8) / 4));
                const uint32_t v = values[rng() % 3];
                for (int k = 0; k < 4; ++k) b[at + k] = static_cast<uint8_t>(v >> (24 - 8 * k));
                if (valid_on(s.channel, b)) {
                  b = s.bytes;
                  const auto tail = random_bytes(64 << 10);
                  b.insert(b.end(), tail.begin(), tail.end());
                }
                publish("huge", s.channel, b);
                break;
              }
            }
          }
          if (std::chrono::steady_clock::now() >= next_big) {
            // 2 MiB with the right fingerprint: ~1400 fragments at MTU 1500.
            const testing::LcmSample& s = samples[rng() % samples.size()];
            std::vector<uint8_t> b(s.bytes.begin(), s.bytes.begin() + 8);
            const auto body = random_bytes(2u << 20);
            b.insert(b.end(), body.begin(), body.end());
            publish("big_2mib", s.channel, b);
            next_big += std::chrono::milliseconds(250);
          }
          if (raw) {
            const uint32_t seq = static_cast<uint32_t>(rng());
            const std::string& ch = samples[rng() % samples.size()].channel;
            std::vector<uint8_t> b;
            switch (tick % 6) {
              case 0:  // a whole message whose channel name never ends
                put32(b, kShortMagic), put32(b, seq);
                for (int k = 0; k < 1200; ++k) b.push_back('A');
                send_raw("unterminated_channel", b);
                break;
              case 1:  // fragment 0 of 200 MiB in 150000 fragments: never completed
                b = fragment(seq, 200u << 20, 0, 0, 65535);
                b.insert(b.end(), ch.begin(), ch.end());
                b.push_back(0);
                for (int k = 0; k < 1000; ++k) b.push_back(static_cast<uint8_t>(rng()));
                send_raw("fragment0_200mib", b);
                break;
              case 2:  // a fragment of a message whose fragment 0 never came
                b = fragment(seq, 100000, 1400, 1, 72);
                for (int k = 0; k < 1400; ++k) b.push_back(static_cast<uint8_t>(rng()));
                send_raw("orphan_fragment", b);
                break;
              case 3:  // fragment 0 declaring 4 KiB, then a fragment that writes beyond it
                b = fragment(seq, 4096, 0, 0, 3);
                b.insert(b.end(), ch.begin(), ch.end());
                b.push_back(0);
                for (int k = 0; k < 1000; ++k) b.push_back(static_cast<uint8_t>(rng()));
                send_raw("fragment0_4kib", b);
                b = fragment(seq, 4096, 4000, 2, 3);
                for (int k = 0; k < 1400; ++k) b.push_back(static_cast<uint8_t>(rng()));
                send_raw("fragment_beyond_message", b);
                break;
              case 4:  // shorter than any header
                send_raw("too_short", random_bytes(1 + rng() % 7));
                break;
              case 5:  // not LCM
                put32(b, 0xdeadbeef);
                for (int k = 0; k < 500; ++k) b.push_back(static_cast<uint8_t>(rng()));
                send_raw("unknown_magic", b);
                break;
            }
          }
          ++tick;
          next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
          std::this_thread::sleep_until(next);
        }
        long long total = 0;
        for (const auto& [k, n] : sent_kind) {
          std::printf("flood_sent %s %lld\n", k.c_str(), n);
          total += n;
        }
        for (const auto& [c, n] : sent_channel)
          std::printf("flood_channel %s %lld\n", c.c_str(), n);
        std::printf("flood_total %lld\nflood_refused_valid %lld\nflood_publish_failed %lld\n",
                    total, refused_valid, publish_failed);
        return 0;
      },
      2);
}

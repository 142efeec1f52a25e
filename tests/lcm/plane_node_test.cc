// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// plane_node's node over memq://: answers SLAM_PLANES with the request's seq (planes of a
// synthetic room, labels, inliers in range), keeps only the newest request, counts and skips
// malformed requests (truncated, garbage, absurd n, too many points); a burst of 1,000 requests
// sent as fast as possible: the node stays alive, its memory stays bounded and it answers the
// newest.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "lcm_test_support.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/plane_node.h"

namespace motionslam::lcmio {
namespace {

using motionslam_lcm::map_points_t;
using motionslam_lcm::planes_t;
using testing::encoded;
using testing::publish_bytes;
using testing::Recorder;

/// A floor (z = 0) and two walls (x = 2, y = -1.5) with 2 cm noise, plus scattered points.
map_points_t room(int64_t seq, int per_plane = 600, uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  std::normal_distribution<float> noise(0, 0.005f);
  map_points_t m{};
  m.seq = seq;
  m.utime = 1000 + seq;
  auto add = [&](float x, float y, float z) { m.xyz.push_back({x, y, z}); };
  for (int i = 0; i < per_plane; ++i) add(-2 + 4 * u(rng), -1.5f + 3 * u(rng), noise(rng));
  for (int i = 0; i < per_plane; ++i) add(2 + noise(rng), -1.5f + 3 * u(rng), 2.5f * u(rng));
  for (int i = 0; i < per_plane; ++i) add(-2 + 4 * u(rng), -1.5f + noise(rng), 2.5f * u(rng));
  for (int i = 0; i < 30; ++i) add(-1 + 2 * u(rng), -1 + 2 * u(rng), 0.3f + 2 * u(rng));
  m.n = int32_t(m.xyz.size());
  return m;
}

PlaneNodeOptions options() {
  PlaneNodeOptions o;
  o.planes.up = Eigen::Vector3f::UnitZ();
  return o;
}

void deliver(::lcm::LCM& lc) {
  while (lc.handleTimeout(0) > 0) {
  }
}

TEST(LcmPlaneNode, AnswersWithTheRequestsSeq) {
  auto lc = connect("memq://");
  PlaneNode node(lc, options());
  Recorder<planes_t> answers(*lc, channels::kSlamPlanes);
  const map_points_t req = room(41);
  lc->publish(channels::kSlamMapPoints, &req);
  deliver(*lc);
  ASSERT_TRUE(node.process_next(0));
  deliver(*lc);
  ASSERT_EQ(answers.got.size(), 1u);
  const planes_t& a = answers.got[0];
  EXPECT_EQ(a.seq, 41);
  EXPECT_GE(a.n_planes, 3);
  EXPECT_GE(a.time_ms, 0.0f);
  int ground = 0, walls = 0;
  for (const auto& p : a.planes) {
    EXPECT_EQ(p.n_inliers, int32_t(p.inlier_indices.size()));
    for (int32_t i : p.inlier_indices) {
      ASSERT_GE(i, 0);
      ASSERT_LT(i, req.n);
    }
    ground += p.label == motionslam_lcm::plane_t::LABEL_GROUND;
    walls += p.label == motionslam_lcm::plane_t::LABEL_WALL;
  }
  EXPECT_EQ(ground, 1);
  EXPECT_EQ(walls, 2);
  // An empty map gets an empty answer (still with its seq).
  map_points_t empty{};
  empty.seq = 42;
  lc->publish(channels::kSlamMapPoints, &empty);
  deliver(*lc);
  ASSERT_TRUE(node.process_next(0));
  deliver(*lc);
  ASSERT_EQ(answers.got.size(), 2u);
  EXPECT_EQ(answers.got[1].seq, 42);
  EXPECT_EQ(answers.got[1].n_planes, 0);
  EXPECT_EQ(node.stats().answered, 2u);
}

TEST(LcmPlaneNode, KeepsOnlyTheNewestRequest) {
  auto lc = connect("memq://");
  PlaneNode node(lc, options());
  Recorder<planes_t> answers(*lc, channels::kSlamPlanes);
  for (int64_t s = 1; s <= 5; ++s) {
    const map_points_t r = room(s, 200);
    lc->publish(channels::kSlamMapPoints, &r);
  }
  deliver(*lc);
  EXPECT_TRUE(node.process_next(0));
  EXPECT_FALSE(node.process_next(0));
  deliver(*lc);
  ASSERT_EQ(answers.got.size(), 1u);
  EXPECT_EQ(answers.got[0].seq, 5);
  EXPECT_EQ(node.stats().requests, 5u);
  EXPECT_EQ(node.stats().dropped, 4u);
  EXPECT_EQ(node.stats().last_seq, 5);
  EXPECT_EQ(node.stats().newest_seq, 5);
}

TEST(LcmPlaneNode, MalformedRequestsAreCountedAndSkipped) {
  auto lc = connect("memq://");
  PlaneNodeOptions o = options();
  o.max_points = 1000;
  PlaneNode node(lc, o);
  Recorder<planes_t> answers(*lc, channels::kSlamPlanes);
  const map_points_t good = room(7, 100);
  const std::vector<uint8_t> bytes = encoded(good);
  publish_bytes(*lc, channels::kSlamMapPoints, encoded(good, 30));  // truncated
  publish_bytes(*lc, channels::kSlamMapPoints, std::vector<uint8_t>(64, 0xee));
  std::vector<uint8_t> huge = bytes;  // n (offset 24) = 2^31 - 1: refused before allocating
  huge[24] = 0x7f, huge[25] = 0xff, huge[26] = 0xff, huge[27] = 0xff;
  publish_bytes(*lc, channels::kSlamMapPoints, huge);
  std::vector<uint8_t> fewer = bytes;  // n one less than the points that follow
  fewer[27] = static_cast<uint8_t>(fewer[27] - 1);
  publish_bytes(*lc, channels::kSlamMapPoints, fewer);
  const map_points_t big = room(8, 400);  // 1230 points > 1000
  lc->publish(channels::kSlamMapPoints, &big);
  map_points_t negative = good;
  negative.seq = -3;
  lc->publish(channels::kSlamMapPoints, &negative);
  deliver(*lc);
  EXPECT_EQ(node.malformed_total(), 6u);
  EXPECT_FALSE(node.process_next(0));
  lc->publish(channels::kSlamMapPoints, &good);
  deliver(*lc);
  EXPECT_TRUE(node.process_next(0));
  deliver(*lc);
  ASSERT_EQ(answers.got.size(), 1u);
  EXPECT_EQ(answers.got[0].seq, 7);
}

/// Resident and peak resident memory of this process (kB), from /proc/self/status.
std::pair<long, long> memory_kb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long rss = -1, hwm = -1;
  while (in >> key) {
    if (key == "VmRSS:") in >> rss;
    if (key == "VmHWM:") in >> hwm;
  }
  return {rss, hwm};
}

TEST(LcmPlaneNode, BurstOfAThousandRequests) {
  auto lc = connect("memq://");
  PlaneNode node(lc, options());
  Recorder<planes_t> answers(*lc, channels::kSlamPlanes);  // delivered on the node's thread
  std::atomic<bool> stop{false};
  std::thread lcm_thread([&] { node.run(stop, 120.0); });
  // Warm-up answer, then the memory baseline.
  const map_points_t first = room(1);
  lc->publish(channels::kSlamMapPoints, &first);
  const auto wait_for = [&](int64_t seq, double timeout_s) {
    const auto t0 = std::chrono::steady_clock::now();
    while (node.stats().last_seq < seq &&
           std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(timeout_s))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return node.stats().last_seq >= seq;
  };
  ASSERT_TRUE(wait_for(1, 30));
  // 1,000 requests (1,830 points, 22 kB each) as fast as the test can publish them.
  std::vector<map_points_t> reqs;
  for (int64_t s = 2; s <= 1001; ++s) reqs.push_back(room(s, 600, uint32_t(s)));
  const auto before = memory_kb();  // the test's own copies of the burst are in the baseline
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& r : reqs) lc->publish(channels::kSlamMapPoints, &r);
  const double publish_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool answered_newest = wait_for(1001, 60);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto after = memory_kb();
  const bool alive = lcm_thread.joinable();
  stop = true;
  lcm_thread.join();
  const PlaneNodeStats s = node.stats();
  std::printf(
      "burst: 1000 requests published in %.3f s; newest answered after %.3f s; %llu requests "
      "taken, %llu segmented and answered, %llu dropped (newest-only); RSS %ld -> %ld kB, peak "
      "%ld -> %ld kB\n",
      publish_s, total_s, static_cast<unsigned long long>(s.requests),
      static_cast<unsigned long long>(s.answered), static_cast<unsigned long long>(s.dropped),
      before.first, after.first, before.second, after.second);
  EXPECT_TRUE(alive);
  ASSERT_TRUE(answered_newest) << "the newest request (seq 1001) was not answered";
  EXPECT_EQ(s.requests, 1001u);
  EXPECT_EQ(s.requests, s.answered + s.dropped);
  EXPECT_LT(s.answered, 1001u);  // the burst was not queued up: most requests were replaced
  EXPECT_EQ(node.malformed_total(), 0u);
  // Every answer's seq increases and the last one is the newest.
  ASSERT_FALSE(answers.got.empty());
  EXPECT_EQ(answers.got.back().seq, 1001);
  for (size_t i = 1; i < answers.got.size(); ++i)
    EXPECT_GT(answers.got[i].seq, answers.got[i - 1].seq);
    // Bounded: the burst is 22 MB encoded and memq itself may queue all of it before the node's
    // thread takes it; a node that kept every request decoded would add another ~100 MB (vectors
    // of 3 floats). 48 MB allows the transport's queue but not a backlog in the node.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // AddressSanitizer keeps freed memory in quarantine (256 MB), ThreadSanitizer frees late and
  // adds shadow memory: resident memory says nothing.
  (void)before;
  (void)after;
#else
  EXPECT_LT(after.second - before.second, 48 * 1024) << "peak resident memory grew too much";
#endif
}

}  // namespace
}  // namespace motionslam::lcmio

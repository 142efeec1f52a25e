// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// MapPlaneWorker: rate limits, newest map wins on the thread (a request that a newer one
// replaces before it runs is dropped; map_updated never waits), in-order mode, and the map-point
// ids of static planes.
#include "motionslam/plane/map_planes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "motionslam/core/error.h"

namespace motionslam {
namespace {
using V = Eigen::Vector3f;

// A floor (z = 0, 4 x 4 m), a wall (x = 2) and a table top (z = 0.75, 1 x 1 m), ids from 100.
MapPointSnapshot room(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  std::normal_distribution<float> n(0, 0.003f);
  MapPointSnapshot s;
  uint64_t id = 100;
  auto add = [&](const V& p) {
    s.ids.push_back(id++);
    s.xyz.push_back(p);
  };
  for (int i = 0; i < 3000; ++i) add(V(4 * u(rng) - 2, 4 * u(rng) - 2, n(rng)));
  for (int i = 0; i < 2000; ++i) add(V(2 + n(rng), 4 * u(rng) - 2, 2.5f * u(rng)));
  for (int i = 0; i < 800; ++i) add(V(u(rng) - 0.5f, u(rng) - 0.5f, 0.75f + n(rng)));
  return s;
}

MapPlaneOptions options() {
  MapPlaneOptions o;
  o.plane.up = V(0, 0, 1);
  return o;
}

TEST(MapPlanes, StaticIdsAreTheInliersOfStaticLabels) {
  MapPlaneOptions o = options();
  o.static_labels = kLabelGround | kLabelWall;
  MapPlaneWorker w(
      o, [] { return room(1); }, false);
  ASSERT_TRUE(w.map_updated(1, 0.0));
  const auto p = w.latest();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->n_points, 5800u);
  EXPECT_EQ(p->request, 1u);
  bool ground = false, wall = false, table = false;
  std::vector<uint64_t> expect;
  for (const MapPlane& pl : p->planes) {
    ground |= pl.label == PlaneLabel::Ground;
    wall |= pl.label == PlaneLabel::Wall;
    table |= pl.label == PlaneLabel::Horizontal;
    EXPECT_EQ(pl.is_static, pl.label == PlaneLabel::Ground || pl.label == PlaneLabel::Wall);
    ASSERT_EQ(pl.point_ids.size(), pl.xyz.size());
    for (size_t k = 0; k < pl.point_ids.size(); ++k) {
      const uint64_t id = pl.point_ids[k];
      ASSERT_GE(id, 100u);
      EXPECT_EQ(pl.xyz[k], p->snapshot.xyz[id - 100]);  // ids name the snapshot's points
      if (pl.is_static) expect.push_back(id);
    }
  }
  EXPECT_TRUE(ground && wall && table);
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(p->static_point_ids, expect);
  EXPECT_GT(expect.size(), 4500u);
  // Table-top points are not static here.
  for (const MapPlane& pl : p->planes) {
    if (pl.label != PlaneLabel::Horizontal) continue;
    for (uint64_t id : pl.point_ids)
      EXPECT_FALSE(std::binary_search(expect.begin(), expect.end(), id));
  }
  // Colours follow the labels; a point in no plane is grey.
  const auto rgb = map_point_colours(*p, {p->planes[0].point_ids[0], 99});
  EXPECT_EQ(rgb[0], plane_label_rgb(p->planes[0].label));
  EXPECT_EQ(rgb[1], non_planar_rgb());
}

TEST(MapPlanes, RateLimits) {
  MapPlaneOptions o = options();
  o.every_keyframes = 2;
  o.min_interval_s = 1.0;
  int snaps = 0;
  MapPlaneWorker w(
      o,
      [&] {
        ++snaps;
        return room(2);
      },
      false);
  EXPECT_TRUE(w.map_updated(1, 0.0));
  EXPECT_FALSE(w.map_updated(2, 5.0));  // one keyframe later
  EXPECT_FALSE(w.map_updated(3, 0.5));  // two later, but 0.5 s
  EXPECT_TRUE(w.map_updated(3, 1.0));
  EXPECT_EQ(snaps, 2);
  EXPECT_EQ(w.stats().done, 2u);
  EXPECT_EQ(w.timings().count(), 2u);
  o.enabled = false;
  MapPlaneWorker off(
      o,
      [&] {
        ++snaps;
        return room(2);
      },
      true);
  EXPECT_FALSE(off.map_updated(1, 0.0));
  EXPECT_FALSE(off.latest());
  EXPECT_TRUE(off.segment_now(1, 0.0));  // on demand also when disabled
  EXPECT_EQ(snaps, 3);
}

TEST(MapPlanes, NewestMapWinsOnTheThread) {
  std::mutex m;
  std::condition_variable cv;
  bool release = false;
  std::atomic<int> snaps{0};
  MapPlaneWorker w(
      options(),
      [&] {
        ++snaps;
        std::unique_lock<std::mutex> lk(m);
        cv.wait(lk, [&] { return release; });  // the first segmentation hangs until released
        return room(3);
      },
      true);
  ASSERT_TRUE(w.map_updated(1, 0.0));
  while (snaps.load() == 0) std::this_thread::yield();  // the thread took request 1
  // The thread is busy: these return at once, each replacing the pending one.
  for (uint64_t v = 2; v <= 5; ++v) ASSERT_TRUE(w.map_updated(v, static_cast<double>(v)));
  EXPECT_EQ(w.stats().replaced, 3u);
  {
    std::lock_guard<std::mutex> lk(m);
    release = true;
  }
  cv.notify_all();
  while (w.stats().done < 2) std::this_thread::yield();
  w.stop();
  EXPECT_EQ(snaps.load(), 2);  // request 1 and the newest, 5
  ASSERT_TRUE(w.latest());
  EXPECT_EQ(w.latest()->request, 5u);
  EXPECT_EQ(w.stats().requested, 5u);
  EXPECT_FALSE(w.map_updated(9, 9.0));  // stopped
}

TEST(MapPlanes, InOrderResultsAreBitIdentical) {
  MapPlaneWorker a(
      options(), [] { return room(4); }, false);
  MapPlaneWorker b(
      options(), [] { return room(4); }, false);
  a.map_updated(1, 0.0);
  b.map_updated(1, 0.0);
  ASSERT_EQ(a.latest()->planes.size(), b.latest()->planes.size());
  for (size_t i = 0; i < a.latest()->planes.size(); ++i) {
    EXPECT_EQ(a.latest()->planes[i].coefficients, b.latest()->planes[i].coefficients);
    EXPECT_EQ(a.latest()->planes[i].point_ids, b.latest()->planes[i].point_ids);
  }
}

TEST(MapPlanes, BadOptionsAndLabels) {
  EXPECT_EQ(parse_plane_labels("ground, wall"), kLabelGround | kLabelWall);
  EXPECT_EQ(parse_plane_labels("none"), 0u);
  EXPECT_THROW(parse_plane_labels("ground,floor"), Error);
  MapPlaneOptions o = options();
  o.every_keyframes = 0;
  EXPECT_THROW(o.validate(), Error);
  o = options();
  o.min_interval_s = -1;
  EXPECT_THROW(o.validate(), Error);
  EXPECT_THROW(MapPlaneWorker(options(), nullptr, false), Error);
  // A snapshot whose ids and points differ is an error, not a crash.
  MapPlaneWorker w(
      options(),
      [] {
        MapPointSnapshot s = room(5);
        s.ids.pop_back();
        return s;
      },
      false);
  EXPECT_THROW(w.map_updated(1, 0.0), Error);
}

}  // namespace
}  // namespace motionslam

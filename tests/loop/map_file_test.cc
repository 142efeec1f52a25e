// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Map files: an exact round trip (loading and saving again gives the same bytes), and every kind
// of bad file (missing, wrong magic, wrong version, truncated anywhere, flipped bytes, payloads
// with a valid checksum but broken content, another camera) is an Error that leaves the map
// empty, never a crash.
#include "motionslam/map/map_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::read_file;
using testing::scratch_dir;
using testing::write_file;

PinholeRgbd camera() {
  PinholeRgbd c;
  c.fx = c.fy = 525, c.cx = 319.5, c.cy = 239.5, c.bf = 40, c.th_depth_m = 3.05;
  c.width = 640, c.height = 480;
  return c;
}

// A textured random image (ORB finds corners in smoothed noise) at a constant depth.
RgbdImage noise_image(uint64_t seed, double t) {
  cv::Mat g(480, 640, CV_8U);
  cv::RNG rng(seed);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.5);
  RgbdImage img;
  img.color = g;
  img.depth_m = cv::Mat(480, 640, CV_32F, cv::Scalar(2.0f));
  img.depth_m(cv::Rect(0, 0, 100, 480)).setTo(0.0f);  // some keypoints without depth
  img.timestamp = t;
  return img;
}

// Three keyframes sharing points (covisibility, spanning tree), one loop edge.
struct TestMap {
  Map map;
  LoopEdges loops;
  TestMap() {
    const OrbExtractor orb{OrbOptions()};
    const PinholeRgbd cam = camera();
    std::vector<KeyFramePtr> kfs;
    for (int k = 0; k < 3; ++k) {
      Frame f(noise_image(7 + k, 10.0 + k), cam, orb, 5 * k);
      const SE3 T(Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Vec3(0.3, 1, 0.2).normalized())),
                  Vec3(0.2 * k, -0.1 * k, 0.05 * k));
      f.set_pose(T);
      f.is_static()[3] = 0;
      auto kf = std::make_shared<KeyFrame>(f, map.new_keyframe_id());
      map.add_keyframe(kf);
      kfs.push_back(kf);
    }
    // Points of keyframe 0, seen again by 1 (and every third by 2) at the same keypoint index.
    for (size_t i = 0; i < kfs[0]->size(); ++i) {
      if (!(kfs[0]->depth(i) > 0)) continue;
      auto p = std::make_shared<MapPoint>(map.new_point_id(), kfs[0]->unproject_world(i), 0, 0);
      for (int k = 0; k < 3; ++k) {
        if (k == 2 && i % 3 != 0) continue;
        if (i >= kfs[k]->size()) continue;
        p->add_observation(kfs[k].get(), static_cast<int>(i));
        kfs[k]->set_map_point(i, p);
      }
      p->compute_distinctive_descriptor();
      p->update_normal_and_depth();
      p->increase_visible(static_cast<int>(i % 5));
      map.add_point(p);
    }
    for (const auto& kf : kfs) kf->update_connections();
    kfs[2]->not_erase = true;
    loops = {{0, 2}};
  }
};

uint64_t fnv1a(const std::string& s, size_t from, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = from; i < from + n; ++i) {
    h ^= static_cast<uint8_t>(s[i]);
    h *= 1099511628211ull;
  }
  return h;
}

class MapFile : public ::testing::Test {
 protected:
  MapFile() : dir_(scratch_dir("map_file")), path_(dir_ + "/map.msmap") {
    save_map_file(path_, m_.map, camera(), m_.loops);
    bytes_ = read_file(path_);
  }
  // Loads `content`; returns the error ("" when it loaded) and checks that a failed load leaves
  // the map empty.
  std::string load_bytes(const std::string& content) {
    const std::string p = dir_ + "/bad.msmap";
    write_file(p, content);
    Map m;
    LoopEdges e;
    const std::string err = error_of([&] { load_map_file(p, m, camera(), e); });
    if (!err.empty()) {
      EXPECT_TRUE(m.keyframes().empty() && m.points().empty());
    }
    return err;
  }
  TestMap m_;
  std::string dir_, path_, bytes_;
};

TEST_F(MapFile, RoundTripIsExact) {
  ASSERT_GT(m_.map.n_points(), 100u);
  Map loaded;
  LoopEdges loops;
  load_map_file(path_, loaded, camera(), loops);
  EXPECT_EQ(loops, m_.loops);
  ASSERT_EQ(loaded.n_keyframes(), 3u);
  ASSERT_EQ(loaded.n_points(), m_.map.n_points());
  EXPECT_EQ(loaded.origin_id(), 0u);
  EXPECT_EQ(loaded.keyframe_id_bound(), 3u);
  for (const auto& [id, kf] : m_.map.keyframes()) {
    const KeyFramePtr o = loaded.keyframe(id);
    ASSERT_TRUE(o);
    EXPECT_EQ(o->frame_id(), kf->frame_id());
    EXPECT_EQ(o->T_cw().matrix(), kf->T_cw().matrix());
    ASSERT_EQ(o->size(), kf->size());
    EXPECT_EQ(cv::norm(o->descriptors(), kf->descriptors(), cv::NORM_HAMMING), 0);
    for (size_t i = 0; i < kf->size(); ++i) {
      EXPECT_EQ(o->depth(i), kf->depth(i));
      EXPECT_EQ(o->is_static(i), kf->is_static(i));
      EXPECT_EQ(o->keypoints()[i].pt, kf->keypoints()[i].pt);
      EXPECT_EQ(!!o->map_point(i), !!kf->map_point(i));
      if (kf->map_point(i)) {
        EXPECT_EQ(o->map_point(i)->id(), kf->map_point(i)->id());
      }
    }
    EXPECT_EQ(o->best_covisibles(-1).size(), kf->best_covisibles(-1).size());
    for (KeyFrame* n : kf->best_covisibles(-1))
      EXPECT_EQ(o->weight(loaded.keyframe(n->id()).get()), kf->weight(n));
    EXPECT_EQ(o->parent() ? o->parent()->id() : 99u, kf->parent() ? kf->parent()->id() : 99u);
    EXPECT_EQ(o->in_area(320, 240, 30), kf->in_area(320, 240, 30));
  }
  for (const auto& [id, p] : m_.map.points()) {
    const MapPointPtr& o = loaded.points().at(id);
    EXPECT_EQ(o->position(), p->position());
    EXPECT_EQ(o->n_observations(), p->n_observations());
    EXPECT_EQ(o->found_ratio(), p->found_ratio());
    EXPECT_EQ(o->max_distance(), p->max_distance());
    EXPECT_EQ(cv::norm(o->descriptor(), p->descriptor(), cv::NORM_HAMMING), 0);
  }
  // Saved again: the same bytes.
  save_map_file(dir_ + "/again.msmap", loaded, camera(), loops);
  EXPECT_EQ(read_file(dir_ + "/again.msmap"), bytes_);
}

TEST_F(MapFile, BadFilesAreClearErrors) {
  Map m;
  LoopEdges e;
  EXPECT_NE(error_of([&] {
              load_map_file(dir_ + "/missing.msmap", m, camera(), e);
            }).find("does not exist"),
            std::string::npos);
  std::string b = bytes_;
  b[1] = 'X';
  EXPECT_NE(load_bytes(b).find("wrong magic"), std::string::npos);
  b = bytes_;
  b[8] = 2;
  EXPECT_NE(load_bytes(b).find("version 2"), std::string::npos);
  PinholeRgbd other = camera();
  other.fx = 500;
  EXPECT_NE(error_of([&] { load_map_file(path_, m, other, e); }).find("another camera"),
            std::string::npos);
  load_map_file(path_, m, camera(), e);
  EXPECT_NE(error_of([&] { load_map_file(path_, m, camera(), e); }).find("empty map"),
            std::string::npos);
  // Truncated at many offsets.
  for (size_t n = 0; n < bytes_.size(); n += n < 64 ? 1 : 1 + n / 16)
    EXPECT_FALSE(load_bytes(bytes_.substr(0, n)).empty()) << "truncated at " << n;
  EXPECT_FALSE(load_bytes(bytes_ + "x").empty());
  // Flipped bytes anywhere.
  Rng rng(3);
  for (int k = 0; k < 100; ++k) {
    b = bytes_;
    const size_t at = rng.uniform_int(b.size());
    b[at] = static_cast<char>(b[at] ^ (1 + rng.uniform_int(255)));
    EXPECT_FALSE(load_bytes(b).empty()) << "byte " << at;
  }
}

TEST_F(MapFile, BrokenContentWithAValidChecksumNeverCrashes) {
  // Bytes changed inside the payload, the checksum made to match: content checks must catch
  // what matters (counts, indices, references); other changes load as a different map.
  const size_t payload = bytes_.size() - 20 - 8;
  Rng rng(5);
  int errors = 0;
  for (int k = 0; k < 150; ++k) {
    std::string b = bytes_;
    const size_t at = 20 + rng.uniform_int(payload);
    b[at] = static_cast<char>(b[at] ^ (1 + rng.uniform_int(255)));
    const uint64_t h = fnv1a(b, 20, payload);
    std::memcpy(&b[20 + payload], &h, 8);
    errors += !load_bytes(b).empty();
  }
  EXPECT_GT(errors, 0);
  // A count made huge: refused before anything is allocated.
  std::string b = bytes_;
  const size_t kf_count_at = 20 + 10 * 8 + 2 * 4 + 3 * 8;
  const uint32_t huge = 0xfffffff0u;
  std::memcpy(&b[kf_count_at], &huge, 4);
  const uint64_t h = fnv1a(b, 20, payload);
  std::memcpy(&b[20 + payload], &h, 8);
  EXPECT_NE(load_bytes(b).find("claims"), std::string::npos);
}

TEST_F(MapFile, KeyframeBoundsMustBeTheCamerasAndTheSizeIsLimited) {
  // The first keyframe's image bounds (they size its search grid) made 0..1e9 px, the checksum
  // made to match: before, a grid of 1e16 cells (an int overflow, then an allocation without
  // limit); now an error naming the bounds.
  const size_t payload = bytes_.size() - 20 - 8;
  size_t at = 20 + 10 * 8 + 2 * 4 + 3 * 8 + 4 + 8 + 8 + 8 + 4;
  uint32_t n;
  std::memcpy(&n, &bytes_[at], 4);
  at += 4 + 8 * n;  // pyramid scales
  std::memcpy(&n, &bytes_[at], 4);
  at += 4 + size_t(n) * (4 * 5 + 4 + 8 + 8 + 1 + 32 + 8);  // keypoints
  float bounds[4];
  std::memcpy(bounds, &bytes_[at], 16);
  ASSERT_EQ(bounds[0], 0.0f);  // the camera has no distortion: [0, 640] x [0, 480]
  ASSERT_EQ(bounds[2], 640.0f);
  ASSERT_EQ(bounds[3], 480.0f);
  std::string b = bytes_;
  const float huge[4] = {0, 0, 1e9f, 1e9f};
  std::memcpy(&b[at], huge, 16);
  const uint64_t h = fnv1a(b, 20, payload);
  std::memcpy(&b[20 + payload], &h, 8);
  const std::string e = load_bytes(b);
  EXPECT_NE(e.find("keyframe image bounds"), std::string::npos) << e;
  EXPECT_NE(e.find("not the camera's (0, 0) - (640, 480)"), std::string::npos) << e;
  // A file above the size limit (sparse: nothing is written or read).
  const std::string big = dir_ + "/big.msmap";
  write_file(big, bytes_.substr(0, 20));
  std::filesystem::resize_file(big, (uint64_t(8) << 30) + 1);
  Map m;
  LoopEdges loops;
  const std::string too_big = error_of([&] { load_map_file(big, m, camera(), loops); });
  EXPECT_NE(too_big.find("the largest read is 8589934592 bytes"), std::string::npos) << too_big;
  std::filesystem::remove(big);
}

}  // namespace
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The mobile-object tracker on synthetic keypoints: a static world of points and moving objects,
// projected into a camera with pixel and Kinect depth noise, each point with its own descriptor.
// The object's keypoints are handed over as tracking outliers (as the tracker reports them).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/motion/mobile_tracker.h"

using namespace motionslam;

namespace {

struct SynthPoint {
  Vec3 p0;                // world position at t = 0
  Vec3 v = Vec3::Zero();  // m/s
  std::array<uint8_t, 32> d{};
  int object = 0;            // 0 static
  bool as_rotation = false;  // reported as a rotation outlier instead of a position outlier
  bool as_dynamic = false;   // marked dynamic by a keypoint filter: skipped by tracking, no outlier
  double stop_t = 1e9;       // it stands still from this time (s)
  Vec3 at(double t) const { return p0 + v * std::min(t, stop_t); }
};

struct SynthFrame {
  std::vector<cv::KeyPoint> kps;
  std::vector<cv::Point2f> uv;
  cv::Mat desc;
  std::vector<float> depth;
  KeypointGrid grid;
  std::vector<OutlierMatch> rot, pos;
  std::vector<uint8_t> has_mp;
  std::vector<uint8_t> is_static;  // the filters' verdict per keypoint
  std::vector<int> object_of;      // per keypoint
  std::vector<uint64_t> mp_ids;    // map point id of inliers (stable per static point), 0 none
  std::vector<float> near_depth;   // as the depth (no depth edges) unless a test sets it
};

class World {
 public:
  explicit World(uint32_t seed) : rng_(seed) {
    cam_.fx = cam_.fy = 525;
    cam_.cx = 319.5;
    cam_.cy = 239.5;
    cam_.width = 640;
    cam_.height = 480;
    cam_.bf = 40;
    cam_.fps = 30;
    for (int l = 0; l < 8; ++l) scales_.push_back(std::pow(1.2, l));
  }

  std::array<uint8_t, 32> random_desc() {
    std::array<uint8_t, 32> d;
    for (auto& b : d) b = static_cast<uint8_t>(rng_() & 0xff);
    return d;
  }

  // Static wall of n points at depth z (camera at the origin looking along +z).
  void add_static(int n, double z) {
    std::uniform_real_distribution<double> x(-1.2 * z / 2, 1.2 * z / 2),
        y(-0.9 * z / 2, 0.9 * z / 2);
    for (int i = 0; i < n; ++i)
      points_.push_back({Vec3(x(rng_), y(rng_), z), Vec3::Zero(), random_desc(), 0});
  }
  // An object: n points on a 0.3 m square around `centre`, moving with v.
  void add_object(int id, int n, const Vec3& centre, const Vec3& v, bool as_rotation = false,
                  bool as_dynamic = false) {
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    for (int i = 0; i < n; ++i)
      points_.push_back({centre + Vec3(u(rng_), u(rng_), 0.3 * u(rng_)), v, random_desc(), id,
                         as_rotation, as_dynamic});
  }

  // Keypoints of frame time t seen from T_wc. Static points each have `static_outlier_prob` of
  // being reported as position outliers (tracking noise). Descriptors get `flip_bits` random bit
  // flips per frame (accumulated from frame 0 for objects when drift is true).
  SynthFrame render(double t, const SE3& T_wc, double static_outlier_prob = 0.0, int flip_bits = 4,
                    double depth_noise = 1.0, bool hide_objects = false) {
    SynthFrame f;
    const SE3 T_cw = T_wc.inverse();
    std::normal_distribution<double> px(0.0, 0.3), unit(0.0, 1.0);
    std::uniform_real_distribution<double> u01(0, 1);
    std::vector<std::array<uint8_t, 32>> rows;
    for (size_t pi = 0; pi < points_.size(); ++pi) {
      const SynthPoint& sp = points_[pi];
      if (hide_objects && sp.object) continue;
      const Vec3 p_c = T_cw * sp.at(t);
      if (p_c.z() < 0.3) continue;
      const Eigen::Vector2d uv = cam_.project(p_c);
      if (uv.x() < 0 || uv.x() >= 640 || uv.y() < 0 || uv.y() >= 480) continue;
      const float u = static_cast<float>(uv.x() + px(rng_)),
                  v = static_cast<float>(uv.y() + px(rng_));
      const double z = p_c.z() + depth_noise *
                                     (0.0012 + 0.0019 * (p_c.z() - 0.4) * (p_c.z() - 0.4)) *
                                     unit(rng_);
      const int k = static_cast<int>(f.kps.size());
      cv::KeyPoint kp(u, v, 31, 0, 0, 0);
      f.kps.push_back(kp);
      f.uv.push_back({u, v});
      f.depth.push_back(static_cast<float>(z));
      f.near_depth.push_back(static_cast<float>(z));
      auto d = sp.d;
      for (int b = 0; b < flip_bits; ++b) {
        const int bit = static_cast<int>(rng_() % 256);
        d[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
      }
      rows.push_back(d);
      f.object_of.push_back(sp.object);
      f.is_static.push_back(sp.object && sp.as_dynamic ? 0 : 1);
      OutlierMatch o;
      o.keypoint = k;
      o.point_id = static_cast<uint64_t>(k) + 1;
      o.depth_m = static_cast<float>(z);
      f.mp_ids.push_back(0);
      if (sp.object && sp.as_dynamic) {
        f.has_mp.push_back(0);
      } else if (sp.object) {
        (sp.as_rotation ? f.rot : f.pos).push_back(o);
        f.has_mp.push_back(0);
      } else if (u01(rng_) < static_outlier_prob) {
        f.pos.push_back(o);
        f.has_mp.push_back(0);
      } else {
        f.has_mp.push_back(1);
        f.mp_ids.back() = pi + 1;
      }
    }
    f.desc = cv::Mat(static_cast<int>(rows.size()), 32, CV_8U);
    for (size_t i = 0; i < rows.size(); ++i)
      std::memcpy(f.desc.ptr(static_cast<int>(i)), rows[i].data(), 32);
    std::vector<int> levels(f.kps.size(), 0);
    f.grid = KeypointGrid(f.uv, levels, 0, 0, 640, 480);
    return f;
  }

  MobileFrameInput input(const SynthFrame& f, double t, const SE3& T_wc) const {
    MobileFrameInput in;
    in.timestamp = t;
    in.T_wc = T_wc;
    in.camera = &cam_;
    in.keypoints = &f.kps;
    in.undistorted = &f.uv;
    in.descriptors = &f.desc;
    in.depth_m = &f.depth;
    in.grid = &f.grid;
    in.scales = &scales_;
    in.rotation_outliers = &f.rot;
    in.position_outliers = &f.pos;
    in.has_map_point = &f.has_mp;
    in.is_static = &f.is_static;
    in.near_depth_m = &f.near_depth;
    in.map_point_ids = &f.mp_ids;
    return in;
  }

  std::vector<SynthPoint>& points() { return points_; }

 private:
  std::mt19937 rng_;
  PinholeRgbd cam_;
  std::vector<double> scales_;
  std::vector<SynthPoint> points_;
};

struct RunResult {
  int first_detection = -1;  // frame index
  std::vector<std::vector<MobileObject>> per_frame;
  MobileTrackerStats max_stats;
};

RunResult run(World& w, MobileObjectTracker& tr, int frames, double static_outlier_prob = 0.0,
              int flip_bits = 4, double depth_noise = 1.0,
              const std::function<SE3(double)>& pose = nullptr) {
  RunResult r;
  for (int i = 0; i < frames; ++i) {
    const double t = i / 30.0;
    const SE3 T_wc = pose ? pose(t) : SE3();
    const SynthFrame f = w.render(t, T_wc, static_outlier_prob, flip_bits, depth_noise);
    const auto& objs = tr.update(w.input(f, t, T_wc));
    r.per_frame.push_back(objs);
    if (!objs.empty() && r.first_detection < 0) r.first_detection = i;
    r.max_stats.candidates = std::max(r.max_stats.candidates, tr.stats().candidates);
    r.max_stats.started = std::max(r.max_stats.started, tr.stats().started);
  }
  return r;
}

}  // namespace

TEST(MobileTracker, DetectsOneObjectWithItsVelocityAndKeepsItsId) {
  World w(1);
  w.add_static(400, 3.0);
  const Vec3 v(0.2, 0, 0);
  w.add_object(1, 40, Vec3(-0.3, 0, 1.5), v);
  MobileObjectTracker tr(MobileObjectOptions{});
  const RunResult r = run(w, tr, 60, 0.02);
  ASSERT_GE(r.first_detection, 0);
  EXPECT_LE(r.first_detection, 15);
  uint64_t id = 0;
  for (size_t i = r.first_detection; i < r.per_frame.size(); ++i) {
    ASSERT_EQ(r.per_frame[i].size(), 1u) << "frame " << i;
    const MobileObject& o = r.per_frame[i][0];
    if (id == 0) id = o.id;
    EXPECT_EQ(o.id, id) << "frame " << i;
    const double t = i / 30.0;
    EXPECT_LT((o.position_w - (Vec3(-0.3, 0, 1.5) + v * t)).norm(), 0.12) << "frame " << i;
    EXPECT_GE(o.n_points, 20);
  }
  const MobileObject& last = r.per_frame.back()[0];
  EXPECT_LT((last.velocity_w - v).norm() / v.norm(), 0.1) << last.velocity_w.transpose();
  // The box holds the object's projection.
  const Vec3 c = Vec3(-0.3, 0, 1.5) + v * (59 / 30.0);
  const double u = 525 * c.x() / c.z() + 319.5;
  EXPECT_GT(u, last.box.x);
  EXPECT_LT(u, last.box.x + last.box.width);
}

TEST(MobileTracker, DepthHoppingOfStaticPointsAtThreeMetresIsNotMotion) {
  // Every static point at 3 m is an outlier in every frame; depth noise there is 14 mm per
  // frame, i.e. a 0.4 m/s "speed" between two frames.
  World w(2);
  w.add_static(500, 3.0);
  MobileObjectTracker tr(MobileObjectOptions{});
  const RunResult r = run(w, tr, 90, 1.0);
  for (size_t i = 0; i < r.per_frame.size(); ++i)
    EXPECT_TRUE(r.per_frame[i].empty()) << "frame " << i;
  // Without the noise-derived threshold the same input is full of false objects.
  MobileObjectOptions lax;
  lax.speed_sigmas = 0;
  lax.consistency_sigmas = 1e6;
  lax.max_residual_sigmas = 1e6;
  lax.max_angle_deg = 180;
  lax.report_sigmas = 0;  // and the object-level test off
  World w2(2);
  w2.add_static(500, 3.0);
  MobileObjectTracker tr2(lax);
  const RunResult r2 = run(w2, tr2, 90, 1.0);
  size_t false_frames = 0;
  for (const auto& objs : r2.per_frame) false_frames += !objs.empty();
  EXPECT_GT(false_frames, 30u);
}

TEST(MobileTracker, SlowObjectAtThreeMetresIsFoundThroughItsLongHistory) {
  World w(3);
  w.add_static(300, 4.0);
  const Vec3 v(0.02, 0, 0);
  w.add_object(1, 40, Vec3(0, 0, 3.0), v);
  MobileObjectTracker tr(MobileObjectOptions{});
  const RunResult r = run(w, tr, 90, 0.05);
  ASSERT_GE(r.first_detection, 0);
  const MobileObject& o = r.per_frame.back().at(0);
  EXPECT_LT((o.velocity_w - v).norm() / v.norm(), 0.3) << o.velocity_w.transpose();
}

TEST(MobileTracker, FastObjectIsFollowedAroundItsPrediction) {
  // 1 m/s at 1 m: 17 px per frame, twice the search radius.
  World w(4);
  w.add_static(300, 3.0);
  const Vec3 v(1.0, 0, 0);
  w.add_object(1, 40, Vec3(-0.45, 0, 1.0), v);
  MobileObjectTracker tr(MobileObjectOptions{});
  const RunResult r = run(w, tr, 25, 0.02);
  ASSERT_GE(r.first_detection, 0);
  EXPECT_LE(r.first_detection, 12);
  ASSERT_FALSE(r.per_frame[r.first_detection].empty());
  EXPECT_LT((r.per_frame[r.first_detection][0].velocity_w - v).norm(), 0.15);
}

TEST(MobileTracker, TwoObjectsSideBySideMovingApartAreTwoObjects) {
  World w(5);
  w.add_static(300, 3.0);
  w.add_object(1, 30, Vec3(-0.25, 0, 1.5), Vec3(-0.15, 0, 0));
  w.add_object(2, 30, Vec3(0.25, 0, 1.5), Vec3(0.15, 0, 0));
  MobileObjectTracker tr(MobileObjectOptions{});
  const RunResult r = run(w, tr, 40, 0.02);
  const auto& last = r.per_frame.back();
  ASSERT_EQ(last.size(), 2u);
  EXPECT_NE(last[0].id, last[1].id);
  EXPECT_LT(last[0].velocity_w.x() * last[1].velocity_w.x(), 0);
}

TEST(MobileTracker, MovingCameraSeesTheMovingObjectOnly) {
  // Camera moving 2 cm/s sideways, object 1 cm/s along the optical axis direction of travel's
  // perpendicular (the report's sensitivity test, faster here to keep the test short).
  World w(6);
  w.add_static(500, 2.5);
  const Vec3 v(0, 0, 0.05);
  w.add_object(1, 40, Vec3(0.2, 0, 1.2), v);
  MobileObjectTracker tr(MobileObjectOptions{});
  const RunResult r = run(w, tr, 90, 0.05, 4, 1.0, [](double t) {
    return SE3(Eigen::Quaterniond::Identity(), Vec3(0.02 * t, 0, 0));
  });
  ASSERT_GE(r.first_detection, 0);
  for (size_t i = r.first_detection; i < r.per_frame.size(); ++i) {
    ASSERT_EQ(r.per_frame[i].size(), 1u) << "frame " << i;
    EXPECT_LT((r.per_frame[i][0].velocity_w - v).norm(), 0.02);
  }
}

TEST(MobileTracker, DescriptorThresholdDecidesWhetherAChangingAppearanceIsFollowed) {
  // 30 bits change between frames: the strict threshold (50) follows, one that is too strict
  // (20) cannot.
  for (int th : {50, 20}) {
    World w(7);
    w.add_static(300, 3.0);
    w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0));
    MobileObjectOptions o;
    o.descriptor_threshold = th;
    MobileObjectTracker tr(o);
    const RunResult r = run(w, tr, 40, 0.0, 15);
    if (th == 50)
      EXPECT_GE(r.first_detection, 0);
    else
      EXPECT_LT(r.first_detection, 0);
  }
}

TEST(MobileTracker, SourcesDecideWhichOutliersStartCandidates) {
  for (const char* sources : {"rot_pos", "pos"}) {
    World w(8);
    w.add_static(300, 3.0);
    w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0), /*as_rotation=*/true);
    MobileObjectOptions o;
    o.sources = parse_candidate_sources(sources);
    MobileObjectTracker tr(o);
    const RunResult r = run(w, tr, 30);
    if (std::string(sources) == "rot_pos")
      EXPECT_GE(r.first_detection, 0);
    else
      EXPECT_LT(r.first_detection, 0);
  }
  // An object a keypoint filter marked dynamic never shows up as a tracking outlier: it is found
  // by default, and not with rotation and position outliers alone.
  for (const bool defaults : {true, false}) {
    World w(8);
    w.add_static(300, 3.0);
    w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0), false, /*as_dynamic=*/true);
    MobileObjectOptions o;
    if (!defaults) o.sources = parse_candidate_sources("rot_pos");
    MobileObjectTracker tr(o);
    EXPECT_EQ(run(w, tr, 30).first_detection >= 0, defaults) << "default sources: " << defaults;
  }
  EXPECT_EQ(parse_candidate_sources("rotation, position"), kSourceRotation | kSourcePosition);
  EXPECT_EQ(parse_candidate_sources("all"), 15u);
  EXPECT_EQ(candidate_sources_name(kSourcePosition | kSourceDynamic), "position,dynamic");
  EXPECT_THROW(parse_candidate_sources("position,velocity"), Error);
  EXPECT_THROW(parse_candidate_sources(""), Error);
}

TEST(MobileTracker, SeedsOnAStaticPlaneNeverStartCandidates) {
  World w(9);
  w.add_static(300, 3.0);
  w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0));
  for (auto& p : w.points())
    if (p.object) p.p0.z() = 1.5;  // flat object in the plane z = 1.5
  MobileObjectTracker tr(MobileObjectOptions{});
  StaticStructure s;
  s.planes.push_back(Eigen::Vector4d(0, 0, 1, -1.5));
  tr.set_static_structure(s);
  const RunResult r = run(w, tr, 30);
  EXPECT_LT(r.first_detection, 0);
  EXPECT_GT(tr.stats().skipped_static, 0u);
  // By map point id: the same with ids instead of a plane.
  MobileObjectTracker tr2(MobileObjectOptions{});
  StaticStructure ids;
  for (uint64_t k = 1; k < 2000; ++k) ids.point_ids.insert(k);
  tr2.set_static_structure(ids);
  World w2(9);
  w2.add_static(300, 3.0);
  w2.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0));
  EXPECT_LT(run(w2, tr2, 30).first_detection, 0);
  StaticStructure bad;
  bad.planes.push_back(Eigen::Vector4d(0, 0, 2, 0));
  EXPECT_THROW(tr2.set_static_structure(bad), Error);
}

TEST(MobileTracker, WorkPerFrameIsBounded) {
  World w(10);
  w.add_static(3000, 3.0);
  MobileObjectOptions o;
  o.max_candidates = 500;
  o.max_new_per_frame = 120;
  MobileObjectTracker tr(o);
  const RunResult r = run(w, tr, 20, 1.0);
  EXPECT_LE(r.max_stats.candidates, 500u);
  EXPECT_LE(r.max_stats.started, 120u);
  EXPECT_EQ(r.max_stats.started, 120u);
}

TEST(MobileTracker, ObjectIsDroppedAfterItWasUnseenForDropAfter) {
  World w(11);
  w.add_static(300, 3.0);
  w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0));
  MobileObjectOptions o;
  o.drop_after_s = 0.5;
  MobileObjectTracker tr(o);
  const RunResult r = run(w, tr, 30);
  ASSERT_FALSE(r.per_frame.back().empty());
  const uint64_t id = r.per_frame.back()[0].id;
  // Hidden for 0.3 s (keeps its id) and for 1 s (a new id), each time from a fresh history.
  int frame = 30;
  auto hide = [&](int n) {
    for (int i = 0; i < n; ++i, ++frame) {
      const double t = frame / 30.0;
      const SynthFrame f = w.render(t, SE3(), 0.0, 4, 1.0, true);
      EXPECT_TRUE(tr.update(w.input(f, t, SE3())).empty());
    }
  };
  auto show = [&](int n) {
    std::vector<MobileObject> last;
    for (int i = 0; i < n; ++i, ++frame) {
      const double t = frame / 30.0;
      const SynthFrame f = w.render(t, SE3());
      last = tr.update(w.input(f, t, SE3()));
    }
    return last;
  };
  hide(3);
  auto again = show(20);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].id, id);
  hide(30);
  again = show(20);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_NE(again[0].id, id);
}

TEST(MobileTracker, BadInputIsAnError) {
  World w(12);
  w.add_static(50, 2.0);
  MobileObjectTracker tr(MobileObjectOptions{});
  SynthFrame f = w.render(0, SE3());
  MobileFrameInput in = w.input(f, 0, SE3());
  in.depth_m = nullptr;
  EXPECT_THROW(tr.update(in), Error);
  std::vector<float> short_depth(3, 1.0f);
  in.depth_m = &short_depth;
  EXPECT_THROW(tr.update(in), Error);
  in = w.input(f, 0, SE3());
  tr.update(in);
  EXPECT_THROW(tr.update(in), Error);  // same timestamp again
  std::vector<OutlierMatch> wild(1);
  wild[0].keypoint = 100000;
  in = w.input(f, 1, SE3());
  in.position_outliers = &wild;
  EXPECT_THROW(tr.update(in), Error);
  MobileObjectOptions o;
  o.min_seen = 9;
  EXPECT_THROW(o.validate(), Error);
  o = MobileObjectOptions{};
  o.group_radius_m = 0;
  EXPECT_THROW(MobileObjectTracker{o}, Error);
}

TEST(MobileTracker, OptionsFromSettingsUseTheSchemaDefaults) {
  Settings s;
  s.set("MobileObjects.Sources", "pos");
  s.set("MobileObjects.DescriptorThreshold", "100");
  const MobileObjectOptions o = MobileObjectOptions::from_settings(s);
  EXPECT_TRUE(o.enabled);
  EXPECT_EQ(o.sources, static_cast<unsigned>(kSourcePosition));
  EXPECT_EQ(o.descriptor_threshold, 100);
  EXPECT_EQ(o.min_seen, 6);
  EXPECT_EQ(o.seen_window, 8);
  s.set("MobileObjects.Sources", "position,wheels");
  EXPECT_THROW(MobileObjectOptions::from_settings(s), Error);
}

TEST(MobileTracker, MarksTheKeypointsOfMobileObjectsBeforeTracking) {
  World w(13);
  w.add_static(400, 3.0);
  w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0));
  MobileObjectTracker tr(MobileObjectOptions{});
  const RunResult r = run(w, tr, 30, 0.02);
  ASSERT_FALSE(r.per_frame.back().empty());
  const double t = 30 / 30.0;
  const SynthFrame f = w.render(t, SE3());
  std::vector<uint8_t> is_static(f.kps.size(), 1);
  const size_t marked = tr.mark_dynamic(w.input(f, t, SE3()), is_static);
  size_t object_kps = 0, object_marked = 0, static_marked = 0;
  for (size_t k = 0; k < f.kps.size(); ++k) {
    if (f.object_of[k]) {
      ++object_kps;
      object_marked += !is_static[k];
    } else {
      static_marked += !is_static[k];
    }
  }
  EXPECT_EQ(marked, object_marked + static_marked);
  EXPECT_GE(object_marked, object_kps * 9 / 10);
  EXPECT_LE(static_marked, 10u);  // static points behind the box are 1.5 m deeper: kept
  // Nothing is marked without objects, and the tracker's state is unchanged by marking.
  MobileObjectTracker fresh(MobileObjectOptions{});
  std::vector<uint8_t> all(f.kps.size(), 1);
  EXPECT_EQ(fresh.mark_dynamic(w.input(f, t, SE3()), all), 0u);
  std::vector<uint8_t> wrong(3, 1);
  EXPECT_THROW(tr.mark_dynamic(w.input(f, t, SE3()), wrong), Error);
}

TEST(MobileTracker, StaticPointsMovedByAPoseErrorAreNoObject) {
  // The estimated camera pose drifts sideways at 3 cm/s while the camera stands still: every
  // static point appears to move at 3 cm/s in the world, and a third of them are outliers
  // (candidates) in every frame. The followed static map points measure that apparent motion,
  // so only the box, moving 10 cm/s against them, is reported.
  auto run_drift = [](bool with_controls, int& false_frames, int& box_frames) {
    World w(11);
    w.add_static(500, 1.6);
    w.add_object(1, 40, Vec3(-0.3, 0, 1.2), Vec3(0.1, 0, 0));
    MobileObjectTracker tr(MobileObjectOptions{});
    false_frames = box_frames = 0;
    for (int i = 0; i < 90; ++i) {
      const double t = i / 30.0;
      const SynthFrame f = w.render(t, SE3(), 0.33);
      const SE3 T_est(Mat3::Identity(), Vec3(0.03 * t, 0, 0));
      MobileFrameInput in = w.input(f, t, T_est);
      if (!with_controls) in.map_point_ids = nullptr;
      for (const MobileObject& o : tr.update(in)) {
        const bool box = std::abs(o.position_w.z() - 1.2) < 0.2;
        (box ? box_frames : false_frames) += 1;
        if (!box && with_controls)
          ADD_FAILURE() << "frame " << i << " object " << o.id << " at " << o.position_w.transpose()
                        << " v " << o.velocity_w.transpose() << " sigmas " << o.sigmas << " n "
                        << o.n_points;
      }
    }
  };
  int false_frames = 0, box_frames = 0;
  run_drift(true, false_frames, box_frames);
  EXPECT_EQ(false_frames, 0);
  EXPECT_GT(box_frames, 45);
  // Without the camera-pose term the drifting background is an object.
  run_drift(false, false_frames, box_frames);
  EXPECT_GT(false_frames, 20);
}

TEST(MobileTracker, KeypointsBeyondADepthEdgeAreNoCandidates) {
  // The object's keypoints sit where a patch reaches a surface 0.5 m nearer (T-junctions at an
  // occluder's edge): they never start candidates, so nothing is reported.
  auto reports = [](double edge_gap) {
    World w(12);
    w.add_static(300, 3.0);
    w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0));
    MobileObjectOptions o;
    o.edge_gap_rel = edge_gap;
    MobileObjectTracker tr(o);
    int n = 0;
    size_t skipped = 0;
    for (int i = 0; i < 60; ++i) {
      const double t = i / 30.0;
      SynthFrame f = w.render(t, SE3(), 0.02);
      for (size_t k = 0; k < f.kps.size(); ++k)
        if (f.object_of[k]) f.near_depth[k] = f.depth[k] - 0.5f;
      n += static_cast<int>(tr.update(w.input(f, t, SE3())).size());
      skipped += tr.stats().skipped_edge;
    }
    return std::make_pair(n, skipped);
  };
  const auto on = reports(0.1);
  EXPECT_EQ(on.first, 0);
  EXPECT_GT(on.second, 0u);
  const auto off = reports(0.0);
  EXPECT_GT(off.first, 20);
  EXPECT_EQ(off.second, 0u);
}

TEST(MobileTracker, AnObjectThatStopsIsRetired) {
  World w(13);
  w.add_static(400, 3.0);
  w.add_object(1, 40, Vec3(-0.3, 0, 1.5), Vec3(0.2, 0, 0));
  for (auto& p : w.points())
    if (p.object) p.stop_t = 1.5;  // stands still from 1.5 s
  MobileObjectTracker tr(MobileObjectOptions{});
  int retired_at = -1, reported_after = 0;
  uint64_t id = 0;
  for (int i = 0; i < 150; ++i) {
    const double t = i / 30.0;
    const SynthFrame f = w.render(t, SE3(), 0.02);
    const auto& objs = tr.update(w.input(f, t, SE3()));
    if (i < 45 && !objs.empty()) id = objs[0].id;
    for (const MobileObject& e : tr.ended())
      if (e.state == MobileObjectState::kRetired && retired_at < 0) {
        EXPECT_EQ(e.id, id);
        retired_at = i;
      }
    if (retired_at >= 0 && i > retired_at) reported_after += static_cast<int>(objs.size());
  }
  ASSERT_NE(id, 0u);
  ASSERT_GE(retired_at, 45) << "retired while moving";
  EXPECT_LE(retired_at, 45 + 75) << "a stopped object must be retired within its window";
  EXPECT_EQ(reported_after, 0);
}

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Renderer geometry against analytic projection and ray casting, and the Kinect-like depth model
// (noise growing with z^2, range limits, grazing angles), colour noise and motion blur.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/camera.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/world.h"
#include "sim_test_util.h"

namespace motionslam::sim {
namespace {
using testing::empty_room;
using testing::ray_box;
using testing::static_box;

// Mean and standard deviation of (sensor depth - true depth) over the pixels with a reading.
struct ErrStats {
  double mean = 0, sd = 0;
  long n = 0;
};
ErrStats depth_error(const RenderedFrame& f) {
  double s = 0, s2 = 0;
  long n = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      const uint16_t r = f.depth.at<uint16_t>(v, u);
      if (!r) continue;
      const double e = r / f.depth_factor - f.depth_true_m.at<float>(v, u);
      s += e;
      s2 += e * e;
      ++n;
    }
  ErrStats st;
  st.n = n;
  if (n) {
    st.mean = s / n;
    st.sd = std::sqrt(std::max(0.0, s2 / n - st.mean * st.mean));
  }
  return st;
}

RenderedFrame render_once(const Scenario& s, double t = 0, uint64_t stream = 0) {
  const World w(s);
  Renderer r(w);
  return r.render(w, t, w.camera_pose(t), stream);
}

TEST(Renderer, FrontoParallelWallDepthIsExact) {
  // The far wall (x = 3) fills the whole view; its depth along the optical axis is 3 - x.
  for (double x : {2.0, 0.5, -0.5}) {
    SCOPED_TRACE(x);
    Scenario s = empty_room(Vec3(x, 0.1, 3.0), Vec3(3, 0.1, 3.0));
    s.room.size = Vec3(6, 8, 6);  // tall and wide enough for the wall to fill the view
    const RenderedFrame f = render_once(s);
    const double d = 3.0 - x;
    const auto expected_raw = static_cast<uint16_t>(std::lround(d * 5000));
    int bad_true = 0, bad_raw = 0;
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u) {
        bad_true += std::abs(f.depth_true_m.at<float>(v, u) - d) > 1e-5;
        bad_raw += f.depth.at<uint16_t>(v, u) != expected_raw;
      }
    EXPECT_EQ(bad_true, 0);
    EXPECT_EQ(bad_raw, 0);
    EXPECT_EQ(cv::countNonZero(f.instances), 0);
  }
}

TEST(Renderer, BoxCornersProjectWherePinholeSays) {
  // A box seen face-on from its mid-height: its mask is exactly the projected front face.
  Scenario s = empty_room(Vec3(-1.5, 0.1, 0.4), Vec3(3, 0.1, 0.4));
  s.objects.push_back(static_box(Vec3(1.0, 0.0, 0.0), Vec3(0.4, 0.6, 0.8)));
  const World w(s);
  Renderer r(w);
  const SE3 T_wc = w.camera_pose(0);
  const RenderedFrame f = r.render(w, 0, T_wc);
  const PinholeRgbd cam = s.pinhole();
  const SE3 T_cw = T_wc.inverse();
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (double y : {-0.3, 0.3})
    for (double z : {0.0, 0.8}) {
      const Eigen::Vector2d px = cam.project(T_cw * Vec3(0.8, y, z));
      umin = std::min(umin, px.x()), umax = std::max(umax, px.x());
      vmin = std::min(vmin, px.y()), vmax = std::max(vmax, px.y());
    }
  int u0 = 1 << 20, u1 = -1, v0 = 1 << 20, v1 = -1, n = 0;
  for (int v = 0; v < f.instances.rows; ++v)
    for (int u = 0; u < f.instances.cols; ++u)
      if (f.instances.at<uint8_t>(v, u) == 1) {
        u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v), ++n;
      }
  EXPECT_EQ(u0, static_cast<int>(std::ceil(umin)));
  EXPECT_EQ(u1, static_cast<int>(std::floor(umax)));
  EXPECT_EQ(v0, static_cast<int>(std::ceil(vmin)));
  EXPECT_EQ(v1, static_cast<int>(std::floor(vmax)));
  EXPECT_EQ(n, (u1 - u0 + 1) * (v1 - v0 + 1));  // a face-on rectangle fills its box
  // Its depth is the distance to the front face.
  EXPECT_NEAR(f.depth_true_m.at<float>((v0 + v1) / 2, (u0 + u1) / 2), 0.8 + 1.5, 1e-5);
}

TEST(Renderer, InstanceMaskAndDepthMatchRayCasting) {
  // Rotated boxes seen from above and aside (several faces visible), one partly out of view, one
  // close enough to be cut by the image border.
  struct Case {
    Vec3 cam, look, box, size;
    double yaw;
  };
  const Case cases[] = {
      {{-1.8, 0.7, 1.5}, {1.0, -0.2, 0.3}, {0.6, -0.1, 0.0}, {0.7, 0.5, 0.9}, 33.0},
      {{-2.0, -1.0, 0.6}, {2.0, 1.5, 0.9}, {0.2, 1.4, 0.0}, {0.5, 1.2, 1.6}, -71.0},
      {{0.0, 0.0, 1.0}, {2.0, 0.3, 0.2}, {0.8, -0.2, 0.0}, {0.4, 0.4, 0.7}, 12.0},
  };
  for (const Case& c : cases) {
    Scenario s = empty_room(c.cam, c.look);
    s.objects.push_back(static_box(c.box, c.size, c.yaw));
    const World w(s);
    Renderer r(w);
    const SE3 T_wc = w.camera_pose(0);
    const RenderedFrame f = r.render(w, 0, T_wc);
    const ObjectState box = w.object_state(1, 0);
    const PinholeRgbd cam = s.pinhole();
    int expected = 0, mismatched = 0, depth_bad = 0;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const Vec3 ray_c = cam.unproject(u, v, 1.0);
        const Vec3 d_w = (T_wc.rotation() * ray_c).normalized();
        const double t = ray_box(T_wc.translation(), d_w, box.T_wo, c.size);
        const bool hit = std::isfinite(t);
        expected += hit;
        mismatched += hit != (f.instances.at<uint8_t>(v, u) == 1);
        if (hit) {
          const double z = t / ray_c.norm();  // depth along the optical axis
          depth_bad += std::abs(f.depth_true_m.at<float>(v, u) - z) > 1e-4;
        }
      }
    EXPECT_GT(expected, 5000);
    EXPECT_EQ(mismatched, 0) << "of " << expected << " box pixels";
    EXPECT_EQ(depth_bad, 0);
  }
}

TEST(Renderer, DepthNoiseGrowsWithZSquared) {
  // Walls at 1.5 m and 3.5 m: the error's standard deviation follows sigma(z) and its scale.
  double measured[2];
  const double dist[2] = {1.5, 3.5};
  for (int i = 0; i < 2; ++i) {
    Scenario s = empty_room(Vec3(3 - dist[i], 0, 3.0), Vec3(3, 0, 3.0));
    s.room.size = Vec3(6, 8, 6);
    s.sensor.depth_noise = 1;
    const ErrStats e = depth_error(render_once(s));
    EXPECT_EQ(e.n, 640 * 480);
    EXPECT_NEAR(e.mean, 0, 0.05 * kinect_depth_sigma(dist[i]));
    EXPECT_NEAR(e.sd, kinect_depth_sigma(dist[i]), 0.03 * kinect_depth_sigma(dist[i]));
    measured[i] = e.sd;
    s.sensor.depth_noise = 2;
    EXPECT_NEAR(depth_error(render_once(s)).sd, 2 * kinect_depth_sigma(dist[i]),
                0.06 * kinect_depth_sigma(dist[i]));
  }
  EXPECT_NEAR(measured[1] / measured[0], kinect_depth_sigma(3.5) / kinect_depth_sigma(1.5), 0.3);
  EXPECT_GT(measured[1] / measured[0], 4.5);  // z^2 growth, not linear (which would be 2.3)
}

TEST(Renderer, NoReadingBeyondRangeOrBelowMinimum) {
  Scenario s = empty_room(Vec3(-1.5, 0, 3.0), Vec3(3, 0, 3.0));  // far wall at 4.5 m
  s.room.size = Vec3(6, 8, 6);                                   // so that it fills the view
  s.sensor.depth_max_m = 4.4;
  EXPECT_EQ(cv::countNonZero(render_once(s).depth), 0);
  s.sensor.depth_max_m = 4.6;
  EXPECT_EQ(cv::countNonZero(render_once(s).depth), 640 * 480);
  // With noise, readings near the limit are dropped, never written beyond it.
  s.sensor.depth_max_m = 4.5;
  s.sensor.depth_noise = 1;
  const RenderedFrame f = render_once(s);
  double max_raw = 0;
  cv::minMaxLoc(f.depth, nullptr, &max_raw);
  EXPECT_LE(max_raw, 4.5 * 5000);
  const int n = cv::countNonZero(f.depth);
  EXPECT_GT(n, 640 * 480 * 0.4);
  EXPECT_LT(n, 640 * 480 * 0.6);
  // Nearer than depth_min_m: nothing.
  Scenario near = empty_room(Vec3(2.7, 0, 1.4), Vec3(3, 0, 1.4));  // wall at 0.3 m
  EXPECT_EQ(cv::countNonZero(render_once(near).depth), 0);
}

TEST(Renderer, NoReadingAtGrazingAngles) {
  // A camera just above the floor, looking along it: the floor far away is seen at grazing angles.
  for (double max_deg : {78.0, 70.0}) {
    SCOPED_TRACE(max_deg);
    Scenario s = empty_room(Vec3(-2.5, 0, 0.3), Vec3(3, 0, 0.3));
    s.sensor.max_incidence_deg = max_deg;
    s.sensor.depth_max_m = 13;
    const World w(s);
    Renderer r(w);
    const SE3 T_wc = w.camera_pose(0);
    const RenderedFrame f = r.render(w, 0, T_wc);
    const PinholeRgbd cam = s.pinhole();
    int floor_px = 0, wrong = 0, none = 0;
    for (int v = 241; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const Vec3 d = (T_wc.rotation() * cam.unproject(u, v, 1.0)).normalized();
        const double t = -T_wc.translation().z() / d.z();  // ray meets the floor
        const Vec3 p = T_wc.translation() + t * d;
        if (std::abs(p.x()) > 2.95 || std::abs(p.y()) > 2.45) continue;  // not the floor
        const double angle = std::acos(std::abs(d.z())) * 180 / M_PI;
        if (std::abs(angle - max_deg) < 0.3) continue;
        ++floor_px;
        const bool reading = f.depth.at<uint16_t>(v, u) != 0;
        none += !reading;
        wrong += reading == (angle > max_deg);
      }
    EXPECT_GT(floor_px, 50000);
    EXPECT_GT(none, 1000);
    EXPECT_EQ(wrong, 0);
  }
}

TEST(Renderer, SameInputsGiveSameBytesAndStreamsDiffer) {
  Scenario s = testing::empty_room();
  s.room.furniture = "standard";
  s.sensor.depth_noise = 1;
  s.sensor.edge_dropout = 0.5;
  s.objects.push_back(static_box(Vec3(0.5, 0, 0), Vec3(0.5, 0.5, 0.5)));
  const World w(s);
  Renderer r1(w), r2(w);
  const SE3 T = w.camera_pose(0);
  const RenderedFrame a = r1.render(w, 0, T, 7), b = r2.render(w, 0, T, 7),
                      c = r1.render(w, 0, T, 8);
  auto same = [](const cv::Mat& x, const cv::Mat& y) {
    return x.size() == y.size() && x.type() == y.type() && cv::norm(x, y, cv::NORM_INF) == 0;
  };
  EXPECT_TRUE(same(a.color, b.color));
  EXPECT_TRUE(same(a.depth, b.depth));
  EXPECT_TRUE(same(a.instances, b.instances));
  EXPECT_TRUE(same(a.color, c.color));   // no colour noise: colour does not depend on the stream
  EXPECT_FALSE(same(a.depth, c.depth));  // depth noise does
  // Another seed, other noise.
  Renderer r3(s.pinhole(), s.sensor, 12345);
  EXPECT_FALSE(same(a.depth, r3.render(w, 0, T, 7).depth));
}

TEST(Renderer, ColourNoiseHasTheConfiguredSigma) {
  Scenario s = testing::empty_room();
  s.room.furniture = "standard";
  const RenderedFrame clean = render_once(s);
  s.sensor.color_noise = 6;
  const RenderedFrame noisy = render_once(s, 0, 3);
  cv::Mat diff;
  cv::subtract(noisy.color, clean.color, diff, cv::noArray(), CV_32FC3);
  cv::Scalar mean, sd;
  cv::meanStdDev(diff.reshape(1), mean, sd);
  EXPECT_NEAR(mean[0], 0, 0.2);
  EXPECT_NEAR(sd[0], 6, 0.3);
  EXPECT_TRUE(cv::norm(noisy.depth, clean.depth, cv::NORM_INF) == 0);
}

TEST(Renderer, MotionBlurSmearsColourOnly) {
  Scenario s = testing::empty_room();
  ObjectSpec box = static_box(Vec3(0.5, 0.6, 0.5), Vec3(0.4, 0.4, 0.6));
  box.motion = "linear";
  box.velocity = Vec3(0, -1.5, 0);
  s.objects.push_back(box);
  const RenderedFrame sharp = render_once(s, 0.5);
  s.sensor.motion_blur_samples = 5;
  s.sensor.exposure_s = 0.03;
  const RenderedFrame blurred = render_once(s, 0.5);
  EXPECT_TRUE(cv::norm(sharp.depth, blurred.depth, cv::NORM_INF) == 0);
  EXPECT_TRUE(cv::norm(sharp.instances, blurred.instances, cv::NORM_INF) == 0);
  cv::Mat diff, grey;
  cv::absdiff(sharp.color, blurred.color, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  // Changed pixels: about the area the box sweeps in 30 ms (4.5 cm), nothing on the still walls.
  const int changed = cv::countNonZero(grey > 8);
  EXPECT_GT(changed, 2000);
  EXPECT_LT(changed, 60000);
}

TEST(Renderer, ToRgbdGivesMetres) {
  const Scenario s = empty_room(Vec3(0.5, 0, 1.4), Vec3(3, 0, 1.4));
  const RgbdImage im = render_once(s).to_rgbd(12.5);
  EXPECT_EQ(im.timestamp, 12.5);
  EXPECT_EQ(im.color.type(), CV_8UC3);
  EXPECT_EQ(im.depth_m.type(), CV_32FC1);
  EXPECT_NEAR(im.depth_m.at<float>(240, 320), 2.5, 1e-4);
}

}  // namespace
}  // namespace motionslam::sim

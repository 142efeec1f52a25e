// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Renders a sim::World to what an RGB-D camera gives: colour, depth with a Kinect-like noise
/// model, and the instance id of every pixel. A z-buffer rasteriser over textured planar quads
/// (perspective-correct, bilinear, mip-mapped, flat shading per face), plus the world's cut-outs
/// of real people as upright billboards facing the camera (their real colour, unshaded, and their
/// depth relief); one core, no threads. With a background the world has no room: pixels without
/// an object are black with depth 0, ready for composite_over (background.h).
/// Usable live (e.g. by a robot simulator that computes its own camera poses): no files.

#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "motionslam/core/camera.h"
#include "motionslam/core/rgbd_image.h"
#include "motionslam/core/se3.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/world.h"

namespace motionslam::sim {

/// One rendered view.
struct RenderedFrame {
  cv::Mat color;         ///< CV_8UC3, BGR
  cv::Mat depth;         ///< CV_16UC1 sensor depth, depth_factor units per metre, 0 = no reading
  cv::Mat depth_true_m;  ///< CV_32FC1 exact z (along the optical axis, m) of the visible surface
  cv::Mat instances;     ///< CV_8UC1 object id per pixel (World ids), 0 = static scene
  double depth_factor = 5000;  ///< of `depth`

  /// Colour and sensor depth in metres, as the library consumes them.
  RgbdImage to_rgbd(double timestamp) const;
};

/// Standard deviation (m) of Kinect depth noise at depth z (m): 0.0012 + 0.0019 (z - 0.4)^2
/// (Nguyen, Izadi and Lovell 2012), before SensorSpec::depth_noise scales it.
double kinect_depth_sigma(double z_m);

/// Owns its scratch buffers: use one Renderer per thread (the World may be shared).
class Renderer {
 public:
  /// `camera`: intrinsics and image size (distortion is ignored: ideal pinhole); `sensor`: depth
  /// model and colour effects; `seed`: seed of every noise draw.
  Renderer(const PinholeRgbd& camera, const SensorSpec& sensor, uint64_t seed);
  /// The camera, sensor and seed of a world's scenario.
  explicit Renderer(const World& world);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  /// Renders `world` at time t (s) from the camera pose T_wc. Noise comes from the stream
  /// `stream` of the seed (sequences pass the frame index), so the output bytes depend only on
  /// (world, t, T_wc, seed, stream). With motion blur on (sensor.motion_blur_samples > 1) the
  /// colour averages sub-frames over [t - exposure_s, t], the camera moving from
  /// `T_wc_exposure_start` (if given, else held still) to T_wc; depth and instances are at t.
  /// `out`'s images are reused when their size and type already fit.
  void render(const World& world, double t, const SE3& T_wc, uint64_t stream, RenderedFrame& out,
              const SE3* T_wc_exposure_start = nullptr);
  RenderedFrame render(const World& world, double t, const SE3& T_wc, uint64_t stream = 0);

  const PinholeRgbd& camera() const;
  const SensorSpec& sensor() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionslam::sim

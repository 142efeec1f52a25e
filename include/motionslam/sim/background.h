// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A real static RGB-D sequence (TUM layout with groundtruth.txt) as the background of a
/// composite: its ground-truth poses are the camera path, its colour and depth are what the
/// objects are drawn over (composite_over). Frames: the background's own (`b`, as in its
/// groundtruth.txt) and the scenario's world (`w`: z up, floor at z = 0, x along the cameras'
/// mean viewing direction, origin on the floor below the mean camera centre); T_bw maps the
/// second into the first. Time: seconds since output frame 0.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/core/rgbd_image.h"
#include "motionslam/core/se3.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/scenario.h"

namespace motionslam::sim {

namespace detail {
struct Ground;
}

class Background {
 public:
  /// Opens the background of `s` (s.background.enabled()): reads its lists and groundtruth.txt,
  /// checks that every frame used exists, has a ground-truth pose, and that the first one read
  /// has the size of s.camera; estimates up and the floor when the scenario leaves them open.
  /// Throws Error naming the key (background.*, frames, camera.*) or the file.
  explicit Background(const Scenario& s);

  /// Number of output frames (the scenario's).
  int frames() const { return static_cast<int>(index_.size()); }
  /// Index in the background sequence of output frame i (first + i, or still_frame).
  int source_index(int i) const { return index_.at(static_cast<size_t>(i)); }
  /// Time of output frame i (s since frame 0).
  double time_s(int i) const { return time_.at(static_cast<size_t>(i)); }
  /// Timestamp text of output frame i: the background's ("1.033333"), or t0 + i / fps when still.
  const std::string& stamp_text(int i) const { return stamp_.at(static_cast<size_t>(i)); }
  /// Ground-truth pose of output frame i, background world frame (camera to world).
  const SE3& T_bc(int i) const { return T_bc_.at(static_cast<size_t>(i)); }
  /// The scenario's world in the background's world frame: p_b = T_bw * p_w.
  const SE3& T_bw() const { return T_bw_; }
  /// Pose of output frame i in the scenario's world.
  SE3 T_wc(int i) const { return T_bw_.inverse() * T_bc(i); }

  /// Unit up direction in the background's frame, and where it came from: "given",
  /// "surfaces" (normals of horizontal surfaces) or "cameras" (the mean image up, when too few
  /// horizontal surfaces are seen).
  const Vec3& up_b() const { return up_b_; }
  const std::string& up_source() const { return up_source_; }
  /// Height of the mean camera centre above the floor (m), and where it came from: "given",
  /// "seen" (the lowest horizontal surface seen, at least 0.8 m below the cameras) or "assumed"
  /// (1.4 m). Up and the floor are estimated from 30 frames spread over the whole background
  /// sequence, so that every segment and still frame of one recording shares them.
  double camera_height_m() const { return camera_height_m_; }
  const std::string& floor_source() const { return floor_source_; }

  /// Colour (BGR) and depth (m, 0 = no reading) of output frame i. Throws Error naming the file
  /// for an unreadable image or one of another size than the camera's.
  RgbdImage load(int i) const;

 private:
  void set_world(const BackgroundSpec& b, const detail::Ground& g);

  std::string dir_;
  int width_ = 0, height_ = 0;
  double depth_factor_ = 1000;
  std::vector<int> index_;
  std::vector<double> time_;
  std::vector<std::string> stamp_, rgb_path_, depth_path_;
  std::vector<SE3> T_bc_;
  SE3 T_bw_;
  Vec3 up_b_{0, 0, 1};
  std::string up_source_ = "cameras", floor_source_ = "assumed";
  double camera_height_m_ = 1.4;
};

/// Composites rendered objects over a real frame, pixel by pixel: where the render has an object
/// (instances > 0) nearer than the real reading `depth_m` (m), or the real reading is 0, the
/// object's colour, sensor depth and id stay; everywhere else `frame` takes the real colour, the
/// real depth (in frame.depth_factor units, rounded) and id 0. A real pixel without a reading
/// counts, for this test only, as the nearest reading within `hole_fill_px` pixels (a square
/// window), so that objects behind a real surface do not show through the small holes of its
/// depth; 0 = holes never occlude. frame.depth_true_m becomes the depth of what is seen (the real
/// reading where the real scene wins). Sizes must agree.
void composite_over(const cv::Mat& color, const cv::Mat& depth_m, int hole_fill_px,
                    RenderedFrame& frame);

}  // namespace motionslam::sim

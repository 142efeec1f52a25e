// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// One RGB-D frame ready for tracking: ORB keypoints (as detected and undistorted), descriptors,
/// the depth of each keypoint, the virtual-stereo right coordinate u_r = u - bf / z, close/far
/// flags, a grid for "keypoints near (u, v)" and the per-keypoint static/dynamic verdict that the
/// keypoint filters write (1 = static; filters mark, they never erase).

#include <cstdint>
#include <functional>
#include <vector>

#include "motionslam/core/camera.h"
#include "motionslam/core/rgbd_image.h"
#include "motionslam/core/se3.h"
#include "motionslam/feature/keypoint_grid.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/map/map_point.h"

namespace motionslam {

/// The undistorted bounds of `cam`'s image (px): the extreme undistorted positions of its four
/// corners ([0, width] x [0, height] without distortion). Keyframes' search grids span these.
void undistorted_image_bounds(const PinholeRgbd& cam, float& x0, float& x1, float& y0, float& y1);

class Frame {
 public:
  /// Extracts features from `img` and reads each keypoint's depth. Throws Error when the colour
  /// or depth image is missing, of the wrong type, or the two sizes differ.
  Frame(const RgbdImage& img, const PinholeRgbd& cam, const OrbExtractor& orb, uint64_t id);
  /// Returns the depth image (CV_32FC1 metres, the colour's size) when the frame needs it.
  using DepthSource = std::function<cv::Mat()>;
  /// The same with the depth fetched late: `depth_m` is called once, after the ORB extraction of
  /// `color` (8-bit grey or BGR), so that a caller can still be decoding it meanwhile. The
  /// result is identical to the first constructor's with that depth. Exceptions from `depth_m`
  /// propagate.
  /// `scratch` (optional) keeps the extraction's pyramid and candidates for refill().
  Frame(const cv::Mat& color, double timestamp, const DepthSource& depth_m, const PinholeRgbd& cam,
        const OrbExtractor& orb, uint64_t id, OrbScratch* scratch = nullptr);

  /// Extracts the frame's features again outside discs around the keypoints `keep` (radius
  /// the larger of `radius_px` and half the keypoint's patch, px; gaps between discs narrower
  /// than 2 x `radius_px` closed), so that the whole feature budget lands elsewhere; the `keep`
  /// keypoints are appended after the new ones. Returns
  /// their new indices. `depth_m`: the depth the frame was made with. Verdicts, map points and
  /// outlier flags are reset (call before tracking). `scratch`: the one the frame was made
  /// with (saves the pyramid and FAST); null: extracted from the frame's image again.
  std::vector<size_t> refill(const OrbExtractor& orb, const std::vector<size_t>& keep,
                             float radius_px, const cv::Mat& depth_m,
                             OrbScratch* scratch = nullptr);

  uint64_t id() const { return id_; }
  double timestamp() const { return timestamp_; }  ///< seconds
  size_t size() const { return keypoints_.size(); }

  const std::vector<cv::KeyPoint>& keypoints() const { return keypoints_; }     ///< as detected
  const std::vector<cv::Point2f>& undistorted() const { return undistorted_; }  ///< px
  const cv::Mat& descriptors() const { return descriptors_; }  ///< 32 bytes per keypoint
  /// Depth of keypoint i (m), read at the detected position; 0 = no reading.
  float depth(size_t i) const { return depth_[i]; }
  /// The same for every keypoint.
  const std::vector<float>& depths() const { return depth_; }
  /// The nearest valid depth (m) within keypoint i's descriptor patch (radius size / 2 around
  /// the detected position, sampled on 8 rays), at most depth(i); 0 when depth(i) is 0. Much
  /// nearer than depth(i): the keypoint lies on the far side of a depth edge, where its patch
  /// shows the occluding surface's edge (a T-junction that moves with that surface).
  float near_depth(size_t i) const { return near_depth_[i]; }
  /// Virtual right coordinate of keypoint i (px), < 0 when it has no depth.
  float u_right(size_t i) const { return u_right_[i]; }
  /// Depth below ThDepth (close points are created directly from depth).
  bool is_close(size_t i) const { return depth_[i] > 0 && depth_[i] < th_depth_m_; }
  /// Camera-frame point of keypoint i (needs depth > 0), metres.
  Vec3 unproject(size_t i) const;
  /// Indices of keypoints within `radius` px of (u, v) in undistorted coordinates, levels in
  /// [min_level, max_level] (max_level < 0: any).
  std::vector<int> in_area(float u, float v, float radius, int min_level = 0,
                           int max_level = -1) const {
    return grid_.in_area(u, v, radius, min_level, max_level);
  }
  const KeypointGrid& grid() const { return grid_; }
  /// Undistorted image bounds [x0, x1) x [y0, y1), pixels.
  cv::Rect2f bounds() const { return {min_x_, min_y_, max_x_ - min_x_, max_y_ - min_y_}; }
  float th_depth_m() const { return th_depth_m_; }
  /// Whether an undistorted position lies inside the image (its undistorted bounds).
  bool in_image(float u, float v) const {
    return u >= min_x_ && u < max_x_ && v >= min_y_ && v < max_y_;
  }

  /// Pyramid scale of each level and 1 / sigma^2 (sigma = scale) for the optimisers.
  const std::vector<double>& scales() const { return scales_; }
  double inv_sigma2(size_t i) const;

  /// Keypoint filters' verdicts: 1 static (default), 0 dynamic.
  std::vector<uint8_t>& is_static() { return is_static_; }
  const std::vector<uint8_t>& is_static() const { return is_static_; }

  const PinholeRgbd& camera() const { return cam_; }
  /// Grey image (kept for the filters and optical flow; shares data with no caller).
  const cv::Mat& gray() const { return gray_; }

  /// Map point matched to each keypoint (null: none) and whether pose optimisation rejected the
  /// match (1 = position outlier). Written by the tracker.
  std::vector<MapPointPtr>& map_points() { return map_points_; }
  const std::vector<MapPointPtr>& map_points() const { return map_points_; }
  std::vector<uint8_t>& outlier() { return outlier_; }
  const std::vector<uint8_t>& outlier() const { return outlier_; }

  /// World-to-camera pose, once tracking has set it.
  bool has_pose() const { return has_pose_; }
  const SE3& T_cw() const { return T_cw_; }
  void set_pose(const SE3& T_cw) {
    T_cw_ = T_cw;
    has_pose_ = true;
  }

 private:
  void set_features(OrbFeatures f, const cv::Mat& depth_m);

  uint64_t id_;
  double timestamp_;
  PinholeRgbd cam_;
  float th_depth_m_;
  std::vector<cv::KeyPoint> keypoints_;
  std::vector<cv::Point2f> undistorted_;
  cv::Mat descriptors_;
  std::vector<float> depth_, near_depth_, u_right_;
  std::vector<uint8_t> is_static_;
  KeypointGrid grid_;
  float min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0;
  std::vector<double> scales_;
  cv::Mat gray_;
  std::vector<MapPointPtr> map_points_;
  std::vector<uint8_t> outlier_;
  SE3 T_cw_;
  bool has_pose_ = false;
};

/// The nearest valid depth (m) of `depth_m` (CV_32FC1) within `radius` px of `centre`, sampled
/// at 24 points on 8 rays, and never more than `depth_at_centre`.
float nearest_depth_in_patch(const cv::Mat& depth_m, cv::Point2f centre, float radius,
                             float depth_at_centre);

}  // namespace motionslam

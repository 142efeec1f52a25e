// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/map/frame.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"

namespace motionslam {

void undistorted_image_bounds(const PinholeRgbd& cam, float& x0, float& x1, float& y0, float& y1) {
  if (!cam.has_distortion()) {
    x0 = 0, y0 = 0, x1 = static_cast<float>(cam.width), y1 = static_cast<float>(cam.height);
    return;
  }
  std::vector<cv::Point2f> c = {{0, 0},
                                {static_cast<float>(cam.width), 0},
                                {0, static_cast<float>(cam.height)},
                                {static_cast<float>(cam.width), static_cast<float>(cam.height)}};
  std::vector<cv::Point2f> u;
  cv::undistortPoints(c, u, cam.K(), cam.dist_coeffs(), cv::noArray(), cam.K());
  x0 = std::min(u[0].x, u[2].x), x1 = std::max(u[1].x, u[3].x);
  y0 = std::min(u[0].y, u[1].y), y1 = std::max(u[2].y, u[3].y);
}

Frame::Frame(const RgbdImage& img, const PinholeRgbd& cam, const OrbExtractor& orb, uint64_t id)
    : Frame(
          img.color, img.timestamp, [&img] { return img.depth_m; }, cam, orb, id) {}

Frame::Frame(const cv::Mat& color, double timestamp, const DepthSource& depth_m,
             const PinholeRgbd& cam, const OrbExtractor& orb, uint64_t id, OrbScratch* scratch)
    : id_(id),
      timestamp_(timestamp),
      cam_(cam),
      th_depth_m_(static_cast<float>(cam.th_depth_m)),
      scales_(orb.scales()) {
  if (color.empty() || color.depth() != CV_8U || (color.channels() != 3 && color.channels() != 1))
    throw Error(cat("frame ", id, ": colour image must be 8-bit grey or BGR"));
  if (color.channels() == 3) {
    // RgbdImage colour is BGR by contract; Camera.RGB concerns only images handed over through
    // the API, which are reordered where they enter (System), never here.
    cv::cvtColor(color, gray_, cv::COLOR_BGR2GRAY);
  } else {
    gray_ = color.clone();
  }
  OrbFeatures f = orb.extract(gray_, cv::Mat(), scratch);
  const cv::Mat depth = depth_m();
  if (depth.type() != CV_32FC1) throw Error(cat("frame ", id, ": depth must be CV_32FC1 metres"));
  if (depth.size() != color.size())
    throw Error(cat("frame ", id, ": depth is ", depth.cols, "x", depth.rows, " but colour is ",
                    color.cols, "x", color.rows));
  set_features(std::move(f), depth);
}

std::vector<size_t> Frame::refill(const OrbExtractor& orb, const std::vector<size_t>& keep,
                                  float radius_px, const cv::Mat& depth_m, OrbScratch* scratch) {
  if (depth_m.type() != CV_32FC1 || depth_m.size() != gray_.size())
    throw Error(cat("frame ", id_, ": refill needs the frame's depth (CV_32FC1, its size)"));
  cv::Mat allowed(gray_.size(), CV_8UC1, cv::Scalar(255));
  for (size_t i : keep)
    cv::circle(allowed, keypoints_[i].pt,
               static_cast<int>(std::ceil(std::max(radius_px, 0.5f * keypoints_[i].size))),
               cv::Scalar(0), cv::FILLED);
  // Close the gaps between the discs (narrower than two radii): a mover's keypoints that no
  // filter caught lie between the ones that were caught, and a new feature there would be one
  // more on the mover.
  // At a quarter of the resolution (a 33 x 33 closing of the full image took longer than the
  // second extraction itself); the coarse closed area is added to the exact discs.
  const int r = static_cast<int>(std::ceil(radius_px / 4));
  if (r > 0 && !keep.empty()) {
    const cv::Mat blocked = allowed == 0;
    cv::Mat small;
    cv::resize(blocked, small, cv::Size((blocked.cols + 3) / 4, (blocked.rows + 3) / 4), 0, 0,
               cv::INTER_AREA);
    small = small > 0;
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
    cv::morphologyEx(small, small, cv::MORPH_CLOSE, kernel);
    cv::Mat closed;
    cv::resize(small, closed, blocked.size(), 0, 0, cv::INTER_NEAREST);
    allowed.setTo(0, closed);
  }
  OrbFeatures f = scratch && !scratch->pyramid.empty() ? orb.extract_again(*scratch, allowed)
                                                       : orb.extract(gray_, allowed);
  // The kept keypoints follow the new ones, with their descriptors.
  std::vector<size_t> index(keep.size());
  cv::Mat kept_desc(static_cast<int>(keep.size()), 32, CV_8U);
  for (size_t j = 0; j < keep.size(); ++j) {
    index[j] = f.keypoints.size() + j;
    descriptors_.row(static_cast<int>(keep[j])).copyTo(kept_desc.row(static_cast<int>(j)));
  }
  for (size_t i : keep) f.keypoints.push_back(keypoints_[i]);
  if (!keep.empty()) cv::vconcat(f.descriptors, kept_desc, f.descriptors);
  set_features(std::move(f), depth_m);
  return index;
}

void Frame::set_features(OrbFeatures f, const cv::Mat& depth) {
  const PinholeRgbd& cam = cam_;
  keypoints_ = std::move(f.keypoints);
  descriptors_ = std::move(f.descriptors);
  undistorted_ = undistort_keypoints(keypoints_, cam.K(), cam.dist_coeffs());
  const size_t n = keypoints_.size();
  depth_.assign(n, 0.0f);
  near_depth_.assign(n, 0.0f);
  u_right_.assign(n, -1.0f);
  is_static_.assign(n, 1);
  map_points_.assign(n, nullptr);
  outlier_.assign(n, 0);
  std::vector<int> levels(n);
  for (size_t i = 0; i < n; ++i) {
    levels[i] = keypoints_[i].octave;
    // Depth is registered to the colour image as recorded, so it is read at the detected
    // (distorted) position; u_r uses the undistorted one.
    const int x = std::clamp(cvRound(keypoints_[i].pt.x), 0, depth.cols - 1);
    const int y = std::clamp(cvRound(keypoints_[i].pt.y), 0, depth.rows - 1);
    const float d = depth.at<float>(y, x);
    if (std::isfinite(d) && d > 0 && d <= cam.max_depth_m) {
      depth_[i] = d;
      u_right_[i] = undistorted_[i].x - static_cast<float>(cam.bf) / d;
      near_depth_[i] =
          nearest_depth_in_patch(depth, keypoints_[i].pt, 0.5f * keypoints_[i].size, d);
    }
  }
  undistorted_image_bounds(cam, min_x_, max_x_, min_y_, max_y_);
  grid_ = KeypointGrid(undistorted_, levels, min_x_, min_y_, max_x_, max_y_);
}

float nearest_depth_in_patch(const cv::Mat& depth_m, cv::Point2f centre, float radius,
                             float depth_at_centre) {
  // 8 directions at 1/3, 2/3 and the full radius: 24 samples, enough to see an edge crossing
  // the patch (a depth edge is a line; it cuts at least one ray within the radius).
  static const float dir[8][2] = {{1, 0},  {0.7071f, 0.7071f},   {0, 1},  {-0.7071f, 0.7071f},
                                  {-1, 0}, {-0.7071f, -0.7071f}, {0, -1}, {0.7071f, -0.7071f}};
  float nearest = depth_at_centre;
  for (const auto& d : dir)
    for (float f : {1.0f / 3.0f, 2.0f / 3.0f, 1.0f}) {
      const int x = cvRound(centre.x + f * radius * d[0]);
      const int y = cvRound(centre.y + f * radius * d[1]);
      if (x < 0 || y < 0 || x >= depth_m.cols || y >= depth_m.rows) continue;
      const float z = depth_m.at<float>(y, x);
      if (std::isfinite(z) && z > 0 && z < nearest) nearest = z;
    }
  return nearest;
}

Vec3 Frame::unproject(size_t i) const {
  return cam_.unproject(undistorted_[i].x, undistorted_[i].y, depth_[i]);
}

double Frame::inv_sigma2(size_t i) const {
  const double s = scales_[keypoints_[i].octave];
  return 1.0 / (s * s);
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Output of the mobile-object tracker: mobile_objects.csv rows and overlay images in the style
/// of the report's Fig. 2 (map points green, mobile-point trails, object centre and velocity
/// arrow), and a contact sheet of overlays.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/motion/mobile_tracker.h"

namespace motionslam {

/// "timestamp,id,x,y,z,vx,vy,vz,n_points,u0,v0,u1,v1,state,sigmas\n"
const char* mobile_objects_csv_header();
/// One row per object (world frame, metres and m/s; box in pixels; state reported, retired or
/// lost; sigmas the significance of its motion), appended to `out`.
void append_mobile_objects_csv(std::string& out, double timestamp,
                               const std::vector<MobileObject>& objects);

struct MobileOverlayInput {
  const cv::Mat* bgr = nullptr;                ///< the frame, 8-bit BGR or grey
  std::vector<cv::Point2f> map_points;         ///< keypoints matched to map points (green)
  std::vector<MobilePointInfo> mobile_points;  ///< candidates (grey) and valid points (trails)
  std::vector<MobileObject> objects;
  const PinholeRgbd* camera = nullptr;
  SE3 T_wc;              ///< to project object centres and velocities
  double arrow_s = 0.5;  ///< velocity arrow shows this many seconds
  std::string caption;
};

/// The overlay image (BGR, same size as the frame).
cv::Mat draw_mobile_overlay(const MobileOverlayInput& in);

/// Tiles `images` (same size) into a grid `cols` wide, each scaled by `scale`.
cv::Mat contact_sheet(const std::vector<cv::Mat>& images, int cols, double scale);

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Carrying an older frame's perception to the current frame with the dense optical flow between
/// them, so that a detection or a mask inferred a few frames ago (on the inference thread) lands
/// where the object is now: the flow moves camera motion and object motion alike. `flow` is a
/// DenseFlow result of the later frame: CV_32FC2, the pixel (u, v) of the later frame was at
/// (u, v) + flow(v, u) in the earlier one.

#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/perception/perception.h"

namespace motionslam {

/// A class-index image (CV_8UC1) of the earlier frame, at the later frame's pixels: each pixel
/// takes the label of the pixel it came from (nearest neighbour); pixels that came from outside
/// the image get 0.
cv::Mat carry_labels(const cv::Mat& labels, const cv::Mat& flow);

/// Boxes of the earlier frame moved by the median flow inside each (sampled every 4 px), clipped
/// to the image; a box that has left the image is dropped.
std::vector<Detection2D> carry_detections(const std::vector<Detection2D>& detections,
                                          const cv::Mat& flow);

}  // namespace motionslam

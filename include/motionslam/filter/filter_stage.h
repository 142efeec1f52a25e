// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The keypoint-filter stage of one System: the configured filter (Filters.Type), the perception
/// sources it needs (opened at construction, so a missing model is an Error at start-up), the
/// previous frame, and the constant-velocity prediction of the camera motion from the poses
/// tracking reported. Runs between Frame construction and tracking.

#include <memory>

#include "motionslam/filter/keypoint_filter.h"

namespace motionslam {

struct FilterStageResult {
  FilterVerdicts verdicts;  ///< empty when no filter is configured
  PerceptionResult seen;
  double filter_ms = 0;     ///< the filters themselves (no inference, no dense flow)
  double inference_ms = 0;  ///< detector + segmenter (networks or files), wall time
  double flow_ms = 0;       ///< dense optical flow
  /// Perception.Async: inference time of the result that arrived with this frame (0: none), and
  /// the age of the result the frame used (ms; -1: none).
  double inference_worker_ms = 0, inference_age_ms = -1;
  size_t removed = 0;   ///< keypoints left dynamic (after the floor)
  size_t restored = 0;  ///< dynamic verdicts the floor took back (Filters.Floor.*)
};

class FilterStage {
 public:
  explicit FilterStage(const Settings& s);
  ~FilterStage();
  FilterStage(FilterStage&&) noexcept;
  FilterStage& operator=(FilterStage&&) noexcept;
  bool enabled() const { return static_cast<bool>(filter_); }
  std::string name() const { return filter_ ? filter_->name() : "none"; }
  /// Whether run() reads the colour of `bgr` (the filter's detector or segmenter does); when not,
  /// a grey `bgr` serves as well.
  bool needs_color() const { return perception_ && perception_->needs_color(); }

  /// Filters one frame. bgr / gray: the frame's images; keypoints as detected, undistorted,
  /// depth (m, 0 = none) per keypoint; t in seconds.
  FilterStageResult run(const cv::Mat& bgr, const cv::Mat& gray,
                        const std::vector<cv::KeyPoint>& keypoints,
                        const std::vector<cv::Point2f>& undistorted,
                        const std::vector<float>& depth, const PinholeRgbd& cam, double t);
  /// Filters the refilled keypoints of the frame run() filtered last (Frame::refill), with the
  /// same perception result: `kept[j]` is the new index of the first run's dynamic keypoint
  /// `first_dynamic[j]`, which stays dynamic with its source. Replaces r.verdicts, adds the
  /// filter time and counts removed and restored again (for the refilled set).
  void refilter(FilterStageResult& r, const std::vector<cv::KeyPoint>& keypoints,
                const std::vector<cv::Point2f>& undistorted, const std::vector<float>& depth,
                const PinholeRgbd& cam, const std::vector<size_t>& first_dynamic,
                const std::vector<size_t>& kept);
  const FilterRefillOptions& refill_options() const { return refill_; }
  /// Tells the stage what tracking made of the frame just filtered (T_cw: world to camera).
  void set_pose(bool has_pose, const SE3& T_cw);

 private:
  std::unique_ptr<KeypointFilter> filter_;
  FilterFloorOptions floor_;
  FilterRefillOptions refill_;
  // The previous frame's image as run() used it (prev_gray_ is the current one after run()).
  cv::Mat run_prev_gray_;
  FilterInput input(const std::vector<cv::KeyPoint>& keypoints,
                    const std::vector<cv::Point2f>& undistorted, const std::vector<float>& depth,
                    const PinholeRgbd& cam, const cv::Mat& gray, const cv::Mat& prev_gray,
                    const PerceptionResult& seen) const;
  std::unique_ptr<Perception> perception_;
  cv::Mat prev_gray_;
  // Poses of the last two frames, when both were tracked and consecutive.
  int poses_ = 0;
  SE3 last_T_cw_, prev_T_cw_;
};

}  // namespace motionslam

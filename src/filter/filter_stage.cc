// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/filter/filter_stage.h"

#include "motionslam/core/timing.h"

namespace motionslam {

FilterStage::FilterStage(const Settings& s)
    : filter_(make_keypoint_filter(s)), floor_(FilterFloorOptions::from_settings(s)) {
  if (filter_)
    perception_ =
        std::make_unique<Perception>(PerceptionOptions::from_settings(s), filter_->needs());
}
FilterStage::~FilterStage() = default;
FilterStage::FilterStage(FilterStage&&) noexcept = default;
FilterStage& FilterStage::operator=(FilterStage&&) noexcept = default;

FilterStageResult FilterStage::run(const cv::Mat& bgr, const cv::Mat& gray,
                                   const std::vector<cv::KeyPoint>& keypoints,
                                   const std::vector<cv::Point2f>& undistorted,
                                   const std::vector<float>& depth, const PinholeRgbd& cam,
                                   double t) {
  FilterStageResult r;
  if (!filter_) return r;
  Stopwatch wall;
  r.seen = perception_->run(bgr, gray, prev_gray_, t);
  const double perception_ms = wall.elapsed_ms();
  r.flow_ms = r.seen.flow_ms;
  r.inference_ms = perception_ms - r.flow_ms;
  r.inference_worker_ms = r.seen.worker_ms;
  r.inference_age_ms = r.seen.age_s >= 0 ? 1e3 * r.seen.age_s : -1;
  FilterInput in;
  in.keypoints = &keypoints;
  in.undistorted = &undistorted;
  in.depth = &depth;
  in.camera = &cam;
  in.gray = gray;
  in.prev_gray = prev_gray_;
  in.seen = &r.seen;
  // Constant velocity: the motion between the last two frames happens again.
  in.has_motion = poses_ >= 2;
  if (in.has_motion) in.T_cur_prev = last_T_cw_ * prev_T_cw_.inverse();
  r.verdicts.reset(keypoints.size());
  Stopwatch sw;
  filter_->apply(in, r.verdicts);
  r.restored = apply_filter_floor(floor_, keypoints, cam.width, cam.height, r.verdicts);
  r.filter_ms = sw.elapsed_ms();
  for (uint8_t s : r.verdicts.is_static) r.removed += s == 0;
  prev_gray_ = gray;
  return r;
}

void FilterStage::set_pose(bool has_pose, const SE3& T_cw) {
  if (!has_pose) {
    poses_ = 0;
    return;
  }
  prev_T_cw_ = last_T_cw_;
  last_T_cw_ = T_cw;
  poses_ = std::min(poses_ + 1, 2);
}

}  // namespace motionslam

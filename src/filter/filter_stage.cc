// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/filter/filter_stage.h"

#include "motionslam/core/timing.h"

namespace motionslam {

FilterStage::FilterStage(const Settings& s)
    : filter_(make_keypoint_filter(s)),
      floor_(FilterFloorOptions::from_settings(s)),
      refill_(FilterRefillOptions::from_settings(s)) {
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
  const FilterInput in = input(keypoints, undistorted, depth, cam, gray, prev_gray_, r.seen);
  r.verdicts.reset(keypoints.size());
  Stopwatch sw;
  filter_->apply(in, r.verdicts);
  r.restored = apply_filter_floor(floor_, keypoints, cam.width, cam.height, r.verdicts);
  r.filter_ms = sw.elapsed_ms();
  for (uint8_t s : r.verdicts.is_static) r.removed += s == 0;
  run_prev_gray_ = prev_gray_;
  prev_gray_ = gray;
  return r;
}

FilterInput FilterStage::input(const std::vector<cv::KeyPoint>& keypoints,
                               const std::vector<cv::Point2f>& undistorted,
                               const std::vector<float>& depth, const PinholeRgbd& cam,
                               const cv::Mat& gray, const cv::Mat& prev_gray,
                               const PerceptionResult& seen) const {
  FilterInput in;
  in.keypoints = &keypoints;
  in.undistorted = &undistorted;
  in.depth = &depth;
  in.camera = &cam;
  in.gray = gray;
  in.prev_gray = prev_gray;
  in.seen = &seen;
  // Constant velocity: the motion between the last two frames happens again.
  in.has_motion = poses_ >= 2;
  if (in.has_motion) in.T_cur_prev = last_T_cw_ * prev_T_cw_.inverse();
  return in;
}

void FilterStage::refilter(FilterStageResult& r, const std::vector<cv::KeyPoint>& keypoints,
                           const std::vector<cv::Point2f>& undistorted,
                           const std::vector<float>& depth, const PinholeRgbd& cam,
                           const std::vector<size_t>& first_dynamic,
                           const std::vector<size_t>& kept) {
  if (!filter_) return;
  const FilterVerdicts first = std::move(r.verdicts);
  // prev_gray_ is this frame's image now (run() moved on); the filter sees the pair run() saw.
  const FilterInput in =
      input(keypoints, undistorted, depth, cam, prev_gray_, run_prev_gray_, r.seen);
  r.verdicts.reset(keypoints.size());
  Stopwatch sw;
  filter_->apply(in, r.verdicts);
  for (size_t j = 0; j < kept.size() && j < first_dynamic.size(); ++j) {
    const size_t i = kept[j], was = first_dynamic[j];
    if (i >= keypoints.size() || was >= first.source.size()) continue;
    r.verdicts.is_static[i] = 0;
    r.verdicts.source[i] = first.source[was];
    r.verdicts.score[i] = first.score[was];
  }
  r.restored = apply_filter_floor(floor_, keypoints, cam.width, cam.height, r.verdicts);
  r.filter_ms += sw.elapsed_ms();
  r.removed = 0;
  for (uint8_t s : r.verdicts.is_static) r.removed += s == 0;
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

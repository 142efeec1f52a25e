// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Keypoint filters: each decides, per keypoint of a frame, whether it lies on something that
/// moves. Filters mark, they never erase or reorder: the tracker leaves keypoints marked dynamic
/// out of pose estimation and mapping, and the mobile-object tracker reads them. Each verdict
/// records which filter made it. Made by make_keypoint_filter() from Filters.Type (settings keys
/// in src/core/settings_schema_filters.cc, meaning in docs/filters/README.md):
///   semantic        keypoints on pixels segmented as a potentially dynamic class
///   bbox            keypoints inside a potentially dynamic detection box
///   bbox_reduction  inside such a box and within L1 distance ThresholdPx of a pixel segmented as
///                   the box's class (the box "reduced" to the object's contour)
///   flow_median     inside a dynamic box, and the keypoint's flow differs from the image's
///                   median flow by more than DeltaPx in u or v
///   flow_rigid      |measured flow - flow of a static point at the keypoint's depth under the
///                   predicted (and flow-refined) camera motion| above ThresholdPx + k sigma(z)
///   epipolar        LK-tracked to the previous frame, F by RANSAC, farther than ThresholdPx
///                   from the epipolar line; object vote over boxes and segments
///   combined        bbox_reduction, plus flow_rigid or epipolar evidence by object vote or by
///                   spatial support (see docs/filters/README.md)
///   oracle          the synthetic ground truth (pixels of objects that move)
/// Pixels: the keypoints as detected (distorted image), u right, v down.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"
#include "motionslam/core/settings.h"
#include "motionslam/perception/perception.h"

namespace motionslam {

/// Which filter marked a keypoint dynamic.
enum class FilterId : uint8_t {
  None = 0,  ///< not marked
  Semantic = 1,
  Bbox = 2,
  BboxReduction = 3,
  FlowMedian = 4,
  FlowRigid = 5,
  Epipolar = 6,
  ObjectVote = 7,  ///< epipolar / flow_rigid evidence spread over a whole object or segment
  Oracle = 8,
};
const char* to_string(FilterId id);

/// Everything a filter may look at for one frame.
struct FilterInput {
  const std::vector<cv::KeyPoint>* keypoints = nullptr;   ///< as detected (px)
  const std::vector<cv::Point2f>* undistorted = nullptr;  ///< px
  const std::vector<float>* depth = nullptr;              ///< m per keypoint, 0 = none
  const PinholeRgbd* camera = nullptr;
  cv::Mat gray, prev_gray;                 ///< this frame, previous frame (empty: first)
  const PerceptionResult* seen = nullptr;  ///< detections, segmentation, flow, truth
  bool has_motion = false;                 ///< T_cur_prev holds the motion model's prediction
  SE3 T_cur_prev;  ///< previous camera frame to this one (X_cur = T * X_prev)
};

/// Per keypoint: 1 static, 0 dynamic, and who said dynamic.
struct FilterVerdicts {
  std::vector<uint8_t> is_static;
  std::vector<FilterId> source;
  /// Confidence of a dynamic verdict: a geometric test's residual over its threshold (>= 1;
  /// 1: at the threshold), infinity for verdicts from a detector or segmenter (the object is
  /// there) and the oracle. The floor (FilterFloorOptions) takes back the weakest first.
  std::vector<float> score;
  void reset(size_t n) {
    is_static.assign(n, 1);
    source.assign(n, FilterId::None);
    score.assign(n, 0.f);
  }
  /// Marks keypoint i dynamic; the first filter to do so is recorded, the strongest score kept.
  void mark(size_t i, FilterId by, float confidence = std::numeric_limits<float>::infinity()) {
    is_static[i] = 0;
    if (source[i] == FilterId::None) source[i] = by;
    score[i] = std::max(score[i], confidence);
  }
};

/// The refill (Filters.Refill.*): when the filters leave at least `min_fraction` of a frame's
/// keypoints dynamic, the frame's features are extracted again outside discs of `radius_px`
/// around them, and the new keypoints filtered, so that a large mover does not take the
/// tracker's feature budget with it.
struct FilterRefillOptions {
  double min_fraction = 0.2;  ///< of the frame's keypoints left dynamic; 0: never
  double radius_px = 16;      ///< no new feature this close to a dynamic keypoint (px)
  static FilterRefillOptions from_settings(const Settings& s);
  /// Throws Error naming the key of a value out of range.
  void validate() const;
  /// Whether a frame with `removed` of `total` keypoints dynamic is refilled.
  bool wanted(size_t removed, size_t total) const {
    return min_fraction > 0 && total > 0 && double(removed) >= min_fraction * double(total);
  }
};

/// The floor that keeps a filter from starving the tracker (Filters.Floor.*): in each cell of an
/// 8 x 6 grid at least `cell_fraction` of the cell's keypoints stay static, taking back marginal
/// geometric verdicts (score below `marginal_score`), weakest first; and in the frame at least
/// `min_static` keypoints stay static, taking back any geometric verdict, weakest first. Verdicts
/// of a detector or segmenter are never taken back.
struct FilterFloorOptions {
  double cell_fraction = 0.25;  ///< Filters.Floor.CellFraction (0: no cell floor)
  double marginal_score = 2.0;  ///< Filters.Floor.MarginalScore
  int min_static = 150;         ///< Filters.Floor.MinStatic (0: no frame floor)
  static FilterFloorOptions from_settings(const Settings& s);
  void validate() const;
};

/// Applies the floor to `v` (keypoints as detected, image of width x height); returns how many
/// verdicts it took back.
size_t apply_filter_floor(const FilterFloorOptions& o, const std::vector<cv::KeyPoint>& keypoints,
                          int width, int height, FilterVerdicts& v);

struct FilterOptions {
  std::vector<std::string> types{"none"};
  int bbox_threshold_px = 2;
  double flow_median_delta_px = 2;
  double rigid_threshold_px = 1.5, rigid_depth_sigmas = 3, rigid_depth_noise = 1;
  bool rigid_refine = false;
  /// flow_rigid: tolerance added per pixel of a static point's predicted image motion (the
  /// flow's error grows with the displacement; with frames dropped between two tracked ones a
  /// fixed 1.5 px marked most of the background moving).
  double rigid_relative = 0;
  double epi_threshold_px = 1, epi_ransac_px = 0.7;
  int lk_window = 9, lk_levels = 1, lk_iterations = 10;
  double vote_fraction = 0.3;
  int vote_min_points = 3;
  std::string combined_geometric = "flow_rigid";
  double cluster_radius_px = 30;
  int cluster_min_points = 3;
  double combined_depth_margin_m = 0.4;  ///< 0: geometric verdicts in dynamic boxes count alone
  double combined_occlusion_px = 32;     ///< 0: no occlusion-edge test outside boxes
  uint64_t seed = 0;                     ///< System.Seed (RANSAC)

  static FilterOptions from_settings(const Settings& s);
  void validate() const;
};

class KeypointFilter {
 public:
  virtual ~KeypointFilter() = default;
  virtual std::string name() const = 0;
  /// What the filter needs from perception.
  virtual PerceptionNeeds needs() const = 0;
  /// Marks the dynamic keypoints of one frame in `out` (sized to the keypoints; verdicts of
  /// earlier filters in a chain are kept). Frames arrive in order (filters may keep the
  /// previous frame's data).
  virtual void apply(const FilterInput& in, FilterVerdicts& out) = 0;
};

/// The filter (or chain) of Filters.Type; nullptr for none. Throws Error for bad options.
std::unique_ptr<KeypointFilter> make_keypoint_filter(const FilterOptions& o);
std::unique_ptr<KeypointFilter> make_keypoint_filter(const Settings& s);

/// The bbox_reduction dynamic-pixel mask of a whole frame (CV_8UC1, 255 dynamic): pixels of
/// dynamic detection boxes within L1 distance `threshold_px` of a pixel segmented as the box's
/// class (any dynamic segment class when the names differ).
cv::Mat bbox_reduction_mask(const PerceptionResult& seen, const cv::Size& size, int threshold_px);

/// Keypoint classification against ground truth: a keypoint on a moving object's pixel is truly
/// dynamic; one off the objects but within `band_px` (L1) of one is ambiguous and not counted
/// (its patch straddles the silhouette); the rest are truly static.
struct KeypointScore {
  size_t tp = 0, fp = 0, fn = 0, tn = 0, ambiguous = 0;
  double precision() const { return tp + fp ? static_cast<double>(tp) / (tp + fp) : 1.0; }
  double recall() const { return tp + fn ? static_cast<double>(tp) / (tp + fn) : 1.0; }
  /// Adds one frame: is_static per keypoint (1 static), gt_moving CV_8UC1 (non-zero moving).
  /// truth (optional) gets per keypoint 1 truly dynamic, 0 truly static, -1 ambiguous.
  void add(const std::vector<cv::KeyPoint>& keypoints, const std::vector<uint8_t>& is_static,
           const cv::Mat& gt_moving, int band_px = 2, std::vector<int8_t>* truth = nullptr);
};

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// ORB-SLAM's local mapping for RGB-D: for each new keyframe, add its observations to the map
/// points it matched, cull young points that tracking rarely finds, triangulate new points with
/// its covisible keyframes (epipolar, parallax, reprojection and scale checks; depth where it
/// gives the better parallax), fuse duplicates with its neighbours, run local bundle adjustment
/// (outer keyframes fixed, outlier observations removed) and cull keyframes whose points at
/// least three others see at the same or a finer scale.
///
/// Runs on its own thread (start()), or in order on the caller's thread (process_all()) for
/// deterministic runs.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "motionslam/core/timing.h"
#include "motionslam/map/map.h"
#include "motionslam/optim/bundle_adjuster.h"

namespace motionslam {

class Settings;

struct LocalMapperOptions {
  int covisible_keyframes =
      10;                ///< neighbours for triangulation and fusion (Mapping.CovisibleKeyFrames)
  bool local_ba = true;  ///< Mapping.LocalBundleAdjustment
  bool keyframe_culling = true;  ///< Mapping.KeyFrameCulling
  double redundant_ratio = 0.9;  ///< Mapping.RedundantRatio
  BundleOptions ba;
  static LocalMapperOptions from_settings(const Settings& s);
  void validate() const;
};

/// Counters of what mapping did (for logs and tests).
struct LocalMapperStats {
  size_t keyframes = 0;       ///< keyframes processed
  size_t points_created = 0;  ///< by triangulation or depth between keyframes
  size_t points_culled = 0;   ///< young points removed
  size_t points_fused = 0;    ///< duplicates merged
  size_t keyframes_culled = 0;
  size_t ba_runs = 0, ba_aborted = 0;
  size_t ba_outliers_removed = 0;
};

class LocalMapper {
 public:
  LocalMapper(Map& map, const LocalMapperOptions& opt);
  ~LocalMapper();
  LocalMapper(const LocalMapper&) = delete;
  LocalMapper& operator=(const LocalMapper&) = delete;

  /// Queues a keyframe (the tracker's); a running bundle adjustment is asked to stop early.
  void insert(const KeyFramePtr& kf);
  /// Processes every queued keyframe on the calling thread (deterministic mode).
  void process_all();
  /// Starts the worker thread; stop() finishes the queue and joins it.
  void start();
  void stop();

  /// Called (on the mapping thread, no lock held) after each keyframe is processed, e.g. to
  /// hand it to loop closing. Set before start().
  void set_on_processed(std::function<void(const KeyFramePtr&)> f) { on_processed_ = std::move(f); }

  bool idle() const { return idle_.load(); }
  size_t queued() const;
  LocalMapperStats stats() const;
  /// Processing time per keyframe (ms).
  TimingStats timings() const;

 private:
  // Triangulation and fusion read a copy of the map taken under its mutex and work without it.
  struct TriangulationJob {
    struct Side {
      KeyFramePtr kf;
      SE3 T_cw;
      std::vector<int> free;  // static keypoints without a map point
    };
    Side first;                    // the new keyframe
    std::vector<Side> neighbours;  // its best covisible keyframes
  };
  struct NewPoint {
    size_t neighbour;  // index in TriangulationJob::neighbours
    int i, j;          // keypoints in the keyframe and the neighbour
    Vec3 p_w;
  };
  struct FusionJob {
    struct Target {
      KeyFramePtr kf;
      SE3 T_cw;
      std::vector<int> own_unseen;  // FusionJob::own entries it does not observe
    };
    KeyFramePtr kf;
    SE3 T_cw;
    std::vector<Target> targets;           // neighbours, then their best neighbours
    std::vector<MapPointView> own;         // the keyframe's points
    std::vector<MapPointView> candidates;  // the targets' points the keyframe does not observe
  };
  struct FusionPlan {
    std::vector<std::vector<std::pair<int, int>>> into_targets;  // per target: (own, keypoint)
    std::vector<std::pair<int, int>> into_kf;                    // (candidate, keypoint)
  };

  void process(const KeyFramePtr& kf);
  void run();
  void process_new_keyframe(const KeyFramePtr& kf);
  void cull_recent_points(const KeyFramePtr& kf);
  TriangulationJob triangulation_job(const KeyFramePtr& kf) const;
  std::vector<NewPoint> triangulate(const TriangulationJob& job) const;
  void add_new_points(const TriangulationJob& job, const std::vector<NewPoint>& fresh);
  FusionJob fusion_job(const KeyFramePtr& kf) const;
  FusionPlan plan_fusion(const FusionJob& job) const;
  void apply_fusion(const KeyFramePtr& kf, const FusionJob& job, const FusionPlan& plan);
  static bool merge(KeyFrame* target, const MapPointPtr& p, int keypoint);
  void local_bundle_adjustment(const KeyFramePtr& kf);
  void cull_keyframes(const KeyFramePtr& kf);

  Map& map_;
  LocalMapperOptions opt_;
  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<KeyFramePtr> queue_;
  std::atomic<bool> idle_{true};
  std::atomic<bool> abort_ba_{false};
  bool stop_ = false;
  std::thread worker_;
  std::function<void(const KeyFramePtr&)> on_processed_;
  std::vector<MapPointPtr> recent_;
  mutable std::mutex stats_mutex_;
  LocalMapperStats stats_;
  TimingStats timings_;
};

}  // namespace motionslam

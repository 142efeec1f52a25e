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
/// Runs on its own thread (start()), or on the caller's thread for deterministic runs: either
/// in order as keyframes come (process_all()), or on a modelled clock (use_modelled_clock(),
/// advance()) that makes each keyframe's work take the frame time a cost model says it takes on
/// the reference machine, so that a deterministic run sees mapping keep up (or fall behind)
/// as a threaded run at the sequence's frame rate does.

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "motionslam/core/timing.h"
#include "motionslam/core/work_queue.h"
#include "motionslam/map/map.h"
#include "motionslam/optim/bundle_adjuster.h"

namespace motionslam {

class Settings;

/// The work of one keyframe's mapping, counted when it starts (what the cost model prices).
struct MappingWork {
  size_t triangulation_pairs = 0;  ///< free keypoints of the keyframe x those of each neighbour
  size_t fusion_points = 0;        ///< the keyframe's points x targets + the targets' points
  size_t ba_observations = 0;      ///< observations of the local window's points
};

/// Time of local mapping per unit of work on the reference machine (the project's 2-core
/// development machine, idle, mapping thread beside a tracker at 30 frames/s), fitted to the
/// steps of threaded runs on synthetic sequences (see docs/tracking). Deterministic runs with
/// Mapping.ModelledTime price every keyframe with it.
struct MappingCostModel {
  double base_ms = 0.6;                    ///< per keyframe (new observations, culling, purging)
  double triangulation_ns_per_pair = 2.5;  ///< per descriptor pair compared
  double fusion_us_per_point = 0.55;       ///< per point projected into a keyframe
  double ba_us_per_observation = 25.0;     ///< local BA, both passes, per observation
  /// Mapping.ModelSpeed: this machine against the reference (2: twice as fast)
  double speed = 1.0;
  void validate() const;
};

/// One keyframe's local mapping (LocalMapper::steps(); rgbd_slam's mapping.csv).
struct MappingStep {
  uint64_t kf_id = 0, frame_id = 0;
  MappingWork work;
  size_t neighbours = 0, neighbours_triangulated = 0;
  bool fused = false, adjusted = false, ba_aborted = false;
  int ba_iterations = 0;
  /// Per step (ms): measured, or the cost model's in a modelled-clock run.
  double triangulation_ms = 0, fusion_ms = 0, ba_ms = 0, total_ms = 0;
  /// Modelled clock: frame times (s) at which it arrived, started and ended (else 0).
  double arrival_s = 0, start_s = 0, end_s = 0;
};

struct LocalMapperOptions {
  /// Mapping.CovisibleKeyFrames: neighbours for triangulation and fusion
  int covisible_keyframes = 10;
  bool local_ba = true;          ///< Mapping.LocalBundleAdjustment
  bool keyframe_culling = true;  ///< Mapping.KeyFrameCulling
  double redundant_ratio = 0.9;  ///< Mapping.RedundantRatio
  BundleOptions ba;
  MappingCostModel cost;  ///< Mapping.ModelSpeed (the rest is fixed)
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
  /// With the modelled clock it arrives at its frame's timestamp.
  void insert(const KeyFramePtr& kf);
  /// Processes every queued keyframe on the calling thread now (deterministic mode; with the
  /// modelled clock: at the end of a run, or when loop closing needs mapping idle).
  void process_all();
  /// Deterministic runs priced by the cost model (call before the first insert(), no thread).
  void use_modelled_clock();
  /// Modelled clock: does the mapping work that has finished by frame time `t` (s; on the
  /// calling thread, with the map's mutex free) and starts the next keyframe's, so that idle()
  /// and queued() answer as a threaded mapper at the sequence's frame rate would.
  void advance(double t);
  /// Starts the worker thread; stop() finishes the queue and joins it.
  void start();
  void stop();

  /// Called (on the mapping thread, no lock held) after each keyframe is processed, e.g. to
  /// hand it to loop closing. Set before start().
  void set_on_processed(std::function<void(const KeyFramePtr&)> f) { on_processed_ = std::move(f); }

  bool idle() const { return modelled_ ? idle_.load() : queue_.idle(); }
  size_t queued() const;
  LocalMapperStats stats() const;
  /// Processing time per keyframe (ms; modelled with the modelled clock).
  TimingStats timings() const;
  /// Every processed keyframe's work and times, in order.
  std::vector<MappingStep> steps() const;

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

  // A keyframe's mapping: begun (new observations, young points culled, triangulation input
  // copied, work counted), then finished; with the modelled clock the decisions that a threaded
  // mapper takes when the next keyframe has arrived (fewer neighbours triangulated, no fusion,
  // no or an aborted BA) follow from the arrival times and the priced steps.
  struct Job {
    KeyFramePtr kf;
    TriangulationJob tri;
    MappingStep step;
    // Modelled clock: the priced steps (ms) and what the arrivals so far decide.
    double base_ms = 0, tri_ms = 0, fuse_ms = 0, ba_ms = 0;
  };
  struct Schedule {
    size_t neighbours = 0;  // triangulated
    bool fuse = false, ba = false;
    int ba_iterations = -1;  // < 0: unlimited
    double end_s = 0;
  };
  Job begin(const KeyFramePtr& kf);
  void finish(Job& job, const Schedule* modelled);
  Schedule schedule(const Job& job) const;
  bool start_next_arrival(double latest_start_s);
  bool arrived_by(double t) const;
  void process(const KeyFramePtr& kf);
  void process_new_keyframe(const KeyFramePtr& kf);
  void cull_recent_points(const KeyFramePtr& kf);
  TriangulationJob triangulation_job(const KeyFramePtr& kf) const;
  /// Triangulates with the neighbours in order while `more(n, found)` says so (n done so far).
  std::vector<NewPoint> triangulate(const TriangulationJob& job,
                                    const std::function<bool(size_t, bool)>& more) const;
  void add_new_points(const TriangulationJob& job, const std::vector<NewPoint>& fresh);
  FusionJob fusion_job(const KeyFramePtr& kf) const;
  FusionPlan plan_fusion(const FusionJob& job) const;
  void apply_fusion(const KeyFramePtr& kf, const FusionJob& job, const FusionPlan& plan);
  static bool merge(KeyFrame* target, const MapPointPtr& p, int keypoint);
  /// Returns the iterations run (0: nothing to adjust); max_iterations as BundleOptions'.
  int local_bundle_adjustment(const KeyFramePtr& kf, int max_iterations, bool* aborted);
  size_t count_ba_observations(const KeyFramePtr& kf) const;
  size_t count_fusion_points(const KeyFramePtr& kf) const;
  std::vector<KeyFrame*> fusion_targets(const KeyFramePtr& kf) const;
  void cull_keyframes(const KeyFramePtr& kf);

  Map& map_;
  LocalMapperOptions opt_;
  std::atomic<bool> idle_{true};  ///< the modelled clock's idle (the queue's otherwise)
  std::atomic<bool> abort_ba_{false};
  /// Keyframes to map, on thread ms-mapping (start()) or drained by process_all(); taking one
  /// clears abort_ba_ (a new keyframe's insert() sets it, to cut a running BA short).
  WorkQueue<KeyFramePtr> queue_{[this](KeyFramePtr& kf) { process(kf); },
                                [this](KeyFramePtr&) { abort_ba_ = false; }};
  std::function<void(const KeyFramePtr&)> on_processed_;
  std::vector<MapPointPtr> recent_;
  mutable std::mutex stats_mutex_;
  LocalMapperStats stats_;
  TimingStats timings_;
  std::vector<MappingStep> steps_;
  // Modelled clock: keyframes waiting with their arrival (s), the one under way, when the last
  // ended.
  bool modelled_ = false;
  std::deque<std::pair<KeyFramePtr, double>> arrivals_;
  std::unique_ptr<Job> current_;
  double free_at_s_ = -1e300;
};

}  // namespace motionslam

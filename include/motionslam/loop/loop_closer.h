// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Loop closing for RGB-D (ORB-SLAM's scheme, rigid instead of Sim(3)):
///  1. **Detection**: every keyframe that local mapping finished goes into the keyframe database;
///     loop candidates are the database's best places that are not covisible with it and score
///     at least as well as its weakest covisible neighbour. A candidate is kept only when its
///     covisibility group is consistent with candidates of `consistency` consecutive keyframes.
///  2. **Verification**: descriptor matches between the keyframe's and the candidate's map
///     points, 3D-3D RANSAC for the rigid transform (Horn's method on 3 points; inliers by
///     reprojection in both images), pose optimisation against the candidate's points, then a
///     projection search of the candidate's covisible points; enough matches accept the loop.
///  3. **Correction**: keyframe insertion stops and local mapping is left idle; the keyframe and
///     its neighbours move to the corrected poses (their points with them), the loop's points
///     are fused with theirs, and a pose graph over the essential graph (spanning tree,
///     covisibility edges of weight >= covisibility_edges, loop edges) spreads the correction
///     over the map; every other point follows its reference keyframe. The graph is solved
///     without the map's lock, so tracking keeps running meanwhile.
///  4. **Global bundle adjustment** (optional, global_ba): every keyframe and point of the map
///     after the pose graph, on its own thread ("ms-gba"; in order in deterministic runs)
///     while tracking and local mapping go on; a new loop aborts it. Its result is merged with
///     keyframe insertion stopped and local mapping idle: the adjusted keyframes and points
///     take their new values, keyframes created meanwhile follow their spanning-tree parent,
///     and points created meanwhile their reference keyframe.
///
/// Runs on its own thread ("ms-loop", start()) or in order on the caller's thread
/// (process_all()) in deterministic runs. The database also serves relocalisation.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "motionslam/core/work_queue.h"
#include "motionslam/loop/keyframe_database.h"
#include "motionslam/map/map.h"

namespace motionslam {

class Settings;

struct LoopOptions {
  bool enabled = true;          ///< System.LoopClosing (the database is kept either way)
  int consistency = 3;          ///< Loop.Consistency: consecutive keyframes agreeing on a place
  int min_keyframes = 10;       ///< Loop.MinKeyFrames: map size, and keyframes since the last loop
  int ransac_iterations = 300;  ///< Loop.RansacIterations
  int min_inliers = 20;         ///< Loop.MinInliers: 3D-3D RANSAC inliers
  int min_matches = 40;         ///< Loop.MinMatches: inliers after the projection search
  /// Loop.ConfirmKeyFrames: consecutive keyframes that must find the loop's points where the
  /// first one's correction puts them (1: the verifying keyframe alone, as ORB-SLAM2)
  int confirm_keyframes = 2;
  int covisibility_edges = 100;  ///< Loop.CovisibilityEdges: essential-graph weight threshold
  int pose_graph_iterations = 20;
  PlaceIndex database = PlaceIndex::Bow;  ///< Loop.Database
  bool global_ba = false;                 ///< Loop.GlobalBA
  int global_ba_iterations = 10;          ///< Loop.GlobalBAIterations (each of the two passes)
  uint64_t seed = 0;                      ///< System.Seed
  static LoopOptions from_settings(const Settings& s);
  void validate() const;
};

/// One closed loop.
struct LoopEvent {
  uint64_t kf_id = 0, kf_frame_id = 0;         ///< the keyframe that closed it
  uint64_t loop_kf_id = 0, loop_frame_id = 0;  ///< the earlier keyframe it matched
  double timestamp = 0;                        ///< of the closing keyframe (s)
  int ransac_inliers = 0, matches = 0;
  double correction_m = 0;    ///< how far the closing keyframe moved (m)
  double correction_deg = 0;  ///< and turned (deg)
  double pose_graph_initial_cost = 0, pose_graph_final_cost = 0;
  /// The global bundle adjustment after it (Loop.GlobalBA): whether it finished and was
  /// merged, its size and the reprojection RMSE (px) of its observations before and after.
  bool global_ba = false, global_ba_aborted = false;
  size_t global_ba_keyframes = 0, global_ba_points = 0;
  double global_ba_rmse_px[2] = {0, 0};
};

struct LoopStats {
  size_t keyframes = 0;    ///< processed
  size_t candidates = 0;   ///< consistent candidates verified
  size_t rejected = 0;     ///< of those, rejected by geometry
  size_t unconfirmed = 0;  ///< verified loops the next keyframe did not confirm (dropped)
  std::vector<LoopEvent> loops;
};

/// The statistics and every loop as JSON (loops.json of rgbd_slam).
std::string loops_json(const LoopStats& s);

class LoopCloser {
 public:
  /// `voc` must outlive the closer.
  LoopCloser(Map& map, const Vocabulary& voc, const LoopOptions& opt);
  ~LoopCloser();
  LoopCloser(const LoopCloser&) = delete;
  LoopCloser& operator=(const LoopCloser&) = delete;

  /// Whether local mapping is idle with nothing queued (correction waits for it). Set before
  /// start(); without it the closer assumes mapping is idle.
  void set_mapper_idle(std::function<bool()> idle) { mapper_idle_ = std::move(idle); }

  /// Queues a keyframe that local mapping has finished.
  void insert(const KeyFramePtr& kf);
  /// Processes the queue on the calling thread (deterministic mode).
  void process_all();
  /// Worker thread; stop() finishes the queue and joins it.
  void start();
  void stop();

  /// True while a correction is under way: the tracker must not create keyframes. Read it with
  /// the map's mutex held.
  bool correcting() const { return correcting_.load(); }
  bool idle() const;

  /// Relocalisation candidates for a frame (its static keypoints' vector); the caller holds the
  /// map's mutex.
  std::vector<KeyFramePtr> relocalization_candidates(const Frame& f, size_t max = 20) const;

  KeyFrameDatabase& database() { return db_; }
  const KeyFrameDatabase& database() const { return db_; }
  LoopStats stats() const;
  /// Loop edges (keyframe id pairs) kept for later pose graphs.
  std::vector<std::pair<uint64_t, uint64_t>> loop_edges() const;
  /// Restores loop edges (a loaded map).
  void set_loop_edges(const std::vector<std::pair<uint64_t, uint64_t>>& e);

  /// What geometric verification found (exposed for tests).
  struct Match {
    KeyFramePtr loop_kf;
    SE3 T_cw;                              ///< corrected world-to-camera pose of the keyframe
    std::vector<MapPointPtr> points;       ///< per keypoint of the keyframe: loop point or null
    std::vector<MapPointPtr> loop_points;  ///< the candidate's and its neighbours' points
    int ransac_inliers = 0, matches = 0;
  };
  /// Verifies `cand` as a loop for `kf`; the caller holds the map's mutex.
  bool verify(const KeyFramePtr& kf, const KeyFramePtr& cand, Match& m) const;

 private:
  // What verification reads of the map, copied under its mutex (verify_input()) so that the
  // verification itself (verify(VerifyInput)) runs without it.
  struct VerifyInput {
    KeyFramePtr kf, cand;
    SE3 kf_T_cw, cand_T_cw;
    std::vector<MapPointPtr> kf_points, cand_points;  // per keypoint: good point or null
    std::vector<Vec3> kf_positions, cand_positions;   // their positions (world)
    std::vector<MapPointView> loop_points;            // the candidate's and its neighbours'
  };
  VerifyInput verify_input(const KeyFramePtr& kf, const KeyFramePtr& cand) const;
  bool verify(const VerifyInput& in, Match& m) const;
  // A verified loop waiting for the next keyframes' confirmation: T_cw corrected = T_cw *
  // correction for the keyframes around the one that verified it.
  struct PendingLoop {
    KeyFramePtr loop_kf;
    SE3 correction;
    int ransac_inliers = 0;
    int confirmations = 0;
  };
  bool confirm(const KeyFramePtr& kf, const PendingLoop& pending, Match& m) const;
  SE3 kf_pose_now(const KeyFramePtr& kf) const;
  void process(const KeyFramePtr& kf);
  std::vector<KeyFramePtr> detect(const KeyFramePtr& kf, const BowVector& bow);
  void correct(const KeyFramePtr& kf, Match& m);
  void global_bundle_adjustment(size_t loop_index);
  void stop_global_ba(bool abort);
  void wait_mapper_idle() const;

  struct Group {
    std::vector<uint64_t> ids;  // sorted
    int count = 0;
  };

  Map& map_;
  const Vocabulary& voc_;
  LoopOptions opt_;
  KeyFrameDatabase db_;
  std::function<bool()> mapper_idle_;
  std::atomic<bool> correcting_{false};
  std::vector<Group> groups_;
  std::unique_ptr<PendingLoop> pending_;
  uint64_t last_loop_kf_id_ = 0;
  bool any_loop_ = false;
  std::vector<std::pair<uint64_t, uint64_t>> loop_edges_;

  /// Keyframes to check, on thread ms-loop (start()) or drained by process_all().
  WorkQueue<KeyFramePtr> queue_{[this](KeyFramePtr& kf) { process(kf); }};
  std::thread gba_thread_;  // the global bundle adjustment (threaded mode)
  std::atomic<bool> abort_gba_{false};
  bool threaded_ = false;  // start() was called
  mutable std::mutex stats_mutex_;
  LoopStats stats_;
};

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The SLAM system a program links against: give it RGB-D frames, get poses back.
///
///     motionslam::System slam(motionslam::Settings::load("config/TUM3.yaml"));
///     for (...) {
///       TrackResult r = slam.track_rgbd(bgr, depth16, t);   // r.T_wc, r.state, r.timings
///     }
///     slam.shutdown();
///     slam.save_camera_trajectory("CameraTrajectory.txt");
///
/// Local mapping runs on its own thread unless System.Deterministic is 1, in which case every
/// step runs in order on the calling thread and the same input gives the same bytes out.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/core/rgbd_image.h"
#include "motionslam/core/se3.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/timing.h"
#include "motionslam/filter/keypoint_filter.h"
#include "motionslam/io/trajectory.h"
#include "motionslam/loop/loop_closer.h"
#include "motionslam/mapping/local_mapper.h"
#include "motionslam/motion/mobile_tracker.h"
#include "motionslam/tracking/tracker.h"

namespace motionslam {

/// What became of one keypoint in tracking.
enum class KeypointVerdict : uint8_t {
  Unmatched = 0,        ///< no map point
  Matched = 1,          ///< matched and used for the pose
  RotationOutlier = 2,  ///< matched by descriptor, rejected by the rotation histogram
  PositionOutlier = 3,  ///< matched, rejected by pose optimisation
  Dynamic = 4,          ///< a keypoint filter marked it dynamic (not used)
};

struct TrackTimings {
  double orb_extraction_ms = 0;  ///< ORB extraction alone
  double tracking_ms = 0;        ///< the whole per-frame tracking, extraction included
  double initial_pose_ms = 0;    ///< motion model or fallbacks (part of tracking_ms)
  double local_map_ms = 0;       ///< local-map tracking (part of tracking_ms)
  double keyframe_ms = 0;        ///< keyframe decision and creation (part of tracking_ms)
  /// Waiting for the map (local mapping or loop closing holding it) before tracking could start
  /// on it (part of tracking_ms); 0 in deterministic mode, where nothing else holds it.
  double map_wait_ms = 0;
  double mapping_ms = 0;  ///< local mapping done on the calling thread (deterministic mode)
  /// Keypoint filters (Filters.Type), parts of tracking_ms: the filters alone (filter_ms), the
  /// detector and segmenter (inference_ms, wall time; networks or files), dense flow (flow_ms).
  double filter_ms = 0, inference_ms = 0, flow_ms = 0;
  /// Perception.Async: the inference thread's time for the result that arrived with this frame
  /// (0: none), and the age of the result this frame used (ms; -1: none or too old).
  double inference_worker_ms = 0, inference_age_ms = -1;
  size_t filter_removed = 0;   ///< keypoints the filters marked dynamic (after the floor)
  size_t filter_restored = 0;  ///< verdicts the floor took back (Filters.Floor.*)
  /// Filters.Refill: the second ORB extraction outside the dynamic keypoints (ms; 0: none; its
  /// second filter pass is in filter_ms)
  double refill_ms = 0;
  double mobile_ms = 0;  ///< mobile-object tracker (MobileObjects.*), after tracking_ms
  /// Plane segmentation of the map on the calling thread (Planes.*, deterministic mode, after a
  /// map update), after tracking_ms; with a thread it runs there (System::plane_timings).
  double plane_ms = 0;
  /// track_rgbd_deferred(): time spent in the depth callback (waiting for the image, converting
  /// it to metres), not part of tracking_ms; 0 for the other calls.
  double depth_wait_ms = 0;
};

struct TrackResult {
  uint64_t frame_id = 0;
  double timestamp = 0;  ///< seconds
  TrackingState state = TrackingState::NotInitialized;
  bool has_pose = false;
  SE3 T_wc;         ///< camera-to-world at tracking time (valid when has_pose)
  int matches = 0;  ///< map-point inliers
  bool new_keyframe = false;
  /// The moving-foreground test (Tracking.MovingCluster) found a moving group in this frame: its
  /// matches are position outliers and the pose comes from the rest of the scene.
  bool moving_cluster = false;
  int moving_matches = 0;  ///< matches to map points flagged moving (all position outliers)
  /// A frame that tried to start the map: its static keypoints with depth and how many
  /// Tracking.MinInitPoints (or MinInitFraction x ORBextractor.nFeatures) asks; 0 and 0 once
  /// the map exists. state NotInitialized with init_points < init_needed says why.
  int init_points = 0, init_needed = 0;
  std::vector<cv::KeyPoint> keypoints;    ///< level-0 pixels, as detected
  std::vector<KeypointVerdict> verdicts;  ///< one per keypoint
  /// One per keypoint: the filter that marked it dynamic (verdict Dynamic), else None. The
  /// Dynamic keypoints are left out of pose and mapping; the mobile-object tracker takes them.
  std::vector<FilterId> dynamic_source;
  std::vector<OutlierMatch> rotation_outliers;
  std::vector<OutlierMatch> position_outliers;
  /// Mobile objects observed in this frame (world frame; empty when MobileObjects.Enabled is 0).
  std::vector<MobileObject> mobile_objects;
  /// Objects whose reporting ended at this frame (state retired or lost).
  std::vector<MobileObject> mobile_ended;
  TrackTimings timings;
};

struct MapPlanes;  // motionslam/plane/map_planes.h (include it to read the planes)
struct MapPlaneWorkerStats;

/// The map's keyframes and points with their ids (world frame), e.g. for a viewer.
struct MapSnapshot {
  std::vector<uint64_t> keyframe_ids;
  std::vector<SE3> keyframe_T_wc;
  std::vector<uint64_t> point_ids;         ///< ascending
  std::vector<Eigen::Vector3f> point_xyz;  ///< m
};

struct MapSummary {
  size_t keyframes = 0, points = 0;
  size_t keyframes_culled = 0, points_fused = 0;
};

class System {
 public:
  /// Validates the settings (camera, ORB, tracking, mapping keys) and starts local mapping.
  explicit System(const Settings& settings);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  /// Tracks one frame. colour: 8-bit, 3 channels (order per Camera.RGB) or grey; depth: 16-bit
  /// raw (divided by DepthMapFactor) or 32-bit float metres; both of the settings' size.
  /// timestamp in seconds, finite and increasing. Throws Error for bad input (nothing changes).
  TrackResult track_rgbd(const cv::Mat& color, const cv::Mat& depth, double timestamp);
  /// The same for an RgbdImage (colour BGR, depth metres).
  TrackResult track(const RgbdImage& image);
  /// Returns a frame's depth image, of the kinds track_rgbd() takes.
  using DepthSource = std::function<cv::Mat()>;
  /// Tracks one frame whose depth may still be on its way (e.g. being decoded on another
  /// thread): `depth` is called once, after the ORB extraction of `color`. The result is that of
  /// track_rgbd(color, depth(), timestamp); the time inside `depth` is timings.depth_wait_ms and
  /// not part of tracking_ms. Throws Error for bad input; exceptions from `depth` propagate.
  /// Either way nothing changes.
  TrackResult track_rgbd_deferred(const cv::Mat& color, const DepthSource& depth, double timestamp);
  /// Whether tracking reads the colour of the images: only a keypoint filter's detector or
  /// segmenter does (Filters.Type, Perception.*). When false, a grey image serves as well as
  /// colour (e.g. a JPEG decoded straight to its luma, about half the decoding work).
  bool needs_color() const;

  /// Finishes local mapping (the queue is processed) and stops its thread. Idempotent.
  void shutdown();

  /// Every tracked frame's pose, with the keyframe corrections since (T_wc, TUM order).
  Trajectory camera_trajectory() const;
  /// The keyframes' poses.
  Trajectory keyframe_trajectory() const;
  void save_camera_trajectory(const std::string& path) const;
  void save_keyframe_trajectory(const std::string& path) const;
  /// Map points (world, m) as PLY; label = number of observing keyframes.
  void save_map_ply(const std::string& path) const;
  /// World points of the map (m).
  std::vector<Vec3> map_points() const;
  MapSummary map_summary() const;
  /// Keyframes and points (not culled) with their ids; holds the map's lock while it copies.
  MapSnapshot map_snapshot() const;
  /// The mobile-object tracker's live candidates and valid mobile points after the last frame.
  std::vector<MobilePointInfo> mobile_points() const;
  /// Static structure (planes, map point ids) whose points never become mobile candidates.
  void set_static_structure(StaticStructure s);
  /// The newest planes of the map (Planes.*): segmented after map updates on the thread
  /// 'ms-planes' (newest map wins), or in order in deterministic mode. Null before the first
  /// segmentation and when Planes.Enabled is 0.
  std::shared_ptr<const MapPlanes> planes() const;
  /// Segments the current map now on the calling thread (also with Planes.Enabled 0, e.g. the
  /// final map after shutdown()); the result becomes planes().
  std::shared_ptr<const MapPlanes> segment_planes();
  /// Ids of the map points on static planes (Planes.StaticLabels) of planes(), ascending.
  std::vector<uint64_t> static_plane_point_ids() const;
  /// What the mobile-object tracker last got as static structure: set_static_structure()'s, plus
  /// the static planes' point ids (and equations: Planes.MobileExclusion).
  StaticStructure static_structure() const;
  /// Time of each plane segmentation (ms) and the worker's counts.
  TimingStats plane_timings() const;
  MapPlaneWorkerStats plane_stats() const;
  /// Writes the map (keyframes, points, covisibility, spanning tree, loop edges; format in
  /// motionslam/map/map_file.h) atomically; after shutdown() it is the final map.
  void save_map(const std::string& path) const;
  /// Loads a map file before the first frame; tracking then relocalises against it. Throws
  /// Error for a bad file (the map stays empty) or once frames were tracked.
  void load_map(const std::string& path);
  /// Localisation only: frames are tracked against the map, which gets no keyframes or points.
  void set_localize_only(bool on);
  /// What loop closing did (loops closed, with the keyframes and corrections).
  LoopStats loop_stats() const;
  /// Local-mapping time per keyframe (ms; modelled in deterministic runs with
  /// Mapping.ModelledTime).
  TimingStats mapping_timings() const;
  /// Every keyframe local mapping processed: its work, what it did and the time of each step.
  std::vector<MappingStep> mapping_steps() const;

  const PinholeRgbd& camera() const;
  const Settings& settings() const;

 private:
  /// track() and track_rgbd_deferred(): `bgr` BGR or grey, `depth_m` returns CV_32FC1 metres.
  TrackResult track_frame(const cv::Mat& bgr, double timestamp, const DepthSource& depth_m);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionslam

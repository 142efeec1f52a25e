// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Planes of the SLAM map, kept up to date while the map grows: a MapPlaneWorker segments a
/// snapshot of the map points (PlaneSegmenter) after map updates, either on its own thread
/// (newest map wins: a single-slot mailbox, a new request replaces a pending one, the caller
/// never waits) or in order on the calling thread (System.Deterministic 1: the same input gives
/// the same planes, bit for bit). Results carry map-point ids, so that other stages (the
/// mobile-object tracker) can tell which map points lie on static planes.
///
/// Frames and units: the world (map) frame, metres. This header includes no PCL.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "motionslam/core/timing.h"
#include "motionslam/plane/plane_segmenter.h"

namespace motionslam {

class Settings;

/// Bit flags of plane labels (MapPlaneOptions::static_labels).
enum PlaneLabelBits : unsigned {
  kLabelGround = 1,
  kLabelWall = 2,
  kLabelHorizontal = 4,
  kLabelUnlabelled = 8,
};
unsigned label_bit(PlaneLabel label);
/// Parses "ground,wall,horizontal,unlabelled" (any subset; "none" = 0). Throws Error naming
/// the unknown word.
unsigned parse_plane_labels(const std::string& text);

/// What the System hands the mobile-object tracker as static structure (Planes.MobileExclusion).
enum class PlaneExclusion {
  None,    ///< nothing
  Ids,     ///< the map-point ids of static planes: seeds matched to them never start candidates
  Planes,  ///< the ids and the (unbounded) plane equations: seeds within
           ///< MobileObjects.StaticPlaneTolerance of a static plane are skipped too
};

/// Section Planes.* of the settings: when the map is segmented, and what counts as static.
struct MapPlaneOptions {
  bool enabled = true;        ///< Planes.Enabled
  int every_keyframes = 1;    ///< Planes.EveryKeyFrames: after every N-th processed keyframe
  double min_interval_s = 0;  ///< Planes.MinInterval: at least this much sequence time apart (s)
  unsigned static_labels = kLabelGround | kLabelWall | kLabelHorizontal;  ///< Planes.StaticLabels
  PlaneExclusion exclusion = PlaneExclusion::Ids;  ///< Planes.MobileExclusion
  PlaneOptions plane;  ///< the segmentation itself (Planes.DistanceThreshold, ...)

  /// Throws Error naming the Planes.* key of the first bad value.
  void validate() const;
  static MapPlaneOptions from_settings(const Settings& settings);
};

/// The map points a segmentation ran on (one entry per point, same order).
struct MapPointSnapshot {
  std::vector<uint64_t> ids;
  std::vector<Eigen::Vector3f> xyz;  ///< world frame (m)
};

/// One plane of the map.
struct MapPlane {
  Eigen::Vector4f coefficients = Eigen::Vector4f(0, 0, 1, 0);  ///< (nx, ny, nz, d), |n| = 1
  PlaneLabel label = PlaneLabel::Unlabelled;
  bool is_static = false;                              ///< its label is in Planes.StaticLabels
  std::vector<uint64_t> point_ids;                     ///< inlier map points, in snapshot order
  std::vector<Eigen::Vector3f> xyz;                    ///< their positions at the snapshot (m)
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< m
  OrientedBox box;                                     ///< extent of the inliers
  float rms_m = 0;  ///< rms distance of the inliers to the plane (m)
};

/// One segmentation of the map.
struct MapPlanes {
  uint64_t request = 0;  ///< the map update it answers (MapPlaneWorker::map_updated's version)
  double timestamp = 0;  ///< frame time of that update (s)
  size_t n_points = 0;   ///< map points segmented
  double time_ms = 0;    ///< segmentation alone (no snapshot)
  std::vector<MapPlane> planes;  ///< largest first
  /// Ids of the map points on static planes (is_static), ascending.
  std::vector<uint64_t> static_point_ids;
  MapPointSnapshot snapshot;       ///< the points it ran on
  PlaneSegmentation segmentation;  ///< indices into snapshot (to_json gives segment_planes' form)
};

/// The planes of `snapshot` from a segmentation of its points.
MapPlanes make_map_planes(MapPointSnapshot snapshot, PlaneSegmentation segmentation,
                          unsigned static_labels);

/// Colours (R, G, B) of map points by plane label in map.ply and the overlays: ground green
/// (60, 180, 75), wall blue (0, 130, 200), other horizontal orange (245, 130, 48), unlabelled
/// plane magenta (240, 50, 230), non-planar (or newer than the segmentation) grey (128, 128, 128).
Eigen::Matrix<uint8_t, 3, 1> plane_label_rgb(PlaneLabel label);
Eigen::Matrix<uint8_t, 3, 1> non_planar_rgb();
/// "ground green, wall blue, ..." (the legend of the colours above).
const char* plane_colour_legend();
/// One colour per id of `ids` (map points), by the label of its plane in `planes`.
std::vector<Eigen::Matrix<uint8_t, 3, 1>> map_point_colours(const MapPlanes& planes,
                                                            const std::vector<uint64_t>& ids);

struct MapPlaneWorkerStats {
  uint64_t requested = 0;  ///< map updates that asked for a segmentation
  uint64_t replaced = 0;   ///< requests a newer one replaced before they ran (threaded)
  uint64_t done = 0;       ///< segmentations finished
};

/// Runs the segmentation after map updates; see the file comment. Thread-safe.
class MapPlaneWorker {
 public:
  /// Takes a snapshot of the map (called on the worker thread, or the calling thread).
  using SnapshotFn = std::function<MapPointSnapshot()>;
  /// threaded: own thread ("ms-planes"); else every request runs inside map_updated().
  MapPlaneWorker(const MapPlaneOptions& options, SnapshotFn snapshot, bool threaded);
  ~MapPlaneWorker();
  MapPlaneWorker(const MapPlaneWorker&) = delete;
  MapPlaneWorker& operator=(const MapPlaneWorker&) = delete;

  const MapPlaneOptions& options() const { return options_; }
  /// A map update: `version` counts them (e.g. keyframes processed), `timestamp` is the frame time
  /// (s). Asks for a segmentation when Enabled, the version moved by EveryKeyFrames and the time
  /// by MinInterval since the last request. Threaded: posts it (replacing a pending one) and
  /// returns at once; otherwise segments before returning. Returns whether it asked.
  bool map_updated(uint64_t version, double timestamp);
  /// Segments the map now on the calling thread (after a running segmentation); the result
  /// becomes the latest. Works when Enabled is 0 and after stop().
  std::shared_ptr<const MapPlanes> segment_now(uint64_t version, double timestamp);
  /// The newest result (null before the first).
  std::shared_ptr<const MapPlanes> latest() const;
  MapPlaneWorkerStats stats() const;
  /// Segmentation time of every finished segmentation (ms, without the snapshot).
  TimingStats timings() const;
  /// Finishes the running segmentation, drops a pending request, joins the thread. Idempotent.
  void stop();

 private:
  struct Request {
    uint64_t version;
    double timestamp;
  };
  std::shared_ptr<const MapPlanes> run(const Request& r);
  void loop();

  MapPlaneOptions options_;
  PlaneSegmenter segmenter_;
  SnapshotFn snapshot_;
  bool threaded_;
  bool have_last_ = false;
  Request last_{0, 0};  // last request asked for (calling thread only)
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false, stop_ = false;
  Request next_{0, 0};
  std::shared_ptr<const MapPlanes> latest_;
  MapPlaneWorkerStats stats_;
  TimingStats timings_;
  std::mutex run_mutex_;  // one segmentation at a time
  std::thread thread_;
};

}  // namespace motionslam

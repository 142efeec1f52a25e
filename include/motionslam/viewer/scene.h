// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// What the browser viewer shows, kept as versioned state so that each client gets only the
/// **changes** since what it last got: keyframes and map points by id (added, moved, removed),
/// the camera trajectory (rewritten from the first moved entry), and the newest frame's items
/// (pose, image, keypoint overlay, mobile objects, planes, loops, status). A slow client simply
/// asks less often and gets the merged changes: nothing queues per client.
///
/// Wire format of one update (little-endian, every section 4-byte aligned so that the page reads
/// its arrays as typed-array views; docs/viewer/README.md):
///
///     u32 magic 0x3156534D ("MSV1"), u32 section count, then per section:
///     u32 type (SectionType), u32 payload bytes, payload, zero padding to 4 bytes
///
/// Frames: world = the SLAM map's frame (metres); poses are T_wc (camera to world), 4x4
/// column-major float32. Image coordinates are pixels of the full-size frame.

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "motionslam/core/se3.h"

namespace motionslam {
namespace viewer {

/// Section types of an update (the page's viewer.js has the same table).
enum class SectionType : uint32_t {
  Status = 1,           ///< UTF-8 JSON object: state, frame, frames, fps, counts, final, ...
  Reset = 2,            ///< empty: the client forgets everything before the sections that follow
  Pose = 3,             ///< u32 frame, u32 has_pose, f64 timestamp (s), f32[16] T_wc
  KeyframesUpsert = 4,  ///< u32 n, u32 id[n], f32 T_wc[16 n]
  KeyframesRemove = 5,  ///< u32 n, u32 id[n]
  PointsUpsert = 6,     ///< u32 n, u32 id[n], f32 xyz[3 n], u8 rgb[3 n]
  PointsRemove = 7,     ///< u32 n, u32 id[n]
  Trajectory = 8,       ///< u32 start, u32 n, f32 xyz[3 n]: keep [0, start), then append
  GroundTruth = 9,      ///< u32 n, f32 xyz[3 n] (replaces; aligned to the map's frame)
  Image = 10,           ///< u32 width, u32 height, u32 full width, u32 bytes, JPEG bytes
  Keypoints = 11,       ///< u32 n, f32 uv[2 n] (full-size px), u8 kind[n], u8 filter[n]
  Objects = 12,         ///< u32 n, u32 id[n], f32 [pos3 vel3 min3 max3][n], u32 np[n], f32 xyz
  Planes = 13,          ///< u32 n, u8 label[n] (padded), f32 [normal3 centre3 axes9 half3][n]
  Loops = 14,           ///< u32 n, u32 [kf id, loop kf id][n] (all loops so far)
};

/// Kinds of keypoints in the overlay (Keypoints section).
enum class KeypointKind : uint8_t {
  Unmatched = 0,
  TrackedStatic = 1,    ///< matched to a map point and used for the pose
  RotationOutlier = 2,  ///< rejected by the rotation histogram
  PositionOutlier = 3,  ///< rejected by pose optimisation
  Dynamic = 4,          ///< a keypoint filter marked it (filter[] says which: FilterId)
  MobilePoint = 5,      ///< a point of the mobile-object tracker seen in this frame
};

struct OverlayKeypoint {
  float u = 0, v = 0;  ///< px, full-size image
  KeypointKind kind = KeypointKind::Unmatched;
  uint8_t filter = 0;  ///< FilterId of a Dynamic keypoint, else 0
};

struct ViewObject {
  uint64_t id = 0;
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  ///< m, world
  Eigen::Vector3f velocity = Eigen::Vector3f::Zero();  ///< m/s, world
  Eigen::Vector3f box_min = Eigen::Vector3f::Zero(), box_max = Eigen::Vector3f::Zero();  ///< m
  std::vector<Eigen::Vector3f> points;  ///< its mobile points (m, world)
};

struct ViewPlane {
  uint8_t label = 0;  ///< PlaneLabel as a number (0 ground, 1 wall, 2 horizontal, 3 unlabelled)
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ(), centre = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();   ///< columns: major, minor, normal
  Eigen::Vector3f half_size = Eigen::Vector3f::Zero();  ///< m
};

/// One frame's items (everything but the map).
struct FrameView {
  uint64_t index = 0;  ///< frame index in the sequence (0-based)
  double timestamp = 0;
  bool has_pose = false;
  SE3 T_wc;
  std::string jpeg;  ///< the frame, JPEG-encoded (possibly scaled down); empty: none
  int jpeg_width = 0, jpeg_height = 0, full_width = 0;
  std::vector<OverlayKeypoint> keypoints;
  std::vector<ViewObject> objects;
  std::string status_json;  ///< a JSON object (see SectionType::Status)
};

/// The map's part: keyframes and points with ids (world frame).
struct MapView {
  std::vector<uint64_t> keyframe_ids;
  std::vector<SE3> keyframe_T_wc;
  std::vector<uint64_t> point_ids;
  std::vector<Eigen::Vector3f> point_xyz;
  std::vector<Eigen::Matrix<uint8_t, 3, 1>> point_rgb;  ///< one per point (or empty: grey)
};

/// Counts of what a client was sent.
struct SceneCounts {
  size_t keyframes = 0, points = 0, trajectory = 0;
};

/// The versioned scene. Thread-safe: producers (set_*) and clients (encode_since) may run on
/// different threads.
class Scene {
 public:
  /// Forgets everything (a new map); every client's next update starts with Reset.
  void reset();
  /// Replaces the keyframes and points by `map` (ids not in it are removed).
  void set_map(const MapView& map);
  /// Replaces the camera trajectory (positions, m, world; in frame order).
  void set_trajectory(const std::vector<Eigen::Vector3f>& positions);
  /// Appends one position to the trajectory.
  void append_trajectory(const Eigen::Vector3f& position);
  void set_ground_truth(const std::vector<Eigen::Vector3f>& positions);
  void set_planes(const std::vector<ViewPlane>& planes);
  /// All loops so far: (closing keyframe id, earlier keyframe id).
  void set_loops(const std::vector<std::pair<uint64_t, uint64_t>>& loops);
  void set_frame(FrameView frame);
  /// Replaces the status JSON of the newest frame (e.g. the final state after a run).
  void set_status(const std::string& status_json);

  /// Version of the newest change (0: nothing yet).
  uint64_t version() const;
  /// One update with everything that changed after `since` (0: the whole scene, from a Reset);
  /// sets `since` to the version it covers. Empty when nothing changed.
  std::string encode_since(uint64_t& since) const;
  SceneCounts counts() const;

 private:
  struct Keyframe {
    SE3 T_wc;
    uint64_t version = 0;
  };
  struct Point {
    Eigen::Vector3f xyz;
    Eigen::Matrix<uint8_t, 3, 1> rgb;
    uint64_t version = 0;
  };
  uint64_t bump() { return ++version_; }

  mutable std::mutex mutex_;
  uint64_t version_ = 0, reset_version_ = 0;
  std::map<uint64_t, Keyframe> keyframes_;
  std::unordered_map<uint64_t, Point> points_;
  std::unordered_map<uint64_t, uint64_t> removed_keyframes_, removed_points_;  ///< id -> version
  std::vector<Eigen::Vector3f> trajectory_;
  std::vector<uint64_t> trajectory_version_;
  std::vector<std::pair<uint64_t, size_t>> trajectory_cuts_;  ///< (version, new length) shrinks
  std::vector<Eigen::Vector3f> ground_truth_;
  uint64_t ground_truth_version_ = 0;
  std::vector<ViewPlane> planes_;
  uint64_t planes_version_ = 0;
  std::vector<std::pair<uint64_t, uint64_t>> loops_;
  uint64_t loops_version_ = 0;
  FrameView frame_;
  uint64_t frame_version_ = 0, status_version_ = 0;
};

/// Reads the sections of an update (for tests and tools). Throws Error on a malformed update.
std::vector<std::pair<SectionType, std::string>> decode_sections(const std::string& update);

}  // namespace viewer
}  // namespace motionslam

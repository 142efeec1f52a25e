// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Mobile-object tracking: the keypoints that camera tracking rejected (rotation and position
/// outliers, keypoints a filter marked dynamic, optionally keypoints with no map point) start
/// **candidate mobile points**. Each later frame matches every candidate by a projection search
/// around its constant-velocity prediction (world frame, projected with the frame's pose) and
/// appends the match's 3D position. A candidate is **interviewed** every frame: it becomes a
/// valid mobile point when it was seen in at least MinSeen of the last SeenWindow frames, its
/// velocity (a line fit over its history) is significant against the depth and pixel noise at
/// its range (so depth hopping is not motion), and the velocities of the two halves of its
/// history agree (direction and magnitude), with residuals at the noise level (no aliasing).
/// Valid points of similar position and velocity are grouped (spatial hash, union-find) into
/// **mobile objects** with a robust (median) position and velocity, an image box and an id that
/// persists across frames; an object is dropped when unseen for DropAfter seconds.
///
/// Frames: positions and velocities in the world frame (metres, m/s); pixels are level-0 image
/// pixels. Work per frame is bounded by MaxCandidates and MaxNewPerFrame.

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"
#include "motionslam/feature/keypoint_grid.h"
#include "motionslam/tracking/tracker.h"

namespace motionslam {

class Settings;
class Frame;

/// Where candidates come from (bit flags of MobileObjectOptions::sources).
enum CandidateSource : unsigned {
  kSourceRotation = 1,   ///< rotation outliers of tracking
  kSourcePosition = 2,   ///< position outliers of tracking (pose optimisation)
  kSourceDynamic = 4,    ///< keypoints a keypoint filter marked dynamic
  kSourceUnmatched = 8,  ///< keypoints with depth and no map-point match
};

/// Parses "rotation,position,dynamic,unmatched" (any subset, or "rot_pos", "pos", "all").
/// Throws Error naming the unknown word.
unsigned parse_candidate_sources(const std::string& text);
std::string candidate_sources_name(unsigned sources);

struct MobileObjectOptions {
  bool enabled = true;  ///< MobileObjects.Enabled
  /// MobileObjects.Sources. With a keypoint filter on, the tracker skips the keypoints it marks
  /// dynamic, so they are never tracking outliers: they must be a source of their own.
  unsigned sources = kSourceRotation | kSourcePosition | kSourceDynamic;
  int descriptor_threshold = 50;   ///< Hamming distance of a match (50 low/strict, 100 high/lax)
  float ratio = 0.9f;              ///< best < ratio * second best
  float search_radius_px = 8;      ///< window half-size around the prediction (level 0)
  float initial_radius_px = 24;    ///< the same for a candidate without velocity yet
  int seen_window = 8;             ///< interview: frames looked back
  int min_seen = 6;                ///< interview: of which it was matched in at least this many
  int max_misses = 3;              ///< candidate dropped after this many misses in a row
  double velocity_window_s = 2.0;  ///< history used for the velocity fit (s)
  int max_history = 64;            ///< observations kept per candidate
  /// Depth noise sigma(z) = a + b (z - c)^2 (m): the Kinect model; PixelSigma for u, v.
  double depth_sigma_a = 0.0012, depth_sigma_b = 0.0019, depth_sigma_c = 0.4;
  double pixel_sigma = 1.0;             ///< keypoint position noise at level 0 (px)
  double position_sigma_floor = 0.002;  ///< added to every axis (m): camera pose noise
  double speed_sigmas = 5.0;            ///< velocity must exceed this many sigmas of its noise
  double min_speed_mps = 0.003;         ///< and this speed
  double max_speed_mps = 5.0;           ///< faster is aliasing
  double consistency_sigmas = 4.0;      ///< halves' velocities differ by at most this many sigmas
  double max_angle_deg = 45.0;          ///< and their directions by at most this (when significant)
  double max_residual_sigmas = 4.0;     ///< RMS of the line fit's normalised residuals
  double group_radius_m = 0.25;         ///< valid points closer than this may group (spatial hash)
  double group_velocity_mps = 0.05;     ///< velocity difference allowed, absolute part
  double group_velocity_rel = 0.3;      ///< ... plus this fraction of the faster point's speed
  int min_object_points = 3;            ///< fewest valid points of an object
  /// An object is reported after this many observations in a row with significant motion.
  int min_object_frames = 5;
  /// Reporting (MobileObjects.ReportSigmas): an object is reported only while its velocity
  /// relative to the static background is significant: v_rel^T S^-1 v_rel >= ReportSigmas^2,
  /// where v_rel is its velocity minus the apparent velocity that the camera pose's errors give
  /// static points at its position, and S the sum of that field's covariance and the standard
  /// error of the object's median velocity (its points' depth and pixel noise, plus the excess
  /// scatter measured on static points), and |v_rel| >= MinSpeed. The field is a rigid motion
  /// (omega x p + tau) fitted to the apparent velocities of up to MaxControls tracked static map
  /// points over the object's own window.
  double report_sigmas = 4.0;
  double retire_after_s = 0.5;  ///< a reported object not significant this long is retired (s)
  int max_controls = 200;       ///< static map points followed to measure the field
  double association_radius_m = 0.5;       ///< object to track association by predicted position
  double drop_after_s = 1.0;               ///< object tracks unseen this long are dropped
  int max_candidates = 1000;               ///< live candidates at most
  int max_new_per_frame = 300;             ///< candidates started per frame at most
  double static_plane_tolerance_m = 0.03;  ///< seeds this close to a static plane are skipped
  /// Depth edges (MobileObjects.EdgeGap): a keypoint whose descriptor patch reaches a surface
  /// nearer than its own depth z by more than EdgeGap * z + 3 sqrt(2) sigma(z) lies on the far
  /// side of an occluding edge. Its image position follows the occluder's edge (a T-junction,
  /// or background uncovered behind a moving object) while its depth is the background's, so
  /// it neither starts a candidate nor extends one. 0 turns the test off.
  double edge_gap_rel = 0.1;
  /// Before tracking, keypoints that valid mobile points match at their predicted positions, and
  /// keypoints inside a reported object's predicted box at its depth, are marked dynamic so that
  /// a moving object does not move the camera pose (MobileObjects.MarkDynamic). Off by default:
  /// on the static 901-frame synthetic loop its false marks raised the ATE from 0.0039 to 0.0100 m.
  bool mark_dynamic = false;
  float box_margin_px = 8;           ///< predicted object boxes grow by this (px)
  double box_depth_margin_m = 0.15;  ///< keypoints this far beyond the object's depth range stay

  static MobileObjectOptions from_settings(const Settings& s);
  /// Throws Error naming the MobileObjects.* key that is out of range.
  void validate() const;
};

/// Structure known to be static: seeds on it never start candidates.
struct StaticStructure {
  /// Planes n . p + d = 0 in the world frame (unit normal n, d in metres) as (nx, ny, nz, d).
  std::vector<Eigen::Vector4d> planes;
  /// Map point ids known to lie on static planes (e.g. plane inliers).
  std::unordered_set<uint64_t> point_ids;
};

/// One frame as the mobile-object tracker reads it; every pointer must stay valid during
/// update(). All vectors have one entry per keypoint.
struct MobileFrameInput {
  double timestamp = 0;  ///< s
  SE3 T_wc;              ///< camera-to-world pose of this frame
  const PinholeRgbd* camera = nullptr;
  const std::vector<cv::KeyPoint>* keypoints = nullptr;   ///< as detected (octave, angle, pt)
  const std::vector<cv::Point2f>* undistorted = nullptr;  ///< level-0 px
  const cv::Mat* descriptors = nullptr;                   ///< CV_8U, 32 bytes per row
  const std::vector<float>* depth_m = nullptr;            ///< 0 = none
  /// Nearest depth in each keypoint's patch (Frame::near_depth), optional: without it the
  /// depth-edge test is off.
  const std::vector<float>* near_depth_m = nullptr;
  const KeypointGrid* grid = nullptr;           ///< over `undistorted`
  const std::vector<double>* scales = nullptr;  ///< pyramid scale per level
  const std::vector<OutlierMatch>* rotation_outliers = nullptr;
  const std::vector<OutlierMatch>* position_outliers = nullptr;
  const std::vector<uint8_t>* is_static = nullptr;      ///< filters' verdict (0 dynamic), optional
  const std::vector<uint8_t>* has_map_point = nullptr;  ///< 1 = matched inlier, optional
  /// Map point id of each keypoint that tracking matched as an inlier (0 = none), optional:
  /// without it the camera-pose term of the reporting test is 0.
  const std::vector<uint64_t>* map_point_ids = nullptr;
};

/// Per-frame vectors that mobile_input_from_frame fills (they must outlive the update).
struct MobileFrameScratch {
  std::vector<float> depth, near_depth;
  std::vector<uint8_t> has_map_point;
  std::vector<uint64_t> map_point_ids;
};

/// Builds the input from a tracked frame (its pose must be set) and that frame's outliers.
MobileFrameInput mobile_input_from_frame(const Frame& f, const std::vector<OutlierMatch>& rot,
                                         const std::vector<OutlierMatch>& pos,
                                         MobileFrameScratch& scratch);

/// reported: moving significantly now; retired: was reported and has not been significant for
/// RetireAfter (reported again with the same id if it moves again); lost: unseen for DropAfter.
enum class MobileObjectState { kReported, kRetired, kLost };
const char* mobile_object_state_name(MobileObjectState s);

struct MobileObject {
  uint64_t id = 0;
  MobileObjectState state = MobileObjectState::kReported;
  Vec3 position_w = Vec3::Zero();  ///< median of its points (m, world)
  Vec3 velocity_w = Vec3::Zero();  ///< median of its points' velocities (m/s, world)
  int n_points = 0;                ///< valid mobile points in it this frame
  cv::Rect2f box;                  ///< image box of its points this frame (px)
  double first_seen = 0;           ///< timestamp its track started (s)
  int frames_seen = 0;             ///< frames its track was observed
  /// Significance of its motion: sqrt(v_rel^T S^-1 v_rel) (see MobileObjectOptions::report_sigmas).
  double sigmas = 0;
};

/// A live candidate or valid mobile point, for visualisation.
struct MobilePointInfo {
  uint64_t id = 0;
  bool valid = false;
  bool seen_now = false;           ///< matched in the latest frame
  int64_t object = -1;             ///< id of its object, -1 none
  std::vector<cv::Point2f> trail;  ///< image positions of its recent matches, oldest first
  Vec3 position_w = Vec3::Zero();
  Vec3 velocity_w = Vec3::Zero();
};

struct MobileTrackerStats {
  size_t candidates = 0;      ///< live after this frame
  size_t started = 0;         ///< started this frame
  size_t matched = 0;         ///< followed this frame
  size_t valid = 0;           ///< valid mobile points this frame
  size_t objects = 0;         ///< objects reported this frame
  size_t skipped_static = 0;  ///< seeds skipped as static structure this frame
  size_t skipped_edge = 0;    ///< seeds and matches on the far side of a depth edge this frame
  size_t controls = 0;        ///< static map points followed (for the camera-pose term)
  size_t merged = 0;          ///< groups merged into another this frame
};

class MobileObjectTracker {
 public:
  explicit MobileObjectTracker(const MobileObjectOptions& opt);
  ~MobileObjectTracker();
  MobileObjectTracker(MobileObjectTracker&&) noexcept;
  MobileObjectTracker& operator=(MobileObjectTracker&&) noexcept;

  /// Follows, interviews, starts candidates and groups them for one frame (timestamps must
  /// increase). Returns the objects observed in this frame (reported ones only). Throws Error
  /// for inconsistent input sizes.
  const std::vector<MobileObject>& update(const MobileFrameInput& in);
  /// A frame without a pose: candidates are not followed (they miss the frame).
  void skip_frame(double timestamp);
  /// Before tracking a new frame (its pose not known yet): sets is_static[k] = 0 for keypoints
  /// that valid mobile points match around their prediction seen from `in.T_wc` (a predicted
  /// pose), and for keypoints inside a reported object's predicted box (grown by BoxMargin)
  /// whose depth lies within the object's depth range (+- BoxDepthMargin). Outliers in `in` are
  /// not used. Returns the number of keypoints newly marked. Changes no tracker state.
  size_t mark_dynamic(const MobileFrameInput& in, std::vector<uint8_t>& is_static) const;

  /// Static structure to exclude from now on (replaces the previous one).
  void set_static_structure(StaticStructure s);

  const std::vector<MobileObject>& objects() const;
  /// Objects whose reporting ended in the latest update (state retired or lost), by id.
  const std::vector<MobileObject>& ended() const;
  std::vector<MobilePointInfo> points() const;
  const MobileTrackerStats& stats() const;
  const MobileObjectOptions& options() const;
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Kinect-like depth sigma at depth z (m) for the options' model.
double mobile_depth_sigma(const MobileObjectOptions& opt, double z_m);

}  // namespace motionslam

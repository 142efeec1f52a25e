// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Multi-plane segmentation of a point cloud (the map's points, a back-projected depth image, any
/// PLY) with PCL's sample consensus: repeatedly fit a plane and remove its inliers until too few
/// points remain, a round finds nothing twice in a row, or Planes.MaxPlanes is reached. Each
/// round, pcl::RandomSampleConsensus scores hypotheses on Planes.ScoringPoints random remaining
/// points (2nd and 3rd sample within Planes.SampleRadius of the first); least squares refines the
/// winner on all remaining points near it; its inliers split into spatially connected parts (two
/// tables at the same height are two planes); parts that are strips of another plane it cuts
/// through, or that do not stand out of the points around them (a slab through scattered points),
/// are not planes. Touching near-duplicates merge at the end. Planes are labelled ground / wall /
/// horizontal / unlabelled against an up direction that comes from the options (the camera
/// mounting, Planes.Up) or is estimated from the planes found: the plane normal direction with the
/// most inliers (the dominant horizontal plane), taken among the directions near Planes.UpHint
/// when a rough up is known (e.g. -y of a roughly level first camera frame). Without a hint the
/// estimate assumes that horizontal planes hold more points than any one wall direction, which
/// fails when the cloud is mostly one wall (a camera facing it): give Planes.Up or a hint then.
///
/// Frames and units: every point, plane and box is in the frame of the input cloud (the world frame
/// for a map), metres. A plane is n . p + d = 0 with |n| = 1 (d in metres): horizontal planes have
/// n . up > 0 (n points up, so d = -height along up), other planes have n pointing towards the
/// centroid of the cloud (walls face into the room).
///
/// Deterministic: the same points and options (seed included) give the same planes, bit for bit.
/// The segmenter holds no state between calls; one instance may serve one thread at a time.
/// Constructing one silences PCL's console output process-wide (pcl::console::L_ALWAYS): PCL's
/// RANSAC reports every degenerate sample it skips as an error, which is routine here.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motionslam {

class Settings;

enum class PlaneLabel {
  Unlabelled,  ///< neither horizontal nor vertical (a ramp, a slanted face), or no up known
  Ground,      ///< the lowest large horizontal plane (and horizontal planes at its height)
  Wall,        ///< normal perpendicular to up (any vertical plane, furniture sides included)
  Horizontal,  ///< other horizontal planes: table tops, shelves, the ceiling
};
/// "unlabelled", "ground", "wall", "horizontal".
const char* to_string(PlaneLabel label);

/// Which plane models RANSAC fits.
enum class PlaneModel {
  Any,   ///< pcl::SampleConsensusModelPlane: planes of any orientation
  Axis,  ///< with Planes.Up given: SampleConsensusModelPerpendicularPlane (horizontal) and
         ///< SampleConsensusModelParallelPlane (vertical) within Planes.AngleToleranceDeg, the
         ///< better of the two each round; without Planes.Up: as Any
};

/// Settings of the segmentation (section Planes.* of the settings file).
struct PlaneOptions {
  double distance_threshold_m = 0.03;  ///< Planes.DistanceThreshold: inlier distance (m)
  int max_planes = 20;                 ///< Planes.MaxPlanes: most planes returned
  int min_inliers = 100;               ///< Planes.MinInliers: fewest points of a plane
  int max_iterations = 100;            ///< Planes.MaxIterations: RANSAC hypotheses per plane
  double probability = 0.99;           ///< Planes.Probability: RANSAC confidence (early stop)
  /// Planes.ScoringPoints: RANSAC scores its hypotheses on a random subset of this many of the
  /// remaining points; inliers and refinement then use all of them. 0 = score on all points.
  int scoring_points = 1000;
  /// Planes.SampleRadius (m): the 2nd and 3rd point of a hypothesis are drawn within this radius of
  /// the first (found with a k-d tree over the scoring subset); 0 = draw them anywhere.
  double sample_radius_m = 0.5;
  /// Planes.ClusterTolerance (m): inliers closer than this belong to one connected plane part;
  /// parts farther apart (in the plane) become separate planes.
  double cluster_tolerance_m = 0.2;
  double merge_angle_deg = 5.0;  ///< Planes.MergeAngleDeg: near-duplicates differ less (deg)
  /// Planes.MergeDistance: ...and their offsets less than this or than twice their combined rms
  /// distance (layers of one noisy surface) (m)
  double merge_distance_m = 0.05;
  /// Planes.Up: the up direction in the cloud's frame (any length; normalised here); zero =
  /// unknown, estimated from the planes. Maps built in the first camera frame (x right, y down,
  /// z forward) of a level camera have up = (0, -1, 0); the synthetic worlds have (0, 0, 1).
  Eigen::Vector3f up = Eigen::Vector3f::Zero();
  /// Planes.UpHint: a rough up (any length) that the estimate refines when Planes.Up is zero, e.g.
  /// -y of the first camera frame of a roughly level camera: (0, -1, 0) for maps in that frame;
  /// zero = none.
  Eigen::Vector3f up_hint = Eigen::Vector3f::Zero();
  /// Planes.UpHintToleranceDeg: the estimated up is a plane normal within this of the hint (deg).
  double up_hint_tolerance_deg = 30.0;
  double angle_tolerance_deg = 10.0;  ///< Planes.AngleToleranceDeg: horizontal / vertical (deg)
  /// Planes.GroundMinFraction: a horizontal plane can be ground when it has at least this fraction
  /// of the inliers of the largest horizontal plane.
  double ground_min_fraction = 0.25;
  PlaneModel model = PlaneModel::Any;  ///< Planes.Model: any | axis
  uint64_t seed = 0;                   ///< System.Seed: seed of every random choice

  /// Throws Error naming the key (Planes.*) and the allowed range of the first bad value.
  void validate() const;
  /// The Planes.* keys (and System.Seed) of `settings`, validated.
  static PlaneOptions from_settings(const Settings& settings);
};

/// An oriented box around a plane's inliers: axes are the two principal in-plane directions and
/// the normal; in the plane it spans the 0.5 % to 99.5 % quantiles of the inliers (a stray inlier
/// at an edge does not stretch it), along the normal all of them.
struct OrientedBox {
  Eigen::Vector3f center = Eigen::Vector3f::Zero();     ///< m
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();   ///< columns: major, minor, normal (unit)
  Eigen::Vector3f half_size = Eigen::Vector3f::Zero();  ///< m along each axis (normal: thickness)
};

struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  ///< unit; see the file comment for its sign
  float d = 0.0f;                                     ///< n . p + d = 0 (m)
  PlaneLabel label = PlaneLabel::Unlabelled;
  std::vector<int> inliers;                            ///< indices into the input points, ascending
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< mean of the inliers (m)
  OrientedBox box;                                     ///< extent of the inliers
  float rms_m = 0.0f;  ///< root-mean-square distance of the inliers to the plane (m)

  /// Signed distance of p to the plane (m), positive on the side the normal points to.
  float distance(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
};

struct PlaneSegmentation {
  /// Largest first (by inlier count); each input point is in at most one plane.
  std::vector<Plane> planes;
  std::vector<int> non_planar;  ///< finite points in no plane, ascending
  std::vector<int> invalid;     ///< points with a NaN or infinite coordinate, ascending
  Eigen::Vector3f up = Eigen::Vector3f::Zero();  ///< unit; zero when unknown and not estimable
  bool up_estimated = false;                     ///< up came from the planes, not the options
  int ground = -1;                               ///< index in `planes` of the largest ground plane
  /// Height of the ground along up (m): -d of the ground plane; NaN without ground.
  float ground_height_m = std::numeric_limits<float>::quiet_NaN();

  /// Per input point: index of its plane, or -1 (non-planar or invalid). `n` = input size.
  std::vector<int> point_plane(size_t n) const;
};

/// Multi-plane RANSAC; see the file comment.
class PlaneSegmenter {
 public:
  /// Throws Error when the options are invalid.
  explicit PlaneSegmenter(const PlaneOptions& options = {});
  const PlaneOptions& options() const { return options_; }

  /// Segments `points` (NaN/inf points are reported as invalid, never in a plane). An empty cloud,
  /// or one without a plane (a line, scattered points), gives no planes. Never throws for any
  /// point values (only for more than 2^31 - 1 points, which int indices cannot name); time grows
  /// linearly with the number of points and planes.
  PlaneSegmentation segment(const std::vector<Eigen::Vector3f>& points) const;

 private:
  PlaneOptions options_;
};

/// The corridor of the obstacle test, in the robot frame: x forward, y left, z up, origin on the
/// ground under the robot's centre (REP 103).
struct ObstacleOptions {
  double min_range_m = 0.05;   ///< Planes.Obstacle.MinRange: corridor starts this far ahead
  double length_m = 1.0;       ///< Planes.Obstacle.Length: ...and ends this far ahead (m)
  double half_width_m = 0.2;   ///< Planes.Obstacle.HalfWidth: |y| at most this (m)
  double min_height_m = 0.05;  ///< Planes.Obstacle.MinHeight: z at least (m, above the ground)
  double max_height_m = 0.5;   ///< Planes.Obstacle.MaxHeight: z at most (m)
  int min_points = 5;          ///< Planes.Obstacle.MinPoints: this many points block the way
  /// Planes.Obstacle.CountPlanes: 1 = points of every plane except ground planes count too (a
  /// wall ahead blocks); 0 = only the non-planar points count.
  bool count_plane_points = true;

  void validate() const;
  static ObstacleOptions from_settings(const Settings& settings);
};

struct ObstacleResult {
  bool blocked = false;     ///< at least min_points points inside the corridor
  std::vector<int> points;  ///< indices of the points inside the corridor, nearest first
  float nearest_m = -1.0f;  ///< forward distance (x) of the nearest one; -1 when none
};

/// Points of `points` (the cloud given to segment(), world frame) inside the corridor ahead of a
/// robot at pose T_wr (robot frame as in ObstacleOptions -> world). Ground-plane points and
/// invalid points never count.
ObstacleResult find_obstacles(const std::vector<Eigen::Vector3f>& points,
                              const PlaneSegmentation& segmentation, const Eigen::Isometry3f& T_wr,
                              const ObstacleOptions& options = {});

/// The segmentation as JSON: {"time_ms": t, "up": [..], "up_estimated": b, "planes": [{"normal":
/// [..], "d", "label", "inliers" (count), "centroid", "box": {"center", "axes", "half_size"},
/// "rms_m", "inlier_indices": [..]}], "non_planar": count, "invalid": count}.
std::string to_json(const PlaneSegmentation& segmentation, double time_ms);

}  // namespace motionslam

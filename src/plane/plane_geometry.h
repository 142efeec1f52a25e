// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Geometry helpers of the plane module (no PCL): least-squares plane fit, in-plane connected
// components on a grid, oriented boxes.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "motionslam/plane/plane_segmenter.h"

namespace motionslam::plane_detail {

using Points = std::vector<Eigen::Vector3f>;

/// A least-squares plane with the mean of its points and their in-plane radius.
struct PlaneFit {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0f;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  float radius = 0.0f;  ///< about the largest distance from the mean within the plane (m)
};
bool fit_plane(const Points& points, const std::vector<int>& idx, PlaneFit& fit);

/// Least-squares plane through points[idx] (smallest principal axis of their covariance, in
/// double). False when fewer than 3 points or all on a line.
bool fit_plane(const Points& points, const std::vector<int>& idx, Eigen::Vector3f& normal,
               float& d);

/// The indices of `idx` within `threshold` of the plane (n, d), ascending when idx is.
std::vector<int> points_within(const Points& points, const std::vector<int>& idx,
                               const Eigen::Vector3f& n, float d, float threshold);

/// Open-addressing hash table from a grid cell key to a dense cell id (ids in order of first
/// insertion, so that everything built on it is deterministic).
class CellTable {
 public:
  explicit CellTable(size_t expected);
  int insert(uint64_t key);      ///< the id of key, inserted when new
  int find(uint64_t key) const;  ///< the id of key, or -1
  const std::vector<uint64_t>& cells() const { return cells_; }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};  // never a key (cells are within +-1e9)
  size_t slot(uint64_t key) const;
  std::vector<uint64_t> keys_;
  std::vector<int> ids_;
  std::vector<uint64_t> cells_;
  size_t mask_ = 0;
};

/// The connected parts of points[idx] projected onto the plane with normal n (grid cells of
/// `tolerance`, 8-neighbourhood: points closer than `tolerance` are always in one part, points
/// farther than 2 sqrt(2) tolerance never directly), and how many other points fall into each
/// part's cells. This is Euclidean clustering in the plane at O(n): PCL's
/// EuclideanClusterExtraction takes 38 ms (tolerance 5 cm) to 275 ms (20 cm) for a 10k-point
/// plane here, against about 0.3 ms.
class PartGrid {
 public:
  PartGrid(const Points& points, const std::vector<int>& idx, const Eigen::Vector3f& n,
           float tolerance);
  /// Ascending inside (when idx is), largest first (ties: smallest first index).
  const std::vector<std::vector<int>>& parts() const { return parts_; }
  /// Per part: how many of points[others] lie in its cells or their 8 neighbours.
  std::vector<size_t> count(const Points& points, const std::vector<int>& others) const;

 private:
  uint64_t key(const Eigen::Vector3f& p) const;
  CellTable table_;
  Eigen::Vector3f u_, v_;
  float inv_;
  std::vector<std::vector<int>> parts_;
  std::vector<int> part_of_cell_;
};

/// Connected parts of points[idx] projected onto the plane with normal n: points closer than
/// `tolerance` are always in one part (grid cells of that size, 8-neighbourhood). Parts are
/// ascending inside, largest first (ties: smallest first index).
std::vector<std::vector<int>> connected_parts(const Points& points, const std::vector<int>& idx,
                                              const Eigen::Vector3f& n, float tolerance);

/// Two unit vectors completing n (unit) to a right-handed orthonormal basis.
void plane_basis(const Eigen::Vector3f& n, Eigen::Vector3f& u, Eigen::Vector3f& v);

/// Fills centroid, box and rms of `plane` from its inliers (normal and d already set).
void describe(const Points& points, Plane& plane);

/// Eigenvalues (ascending) of the covariance of points[idx]; zero for fewer than 2 points.
Eigen::Vector3d spread(const Points& points, const std::vector<int>& idx);

}  // namespace motionslam::plane_detail

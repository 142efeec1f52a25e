// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Geometry helpers of the plane module (no PCL): least-squares plane fit, in-plane connected
// components on a grid, oriented boxes.
#pragma once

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

/// Connected parts of points[idx] projected onto the plane with normal n: points closer than
/// `tolerance` are always in one part (grid cells of that size, 8-neighbourhood). Parts are
/// ascending inside, largest first (ties: smallest first index).
std::vector<std::vector<int>> connected_parts(const Points& points, const std::vector<int>& idx,
                                              const Eigen::Vector3f& n, float tolerance);

/// For each part (as connected_parts returned it for the same n and tolerance): how many of
/// points[others] fall into the part's grid cells.
std::vector<size_t> count_in_parts(const Points& points, const std::vector<std::vector<int>>& parts,
                                   const std::vector<int>& others, const Eigen::Vector3f& n,
                                   float tolerance);

/// Two unit vectors completing n (unit) to a right-handed orthonormal basis.
void plane_basis(const Eigen::Vector3f& n, Eigen::Vector3f& u, Eigen::Vector3f& v);

/// Fills centroid, box and rms of `plane` from its inliers (normal and d already set).
void describe(const Points& points, Plane& plane);

/// Eigenvalues (ascending) of the covariance of points[idx]; zero for fewer than 2 points.
Eigen::Vector3d spread(const Points& points, const std::vector<int>& idx);

}  // namespace motionslam::plane_detail

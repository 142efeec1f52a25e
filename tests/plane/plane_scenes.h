// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Synthetic point clouds with known planes (the plane tests and tests/bench/plane_bench.cc), and
// the accuracy of a segmentation against them.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motionslam/core/random.h"
#include "motionslam/plane/plane_segmenter.h"

namespace motionslam::testing {

struct SyntheticCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<int> truth;                ///< per point: index into `planes`, -1 = outlier
  std::vector<Eigen::Vector3f> normals;  ///< true unit normal of each plane
  std::vector<float> offsets;            ///< true d (n . p + d = 0)

  /// A rectangle centred at c spanned by unit u, v (half sizes hu, hv), `n` points with Gaussian
  /// noise `sigma` (m) along its normal. Returns its index.
  int add_rectangle(const Eigen::Vector3f& c, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
                    float hu, float hv, int n, float sigma, Rng& rng) {
    const Eigen::Vector3f normal = u.cross(v).normalized();
    const int id = static_cast<int>(normals.size());
    normals.push_back(normal);
    offsets.push_back(-normal.dot(c));
    for (int i = 0; i < n; ++i) {
      const float a = static_cast<float>(rng.uniform(-hu, hu));
      const float b = static_cast<float>(rng.uniform(-hv, hv));
      points.push_back(c + a * u + b * v + static_cast<float>(rng.normal(0, sigma)) * normal);
      truth.push_back(id);
    }
    return id;
  }
  /// `n` points uniform in the box [lo, hi].
  void add_outliers(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, int n, Rng& rng) {
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3f p;
      for (int k = 0; k < 3; ++k) p[k] = static_cast<float>(rng.uniform(lo[k], hi[k]));
      points.push_back(p);
      truth.push_back(-1);
    }
  }
};

/// Accuracy of the found plane that overlaps true plane `id` most.
struct PlaneMatch {
  int found = -1;  ///< index in the segmentation's planes, -1 = none
  double normal_error_deg = 180;
  double precision = 0, recall = 0, f1 = 0;
};

inline PlaneMatch match_plane(const SyntheticCloud& cloud, const PlaneSegmentation& seg, int id) {
  PlaneMatch m;
  size_t truth_size = 0;
  for (int t : cloud.truth) truth_size += t == id;
  size_t best_tp = 0;
  for (size_t k = 0; k < seg.planes.size(); ++k) {
    size_t tp = 0;
    for (int i : seg.planes[k].inliers) tp += cloud.truth[i] == id;
    if (tp > best_tp) {
      best_tp = tp;
      m.found = static_cast<int>(k);
    }
  }
  if (m.found < 0) return m;
  const Plane& p = seg.planes[m.found];
  const double c = std::min(1.0, std::abs(static_cast<double>(p.normal.dot(cloud.normals[id]))));
  m.normal_error_deg = std::acos(c) * 180.0 / 3.14159265358979323846;
  m.precision = static_cast<double>(best_tp) / static_cast<double>(p.inliers.size());
  m.recall = static_cast<double>(best_tp) / static_cast<double>(truth_size);
  m.f1 = 2 * m.precision * m.recall / (m.precision + m.recall);
  return m;
}

/// The benchmark's scene: `planes` squares of 2 m x 2 m, `per_plane` points each with 1 cm noise,
/// random orientations, centres on a 3 m lattice, plus outliers making `outlier_fraction` of all
/// points, uniform in the bounding box grown by 0.5 m.
inline SyntheticCloud benchmark_cloud(int planes, int per_plane, double outlier_fraction,
                                      uint64_t seed) {
  Rng rng(seed);
  SyntheticCloud cloud;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (int k = 0; k < planes; ++k) {
    const Eigen::Vector3f c(3.0f * static_cast<float>(k % 3),
                            3.0f * static_cast<float>((k / 3) % 3),
                            3.0f * static_cast<float>(k / 9));
    Eigen::Vector3f n(static_cast<float>(rng.normal()), static_cast<float>(rng.normal()),
                      static_cast<float>(rng.normal()));
    n.normalize();
    Eigen::Vector3f u = n.unitOrthogonal();
    Eigen::Vector3f v = n.cross(u);
    cloud.add_rectangle(c, u, v, 1.0f, 1.0f, per_plane, 0.01f, rng);
    lo = lo.cwiseMin(c - Eigen::Vector3f::Constant(1.5f));
    hi = hi.cwiseMax(c + Eigen::Vector3f::Constant(1.5f));
  }
  const double total = planes * per_plane / (1.0 - outlier_fraction);
  cloud.add_outliers(lo, hi, static_cast<int>(std::lround(total)) - planes * per_plane, rng);
  return cloud;
}

}  // namespace motionslam::testing

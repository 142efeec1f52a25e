// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "plane_geometry.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

namespace motionslam::plane_detail {
namespace {

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  size_t n = 0;
};

// Two passes (mean, then centred products) so that far-away clouds keep their precision.
Moments moments(const Points& points, const std::vector<int>& idx) {
  Moments m;
  m.n = idx.size();
  if (idx.empty()) return m;
  for (int i : idx) m.mean += points[i].cast<double>();
  m.mean /= static_cast<double>(idx.size());
  for (int i : idx) {
    const Eigen::Vector3d q = points[i].cast<double>() - m.mean;
    m.cov.noalias() += q * q.transpose();
  }
  m.cov /= static_cast<double>(idx.size());
  return m;
}

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

int32_t cell_of(float x, float inv_cell) {
  const double c = std::floor(static_cast<double>(x) * inv_cell);
  return static_cast<int32_t>(std::clamp(c, -1.0e9, 1.0e9));
}

// Cell coordinates are within +-1e9, so that the neighbours of a cell never wrap around.
uint64_t cell_key(int32_t cx, int32_t cy) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(cx) ^ 0x80000000u) << 32) |
         (static_cast<uint32_t>(cy) ^ 0x80000000u);
}
int32_t key_x(uint64_t key) {
  return static_cast<int32_t>(static_cast<uint32_t>(key >> 32) ^ 0x80000000u);
}
int32_t key_y(uint64_t key) {
  return static_cast<int32_t>(static_cast<uint32_t>(key) ^ 0x80000000u);
}

}  // namespace

bool fit_plane(const Points& points, const std::vector<int>& idx, PlaneFit& fit) {
  if (idx.size() < 3) return false;
  const Moments m = moments(points, idx);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.cov);
  if (es.info() != Eigen::Success) return false;
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev[2] > 0) || ev[1] <= 1e-12 * ev[2]) return false;  // a point or a line
  const Eigen::Vector3d n = es.eigenvectors().col(0).normalized();
  if (!n.allFinite()) return false;
  fit.normal = n.cast<float>();
  fit.d = static_cast<float>(-n.dot(m.mean));
  fit.mean = m.mean.cast<float>();
  // A uniform rectangle reaches 1.7 sqrt(var_u + var_v) from its centre (its half diagonal).
  fit.radius = static_cast<float>(2.0 * std::sqrt(std::max(0.0, ev[1] + ev[2])));
  return true;
}

bool fit_plane(const Points& points, const std::vector<int>& idx, Eigen::Vector3f& normal,
               float& d) {
  PlaneFit f;
  if (!fit_plane(points, idx, f)) return false;
  normal = f.normal;
  d = f.d;
  return true;
}

std::vector<int> points_within(const Points& points, const std::vector<int>& idx,
                               const Eigen::Vector3f& n, float d, float threshold) {
  std::vector<int> out;
  out.reserve(idx.size() / 2);
  for (int i : idx)
    if (std::abs(n.dot(points[i]) + d) <= threshold) out.push_back(i);
  return out;
}

void plane_basis(const Eigen::Vector3f& n, Eigen::Vector3f& u, Eigen::Vector3f& v) {
  // The coordinate axis least aligned with n gives a well-conditioned first in-plane direction.
  Eigen::Vector3f a = Eigen::Vector3f::UnitX();
  if (std::abs(n.y()) < std::abs(n.x()) && std::abs(n.y()) <= std::abs(n.z()))
    a = Eigen::Vector3f::UnitY();
  else if (std::abs(n.z()) < std::abs(n.x()) && std::abs(n.z()) < std::abs(n.y()))
    a = Eigen::Vector3f::UnitZ();
  u = (a - n * n.dot(a)).normalized();
  v = n.cross(u);
}

namespace {

// Open-addressing hash table from grid cell to a dense cell id (ids in order of first insertion,
// so that everything built on it is deterministic).
class CellTable {
 public:
  explicit CellTable(size_t expected) {
    size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    keys_.assign(cap, kEmpty);
    ids_.assign(cap, -1);
    mask_ = cap - 1;
  }
  /// The id of `key`, inserting it when new.
  int insert(uint64_t key) {
    size_t h = slot(key);
    while (keys_[h] != kEmpty && keys_[h] != key) h = (h + 1) & mask_;
    if (keys_[h] == kEmpty) {
      keys_[h] = key;
      ids_[h] = static_cast<int>(cells_.size());
      cells_.push_back(key);
    }
    return ids_[h];
  }
  /// The id of `key`, or -1.
  int find(uint64_t key) const {
    size_t h = slot(key);
    while (keys_[h] != kEmpty) {
      if (keys_[h] == key) return ids_[h];
      h = (h + 1) & mask_;
    }
    return -1;
  }
  const std::vector<uint64_t>& cells() const { return cells_; }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};  // never a key: coordinates are within 1e9
  size_t slot(uint64_t key) const {
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdULL;
    key ^= key >> 33;
    return static_cast<size_t>(key) & mask_;
  }
  std::vector<uint64_t> keys_;
  std::vector<int> ids_;
  std::vector<uint64_t> cells_;
  size_t mask_ = 0;
};

struct Grid {
  Eigen::Vector3f u, v;
  float inv = 1.0f;
  Grid(const Eigen::Vector3f& n, float tolerance) : inv(1.0f / tolerance) { plane_basis(n, u, v); }
  uint64_t key(const Eigen::Vector3f& p) const {
    return cell_key(cell_of(u.dot(p), inv), cell_of(v.dot(p), inv));
  }
};

}  // namespace

std::vector<std::vector<int>> connected_parts(const Points& points, const std::vector<int>& idx,
                                              const Eigen::Vector3f& n, float tolerance) {
  std::vector<std::vector<int>> parts;
  if (idx.empty()) return parts;
  const Grid grid(n, tolerance);
  CellTable table(idx.size() / 2 + 1);
  std::vector<int> cell_of_point(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) cell_of_point[k] = table.insert(grid.key(points[idx[k]]));
  const std::vector<uint64_t>& cells = table.cells();
  std::vector<int> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0);
  const std::pair<int32_t, int32_t> steps[4] = {{0, 1}, {1, -1}, {1, 0}, {1, 1}};
  for (size_t c = 0; c < cells.size(); ++c) {
    const int32_t cx = key_x(cells[c]), cy = key_y(cells[c]);
    for (const auto& s : steps) {
      const int other = table.find(cell_key(cx + s.first, cy + s.second));
      if (other < 0) continue;
      const int a = find(parent, static_cast<int>(c));
      const int b = find(parent, other);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  // Parts numbered by their first point; points appended in idx order (ascending if idx is).
  std::vector<int> part_of_root(cells.size(), -1);
  for (size_t k = 0; k < idx.size(); ++k) {
    const int r = find(parent, cell_of_point[k]);
    if (part_of_root[r] < 0) {
      part_of_root[r] = static_cast<int>(parts.size());
      parts.emplace_back();
    }
    parts[part_of_root[r]].push_back(idx[k]);
  }
  std::stable_sort(
      parts.begin(), parts.end(),
      [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() > b.size(); });
  return parts;
}

std::vector<size_t> count_in_parts(const Points& points, const std::vector<std::vector<int>>& parts,
                                   const std::vector<int>& others, const Eigen::Vector3f& n,
                                   float tolerance) {
  std::vector<size_t> counts(parts.size(), 0);
  if (others.empty() || parts.empty()) return counts;
  const Grid grid(n, tolerance);
  size_t total = 0;
  for (const auto& p : parts) total += p.size();
  CellTable table(total / 2 + 1);
  std::vector<int> part_of_cell;
  for (size_t k = 0; k < parts.size(); ++k)
    for (int i : parts[k]) {
      const int c = table.insert(grid.key(points[i]));
      if (c == static_cast<int>(part_of_cell.size())) part_of_cell.push_back(static_cast<int>(k));
    }
  for (int i : others) {
    const int c = table.find(grid.key(points[i]));
    if (c >= 0) ++counts[part_of_cell[c]];
  }
  return counts;
}

void describe(const Points& points, Plane& plane) {
  const Moments m = moments(points, plane.inliers);
  plane.centroid = m.mean.cast<float>();
  Eigen::Vector3f u, v;
  plane_basis(plane.normal, u, v);
  // Principal in-plane directions: eigenvectors of the 2x2 projected covariance.
  const Eigen::Vector3d ud = u.cast<double>(), vd = v.cast<double>();
  Eigen::Matrix2d c2;
  c2 << ud.dot(m.cov * ud), ud.dot(m.cov * vd), vd.dot(m.cov * ud), vd.dot(m.cov * vd);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c2);
  Eigen::Vector2d major = es.eigenvectors().col(1);
  if (!major.allFinite() || major.norm() < 0.5) major = Eigen::Vector2d(1, 0);
  Eigen::Vector3f a0 = (major.x() * ud + major.y() * vd).normalized().cast<float>();
  Eigen::Vector3f a1 = plane.normal.cross(a0);
  plane.box.axes.col(0) = a0;
  plane.box.axes.col(1) = a1;
  plane.box.axes.col(2) = plane.normal;
  // Extent: the 0.5 % and 99.5 % quantiles along the two in-plane axes, so that a stray inlier
  // at the edge of a part does not stretch the box; the full range along the normal.
  const Eigen::Matrix3d axes = plane.box.axes.cast<double>();
  const size_t n = plane.inliers.size();
  std::vector<float> coord[2];
  for (auto& c : coord) c.reserve(n);
  double sq = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  for (int i : plane.inliers) {
    const Eigen::Vector3d c = axes.transpose() * (points[i].cast<double>() - m.mean);
    coord[0].push_back(static_cast<float>(c[0]));
    coord[1].push_back(static_cast<float>(c[1]));
    lo[2] = std::min(lo[2], c[2]);
    hi[2] = std::max(hi[2], c[2]);
    const double dist = plane.normal.cast<double>().dot(points[i].cast<double>()) + plane.d;
    sq += dist * dist;
  }
  if (n > 0) {
    const size_t a = static_cast<size_t>(0.005 * static_cast<double>(n - 1));
    const size_t b = n - 1 - a;
    for (int k = 0; k < 2; ++k) {
      auto& c = coord[k];
      std::nth_element(c.begin(), c.begin() + static_cast<long>(a), c.end());
      lo[k] = c[a];
      std::nth_element(c.begin() + static_cast<long>(a), c.begin() + static_cast<long>(b), c.end());
      hi[k] = c[b];
    }
  }
  plane.box.center = (m.mean + axes * (0.5 * (lo + hi))).cast<float>();
  plane.box.half_size = (0.5 * (hi - lo)).cast<float>();
  plane.rms_m = plane.inliers.empty()
                    ? 0.0f
                    : static_cast<float>(std::sqrt(sq / static_cast<double>(plane.inliers.size())));
}

Eigen::Vector3d spread(const Points& points, const std::vector<int>& idx) {
  if (idx.size() < 2) return Eigen::Vector3d::Zero();
  const Moments m = moments(points, idx);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.cov, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

}  // namespace motionslam::plane_detail

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "plane_geometry.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

#include "motionslam/core/stats.h"

namespace motionslam::plane_detail {
namespace {

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  size_t n = 0;
};

// One pass over the points shifted by the first one (so that far-away clouds keep their
// precision), in double.
Moments moments(const Points& points, const std::vector<int>& idx) {
  Moments m;
  m.n = idx.size();
  if (idx.empty()) return m;
  const Eigen::Vector3d o = points[idx.front()].cast<double>();
  double sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (int i : idx) {
    const double x = points[i].x() - o.x(), y = points[i].y() - o.y(), z = points[i].z() - o.z();
    sx += x;
    sy += y;
    sz += z;
    xx += x * x;
    xy += x * y;
    xz += x * z;
    yy += y * y;
    yz += y * z;
    zz += z * z;
  }
  const double inv = 1.0 / static_cast<double>(idx.size());
  const Eigen::Vector3d mean(sx * inv, sy * inv, sz * inv);
  m.cov << xx * inv - mean.x() * mean.x(), xy * inv - mean.x() * mean.y(),
      xz * inv - mean.x() * mean.z(), 0, yy * inv - mean.y() * mean.y(),
      yz * inv - mean.y() * mean.z(), 0, 0, zz * inv - mean.z() * mean.z();
  m.cov(1, 0) = m.cov(0, 1);
  m.cov(2, 0) = m.cov(0, 2);
  m.cov(2, 1) = m.cov(1, 2);
  m.mean = o + mean;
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
  const float c = std::floor(x * inv_cell);
  return static_cast<int32_t>(std::clamp(c, -1.0e9f, 1.0e9f));  // NaN cannot reach here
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

CellTable::CellTable(size_t expected) {
  size_t cap = 16;
  while (cap < 2 * expected) cap <<= 1;
  keys_.assign(cap, kEmpty);
  ids_.assign(cap, -1);
  mask_ = cap - 1;
}

int CellTable::insert(uint64_t key) {
  size_t h = slot(key);
  while (keys_[h] != kEmpty && keys_[h] != key) h = (h + 1) & mask_;
  if (keys_[h] == kEmpty) {
    keys_[h] = key;
    ids_[h] = static_cast<int>(cells_.size());
    cells_.push_back(key);
  }
  return ids_[h];
}

int CellTable::find(uint64_t key) const {
  size_t h = slot(key);
  while (keys_[h] != kEmpty) {
    if (keys_[h] == key) return ids_[h];
    h = (h + 1) & mask_;
  }
  return -1;
}

size_t CellTable::slot(uint64_t key) const {
  key ^= key >> 33;
  key *= 0xff51afd7ed558ccdULL;
  key ^= key >> 33;
  return static_cast<size_t>(key) & mask_;
}

PartGrid::PartGrid(const Points& points, const std::vector<int>& idx, const Eigen::Vector3f& n,
                   float tolerance)
    : table_(idx.size() / 2 + 1), inv_(1.0f / tolerance) {
  plane_basis(n, u_, v_);
  if (idx.empty()) return;
  std::vector<int> cell_of_point(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) cell_of_point[k] = table_.insert(key(points[idx[k]]));
  const std::vector<uint64_t>& cells = table_.cells();
  std::vector<int> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0);
  const std::pair<int32_t, int32_t> steps[4] = {{0, 1}, {1, -1}, {1, 0}, {1, 1}};
  for (size_t c = 0; c < cells.size(); ++c) {
    const int32_t cx = key_x(cells[c]), cy = key_y(cells[c]);
    for (const auto& s : steps) {
      const int other = table_.find(cell_key(cx + s.first, cy + s.second));
      if (other < 0) continue;
      const int a = find(parent, static_cast<int>(c));
      const int b = find(parent, other);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  // Parts numbered by their first point; points appended in idx order (ascending if idx is).
  std::vector<int> part_of_root(cells.size(), -1);
  part_of_cell_.assign(cells.size(), -1);
  for (size_t k = 0; k < idx.size(); ++k) {
    const int r = find(parent, cell_of_point[k]);
    if (part_of_root[r] < 0) {
      part_of_root[r] = static_cast<int>(parts_.size());
      parts_.emplace_back();
    }
    parts_[part_of_root[r]].push_back(idx[k]);
    part_of_cell_[cell_of_point[k]] = part_of_root[r];
  }
  // Largest first, ties by first point; part_of_cell_ follows the new order.
  std::vector<int> order(parts_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return parts_[a].size() > parts_[b].size(); });
  std::vector<int> rank(parts_.size());
  std::vector<std::vector<int>> sorted(parts_.size());
  for (size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = static_cast<int>(r);
    sorted[r] = std::move(parts_[order[r]]);
  }
  parts_ = std::move(sorted);
  for (int& p : part_of_cell_) p = rank[p];
}

uint64_t PartGrid::key(const Eigen::Vector3f& p) const {
  return cell_key(cell_of(u_.dot(p), inv_), cell_of(v_.dot(p), inv_));
}

std::vector<size_t> PartGrid::count(const Points& points, const std::vector<int>& others) const {
  // A cell counts for a part when it or one of its 8 neighbours holds the part's points: the area
  // the part connects, also where it is sparse.
  std::vector<size_t> counts(parts_.size(), 0);
  for (int i : others) {
    const Eigen::Vector3f& p = points[i];
    const int32_t cx = cell_of(u_.dot(p), inv_), cy = cell_of(v_.dot(p), inv_);
    int c = table_.find(cell_key(cx, cy));
    for (int dx = -1; dx <= 1 && c < 0; ++dx)
      for (int dy = -1; dy <= 1 && c < 0; ++dy) c = table_.find(cell_key(cx + dx, cy + dy));
    if (c >= 0) ++counts[part_of_cell_[c]];
  }
  return counts;
}

std::vector<std::vector<int>> connected_parts(const Points& points, const std::vector<int>& idx,
                                              const Eigen::Vector3f& n, float tolerance) {
  return PartGrid(points, idx, n, tolerance).parts();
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
      lo[k] = select_rank(c, a);
      hi[k] = select_rank(c, b);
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

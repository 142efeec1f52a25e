// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The fit/remove loop: RANSAC proposes a plane on a random subset of the remaining points, least
// squares refines it on all of them, its inliers split into connected parts, the large parts
// become planes and every inlier leaves the remaining set. Then touching near-duplicates merge,
// up is resolved and the planes are oriented and labelled.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <memory>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "motionslam/core/stats.h"
#include "motionslam/plane/plane_segmenter.h"
#include "pcl_ransac.h"
#include "plane_geometry.h"

namespace motionslam {
using plane_detail::Points;

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr float kBand = 4.0f;  // refinement looks at points within 4 thresholds of the proposal
constexpr int kMaxEmptyRounds = 2;  // rounds in a row without a plane end the search
// A plane part stands out of the band of the same width around it: at least 1.5x its points (a
// slab through scattered points has about 1x, a plane with noise sigma = threshold 2.5x, 1.5
// thresholds 1.6x) and 6 Poisson standard deviations more (the RANSAC winner is the densest slab
// it met, which biases a slab's count up by a few).
constexpr double kContrast = 1.5;
constexpr double kSignificance = 6.0;
const float kPartCos = static_cast<float>(std::cos(2.0 * kDegToRad));  // a part lies in it

std::vector<int> minus(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  out.reserve(a.size() - std::min(a.size(), b.size()));
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

std::vector<int> merged(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  out.reserve(a.size() + b.size());
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

// About `k` distinct indices of `from` (k draws with replacement, duplicates dropped), sorted.
std::vector<int> subsample(const std::vector<int>& from, size_t k, Rng& rng) {
  if (k == 0 || from.size() <= k) return from;
  std::vector<size_t> at(k);
  for (auto& a : at) a = static_cast<size_t>(rng.uniform_int(from.size()));
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  std::vector<int> out(at.size());
  for (size_t i = 0; i < at.size(); ++i) out[i] = from[at[i]];
  return out;
}

// Least squares on the inliers of (n, d); the inlier set follows the refined plane.
bool refine(const Points& pts, const std::vector<int>& candidates, float thr, Eigen::Vector3f& n,
            float& d, std::vector<int>& inliers) {
  inliers = plane_detail::points_within(pts, candidates, n, d, thr);
  Eigen::Vector3f n2;
  float d2;
  if (!plane_detail::fit_plane(pts, inliers, n2, d2)) return false;
  n = n2;
  d = d2;
  inliers = plane_detail::points_within(pts, candidates, n, d, thr);
  return true;
}

// A thin part: a strip where this plane cuts through another one, with a few scattered points of
// the slab attached. The interquartile range of its minor in-plane coordinate ignores those.
bool is_strip(const Points& pts, const Plane& p, float min_width) {
  std::vector<float> minor;
  minor.reserve(p.inliers.size());
  const Eigen::Vector3f axis = p.box.axes.col(1);
  for (int i : p.inliers) minor.push_back(axis.dot(pts[i]));
  if (minor.size() < 4) return true;
  const size_t q1 = minor.size() / 4, q3 = minor.size() - 1 - q1;
  const float lo = select_rank(minor, q1);
  return select_rank(minor, q3) - lo < min_width;
}

Plane make_plane(const Points& pts, std::vector<int> inliers, const Eigen::Vector3f& n_guess,
                 float d_guess) {
  Plane p;
  p.inliers = std::move(inliers);
  if (!plane_detail::fit_plane(pts, p.inliers, p.normal, p.d)) {
    p.normal = n_guess;
    p.d = d_guess;
  }
  plane_detail::describe(pts, p);
  return p;
}

class Segmentation {
 public:
  Segmentation(const PlaneOptions& o, const Points& pts) : o_(o), pts_(pts) {}

  PlaneSegmentation run() {
    PlaneSegmentation out;
    std::vector<int> remaining;
    remaining.reserve(pts_.size());
    for (size_t i = 0; i < pts_.size(); ++i) {
      if (pts_[i].allFinite())
        remaining.push_back(static_cast<int>(i));
      else
        out.invalid.push_back(static_cast<int>(i));
    }
    valid_ = remaining;
    if (o_.up.norm() > 0) up_ = o_.up.normalized();
    std::vector<int> leftovers;  // inliers of parts too small to be planes
    extract(remaining, leftovers);
    merge_duplicates();
    std::sort(planes_.begin(), planes_.end(), [](const Plane& a, const Plane& b) {
      return a.inliers.size() != b.inliers.size() ? a.inliers.size() > b.inliers.size()
                                                  : a.inliers.front() < b.inliers.front();
    });
    out.non_planar = merged(remaining, leftovers);
    if (up_.norm() > 0) {
      out.up = up_;
    } else {
      out.up = estimate_up();
      out.up_estimated = out.up.norm() > 0;
    }
    label(out);
    out.planes = std::move(planes_);
    return out;
  }

 private:
  void extract(std::vector<int>& remaining, std::vector<int>& leftovers) {
    const float thr = static_cast<float>(o_.distance_threshold_m);
    const size_t min_inliers = static_cast<size_t>(std::max(o_.min_inliers, 3));
    const int max_rounds = 2 * o_.max_planes + 5;
    int empty_rounds = 0;  // consecutive rounds without a plane
    for (int round = 0; round < max_rounds && static_cast<int>(planes_.size()) < o_.max_planes;
         ++round) {
      if (remaining.size() < min_inliers || empty_rounds >= kMaxEmptyRounds) break;
      Rng rng = Rng::for_stream(o_.seed, static_cast<uint64_t>(round));
      const std::vector<int> scored =
          subsample(remaining, static_cast<size_t>(o_.scoring_points), rng);
      // A point, a line or nothing but duplicates: no plane can be fitted (and PCL would spend
      // its sample checks on degenerate triples).
      const Eigen::Vector3d ev = plane_detail::spread(pts_, scored);
      if (!(ev[2] > 0) || ev[1] <= 1e-10 * ev[2]) break;
      // After a round without a plane the rest is mostly scattered points, where drawing samples
      // near each other costs many radius searches: draw them anywhere then.
      plane_detail::RansacPlane best =
          propose(scored, empty_rounds > 0 ? 0.0 : o_.sample_radius_m, rng);
      std::vector<int> inliers;
      Eigen::Vector3f n = best.normal;
      float d = best.d;
      if (!best.found && o_.sample_radius_m > 0 && empty_rounds == 0) {
        // No sample triple within the radius (a sparse cloud): hypotheses from anywhere instead.
        best = propose(scored, 0.0, rng);
        n = best.normal;
        d = best.d;
      }
      if (!best.found) break;
      // Everything below works on the band of remaining points near the proposed plane.
      const std::vector<int> band = plane_detail::points_within(pts_, remaining, n, d, kBand * thr);
      if (!refine(pts_, band, thr, n, d, inliers) || inliers.size() < min_inliers) break;
      // The largest connected part decides the plane: refit on it alone (strips where this plane
      // cuts through others no longer pull it) until the fit moves less than a tenth of the
      // threshold anywhere on the part.
      const float tol = static_cast<float>(o_.cluster_tolerance_m);
      auto grid = std::make_unique<plane_detail::PartGrid>(pts_, inliers, n, tol);
      for (int settle = 0; settle < 3 && grid->parts().front().size() >= min_inliers; ++settle) {
        plane_detail::PlaneFit f;
        if (!plane_detail::fit_plane(pts_, grid->parts().front(), f)) break;
        if (f.normal.dot(n) < 0) {
          f.normal = -f.normal;
          f.d = -f.d;
        }
        const float moved =
            std::abs((f.normal - n).dot(f.mean) + (f.d - d)) + (f.normal - n).norm() * f.radius;
        n = f.normal;
        d = f.d;
        if (moved < 0.1f * thr) break;
        inliers = plane_detail::points_within(pts_, band, n, d, thr);
        grid = std::make_unique<plane_detail::PartGrid>(pts_, inliers, n, tol);
      }
      const auto& parts = grid->parts();
      // Large parts that lie in this plane become planes and leave. A part whose own fit tilts
      // away is a strip of another plane that this one cuts through: it stays for that one. A
      // plane without any large part (a slab through scattered points) takes all its inliers
      // away, so that every round makes progress.
      // A part must stand out of its surroundings: a slab through a uniform cloud has as many
      // points just outside the threshold as inside.
      std::vector<int> shell;
      for (int i : band) {
        const float dist = std::abs(n.dot(pts_[i]) + d);
        if (dist > thr && dist <= 2 * thr) shell.push_back(i);
      }
      const std::vector<size_t> around = grid->count(pts_, shell);
      std::vector<int> taken;
      for (size_t k = 0; k < parts.size(); ++k) {
        const auto& part = parts[k];
        if (part.size() < min_inliers || static_cast<int>(planes_.size()) >= o_.max_planes) break;
        const double inside = static_cast<double>(part.size());
        const double outside = static_cast<double>(around[k]);
        if (inside < kContrast * outside ||
            inside - outside < kSignificance * std::sqrt(outside + 1))
          continue;
        Plane p = make_plane(pts_, part, n, d);
        if (!taken.empty() && (std::abs(p.normal.dot(n)) < kPartCos || is_strip(pts_, p, 2 * thr)))
          continue;
        taken = merged(taken, p.inliers);
        planes_.push_back(std::move(p));
      }
      empty_rounds = taken.empty() ? empty_rounds + 1 : 0;
      if (taken.empty()) {
        leftovers = merged(leftovers, inliers);
        taken = inliers;
      }
      remaining = minus(remaining, taken);
    }
  }

  plane_detail::RansacPlane propose(const std::vector<int>& scored, double radius, Rng& rng) {
    plane_detail::RansacParams p;
    p.threshold_m = o_.distance_threshold_m;
    p.max_iterations = o_.max_iterations;
    p.probability = o_.probability;
    p.sample_radius_m = radius;
    p.eps_angle_rad = o_.angle_tolerance_deg * kDegToRad;
    p.axis = up_;
    if (o_.model == PlaneModel::Axis && up_.norm() > 0) {
      p.model = plane_detail::RansacModel::Horizontal;
      p.seed = static_cast<uint32_t>(rng.next_u64());
      const auto h = plane_detail::ransac_plane(pts_, scored, p);
      p.model = plane_detail::RansacModel::Vertical;
      p.seed = static_cast<uint32_t>(rng.next_u64());
      const auto v = plane_detail::ransac_plane(pts_, scored, p);
      if (!v.found || (h.found && h.inliers >= v.inliers)) return h;
      return v;
    }
    p.model = plane_detail::RansacModel::Plane;
    p.seed = static_cast<uint32_t>(rng.next_u64());
    return plane_detail::ransac_plane(pts_, scored, p);
  }

  // Planes with nearly the same coefficients whose inliers touch are one plane extracted twice
  // (or in layers, when the noise is as large as the threshold): offsets within MergeDistance or
  // within twice their combined rms thickness.
  void merge_duplicates() {
    const float cos_max = static_cast<float>(std::cos(o_.merge_angle_deg * kDegToRad));
    const float tol = static_cast<float>(o_.cluster_tolerance_m);
    bool changed = true;
    while (changed) {
      changed = false;
      for (size_t i = 0; i < planes_.size() && !changed; ++i) {
        for (size_t j = i + 1; j < planes_.size() && !changed; ++j) {
          const Plane& a = planes_[i];
          const Plane& b = planes_[j];
          if (std::abs(a.normal.dot(b.normal)) < cos_max) continue;
          const float near =
              std::max(static_cast<float>(o_.merge_distance_m), 2 * (a.rms_m + b.rms_m));
          if (std::abs(a.distance(b.centroid)) > near || std::abs(b.distance(a.centroid)) > near)
            continue;
          std::vector<int> both = merged(a.inliers, b.inliers);
          if (plane_detail::connected_parts(pts_, both, a.normal, tol).size() != 1) continue;
          Plane m = make_plane(pts_, std::move(both), a.normal, a.d);
          planes_[i] = std::move(m);
          planes_.erase(planes_.begin() + static_cast<long>(j));
          changed = true;
        }
      }
    }
  }

  // Up from the planes: the normal direction with the most inliers (parallel planes count
  // together), among the directions within Planes.UpHintToleranceDeg of the hint when there is
  // one. Signed along the hint, else so that most points lie above the largest plane of that
  // direction (the floor). Without a plane: the hint (zero without one).
  Eigen::Vector3f estimate_up() const {
    const bool hinted = o_.up_hint.norm() > 0;
    const Eigen::Vector3f hint = hinted ? Eigen::Vector3f(o_.up_hint.normalized()) : o_.up_hint;
    const float cos_tol = static_cast<float>(std::cos(o_.angle_tolerance_deg * kDegToRad));
    const float cos_hint = static_cast<float>(std::cos(o_.up_hint_tolerance_deg * kDegToRad));
    size_t best_support = 0;
    int best = -1;
    for (size_t i = 0; i < planes_.size(); ++i) {
      if (hinted && std::abs(planes_[i].normal.dot(hint)) < cos_hint) continue;
      size_t support = 0;
      for (const Plane& q : planes_)
        if (std::abs(q.normal.dot(planes_[i].normal)) >= cos_tol) support += q.inliers.size();
      if (support > best_support) {
        best_support = support;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) return hint;
    const Plane& p = planes_[best];
    if (hinted) return p.normal.dot(hint) < 0 ? Eigen::Vector3f(-p.normal) : p.normal;
    size_t above = 0, below = 0;
    const float thr = static_cast<float>(o_.distance_threshold_m);
    for (int i : valid_) {
      const float s = p.distance(pts_[i]);
      if (s > thr) ++above;
      if (s < -thr) ++below;
    }
    return below > above ? Eigen::Vector3f(-p.normal) : p.normal;
  }

  void label(PlaneSegmentation& out) {
    out.ground = -1;
    out.ground_height_m = std::numeric_limits<float>::quiet_NaN();
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : valid_) c += pts_[i].cast<double>();
    const Eigen::Vector3f center = valid_.empty()
                                       ? Eigen::Vector3f(0, 0, 0)
                                       : Eigen::Vector3f((c / double(valid_.size())).cast<float>());
    const bool has_up = out.up.norm() > 0;
    const float cos_tol = static_cast<float>(std::cos(o_.angle_tolerance_deg * kDegToRad));
    const float sin_tol = static_cast<float>(std::sin(o_.angle_tolerance_deg * kDegToRad));
    size_t largest_horizontal = 0;
    for (Plane& p : planes_) {
      const float along = has_up ? p.normal.dot(out.up) : 0.0f;
      if (has_up && std::abs(along) >= cos_tol) {
        p.label = PlaneLabel::Horizontal;
        if (along < 0) flip(p);
        largest_horizontal = std::max(largest_horizontal, p.inliers.size());
        continue;
      }
      p.label = has_up && std::abs(along) <= sin_tol ? PlaneLabel::Wall : PlaneLabel::Unlabelled;
      if (p.distance(center) < 0) flip(p);
    }
    if (largest_horizontal == 0) return;
    // Ground: the lowest horizontal plane that is large, with every horizontal plane at its
    // height (a floor split by furniture is several parts).
    float ground_h = std::numeric_limits<float>::infinity();
    for (const Plane& p : planes_)
      if (p.label == PlaneLabel::Horizontal &&
          static_cast<double>(p.inliers.size()) >=
              o_.ground_min_fraction * static_cast<double>(largest_horizontal))
        ground_h = std::min(ground_h, -p.d);
    const float same = static_cast<float>(std::max(o_.merge_distance_m, o_.distance_threshold_m));
    for (size_t k = 0; k < planes_.size(); ++k) {
      Plane& p = planes_[k];
      if (p.label != PlaneLabel::Horizontal || std::abs(-p.d - ground_h) > same) continue;
      p.label = PlaneLabel::Ground;
      if (out.ground < 0) out.ground = static_cast<int>(k);  // planes are largest first
    }
    out.ground_height_m = -planes_[out.ground].d;
  }

  static void flip(Plane& p) {
    p.normal = -p.normal;
    p.d = -p.d;
    p.box.axes.col(1) = -p.box.axes.col(1);  // keeps the box right-handed
    p.box.axes.col(2) = p.normal;
  }

  const PlaneOptions& o_;
  const Points& pts_;
  std::vector<int> valid_;
  Eigen::Vector3f up_ = Eigen::Vector3f::Zero();
  std::vector<Plane> planes_;
};

}  // namespace

std::vector<int> PlaneSegmentation::point_plane(size_t n) const {
  std::vector<int> out(n, -1);
  for (size_t k = 0; k < planes.size(); ++k)
    for (int i : planes[k].inliers)
      if (i >= 0 && static_cast<size_t>(i) < n) out[i] = static_cast<int>(k);
  return out;
}

PlaneSegmenter::PlaneSegmenter(const PlaneOptions& options) : options_(options) {
  options_.validate();
  plane_detail::quiet_pcl();
}

PlaneSegmentation PlaneSegmenter::segment(const std::vector<Eigen::Vector3f>& points) const {
  if (points.size() > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw Error(
        cat("plane segmentation: ", points.size(), " points are more than int indices name"));
  return Segmentation(options_, points).run();
}

}  // namespace motionslam

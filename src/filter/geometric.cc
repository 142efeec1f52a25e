// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The geometric tests (rigid flow, epipolar) and the object vote.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "filter_detail.h"
#include "motionslam/core/random.h"
#include "motionslam/core/stats.h"

namespace motionslam::filter_detail {
namespace {

// Undistorted pixel of a distorted one (identity without distortion).
std::vector<cv::Point2f> undistort(const std::vector<cv::Point2f>& p, const PinholeRgbd& cam) {
  if (!cam.has_distortion() || p.empty()) return p;
  std::vector<cv::Point2f> out;
  cv::undistortPoints(p, out, cam.K(), cam.dist_coeffs(), cv::noArray(), cam.K());
  return out;
}

double depth_sigma(double z, double scale) {
  return scale * (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4));
}

// The camera motion (this camera -> the previous one) that best maps the points X onto where
// the flow puts them in the previous image (px), by robust Gauss-Newton from T0 (Huber 2 px for
// four iterations, then 1 px with residuals over 4 px cut); only the points `use` marks.
SE3 fit_rigid_motion(SE3 T, const std::vector<Vec3>& X, const std::vector<cv::Point2f>& prev_px,
                     const std::vector<uint8_t>& use, const PinholeRgbd& cam) {
  double huber = 2.0;
  for (int it = 0; it < 8; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    int used = 0;
    for (size_t k = 0; k < X.size(); ++k) {
      if (!use[k]) continue;
      const Vec3 P = T * X[k];
      if (P.z() <= 1e-3) continue;
      const double iz = 1.0 / P.z();
      const Eigen::Vector2d e(cam.fx * P.x() * iz + cam.cx - prev_px[k].x,
                              cam.fy * P.y() * iz + cam.cy - prev_px[k].y);
      const double r = e.norm();
      if (it >= 4 && r > 4 * huber) continue;
      const double w = r <= huber ? 1.0 : huber / r;
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << cam.fx * iz, 0, -cam.fx * P.x() * iz * iz, 0, cam.fy * iz, -cam.fy * P.y() * iz * iz;
      Eigen::Matrix<double, 3, 6> Jx;  // d(exp(xi) P)/d xi, xi = (rho, phi)
      Jx.leftCols<3>().setIdentity();
      Jx.rightCols<3>() << 0, P.z(), -P.y(), -P.z(), 0, P.x(), P.y(), -P.x(), 0;
      const Eigen::Matrix<double, 2, 6> J = Jp * Jx;
      H += w * J.transpose() * J;
      b += w * J.transpose() * e;
      ++used;
    }
    if (used < 6) break;
    const Eigen::Matrix<double, 6, 1> dx = H.ldlt().solve(-b);
    if (!dx.allFinite()) break;
    T = SE3::exp(dx) * T;
    if (dx.norm() < 1e-8) break;
    if (it == 3) huber = 1.0;
  }
  return T;
}

}  // namespace

GeometricResult RigidFlowTest::run(const FilterInput& in) const {
  const size_t n = in.keypoints->size();
  GeometricResult g;
  g.moves.assign(n, -1);
  g.score.assign(n, 0.f);
  const cv::Mat& flow = in.seen->flow;
  if (flow.empty()) return g;
  const PinholeRgbd& cam = *in.camera;
  // Correspondences: X in this camera (from depth), m = where the flow puts it in the previous
  // image (undistorted).
  std::vector<int> idx;
  std::vector<cv::Point2f> prev_px;
  for (size_t i = 0; i < n; ++i) {
    const float z = (*in.depth)[i];
    if (!(z > 0)) continue;
    const cv::Point p = pixel_of((*in.keypoints)[i], flow.size());
    const cv::Vec2f f = flow.at<cv::Vec2f>(p);
    if (!std::isfinite(f[0]) || !std::isfinite(f[1])) continue;
    idx.push_back(static_cast<int>(i));
    prev_px.emplace_back((*in.keypoints)[i].pt.x + f[0], (*in.keypoints)[i].pt.y + f[1]);
  }
  if (idx.size() < 6) return g;
  prev_px = undistort(prev_px, cam);
  std::vector<Vec3> X(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const cv::Point2f& u = (*in.undistorted)[idx[k]];
    X[k] = cam.unproject(u.x, u.y, (*in.depth)[idx[k]]);
  }
  // Keypoints in dynamic boxes do not vote for the camera motion.
  std::vector<uint8_t> use(idx.size(), 1);
  for (const auto& d : in.seen->detections) {
    if (!d.dynamic) continue;
    for (size_t k = 0; k < idx.size(); ++k)
      if (d.box.contains((*in.keypoints)[idx[k]].pt)) use[k] = 0;
  }
  // Each keypoint's residual (px) and threshold under T (this camera -> the previous one).
  auto residuals = [&](const SE3& T, std::vector<double>& r, std::vector<double>& th) {
    r.assign(idx.size(), -1);
    th.assign(idx.size(), 0);
    for (size_t k = 0; k < idx.size(); ++k) {
      const Vec3 P = T * X[k];
      if (P.z() <= 1e-3) continue;
      const Eigen::Vector2d q = cam.project(P);
      r[k] = std::hypot(q.x() - prev_px[k].x, q.y() - prev_px[k].y);
      // The flow error a depth error of one sigma makes, along the keypoint's ray.
      const double z = (*in.depth)[idx[k]];
      const Vec3 X2 = X[k] * ((z + depth_sigma(z, o_.rigid_depth_noise)) / z);
      const Eigen::Vector2d q2 = cam.project(T * X2);
      const double sigma_px = (q2 - q).norm();
      // The static point's predicted image motion (this frame -> the previous one).
      const cv::Point2f& u = (*in.undistorted)[idx[k]];
      const double moved_px = std::hypot(q.x() - u.x, q.y() - u.y);
      th[k] =
          o_.rigid_threshold_px + o_.rigid_depth_sigmas * sigma_px + o_.rigid_relative * moved_px;
    }
  };
  // Median of residual / threshold over the keypoints that vote: the static majority fits a
  // right motion well within its thresholds.
  auto median_ratio = [&](const std::vector<double>& r, const std::vector<double>& th) {
    std::vector<double> q;
    for (size_t k = 0; k < r.size(); ++k)
      if (use[k] && r[k] >= 0) q.push_back(r[k] / std::max(th[k], 1e-9));
    if (q.empty()) return std::numeric_limits<double>::infinity();
    return median_upper(q);
  };
  // T maps this camera to the previous one: the constant-velocity prediction. A hand-held camera
  // accelerates, and where the prediction is off the whole static scene misfits it (on real
  // 7-Scenes frames a quarter of the keypoints, and tracking was lost on a fifth of the frames).
  // So the motion is fitted to the flow itself (robust Gauss-Newton from the prediction) when
  // asked (Filters.FlowRigid.Refine), without a prediction, or when the majority misfits the
  // prediction (median residual over half its threshold); the fit is kept when the majority
  // fits it better.
  SE3 T = in.has_motion ? in.T_cur_prev.inverse() : SE3();
  std::vector<double> r, th;
  residuals(T, r, th);
  if (o_.rigid_refine || !in.has_motion || median_ratio(r, th) > 0.5) {
    const SE3 fit = fit_rigid_motion(T, X, prev_px, use, cam);
    std::vector<double> r2, th2;
    residuals(fit, r2, th2);
    if (!in.has_motion || median_ratio(r2, th2) < median_ratio(r, th)) r.swap(r2), th.swap(th2);
  }
  for (size_t k = 0; k < idx.size(); ++k) {
    if (r[k] < 0) continue;
    g.moves[idx[k]] = r[k] > th[k] ? 1 : 0;
    g.score[idx[k]] = static_cast<float>(r[k] / std::max(th[k], 1e-9));
  }
  return g;
}

namespace {
// Distance (px) of b to the epipolar line F a.
double epipolar_distance(const cv::Matx33d& F, const cv::Point2f& a, const cv::Point2f& b) {
  const cv::Vec3d l = F * cv::Vec3d(a.x, a.y, 1.0);
  const double norm = std::hypot(l[0], l[1]);
  return norm < 1e-12 ? std::numeric_limits<double>::infinity()
                      : std::abs(l[0] * b.x + l[1] * b.y + l[2]) / norm;
}

// RANSAC over OpenCV's 7-point solver, with samples drawn from `rng` (OpenCV's FM_RANSAC draws
// from a fixed seed of its own). A point is an inlier when it lies within `threshold_px` of its
// epipolar line both ways. Returns an empty Mat when no model has 8 or more inliers.
cv::Mat fundamental_ransac(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b,
                           double threshold_px, double confidence, Rng& rng) {
  constexpr int kMaxDraws = 1000, kSample = 7;
  const int n = static_cast<int>(a.size());
  cv::Matx33d best;
  int best_inliers = 0;
  std::vector<int> s;
  std::vector<cv::Point2f> sa(kSample), sb(kSample);
  for (int draw = 0, draws = kMaxDraws; draw < draws; ++draw) {
    draw_distinct(rng, n, kSample, s);
    for (int k = 0; k < kSample; ++k) sa[k] = a[s[k]], sb[k] = b[s[k]];
    cv::Mat F;
    try {
      F = cv::findFundamentalMat(sa, sb, cv::FM_7POINT);
    } catch (const cv::Exception&) {
      continue;
    }
    for (int m = 0; m + 3 <= F.rows; m += 3) {  // up to three solutions, stacked
      const cv::Matx33d Fm(F.rowRange(m, m + 3));
      const cv::Matx33d Ft = Fm.t();
      int inliers = 0;
      for (int k = 0; k < n; ++k)
        inliers += epipolar_distance(Fm, a[k], b[k]) <= threshold_px &&
                   epipolar_distance(Ft, b[k], a[k]) <= threshold_px;
      if (inliers > best_inliers) {
        best_inliers = inliers, best = Fm;
        draws = std::min(draws, ransac_draws(confidence, double(inliers) / n, kSample, kMaxDraws));
      }
    }
  }
  return best_inliers >= 8 ? cv::Mat(best) : cv::Mat();
}
}  // namespace

GeometricResult EpipolarTest::run(const FilterInput& in) {
  const size_t n = in.keypoints->size();
  GeometricResult g;
  g.moves.assign(n, -1);
  g.score.assign(n, 0.f);
  std::vector<cv::Mat> pyr;
  const cv::Size win(o_.lk_window, o_.lk_window);
  // Two levels more than LkLevels are built: without a motion prediction (the first frames,
  // after a loss) the tracks start at the keypoint itself and need the wider search.
  const int built = o_.lk_levels + 2;
  cv::buildOpticalFlowPyramid(in.gray, pyr, win, built, false);
  // The previous frame's pyramid, built last time (rebuilt if the caller skipped a frame).
  if (!in.prev_gray.empty() && (prev_pyramid_.empty() || prev_gray_ref_.data != in.prev_gray.data))
    cv::buildOpticalFlowPyramid(in.prev_gray, prev_pyramid_, win, built, false);
  const bool have_prev = !in.prev_gray.empty();
  std::vector<cv::Mat> prev = std::move(prev_pyramid_);
  prev_pyramid_ = std::move(pyr);
  prev_gray_ref_ = in.gray;
  if (!have_prev || n < 8) return g;

  std::vector<cv::Point2f> cur(n), back(n);
  for (size_t i = 0; i < n; ++i) cur[i] = (*in.keypoints)[i].pt;
  // Start each track where a static point would be under the motion model's prediction (its
  // depth, else its bearing): static points, most of them, then converge in a step or two.
  int flags = 0;
  if (in.has_motion && in.camera && in.undistorted && in.depth) {
    const PinholeRgbd& cam = *in.camera;
    const SE3 T_prev_cur = in.T_cur_prev.inverse();
    for (size_t i = 0; i < n; ++i) {
      const cv::Point2f& u = (*in.undistorted)[i];
      const float z = (*in.depth)[i];
      const Vec3 X = cam.unproject(u.x, u.y, z > 0 ? z : 1.0);
      const Vec3 P = z > 0 ? Vec3(T_prev_cur * X) : Vec3(T_prev_cur.rotation() * X);
      back[i] = cur[i];
      if (P.z() <= 1e-3) continue;
      const Eigen::Vector2d q = cam.project(P);
      back[i] += cv::Point2f(static_cast<float>(q.x() - u.x), static_cast<float>(q.y() - u.y));
    }
    flags = cv::OPTFLOW_USE_INITIAL_FLOW;
  }
  std::vector<uint8_t> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(
      prev_pyramid_, prev, cur, back, status, err, win, flags ? o_.lk_levels : built,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, o_.lk_iterations, 0.05),
      flags);
  std::vector<int> idx;
  std::vector<cv::Point2f> a, b;  // previous, current (undistorted)
  for (size_t i = 0; i < n; ++i) {
    if (!status[i]) continue;
    if (back[i].x < 0 || back[i].y < 0 || back[i].x > in.gray.cols - 1 ||
        back[i].y > in.gray.rows - 1)
      continue;
    idx.push_back(static_cast<int>(i));
    a.push_back(back[i]);
    b.push_back((*in.undistorted)[i]);
  }
  if (idx.size() < 8) return g;
  a = undistort(a, *in.camera);
  Rng rng = Rng::for_stream(o_.seed, calls_++);
  const cv::Mat F = fundamental_ransac(a, b, o_.epi_ransac_px, 0.99, rng);
  if (F.empty()) return g;
  for (size_t k = 0; k < idx.size(); ++k) {
    // Distance of the current point to the epipolar line of its previous position:
    // |m'^T F m| / |(F m)_{1,2}|.
    const double d = epipolar_distance(cv::Matx33d(F), a[k], b[k]);
    if (!std::isfinite(d)) continue;
    g.moves[idx[k]] = d > o_.epi_threshold_px ? 1 : 0;
    g.score[idx[k]] = static_cast<float>(d / std::max(o_.epi_threshold_px, 1e-9));
  }
  return g;
}

void object_vote(const FilterInput& in, const GeometricResult& g, const FilterOptions& o,
                 FilterVerdicts& out) {
  if (o.vote_fraction >= 1.0) return;
  const size_t n = in.keypoints->size();
  const PerceptionResult& seen = *in.seen;
  // Regions: each dynamic box (its reduced part when segmented), then each segment.
  std::vector<std::vector<int>> regions;
  std::vector<int> box_of;
  if (!seen.detections.empty()) {
    const std::vector<uint8_t> hits = seen.segmentation.empty()
                                          ? std::vector<uint8_t>(n, 1)
                                          : reduced_box_hits(in, o.bbox_threshold_px, &box_of);
    for (size_t d = 0; d < seen.detections.size(); ++d) {
      if (!seen.detections[d].dynamic) continue;
      std::vector<int> r;
      for (size_t i = 0; i < n; ++i) {
        const bool in_box = seen.detections[d].box.contains((*in.keypoints)[i].pt);
        if (in_box && hits[i] && (box_of.empty() || box_of[i] == static_cast<int>(d)))
          r.push_back(static_cast<int>(i));
      }
      regions.push_back(std::move(r));
    }
  }
  if (!seen.segmentation.empty()) {
    // Connected foreground segments, split by class: a person touching (or in front of) a
    // chair in the image is two regions, so the person's motion never votes the chair dynamic.
    cv::Mat fg = seen.segmentation != 0, labels;
    const int count = cv::connectedComponents(fg, labels, 8, CV_32S);
    std::map<std::pair<int, int>, std::vector<int>> seg;  // (component, class) -> keypoints
    for (size_t i = 0; i < n; ++i) {
      const cv::Point p = pixel_of((*in.keypoints)[i], labels.size());
      const int l = labels.at<int>(p);
      if (l > 0 && l < count)
        seg[{l, seen.segmentation.at<uint8_t>(p)}].push_back(static_cast<int>(i));
    }
    for (auto& [key, r] : seg) regions.push_back(std::move(r));
  }
  for (const auto& r : regions) {
    int moving = 0, known = 0;
    for (int i : r) {
      if (g.moves[i] < 0) continue;
      ++known;
      moving += g.moves[i];
    }
    // A member the test saw move keeps its own score; the others are marked on the region's
    // word alone, at the threshold (the weakest verdict).
    if (moving >= o.vote_min_points && moving >= o.vote_fraction * known)
      for (int i : r) out.mark(i, FilterId::ObjectVote, g.moves[i] == 1 ? g.score[i] : 1.f);
  }
}

}  // namespace motionslam::filter_detail

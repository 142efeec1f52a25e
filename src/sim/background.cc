// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The real background of a composite: frames and poses from a TUM-layout sequence, the scenario's
// world frame from those poses (up from the normals of horizontal surfaces, the floor from the
// lowest of them), and the per-pixel z-test that puts rendered objects into the real frame.
#include "motionslam/sim/background.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/io/tum_sequence.h"
#include "motionslam/sim/sequence_writer.h"

namespace motionslam::sim {
namespace fs = std::filesystem;

namespace {

constexpr double kDefaultCameraHeight = 1.4;  // m, when no floor is seen
constexpr double kGtMaxDiff = 0.02;           // s, image to ground-truth stamp

std::string stamp_of(double t) {
  const long long us = std::llround(t * 1e6);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%lld.%06lld", us / 1000000, us % 1000000);
  return buf;
}

// The ground-truth pose nearest to t (within kGtMaxDiff), or throws naming groundtruth.txt.
SE3 pose_at(const Trajectory& gt, double t, const std::string& gt_file) {
  const auto it = std::lower_bound(gt.stamps.begin(), gt.stamps.end(), t);
  size_t best = gt.size();
  double best_d = kGtMaxDiff;
  for (auto j : {it - gt.stamps.begin() - 1, it - gt.stamps.begin()}) {
    if (j < 0 || static_cast<size_t>(j) >= gt.size()) continue;
    const double d = std::abs(gt.stamps[static_cast<size_t>(j)] - t);
    if (d <= best_d) best_d = d, best = static_cast<size_t>(j);
  }
  if (best == gt.size())
    throw Error::at(gt_file, 0,
                    cat("no ground-truth pose within ", kGtMaxDiff, " s of the frame at t = ",
                        stamp_of(t), " (key background.sequence)"));
  return gt.poses[best];
}

// Points of one depth image on a 4-pixel grid with the normal of the surface there (camera
// frame), where the neighbours 3 pixels right and down have depth and no jump.
struct SurfacePoint {
  Vec3 p, n;
};

std::vector<SurfacePoint> surface_points(const cv::Mat& depth_m, const CameraSpec& c) {
  std::vector<SurfacePoint> out;
  auto point = [&](int u, int v) {
    const double z = depth_m.at<float>(v, u);
    return Vec3((u - c.cx) / c.fx * z, (v - c.cy) / c.fy * z, z);
  };
  constexpr int kStep = 4, kGap = 3;
  for (int v = 0; v + kGap < depth_m.rows; v += kStep)
    for (int u = 0; u + kGap < depth_m.cols; u += kStep) {
      const float z = depth_m.at<float>(v, u), zr = depth_m.at<float>(v, u + kGap),
                  zd = depth_m.at<float>(v + kGap, u);
      if (z <= 0 || zr <= 0 || zd <= 0) continue;
      if (std::abs(zr - z) > 0.05 * z || std::abs(zd - z) > 0.05 * z) continue;
      const Vec3 p = point(u, v);
      Vec3 n = (point(u + kGap, v) - p).cross(point(u, v + kGap) - p);
      if (n.norm() < 1e-12) continue;
      n.normalize();
      if (n.dot(p) > 0) n = -n;  // towards the camera
      out.push_back({p, n});
    }
  return out;
}

// The direction that most normals lie close to, starting from `u0` (mean shift on the sphere).
Vec3 dominant_normal(const std::vector<Vec3>& normals, Vec3 u, int* support) {
  for (const double deg : {25.0, 15.0, 10.0, 10.0, 10.0}) {
    const double c = std::cos(deg * M_PI / 180.0);
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (const Vec3& x : normals)
      if (x.dot(u) > c) sum += x, ++n;
    if (n == 0) break;
    u = sum.normalized();
    *support = n;
  }
  return u;
}

}  // namespace

Background::Background(const Scenario& s) {
  const BackgroundSpec& b = s.background;
  if (!b.enabled()) throw Error("Background: the scenario has no background.sequence");
  dir_ = b.sequence;
  width_ = s.camera.width;
  height_ = s.camera.height;
  depth_factor_ = b.depth_factor;
  std::error_code ec;
  if (!fs::is_directory(dir_, ec))
    throw Error::at(dir_, 0, "key background.sequence: the background folder does not exist");
  const std::string gt_file = (fs::path(dir_) / "groundtruth.txt").string();
  if (!fs::is_regular_file(gt_file, ec))
    throw Error::at(gt_file, 0,
                    "key background.sequence: the background has no ground truth (its camera "
                    "poses are the camera path)");
  TumSequenceOptions opt;
  opt.depth_factor = b.depth_factor;
  opt.expected_width = width_;
  opt.expected_height = height_;
  const TumSequence seq = TumSequence::open(dir_, opt);
  const int n = static_cast<int>(seq.size());
  const std::string list = seq.association_source();
  if (b.still_frame >= n)
    throw Error(cat("key background.still_frame: frame ", b.still_frame,
                    " does not exist; the background has ", n, " frames (", list, ")"));
  if (b.still_frame < 0 && b.first + s.frames > n)
    throw Error(cat("key background.first: frames ", b.first, "..", b.first + s.frames - 1,
                    " (background.first + frames) do not exist; the background has ", n,
                    " frames (", list, ")"));
  const Trajectory& gt = seq.groundtruth();
  const double t_first = seq.entry(static_cast<size_t>(b.still_frame >= 0 ? b.still_frame : b.first)).t_rgb;
  for (int i = 0; i < s.frames; ++i) {
    const int k = b.still_frame >= 0 ? b.still_frame : b.first + i;
    const SequenceEntry& e = seq.entry(static_cast<size_t>(k));
    index_.push_back(k);
    rgb_path_.push_back(e.rgb_path);
    depth_path_.push_back(e.depth_path);
    T_bc_.push_back(pose_at(gt, e.t_rgb, gt_file));
    if (b.still_frame >= 0) {
      time_.push_back(static_cast<double>(std::llround(i * 1e6 / s.fps)) / 1e6);
      stamp_.push_back(frame_timestamp_text(s, i));
    } else {
      time_.push_back(static_cast<double>(std::llround((e.t_rgb - t_first) * 1e6)) / 1e6);
      stamp_.push_back(stamp_of(e.t_rgb));
    }
  }
  load(0);  // size and format of the first frame, before anything is written
  estimate_up_and_floor(s);
}

void Background::estimate_up_and_floor(const Scenario& s) {
  const BackgroundSpec& b = s.background;
  Vec3 mean_down = Vec3::Zero(), mean_fwd = Vec3::Zero(), mean_c = Vec3::Zero();
  for (const SE3& T : T_bc_) {
    const Mat3 R = T.rotation_matrix();
    mean_down += R.col(1);
    mean_fwd += R.col(2);
    mean_c += T.translation();
  }
  mean_c /= static_cast<double>(T_bc_.size());
  // Surface points of a few frames, in the background's world frame.
  std::vector<Vec3> normals, points;
  const int step = std::max(1, frames() / 20);
  const int count = index_.front() == index_.back() ? 1 : frames();
  for (int i = 0; i < count; i += step) {
    const RgbdImage im = load(i);
    const SE3& T = T_bc_[static_cast<size_t>(i)];
    for (const auto& sp : surface_points(im.depth_m, s.camera)) {
      normals.push_back(T.rotation() * sp.n);
      points.push_back(T * sp.p);
    }
  }
  up_b_ = -mean_down.normalized();
  int support = 0;
  if (b.up.norm() > 1e-9) {
    up_b_ = b.up.normalized();
    up_source_ = "given";
  } else {
    const Vec3 u = dominant_normal(normals, up_b_, &support);
    // Horizontal surfaces must be a real part of what is seen, and near the cameras' up.
    if (support >= 200 && u.dot(up_b_) > std::cos(30 * M_PI / 180.0)) {
      up_b_ = u;
      up_source_ = "surfaces";
    }
  }
  // The floor: the lowest height where at least 2 % of the up-facing points lie (5 cm bins).
  camera_height_m_ = kDefaultCameraHeight;
  if (b.camera_height_m > 0) {
    camera_height_m_ = b.camera_height_m;
    floor_source_ = "given";
  } else {
    const double c10 = std::cos(10 * M_PI / 180.0);
    std::vector<int> bins(100, 0);
    int total = 0;
    for (size_t k = 0; k < normals.size(); ++k) {
      if (normals[k].dot(up_b_) < c10) continue;
      const double below = (mean_c - points[k]).dot(up_b_);
      const int bin = static_cast<int>(std::floor(below / 0.05));
      if (bin < 0 || bin >= static_cast<int>(bins.size())) continue;
      ++bins[static_cast<size_t>(bin)];
      ++total;
    }
    for (int k = static_cast<int>(bins.size()) - 1; k >= 0 && total >= 200; --k) {
      if (bins[static_cast<size_t>(k)] < 0.02 * total) continue;
      const double h = (k + 0.5) * 0.05;
      if (h >= 0.8) camera_height_m_ = h, floor_source_ = "seen";  // else a table, not a floor
      break;
    }
  }
  Vec3 f = mean_fwd - mean_fwd.dot(up_b_) * up_b_;
  if (f.norm() < 1e-6) f = Vec3(up_b_.unitOrthogonal());
  f.normalize();
  Mat3 R;
  R.col(0) = f;
  R.col(1) = up_b_.cross(f);
  R.col(2) = up_b_;
  T_bw_ = SE3(R, mean_c - camera_height_m_ * up_b_);
}

RgbdImage Background::load(int i) const {
  RgbdImage im;
  im.timestamp = time_s(i);
  const std::string& rgb = rgb_path_.at(static_cast<size_t>(i));
  const std::string& depth = depth_path_.at(static_cast<size_t>(i));
  im.color = read_color_image(rgb);
  im.depth_m = read_depth_image(depth, depth_factor_);
  for (const auto& [path, m] : {std::pair<const std::string*, cv::Mat*>{&rgb, &im.color},
                                {&depth, &im.depth_m}})
    if (m->cols != width_ || m->rows != height_)
      throw Error::at(*path, 0,
                      cat("image is ", m->cols, "x", m->rows, " but camera.width x camera.height",
                          " is ", width_, "x", height_, " (key background.sequence)"));
  return im;
}

void composite_over(const cv::Mat& color, const cv::Mat& depth_m, RenderedFrame& f) {
  CV_Assert(color.type() == CV_8UC3 && depth_m.type() == CV_32FC1);
  CV_Assert(color.size() == f.color.size() && depth_m.size() == f.color.size());
  const double factor = f.depth_factor;
  for (int v = 0; v < f.color.rows; ++v) {
    const auto* rc = color.ptr<cv::Vec3b>(v);
    const float* rz = depth_m.ptr<float>(v);
    auto* oc = f.color.ptr<cv::Vec3b>(v);
    auto* od = f.depth.ptr<uint16_t>(v);
    float* oz = f.depth_true_m.ptr<float>(v);
    uint8_t* id = f.instances.ptr<uint8_t>(v);
    for (int u = 0; u < f.color.cols; ++u) {
      if (id[u] && (rz[u] <= 0 || oz[u] < rz[u])) continue;  // the object is in front
      id[u] = 0;
      oc[u] = rc[u];
      oz[u] = rz[u];
      od[u] = static_cast<uint16_t>(std::clamp(std::lround(rz[u] * factor), 0L, 65535L));
    }
  }
}

}  // namespace motionslam::sim

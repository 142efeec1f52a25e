// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The real background of a composite: frames and poses from a TUM-layout sequence, the scenario's
// world frame from those poses (up from the normals of horizontal surfaces, the floor from the
// lowest of them), and the per-pixel z-test that puts rendered objects into the real frame.
#include "motionslam/sim/background.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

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
                    cat("no ground-truth pose within ", kGtMaxDiff,
                        " s of the frame at t = ", stamp_of(t), " (key background.sequence)"));
  return gt.poses[best];
}

// Points of one depth image on a grid with the normal of the surface there (camera frame), where
// the neighbours 0.02 rad right and down (12 pixels at fx = 585) have depth and no jump: a wide
// base, as Kinect depth is quantised in rows and short bases tilt the normals.
struct SurfacePoint {
  Vec3 p, n;
};

std::vector<SurfacePoint> surface_points(const cv::Mat& depth_m, const CameraSpec& c) {
  std::vector<SurfacePoint> out;
  auto point = [&](int u, int v) {
    const double z = depth_m.at<float>(v, u);
    return Vec3((u - c.cx) / c.fx * z, (v - c.cy) / c.fy * z, z);
  };
  const int kGap = std::max(2, static_cast<int>(std::lround(0.02 * c.fx)));
  const int kStep = std::max(1, kGap / 3);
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

// The direction that most normals lie close to, starting from `u` (mean shift on the sphere,
// narrowing from 40 degrees: wide enough to reach horizontal surfaces from the image up of a
// camera tilted 30 degrees, narrow enough to leave vertical ones out).
Vec3 dominant_normal(const std::vector<Vec3>& normals, Vec3 u, int* support) {
  *support = 0;
  for (const double deg : {40.0, 25.0, 15.0, 10.0, 10.0}) {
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

namespace detail {
// Up and the floor of the whole background sequence (both are properties of its world, so every
// segment and every still frame of one recording gets the same): surface points of up to 30
// frames spread over it, in its world frame.
struct Ground {
  Vec3 up{0, 0, 1};
  bool up_from_surfaces = false;
  double floor_level = 0;  // floor height along `up` (m), when seen
  bool floor_seen = false;
};
}  // namespace detail

namespace {
using detail::Ground;

Ground estimate_ground(const TumSequence& seq, const Trajectory& gt, const std::string& gt_file,
                       const CameraSpec& cam, double depth_factor) {
  std::vector<Vec3> normals, points;
  Vec3 mean_down = Vec3::Zero(), mean_c = Vec3::Zero();
  const size_t n = seq.size(), samples = std::min<size_t>(30, n);
  for (size_t j = 0; j < samples; ++j) {
    const SequenceEntry& e = seq.entry(j * n / samples);
    const SE3 T = pose_at(gt, e.t_rgb, gt_file);
    mean_down += T.rotation_matrix().col(1);
    mean_c += T.translation();
    for (const auto& sp : surface_points(read_depth_image(e.depth_path, depth_factor), cam)) {
      normals.push_back(T.rotation() * sp.n);
      points.push_back(T * sp.p);
    }
  }
  mean_c /= static_cast<double>(samples);
  Ground g;
  g.up = -mean_down.normalized();
  int support = 0;
  const Vec3 u = dominant_normal(normals, g.up, &support);
  if (support >= 200 && u.dot(g.up) > std::cos(45 * M_PI / 180.0)) {
    g.up = u;
    g.up_from_surfaces = true;
  }
  // The floor: the lowest height where at least 0.3 % of the up-facing points lie (5 cm bins), at
  // least 0.8 m below the mean camera (anything higher is a table).
  const double c10 = std::cos(10 * M_PI / 180.0);
  std::vector<int> bins(100, 0);
  int total = 0;
  for (size_t k = 0; k < normals.size(); ++k) {
    if (normals[k].dot(g.up) < c10) continue;
    const int bin = static_cast<int>(std::floor((mean_c - points[k]).dot(g.up) / 0.05));
    if (bin < 0 || bin >= static_cast<int>(bins.size())) continue;
    ++bins[static_cast<size_t>(bin)];
    ++total;
  }
  for (int k = static_cast<int>(bins.size()) - 1; k >= 0 && total >= 200; --k) {
    if (bins[static_cast<size_t>(k)] < 0.003 * total) continue;
    const double below = (k + 0.5) * 0.05;
    if (below >= 0.8) g.floor_level = mean_c.dot(g.up) - below, g.floor_seen = true;
    break;
  }
  return g;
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
  const double t_first =
      seq.entry(static_cast<size_t>(b.still_frame >= 0 ? b.still_frame : b.first)).t_rgb;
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
  set_world(b, estimate_ground(seq, gt, gt_file, s.camera, b.depth_factor));
}

void Background::set_world(const BackgroundSpec& b, const Ground& g) {
  Vec3 mean_fwd = Vec3::Zero(), mean_c = Vec3::Zero();
  for (const SE3& T : T_bc_) {
    mean_fwd += T.rotation_matrix().col(2);
    mean_c += T.translation();
  }
  mean_c /= static_cast<double>(T_bc_.size());
  up_b_ = g.up;
  up_source_ = g.up_from_surfaces ? "surfaces" : "cameras";
  if (b.up.norm() > 1e-9) up_b_ = b.up.normalized(), up_source_ = "given";
  camera_height_m_ = kDefaultCameraHeight;
  floor_source_ = "assumed";
  if (b.camera_height_m > 0) {
    camera_height_m_ = b.camera_height_m;
    floor_source_ = "given";
  } else if (g.floor_seen && up_source_ != "given") {
    camera_height_m_ = mean_c.dot(up_b_) - g.floor_level;
    floor_source_ = "seen";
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
  for (const auto& [path, m] :
       {std::pair<const std::string*, cv::Mat*>{&rgb, &im.color}, {&depth, &im.depth_m}})
    if (m->cols != width_ || m->rows != height_)
      throw Error::at(*path, 0,
                      cat("image is ", m->cols, "x", m->rows, " but camera.width x camera.height",
                          " is ", width_, "x", height_, " (key background.sequence)"));
  return im;
}

namespace {

// The depth the z-test uses: each reading, and in a hole the nearest reading within r pixels
// (0 when there is none).
cv::Mat occluding_depth(const cv::Mat& depth_m, int r) {
  if (r <= 0) return depth_m;
  constexpr float kNone = 1e9f;
  cv::Mat d = depth_m.clone();
  d.setTo(kNone, depth_m <= 0);
  cv::Mat nearest;
  cv::erode(d, nearest, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1)));
  nearest.setTo(0, nearest >= kNone);
  depth_m.copyTo(nearest, depth_m > 0);
  return nearest;
}

}  // namespace

void composite_over(const cv::Mat& color, const cv::Mat& depth_m, int hole_fill_px,
                    RenderedFrame& f) {
  CV_Assert(color.type() == CV_8UC3 && depth_m.type() == CV_32FC1);
  CV_Assert(color.size() == f.color.size() && depth_m.size() == f.color.size());
  const double factor = f.depth_factor;
  const cv::Mat occluder = occluding_depth(depth_m, hole_fill_px);
  for (int v = 0; v < f.color.rows; ++v) {
    const auto* rc = color.ptr<cv::Vec3b>(v);
    const float* rz = depth_m.ptr<float>(v);
    const float* oz_real = occluder.ptr<float>(v);
    auto* oc = f.color.ptr<cv::Vec3b>(v);
    auto* od = f.depth.ptr<uint16_t>(v);
    float* oz = f.depth_true_m.ptr<float>(v);
    uint8_t* id = f.instances.ptr<uint8_t>(v);
    for (int u = 0; u < f.color.cols; ++u) {
      if (id[u] && (oz_real[u] <= 0 || oz[u] < oz_real[u])) continue;  // the object is in front
      id[u] = 0;
      oc[u] = rc[u];
      oz[u] = rz[u];
      od[u] = static_cast<uint16_t>(std::clamp(std::lround(rz[u] * factor), 0L, 65535L));
    }
  }
}

}  // namespace motionslam::sim

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/viewer_node.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/plane/map_planes.h"

namespace motionslam {
namespace lcmio {
namespace {

constexpr size_t kKeptRequests = 4;  // SLAM_PLANES answers one of the last few requests

bool finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

PlaneLabel label_of(int8_t l) {
  switch (l) {
    case motionslam_lcm::plane_t::LABEL_GROUND:
      return PlaneLabel::Ground;
    case motionslam_lcm::plane_t::LABEL_WALL:
      return PlaneLabel::Wall;
    case motionslam_lcm::plane_t::LABEL_HORIZONTAL:
      return PlaneLabel::Horizontal;
    default:
      return PlaneLabel::Unlabelled;
  }
}

// The plane's box from its inliers: centre, in-plane axes by principal components, half sizes.
viewer::ViewPlane plane_box(const motionslam_lcm::plane_t& p,
                            const motionslam_lcm::map_points_t& req) {
  viewer::ViewPlane v;
  v.label = static_cast<uint8_t>(label_of(p.label));
  v.normal = Eigen::Vector3f(p.normal[0], p.normal[1], p.normal[2]).normalized();
  v.centre = Eigen::Vector3f(p.centroid[0], p.centroid[1], p.centroid[2]);
  std::vector<Eigen::Vector3f> x;
  for (int32_t i : p.inlier_indices)
    if (i >= 0 && i < req.n) x.emplace_back(req.xyz[i][0], req.xyz[i][1], req.xyz[i][2]);
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const auto& q : x) cov += (q - v.centre) * (q - v.centre).transpose();
  // In-plane directions: the principal axes of the inliers with the normal projected out.
  const Eigen::Matrix3f P = Eigen::Matrix3f::Identity() - v.normal * v.normal.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es(P * cov * P);
  Eigen::Vector3f major = es.eigenvectors().col(2);
  if (x.size() < 3 || !major.allFinite() || major.norm() < 0.5f) major = v.normal.unitOrthogonal();
  const Eigen::Vector3f minor = v.normal.cross(major).normalized();
  v.axes.col(0) = major;
  v.axes.col(1) = minor;
  v.axes.col(2) = v.normal;
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
  for (const auto& q : x) {
    const Eigen::Vector3f c = v.axes.transpose() * (q - v.centre);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  v.centre += v.axes * (0.5f * (lo + hi));
  v.half_size = 0.5f * (hi - lo);
  if (x.empty()) v.half_size = 0.5f * Eigen::Vector3f(p.extent[0], p.extent[1], p.extent[2]);
  return v;
}

}  // namespace

ViewerNode::ViewerNode(std::shared_ptr<::lcm::LCM> lcm, viewer::Scene& scene,
                       std::function<void()> changed, Clock clock)
    : Node(std::move(lcm), std::move(clock)), scene_(scene), changed_(std::move(changed)) {
  subscribe<motionslam_lcm::slam_pose_t>(
      channels::kSlamPose, [this](const auto& m, int64_t t) { return on_pose(m, t); });
  subscribe<motionslam_lcm::map_points_t>(
      channels::kSlamMapPoints, [this](const auto& m, int64_t t) { return on_points(m, t); });
  subscribe<motionslam_lcm::planes_t>(channels::kSlamPlanes,
                                      [this](const auto& m, int64_t t) { return on_planes(m, t); });
  subscribe<motionslam_lcm::mobile_objects_t>(
      channels::kMobileObjects, [this](const auto& m, int64_t t) { return on_objects(m, t); });
  subscribe<motionslam_lcm::follow_target_t>(
      channels::kFollowTarget, [this](const auto& m, int64_t t) { return on_target(m, t); });
  subscribe<motionslam_lcm::odometry_t>(
      channels::kOdometry, [this](const auto& m, int64_t t) { return on_odometry(m, t); });
}

bool ViewerNode::on_pose(const motionslam_lcm::slam_pose_t& m, int64_t recv) {
  if (!finite(m.position, 3) || !finite(m.orientation, 4)) return false;
  if (m.map_id != map_id_) {
    if (map_id_ >= 0) ++maps_;
    map_id_ = m.map_id;
    scene_.reset();
    requests_.clear();
  }
  ++poses_;
  last_pose_recv_ = recv;
  state_ = m.state;
  frame_.index = static_cast<uint64_t>(std::max<int64_t>(0, m.frame_seq));
  frame_.timestamp = m.utime * 1e-6;
  frame_.has_pose = m.state == motionslam_lcm::slam_pose_t::STATE_OK ||
                    m.state == motionslam_lcm::slam_pose_t::STATE_RELOCALISED;
  if (frame_.has_pose) {
    const Eigen::Quaterniond q(m.orientation[0], m.orientation[1], m.orientation[2],
                               m.orientation[3]);
    if (q.norm() < 1e-6) return false;
    frame_.T_wc = SE3(q.normalized(), Vec3(m.position[0], m.position[1], m.position[2]));
    scene_.append_trajectory(frame_.T_wc.translation().cast<float>());
  }
  publish_frame();
  return true;
}

bool ViewerNode::on_points(const motionslam_lcm::map_points_t& m, int64_t) {
  viewer::MapView v;
  v.point_ids.reserve(m.xyz.size());
  for (size_t i = 0; i < m.xyz.size(); ++i) {
    const Eigen::Vector3f p(m.xyz[i][0], m.xyz[i][1], m.xyz[i][2]);
    if (!p.allFinite()) continue;
    v.point_ids.push_back(i + 1);
    v.point_xyz.push_back(p);
  }
  n_points_ = v.point_ids.size();
  scene_.set_map(v);
  requests_.push_back(m);
  while (requests_.size() > kKeptRequests) requests_.pop_front();
  publish_frame();
  return true;
}

bool ViewerNode::on_planes(const motionslam_lcm::planes_t& m, int64_t) {
  const motionslam_lcm::map_points_t* req = nullptr;
  for (const auto& r : requests_)
    if (r.seq == m.seq) req = &r;
  if (!req) return true;  // answers a request this viewer did not see (or an older map)
  std::vector<viewer::ViewPlane> planes;
  std::vector<PlaneLabel> label(static_cast<size_t>(req->n), PlaneLabel::Unlabelled);
  std::vector<bool> planar(static_cast<size_t>(req->n), false);
  for (const auto& p : m.planes) {
    planes.push_back(plane_box(p, *req));
    for (int32_t i : p.inlier_indices)
      if (i >= 0 && i < req->n) {
        label[static_cast<size_t>(i)] = label_of(p.label);
        planar[static_cast<size_t>(i)] = true;
      }
  }
  // The points of that request again, coloured by plane label (the newest request's points
  // stay as they are when the answer is for an older one).
  if (&requests_.back() == req) {
    viewer::MapView v;
    for (size_t i = 0; i < req->xyz.size(); ++i) {
      const Eigen::Vector3f p(req->xyz[i][0], req->xyz[i][1], req->xyz[i][2]);
      if (!p.allFinite()) continue;
      v.point_ids.push_back(i + 1);
      v.point_xyz.push_back(p);
      v.point_rgb.push_back(planar[i] ? plane_label_rgb(label[i]) : non_planar_rgb());
    }
    scene_.set_map(v);
  }
  n_planes_ = planes.size();
  scene_.set_planes(planes);
  publish_frame();
  return true;
}

bool ViewerNode::on_objects(const motionslam_lcm::mobile_objects_t& m, int64_t) {
  frame_.objects.clear();
  for (const auto& o : m.objects) {
    if (!finite(o.position, 3) || !finite(o.velocity, 3)) return false;
    viewer::ViewObject v;
    v.id = static_cast<uint64_t>(std::max(0, o.id));
    v.position = Eigen::Vector3d(o.position[0], o.position[1], o.position[2]).cast<float>();
    v.velocity = Eigen::Vector3d(o.velocity[0], o.velocity[1], o.velocity[2]).cast<float>();
    v.box_min = v.position - Eigen::Vector3f::Constant(0.15f);
    v.box_max = v.position + Eigen::Vector3f::Constant(0.15f);
    frame_.objects.push_back(v);
  }
  publish_frame();
  return true;
}

bool ViewerNode::on_target(const motionslam_lcm::follow_target_t& m, int64_t) {
  has_target_ = m.has_target;
  target_id_ = m.target_id;
  obstacle_ahead_ = m.obstacle_ahead;
  obstacle_stale_ = m.obstacle_stale;
  publish_frame();
  return true;
}

bool ViewerNode::on_odometry(const motionslam_lcm::odometry_t& m, int64_t recv) {
  if (!std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.theta)) return false;
  odom_[0] = m.x;
  odom_[1] = m.y;
  odom_[2] = m.theta;
  last_odom_recv_ = recv;
  return true;  // shown with the next status refresh (tick) or message
}

void ViewerNode::tick(int64_t now_utime) {
  now_ = now_utime;
  scene_.set_status(status_json());
  if (changed_) changed_();
}

void ViewerNode::publish_frame() {
  frame_.status_json = status_json();
  scene_.set_frame(frame_);
  if (changed_) changed_();
}

std::string ViewerNode::status_json() const {
  static const char* names[] = {"not initialised", "OK", "lost", "relocalised", "input stale"};
  const char* state = state_ >= 0 && state_ <= 4 ? names[state_] : "?";
  auto age = [&](int64_t t) { return t < 0 || now_ < t ? -1.0 : (now_ - t) * 1e-6; };
  return cat("{\"state\": \"", state, "\", \"frame\": ", frame_.index, ", \"frames\": 0",
             ", \"points\": ", n_points_, ", \"planes\": ", n_planes_,
             ", \"objects\": ", frame_.objects.size(), ", \"map_id\": ", map_id_,
             ", \"target\": ", has_target_ ? target_id_ : -1,
             ", \"obstacle_ahead\": ", obstacle_ahead_ ? "true" : "false",
             ", \"obstacle_stale\": ", obstacle_stale_ ? "true" : "false", ", \"odometry\": [",
             odom_[0], ", ", odom_[1], ", ", odom_[2], "], \"pose_age_s\": ", age(last_pose_recv_),
             ", \"odometry_age_s\": ", age(last_odom_recv_),
             ", \"timestamp\": ", format_number(frame_.timestamp), ", \"final\": false}");
}

std::string ViewerNode::summary() const {
  return cat("poses ", poses_, ", maps ", maps_ + (map_id_ >= 0), ", points ", n_points_,
             ", planes ", n_planes_, "; ", stats_line());
}

}  // namespace lcmio
}  // namespace motionslam

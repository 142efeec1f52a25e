// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/camera_perception.h"

#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "motionslam/core/error.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/world.h"

namespace motionslam::lcmio {

namespace {
sim::Scenario scenario_of(const control::MbotSimOptions& so, const CameraPerceptionOptions& o) {
  sim::Scenario sc;
  sc.name = "mbot_sim";
  sc.frames = 1;
  sc.seed = o.seed;
  sc.room.size = Vec3(so.room_x_m, so.room_y_m, 2.8);
  sc.room.furniture = "none";
  sc.camera_path.type = "still";
  sc.camera_path.position = Vec3(so.start.x, so.start.y, o.height_m);
  sc.camera_path.look_at = Vec3(so.start.x + std::cos(so.start.theta),
                                so.start.y + std::sin(so.start.theta), o.height_m);
  if (!so.target_path.empty()) {
    sim::ObjectSpec person;
    person.kind = "person";
    if (so.target_path.size() == 1 || so.target_speed <= 0) {
      person.motion = "static";
      person.position = Vec3(so.target_path[0][0], so.target_path[0][1], 0);
    } else {
      person.motion = "waypoints";
      for (const auto& p : so.target_path) person.waypoints.emplace_back(p[0], p[1]);
      if (so.target_loop) person.waypoints.emplace_back(so.target_path[0][0], so.target_path[0][1]);
      person.speed_mps = so.target_speed;
      person.repeat = so.target_loop ? "loop" : "none";
      person.start_time_s = so.target_start_s;
    }
    sc.objects.push_back(person);
  }
  sc.validate();
  return sc;
}
}  // namespace

struct CameraPerception::Impl {
  CameraPerceptionOptions o;
  sim::World world;
  sim::Renderer renderer;
  sim::RenderedFrame frame;
  int64_t seq = 0;
  Impl(const control::MbotSimOptions& so, const CameraPerceptionOptions& opt)
      : o(opt), world(scenario_of(so, opt)), renderer(world) {}
};

CameraPerception::CameraPerception(const control::MbotSimOptions& sim,
                                   const CameraPerceptionOptions& o) {
  if (!(o.height_m > 0.01 && o.height_m < 2.7))
    throw Error(cat("camera height ", o.height_m, " m is outside (0.01, 2.7)"));
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100)
    throw Error(cat("JPEG quality ", o.jpeg_quality, " is outside [1, 100]"));
  impl_ = std::make_unique<Impl>(sim, o);
}
CameraPerception::~CameraPerception() = default;
CameraPerception::CameraPerception(CameraPerception&&) noexcept = default;
CameraPerception& CameraPerception::operator=(CameraPerception&&) noexcept = default;
int64_t CameraPerception::frames() const {
  return impl_->seq;
}

motionslam_lcm::rgbd_frame_t CameraPerception::render(const control::MbotSim& sim, int64_t utime) {
  Impl& m = *impl_;
  const auto& p = sim.pose();
  const Vec3 fwd(std::cos(p.theta), std::sin(p.theta), 0);
  const SE3 T_wc(sim::look_rotation(fwd), Vec3(p.x, p.y, m.o.height_m));
  m.renderer.render(m.world, sim.time(), T_wc, static_cast<uint64_t>(m.seq), m.frame);
  const PinholeRgbd& cam = m.renderer.camera();
  motionslam_lcm::rgbd_frame_t f{};
  f.utime = utime;
  f.depth_utime = utime;
  f.seq = m.seq++;
  f.width = m.frame.color.cols;
  f.height = m.frame.color.rows;
  f.fx = cam.fx;
  f.fy = cam.fy;
  f.cx = cam.cx;
  f.cy = cam.cy;
  f.depth_factor = m.frame.depth_factor;
  f.depth_repeated = false;
  f.depth_stale = false;
  f.repeated_count = 0;
  if (m.o.compress) {
    f.color_encoding = motionslam_lcm::rgbd_frame_t::COLOR_JPEG;
    f.depth_encoding = motionslam_lcm::rgbd_frame_t::DEPTH_PNG16;
    std::vector<uchar> c, d;
    cv::imencode(".jpg", m.frame.color, c, {cv::IMWRITE_JPEG_QUALITY, m.o.jpeg_quality});
    // OpenCV's speed path (SUB filter, zlib level 1, RLE), as camera_driver's encoder.
    cv::imencode(".png", m.frame.depth, d,
                 {cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE});
    f.color.assign(c.begin(), c.end());
    f.depth.assign(d.begin(), d.end());
  } else {
    f.color_encoding = motionslam_lcm::rgbd_frame_t::COLOR_RAW_BGR8;
    f.depth_encoding = motionslam_lcm::rgbd_frame_t::DEPTH_RAW_U16;
    const cv::Mat color = m.frame.color.isContinuous() ? m.frame.color : m.frame.color.clone();
    const cv::Mat depth = m.frame.depth.isContinuous() ? m.frame.depth : m.frame.depth.clone();
    f.color.assign(color.data, color.data + color.total() * color.elemSize());
    f.depth.resize(depth.total() * 2);
    // Little endian, whatever the host.
    for (size_t i = 0; i < depth.total(); ++i) {
      const uint16_t v = depth.ptr<uint16_t>()[i];
      f.depth[2 * i] = static_cast<uint8_t>(v & 0xff);
      f.depth[2 * i + 1] = static_cast<uint8_t>(v >> 8);
    }
  }
  f.color_size = static_cast<int32_t>(f.color.size());
  f.depth_size = static_cast<int32_t>(f.depth.size());
  return f;
}

MbotSimNode::PerceptionHook CameraPerception::hook() {
  return [this](MbotSimNode& node, const control::MbotSim& sim) {
    // The capture time on the simulation's clock: with a machine that cannot render in real
    // time, wall-clock stamps would make the world seem to move at a varying speed.
    node.publish_message(channels::kRgbdFrame, render(sim, node.sim_stamp()));
  };
}

}  // namespace motionslam::lcmio

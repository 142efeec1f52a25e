// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/lcm/camera_driver_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "motionslam/core/error.h"
#include "motionslam/core/image_file.h"
#include "motionslam/core/settings.h"
#include "motionslam/io/tum_sequence.h"
#include "motionslam/lcm/channels.h"

#ifdef MOTIONSLAM_HAVE_OPENNI2
#include <OpenNI.h>
#endif

namespace motionslam::lcmio {

void CameraDriverOptions::validate() const {
  if (!(rate > 0 && rate <= 1000)) throw Error(cat("replay rate ", rate, " is outside (0, 1000]"));
  if (!(max_depth_lag_s > 0))
    throw Error(cat("Lcm.Camera.MaxDepthLagS ", max_depth_lag_s, " <= 0"));
  if (max_frames < 0) throw Error(cat("frame limit ", max_frames, " < 0"));
  encoding.validate();
}

CameraDriverOptions CameraDriverOptions::from_settings(const Settings& s) {
  CameraDriverOptions o;
  o.encoding.compress = s.get_bool("Lcm.Camera.Compress");
  o.encoding.jpeg_quality = s.get_int("Lcm.Camera.JpegQuality");
  o.encoding.raw_depth = s.get_bool("Lcm.Camera.RawDepth");
  o.max_depth_lag_s = s.get_real("Lcm.Camera.MaxDepthLagS");
  o.drop_suspect_depth = s.get_bool("Lcm.Camera.DropRepeated");
  o.validate();
  return o;
}

// ---- TUM-layout sequence ----

namespace {
class TumSource : public FrameSource {
 public:
  TumSource(const std::string& dir, const PinholeRgbd& cam, bool loop) : cam_(cam), loop_(loop) {
    TumSequenceOptions so;
    so.depth_factor = cam.depth_factor;
    so.expected_width = cam.width;
    so.expected_height = cam.height;
    seq_ = TumSequence::open(dir, so);
    if (seq_.size() == 0) throw Error(cat(dir, ": the sequence has no frames"));
    const double first = seq_.entry(0).t_rgb, last = seq_.entry(seq_.size() - 1).t_rgb;
    const double period = seq_.size() > 1 ? (last - first) / double(seq_.size() - 1) : 1.0 / 30;
    pass_length_s_ = last - first + period;
  }
  bool next(CameraFrame& out) override {
    if (i_ >= seq_.size()) {
      if (!loop_) return false;
      i_ = 0;
      ++pass_;
    }
    const SequenceEntry& e = seq_.entry(i_++);
    out.color = read_color_image(e.rgb_path);
    if (out.color.cols != cam_.width || out.color.rows != cam_.height)
      throw Error(cat(e.rgb_path, ": image of ", out.color.cols, "x", out.color.rows,
                      " differs from Camera.width/height ", cam_.width, "x", cam_.height));
    out.depth_png.clear();
    std::vector<uint8_t> bytes;
    const cv::Mat d = read_image_file(e.depth_path, cv::IMREAD_UNCHANGED, "depth image",
                                      int64_t(cam_.width) * cam_.height, &bytes);
    if (d.type() != CV_16UC1)
      throw Error(cat(e.depth_path, ": depth image is ", d.elemSize1() * 8, "-bit with ",
                      d.channels(),
                      " channel(s); expected 16-bit, 1 channel (DepthMapFactor units)"));
    if (d.size() != out.color.size())
      throw Error(cat(e.depth_path, ": depth and colour (", e.rgb_path, ") differ in size"));
    out.depth = d;
    static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() > 8 && std::equal(kPng, kPng + 8, bytes.begin()))
      out.depth_png = std::move(bytes);
    const double shift = pass_ * pass_length_s_;
    out.t_color_s = e.t_rgb + shift;
    out.t_depth_s = e.t_depth + shift;
    out.depth_index = -1;
    return true;
  }
  const PinholeRgbd& camera() const override { return cam_; }
  bool live() const override { return false; }
  std::string describe() const override {
    return cat("TUM sequence ", seq_.dir(), " (", seq_.size(), " frames", loop_ ? ", looped" : "",
               ")");
  }

 private:
  PinholeRgbd cam_;
  bool loop_;
  TumSequence seq_;
  size_t i_ = 0;
  int64_t pass_ = 0;
  double pass_length_s_ = 0;
};
}  // namespace

std::unique_ptr<FrameSource> open_tum_source(const std::string& dir, const PinholeRgbd& camera,
                                             bool loop) {
  return std::make_unique<TumSource>(dir, camera, loop);
}

namespace {
class PreloadedSource : public FrameSource {
 public:
  PreloadedSource(std::unique_ptr<FrameSource> src, bool loop, size_t max_bytes)
      : cam_(src->camera()), loop_(loop), desc_(src->describe()) {
    if (src->live()) throw Error("preloading needs a recorded sequence, not a live camera");
    size_t bytes = 0;
    CameraFrame f;
    while (src->next(f)) {
      bytes += f.color.total() * f.color.elemSize() + f.depth.total() * f.depth.elemSize() +
               f.depth_png.size();
      if (bytes > max_bytes)
        throw Error(cat("preloading ", desc_, ": more than ", max_bytes >> 20, " MiB after ",
                        frames_.size() + 1, " frames (leave out --preload)"));
      frames_.push_back(std::move(f));
      f = CameraFrame();
    }
    if (frames_.empty()) throw Error(cat("preloading ", desc_, ": no frames"));
    const double first = frames_.front().t_color_s, last = frames_.back().t_color_s;
    const double period =
        frames_.size() > 1 ? (last - first) / double(frames_.size() - 1) : 1.0 / 30;
    pass_length_s_ = last - first + period;
  }
  bool next(CameraFrame& out) override {
    if (i_ >= frames_.size()) {
      if (!loop_) return false;
      i_ = 0;
      ++pass_;
    }
    const CameraFrame& f = frames_[i_++];
    out.color = f.color.clone();  // the caller owns what it gets
    out.depth = f.depth.clone();
    out.depth_png = f.depth_png;
    out.t_color_s = f.t_color_s + double(pass_) * pass_length_s_;
    out.t_depth_s = f.t_depth_s + double(pass_) * pass_length_s_;
    out.depth_index = f.depth_index;
    return true;
  }
  const PinholeRgbd& camera() const override { return cam_; }
  bool live() const override { return false; }
  std::string describe() const override {
    return cat(desc_, ", preloaded", loop_ ? ", looped" : "");
  }

 private:
  PinholeRgbd cam_;
  bool loop_;
  std::string desc_;
  std::vector<CameraFrame> frames_;
  size_t i_ = 0;
  int64_t pass_ = 0;
  double pass_length_s_ = 0;
};
}  // namespace

std::unique_ptr<FrameSource> preload_source(std::unique_ptr<FrameSource> source, bool loop,
                                            size_t max_bytes) {
  if (!source) throw Error("preload_source: no source");
  return std::make_unique<PreloadedSource>(std::move(source), loop, max_bytes);
}

// ---- OpenNI2 ----

#ifdef MOTIONSLAM_HAVE_OPENNI2
namespace {
std::string oni_error(const char* what) {
  return cat("OpenNI2: ", what, ": ", openni::OpenNI::getExtendedError());
}

class OpenNi2Source : public FrameSource {
 public:
  OpenNi2Source() {
    if (openni::OpenNI::initialize() != openni::STATUS_OK)
      throw Error(oni_error("initialisation failed"));
    initialised_ = true;
    openni::Array<openni::DeviceInfo> devices;
    openni::OpenNI::enumerateDevices(&devices);
    if (devices.getSize() == 0) {
      // OpenNI stays initialised: shutdown() unloads the driver plugins, whose process-lifetime
      // allocations would then show up as leaks; nothing else is held.
      initialised_ = false;
      throw Error("no OpenNI2 device attached (OpenNI2 found no RGB-D camera)");
    }
    if (device_.open(openni::ANY_DEVICE) != openni::STATUS_OK) {
      const std::string m = oni_error("cannot open the device");
      close();
      throw Error(m);
    }
    try {
      start(depth_, openni::SENSOR_DEPTH, openni::PIXEL_FORMAT_DEPTH_1_MM);
      start(color_, openni::SENSOR_COLOR, openni::PIXEL_FORMAT_RGB888);
    } catch (...) {
      close();
      throw;
    }
    if (device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
      device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    device_.setDepthColorSyncEnabled(true);
    const openni::VideoMode m = depth_.getVideoMode();
    cam_.width = m.getResolutionX();
    cam_.height = m.getResolutionY();
    cam_.fps = m.getFps();
    // Pinhole from the fields of view; principal point at the centre (no factory calibration).
    cam_.fx = cam_.width / (2.0 * std::tan(depth_.getHorizontalFieldOfView() / 2.0));
    cam_.fy = cam_.height / (2.0 * std::tan(depth_.getVerticalFieldOfView() / 2.0));
    cam_.cx = (cam_.width - 1) / 2.0;
    cam_.cy = (cam_.height - 1) / 2.0;
    cam_.depth_factor = 1000.0;  // PIXEL_FORMAT_DEPTH_1_MM
    name_ = device_.getDeviceInfo().getName();
  }
  ~OpenNi2Source() override { close(); }

  bool next(CameraFrame& out) override {
    openni::VideoFrameRef c, d;
    if (!wait(color_) || color_.readFrame(&c) != openni::STATUS_OK)
      throw Error(oni_error("no colour frame within 2 s (device unplugged?)"));
    if (!wait(depth_) || depth_.readFrame(&d) != openni::STATUS_OK)
      throw Error(oni_error("no depth frame within 2 s (device unplugged?)"));
    const cv::Mat rgb(c.getHeight(), c.getWidth(), CV_8UC3, const_cast<void*>(c.getData()),
                      size_t(c.getStrideInBytes()));
    cv::cvtColor(rgb, out.color, cv::COLOR_RGB2BGR);
    cv::Mat(d.getHeight(), d.getWidth(), CV_16UC1, const_cast<void*>(d.getData()),
            size_t(d.getStrideInBytes()))
        .copyTo(out.depth);
    if (out.color.size() != out.depth.size())
      cv::resize(out.color, out.color, out.depth.size(), 0, 0, cv::INTER_AREA);
    out.t_color_s = double(c.getTimestamp()) * 1e-6;  // device clock, microseconds
    out.t_depth_s = double(d.getTimestamp()) * 1e-6;
    out.depth_index = d.getFrameIndex();
    out.depth_png.clear();
    return true;
  }
  const PinholeRgbd& camera() const override { return cam_; }
  bool live() const override { return true; }
  std::string describe() const override { return cat("OpenNI2 device ", name_); }

 private:
  void start(openni::VideoStream& s, openni::SensorType type, openni::PixelFormat format) {
    if (s.create(device_, type) != openni::STATUS_OK)
      throw Error(oni_error("cannot open a stream"));
    openni::VideoMode m = s.getVideoMode();
    m.setResolution(640, 480);
    m.setFps(30);
    m.setPixelFormat(format);
    s.setVideoMode(m);  // keeps the device's mode when it refuses this one
    s.setMirroringEnabled(false);
    if (s.start() != openni::STATUS_OK) throw Error(oni_error("cannot start a stream"));
  }
  static bool wait(openni::VideoStream& s) {
    openni::VideoStream* streams[] = {&s};
    int ready = -1;
    return openni::OpenNI::waitForAnyStream(streams, 1, &ready, 2000) == openni::STATUS_OK;
  }
  void close() {
    if (depth_.isValid()) {
      depth_.stop();
      depth_.destroy();
    }
    if (color_.isValid()) {
      color_.stop();
      color_.destroy();
    }
    if (device_.isValid()) device_.close();
    if (initialised_) openni::OpenNI::shutdown();
    initialised_ = false;
  }
  openni::Device device_;
  openni::VideoStream depth_, color_;
  PinholeRgbd cam_;
  std::string name_;
  bool initialised_ = false;
};
}  // namespace

bool have_openni2() {
  return true;
}
std::unique_ptr<FrameSource> open_openni2_source() {
  return std::make_unique<OpenNi2Source>();
}
#else
bool have_openni2() {
  return false;
}
std::unique_ptr<FrameSource> open_openni2_source() {
  throw Error(
      "this camera_driver was built without OpenNI2 (install libopenni2-dev and rebuild): no "
      "live camera");
}
#endif

// ---- depth check ----

DepthCheck DepthRepeatDetector::check(const CameraFrame& f) {
  DepthCheck v;
  const uint64_t h = image_hash(f.depth);
  if (have_prev_) {
    v.repeated = h == prev_hash_ || f.t_depth_s == prev_t_depth_ ||
                 (f.depth_index >= 0 && f.depth_index == prev_index_);
  }
  v.stale = std::fabs(f.t_color_s - f.t_depth_s) > max_lag_s_;
  have_prev_ = true;
  prev_hash_ = h;
  prev_t_depth_ = f.t_depth_s;
  prev_index_ = f.depth_index;
  repeated_ += v.repeated;
  stale_ += v.stale;
  suspect_ += v.repeated || v.stale;
  return v;
}

// ---- node ----

CameraDriverNode::CameraDriverNode(std::shared_ptr<::lcm::LCM> lcm, const CameraDriverOptions& o,
                                   std::unique_ptr<FrameSource> source, Clock clock, Clock stamp)
    : Node(std::move(lcm), std::move(clock), std::move(stamp)),
      o_(o),
      source_(std::move(source)),
      detector_(o.max_depth_lag_s) {
  o_.validate();
  if (!source_) throw Error("camera driver: no frame source");
}

bool CameraDriverNode::read_next() {
  if (o_.max_frames > 0 && int64_t(frames_published_) >= o_.max_frames) return false;
  return source_->next(frame_);
}

void CameraDriverNode::prepare() {
  const DepthCheck v = detector_.check(frame_);
  send_ = !((v.repeated || v.stale) && o_.drop_suspect_depth);
  if (!send_) {
    ++frames_dropped_;
    return;
  }
  motionslam_lcm::rgbd_frame_t& m = msg_;
  encode_images(frame_.color, frame_.depth, o_.encoding, m, &frame_.depth_png);
  set_intrinsics(source_->camera(), m);
  m.depth_repeated = v.repeated;
  m.depth_stale = v.stale;
  m.repeated_count = static_cast<int32_t>(std::min<uint64_t>(detector_.suspect(), INT32_MAX));
}

void CameraDriverNode::send() {
  if (!send_) return;
  send_ = false;
  msg_.utime =
      o_.source_stamps ? static_cast<int64_t>(std::llround(frame_.t_color_s * 1e6)) : stamp();
  msg_.depth_utime =
      msg_.utime + static_cast<int64_t>(std::llround((frame_.t_depth_s - frame_.t_color_s) * 1e6));
  msg_.seq = seq_++;
  if (publish(channels::kRgbdFrame, msg_)) ++frames_published_;
}

bool CameraDriverNode::step() {
  if (!read_next()) return false;
  prepare();
  send();
  return true;
}

void CameraDriverNode::run(const std::atomic<bool>& stop, double duration_s) {
  const int64_t start = now();
  const int64_t end = duration_s > 0 ? start + static_cast<int64_t>(duration_s * 1e6) : INT64_MAX;
  int64_t next_progress = start + progress_period_;
  bool anchored = false;
  int64_t anchor_clock = 0;
  double anchor_t = 0;
  while (!stop.load() && now() < end) {
    if (!read_next()) break;
    // Read, check and encode before the frame is due, so it goes out on time.
    prepare();
    if (!source_->live()) {
      // Due at anchor + (t - t_anchor) / rate; sleep in slices to see the stop flag.
      if (!anchored) {
        anchored = true;
        anchor_clock = now();
        anchor_t = frame_.t_color_s;
      }
      const int64_t due =
          anchor_clock + static_cast<int64_t>((frame_.t_color_s - anchor_t) / o_.rate * 1e6);
      for (int64_t t = now(); t < due && !stop.load() && t < end; t = now())
        std::this_thread::sleep_for(std::chrono::microseconds(std::min<int64_t>(due - t, 50000)));
      if (stop.load() || now() >= end) break;
      // More than 100 ms behind: start the schedule again here instead of bursting.
      if (now() - due > 100000) {
        anchor_clock = now();
        anchor_t = frame_.t_color_s;
      }
    }
    send();
    if (progress_ && progress_period_ > 0 && now() >= next_progress) {
      progress_();
      next_progress = now() + progress_period_;
    }
    drain();  // nothing is subscribed; keeps memq/udpm queues from growing
  }
}

std::string CameraDriverNode::summary() const {
  return cat(frames_published_, " frames published, ", detector_.repeated(), " repeated, ",
             detector_.stale(), " stale depth, ", frames_dropped_, " dropped");
}

}  // namespace motionslam::lcmio

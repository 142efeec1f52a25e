// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The camera driver over LCM (program camera_driver): RGB-D frames from a TUM-layout sequence
/// (paced by its timestamps) or a live OpenNI2 camera, out on RGBD_FRAME. Every frame's depth is
/// checked against the previous one: a depth image with the same content hash, the same depth
/// timestamp or the same device frame index is "repeated"; one whose capture lags the colour by
/// more than max_depth_lag_s is "stale". Both are counted and flagged in the message
/// (depth_repeated, depth_stale, repeated_count) and, with drop_suspect_depth, not published.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "motionslam/core/camera.h"
#include "motionslam/lcm/node.h"
#include "motionslam/lcm/rgbd_codec.h"
#include "motionslam_lcm/rgbd_frame_t.hpp"

namespace motionslam {
class Settings;

namespace lcmio {

/// One captured frame.
struct CameraFrame {
  cv::Mat color;             ///< CV_8UC3, BGR
  cv::Mat depth;             ///< CV_16UC1, raw units (camera().depth_factor per metre)
  double t_color_s = 0;      ///< colour capture time (s, source clock)
  double t_depth_s = 0;      ///< depth capture time (s, same clock)
  int64_t depth_index = -1;  ///< device frame number of the depth image; -1 when unknown
  /// The depth image already encoded as PNG-16 (a sequence's file), sent as is when compressing
  /// with RgbdEncoding::pass_depth_png; empty or without it: encoded here.
  std::vector<uint8_t> depth_png;
};

/// Where frames come from.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame; false at the end (a live source blocks until one arrives or fails).
  virtual bool next(CameraFrame& out) = 0;
  /// Intrinsics and depth factor of the images.
  virtual const PinholeRgbd& camera() const = 0;
  /// True when next() paces itself (a live camera); false when the driver must pace by the
  /// frame timestamps (a recorded sequence).
  virtual bool live() const = 0;
  /// One line for logs.
  virtual std::string describe() const = 0;
};

/// A TUM-layout folder (io's TumSequence: rgb.txt/depth.txt or associations.txt), read frame by
/// frame. With `loop`, starts over at the end; timestamps go on increasing (each pass is shifted
/// by the sequence's duration plus one frame period).
std::unique_ptr<FrameSource> open_tum_source(const std::string& dir, const PinholeRgbd& camera,
                                             bool loop);
/// All frames of a recorded (not looping) `source` read into memory now, then served from there;
/// with `loop`, over and over, timestamps going on increasing as open_tum_source()'s do. For
/// replaying on the machine that runs SLAM: reading and decoding the files (about a core at
/// 30 Hz for 640x480 PNG colour and depth) is then done before the first frame goes out, and
/// per frame only what a live camera's driver does remains (checking, encoding). Throws Error
/// for a live source, an empty one, or when the images exceed `max_bytes`.
std::unique_ptr<FrameSource> preload_source(std::unique_ptr<FrameSource> source, bool loop,
                                            size_t max_bytes);
/// The first OpenNI2 device (colour registered to depth, mirroring off). Throws Error "no OpenNI2
/// device attached" when there is none, or, in a build without libopenni2, an Error saying so.
std::unique_ptr<FrameSource> open_openni2_source();
/// Whether this build has the OpenNI2 path.
bool have_openni2();

struct CameraDriverOptions {
  double rate = 1.0;                ///< replay speed factor of a recorded sequence (> 0)
  RgbdEncoding encoding;            ///< Lcm.Camera.Compress, Lcm.Camera.JpegQuality
  double max_depth_lag_s = 0.05;    ///< Lcm.Camera.MaxDepthLagS: |t_colour - t_depth| above: stale
  bool drop_suspect_depth = false;  ///< Lcm.Camera.DropRepeated: do not publish flagged frames
  int64_t max_frames = 0;           ///< stop after publishing this many (0: no limit)
  /// utime and depth_utime from the source's own timestamps (a recorded sequence's times, shifted
  /// per --loop pass) instead of the stamp clock (wall) at publishing: a replay at any rate then
  /// carries the recording's times, so velocities keep their true scale and deterministic runs
  /// repeat exactly. Receivers measure ages with their own clock, never with utime.
  bool source_stamps = false;
  void validate() const;
  static CameraDriverOptions from_settings(const Settings& s);
};

/// Verdict of the depth check on one frame.
struct DepthCheck {
  bool repeated = false;  ///< same content, depth timestamp or device index as the previous frame
  bool stale = false;     ///< depth lags the colour by more than the limit
};

/// The repeated/stale depth detector (the state is the previous frame's depth).
class DepthRepeatDetector {
 public:
  explicit DepthRepeatDetector(double max_lag_s) : max_lag_s_(max_lag_s) {}
  DepthCheck check(const CameraFrame& f);
  uint64_t repeated() const { return repeated_; }
  uint64_t stale() const { return stale_; }
  /// Frames that were repeated or stale (or both).
  uint64_t suspect() const { return suspect_; }

 private:
  double max_lag_s_;
  bool have_prev_ = false;
  uint64_t prev_hash_ = 0;
  double prev_t_depth_ = 0;
  int64_t prev_index_ = -1;
  uint64_t repeated_ = 0, stale_ = 0, suspect_ = 0;
};

class CameraDriverNode : public Node {
 public:
  CameraDriverNode(std::shared_ptr<::lcm::LCM> lcm, const CameraDriverOptions& o,
                   std::unique_ptr<FrameSource> source, Clock clock = steady_utime,
                   Clock stamp = wall_utime);
  /// Reads, checks and publishes (or drops) one frame now. False at the end of the source.
  /// The message's utime is the publish time (stamp clock); depth_utime keeps the source's
  /// colour-to-depth offset.
  bool step();
  /// Publishes until the source ends, max_frames, `stop`, or `duration_s` (> 0) of the clock.
  /// A recorded sequence is paced by its timestamps / rate; when the driver falls behind it
  /// publishes at once and re-anchors the schedule (no burst to catch up).
  void run(const std::atomic<bool>& stop, double duration_s = 0);

  /// Calls `fn` from run() every `interval_s` seconds of the clock (0: never); for logs.
  void set_progress(double interval_s, std::function<void()> fn) {
    progress_period_ = interval_s > 0 ? static_cast<int64_t>(interval_s * 1e6) : 0;
    progress_ = std::move(fn);
  }

  uint64_t frames_published() const { return frames_published_; }
  uint64_t frames_dropped() const { return frames_dropped_; }
  const DepthRepeatDetector& detector() const { return detector_; }
  const FrameSource& source() const { return *source_; }
  /// "N frames published, R repeated, S stale, D dropped" for logs.
  std::string summary() const;

 private:
  CameraDriverOptions o_;
  std::unique_ptr<FrameSource> source_;
  DepthRepeatDetector detector_;
  CameraFrame frame_;
  motionslam_lcm::rgbd_frame_t msg_;  // the prepared message of frame_
  bool send_ = false;                 // msg_ is to be published (not dropped)
  int64_t seq_ = 0;
  uint64_t frames_published_ = 0, frames_dropped_ = 0;
  int64_t progress_period_ = 0;
  std::function<void()> progress_;
  bool read_next();
  /// Checks and encodes frame_ into msg_ (or drops it).
  void prepare();
  /// Stamps msg_ with the time now and publishes it.
  void send();
};

}  // namespace lcmio
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// The browser viewer of a System run (rgbd_slam --viewer PORT): after each tracked frame the
/// caller hands frame() the image and the TrackResult; a thread of its own ("ms-viewer") turns
/// the newest of them into the Scene (the frame as JPEG with its keypoint verdicts, the mobile
/// objects) and, every MapIntervalS, a snapshot of the map (keyframes, points coloured by plane
/// label, the corrected trajectory, planes, loops). A Server pushes the changes to browsers; a
/// Recorder writes them, one update per processed frame, into a folder the page replays.
///
/// frame() never waits for the viewer: a frame that comes while the previous one is still being
/// built replaces it (counted in ViewerStats::frames_replaced), so neither a slow browser nor the
/// viewer's own work slows tracking. Its own cost on the tracking thread is measured (offer_ms).

#include <memory>
#include <string>

#include "motionslam/core/rgbd_image.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/timing.h"
#include "motionslam/io/trajectory.h"
#include "motionslam/system/system.h"
#include "motionslam/viewer/scene.h"

namespace motionslam {
namespace viewer {

struct ViewerOptions {
  int port = -1;                   ///< < 0: no server; 0: any free port
  std::string bind = "127.0.0.1";  ///< --viewer-bind
  std::string page_dir;            ///< "" : default_page_dir()
  std::string record_dir;          ///< "" : no recording; else the replay folder to write
  double map_interval_s = 0.2;     ///< Viz.Browser.MapIntervalS: wall time between map snapshots
  double image_scale = 0.5;        ///< Viz.Browser.ImageScale: the frame JPEG size [0.05, 1]
  int jpeg_quality = 70;           ///< Viz.Browser.JpegQuality [1, 100]
  double max_rate_hz = 10;         ///< Viz.Browser.MaxRateHz: updates a second per browser
  /// Throws Error naming the Viz.Browser.* key of the first bad value.
  void validate() const;
  /// Viz.Browser.* of the settings over the defaults (port, bind and folders stay as they are).
  void load(const Settings& settings);
};

struct ViewerStats {
  size_t frames_offered = 0;   ///< frame() calls
  size_t frames_built = 0;     ///< turned into an update
  size_t frames_replaced = 0;  ///< replaced by a newer frame before the viewer got to them
  size_t map_snapshots = 0;
  TimingStats offer_ms;     ///< frame() on the tracking thread
  TimingStats build_ms;     ///< one frame's update on the viewer thread (JPEG, snapshot, record)
  TimingStats snapshot_ms;  ///< the map snapshot alone (part of build_ms; holds the map lock)
  uint64_t clients_connected = 0, updates_sent = 0, bytes_sent = 0;
  size_t recorded_updates = 0;
  uint64_t recorded_bytes = 0;
  /// timings.json's "viewer" object.
  std::string json() const;
};

class SystemViewer {
 public:
  /// Starts the server (options.port >= 0) and the recording (options.record_dir). `frames`: the
  /// sequence length (for the status line); `ground_truth` (may be empty) is drawn aligned to
  /// the map by the first tracked frame. Throws Error when the port cannot be used.
  SystemViewer(const System& slam, const ViewerOptions& options, size_t frames,
               const Trajectory& ground_truth = {});
  ~SystemViewer();
  SystemViewer(const SystemViewer&) = delete;
  SystemViewer& operator=(const SystemViewer&) = delete;

  /// After tracking frame `index`: cheap, never blocks (see the file comment). Call it on the
  /// thread that tracks, between track calls.
  void frame(size_t index, const RgbdImage& image, const TrackResult& result);
  /// After System::shutdown(): the final map, trajectory and status ("final": true), and the
  /// recording written (atomically: the folder appears complete or not at all). The server goes
  /// on serving the final state until destruction.
  void finish();
  /// http://BIND:PORT/ ("" without a server).
  std::string url() const;
  ViewerStats stats() const;
  const Scene& scene() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace viewer
}  // namespace motionslam

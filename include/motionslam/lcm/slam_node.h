// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// SLAM over LCM (program slam_node). Two threads:
///  - the LCM thread (run()/handle()) only checks headers and copies: RGBD_FRAME goes into a
///    newest-only mailbox, SLAM_PLANES answers are matched to the outstanding map-points request
///    by seq; it never waits for decoding or tracking, so nothing queues up inside LCM;
///  - a decoder thread decodes the newest frame's JPEG/PNG (while the worker tracks the previous
///    frame) into a second newest-only mailbox; a frame replaced in either before it was taken is
///    counted as dropped. The frame goes to the worker as soon as its colour is decoded: the
///    depth decodes on a thread of its own meanwhile, and the worker waits for it only after the
///    ORB extraction (SlamBackend::track_deferred), so that decoding the depth (a PNG of noisy
///    depth takes about as long as the extraction) is off the latency path when a core is free.
///    A JPEG colour is decoded to grey only when the backend reads no colour (needs_color());
///  - the worker thread takes the newest frame, tracks it (SlamBackend: System in the program)
///    and publishes SLAM_POSE for every processed frame, FOLLOW_TARGET, MOBILE_OBJECTS (only with
///    a mobile-object hook) and, after map updates, SLAM_MAP_POINTS with a sequence number.
/// At most one map-points request is outstanding: the next waits for the SLAM_PLANES answer with
/// that seq, or for Lcm.Slam.MapRequestTimeoutS; tracking never waits for either.
///
/// Frames: SLAM world = the SLAM map's frame (first camera frame for System: x right, y down,
/// z forward, metres). Robot frame (FOLLOW_TARGET): x forward, y left, z up, on the ground under
/// a level camera (Lcm.Slam.CameraHeightM) that looks along the robot's x axis.

#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motionslam/control/target_choice.h"
#include "motionslam/core/camera.h"
#include "motionslam/core/polling_threads.h"
#include "motionslam/core/se3.h"
#include "motionslam/lcm/mailbox.h"
#include "motionslam/lcm/nested_types.h"
#include "motionslam/lcm/node.h"
#include "motionslam/lcm/rgbd_codec.h"
#include "motionslam/plane/obstacle_ahead.h"
#include "motionslam/plane/plane_segmenter.h"
#include "motionslam_lcm/rgbd_frame_t.hpp"

namespace motionslam {
class Settings;
struct TrackResult;

namespace lcmio {

/// One tracked frame, as the node needs it.
struct SlamFrame {
  bool has_pose = false;
  SE3 T_wc;                  ///< camera -> SLAM world (valid when has_pose)
  int8_t state = 0;          ///< slam_pose_t::STATE_*
  int inliers = 0;           ///< map points used for the pose
  bool map_changed = false;  ///< the map got a keyframe (time to send SLAM_MAP_POINTS)
  /// The map the pose is in: 0, then one more each time the backend starts a new map
  /// (SlamBackend::new_map(); the SLAM world frame restarts with it).
  int32_t map_id = 0;
  /// Time spent tracking this frame (System: TrackTimings::tracking_ms, i.e. ORB extraction,
  /// keypoint filters and pose tracking; not the wait for the depth, nor mobile objects).
  double tracking_ms = 0;
  /// The full result when the backend is System (keypoints, verdicts, outliers), else null;
  /// valid during the hook call only.
  const TrackResult* full = nullptr;
};

/// What the node needs from SLAM; the program uses make_system_backend(), tests a fake.
class SlamBackend {
 public:
  virtual ~SlamBackend() = default;
  /// Tracks one frame (colour BGR8, or grey when needs_color() is false; depth u16 in
  /// `camera.depth_factor` units per metre, at t_s seconds, increasing). Throws Error for a frame
  /// it cannot use (nothing changes).
  virtual SlamFrame track(const DecodedRgbd& images, const PinholeRgbd& camera, double t_s) = 0;
  /// The same with the depth fetched late: `depth()` returns it (it may wait for a decoder) and
  /// is called once, when the backend needs it; its exceptions propagate. The default fetches
  /// it first and calls track().
  virtual SlamFrame track_deferred(const cv::Mat& color, const std::function<cv::Mat()>& depth,
                                   const PinholeRgbd& camera, double t_s) {
    return track(DecodedRgbd{color, depth()}, camera, t_s);
  }
  /// Whether track() reads the colour; when false, a grey image (CV_8UC1) serves as well, and
  /// the node decodes JPEG colour straight to grey. Called from the node's decoder thread, while
  /// the worker tracks: must be thread-safe. The default: true.
  virtual bool needs_color() const { return true; }
  /// The map's points (SLAM world, metres).
  virtual std::vector<Eigen::Vector3f> map_points() = 0;
  /// Drops the map and starts a new one with the next frame (whose camera becomes the new SLAM
  /// world frame; SlamFrame::map_id counts up). Returns false when it cannot (the default).
  virtual bool new_map() { return false; }
  /// Finishes background work; idempotent.
  virtual void shutdown() {}
};

/// motionslam::System behind the interface. The System is built at the first frame, with the
/// settings' Camera.fx/fy/cx/cy/width/height and DepthMapFactor replaced by the frame's (the
/// baseline bf/fx kept); a later frame with other intrinsics or size is refused (Error).
/// needs_color() is true until then, afterwards System::needs_color(). new_map() shuts the
/// System down and builds a new one at the next frame.
std::unique_ptr<SlamBackend> make_system_backend(const Settings& settings);

/// Hook for the mobile-object tracker (make_system_mobile_hook()). Called on the worker thread for
/// every processed frame; returns the moving objects (SLAM world frame) and the index of the one
/// to follow (-1: none). With a hook, the node publishes MOBILE_OBJECTS every frame and
/// FOLLOW_TARGET for the chosen object, converted to the robot frame. Without one (the default),
/// no MOBILE_OBJECTS is published and FOLLOW_TARGET says has_target = 0: no target is invented.
struct MobileObjects {
  std::vector<motionslam_lcm::mobile_object_t> objects;
  int follow = -1;
};
using MobileObjectHook = std::function<MobileObjects(const SlamFrame& frame, int64_t utime)>;

/// The frame's mobile objects as candidates of the follow-target choice (control/target_choice.h).
std::vector<control::TargetCandidate> target_candidates(
    const std::vector<motionslam_lcm::mobile_object_t>& objects);

/// The hook for the System backend: the frame's TrackResult::mobile_objects as MOBILE_OBJECTS
/// (SLAM world frame), the target from a control::TargetChooser(min_speed_mps), reset when the
/// frame's map_id changes. Frames without a full result (another backend) give no objects.
MobileObjectHook make_system_mobile_hook(double min_speed_mps = 0);

struct SlamNodeOptions {
  double map_request_timeout_s = 2.0;  ///< Lcm.Slam.MapRequestTimeoutS
  double map_min_interval_s = 0.5;     ///< Lcm.Slam.MapPointsMinIntervalS
  double camera_height_m = 0.2;        ///< Lcm.Slam.CameraHeightM
  double obstacle_max_age_s = 5.0;     ///< Lcm.Slam.ObstacleMaxAgeS
  /// Lcm.Slam.InputStaleS: after a first frame, no frame for this long (s) -> SLAM_POSE with
  /// STATE_INPUT_STALE (no pose), repeated every 0.5 s while it lasts.
  double input_stale_s = 0.5;
  /// Lcm.Slam.MobileClearanceM: corridor points closer than this (horizontal distance, m) to a
  /// mobile object of the frame do not count for obstacle_ahead (a followed target inside the
  /// corridor would otherwise stop the robot short of its following distance). Corridor points
  /// that the frame's depth image sees through (the nearest depth within 2 pixels of theirs lies
  /// more than 0.15 m + 5 % behind them) do not count either: map points left where a person
  /// stood are not an obstacle once the camera sees the space empty. Nor do points where the
  /// depth image reads nothing within 2 pixels, unless they are nearer than
  /// obstacle_depth_min_m (points triangulated without depth, e.g. on the floor seen at a
  /// grazing angle, a few cm off). Nor do points outside the view or
  /// within 0.1 m of the camera, which the frame cannot confirm (following a person, the robot
  /// drives where the person's stale points are; a real obstacle enters the corridor in view). Nor
  /// do corridor points farther ahead (robot x) than the followed target less this clearance: the
  /// robot stops at its following distance before reaching them.
  double mobile_clearance_m = 0.4;
  /// Lcm.Slam.ObstacleDepthMinM: the depth camera's minimum range (camera z, m). A corridor point
  /// nearer than this with no depth reading around it still counts for obstacle_ahead (the
  /// camera cannot read that near); a farther one does not.
  double obstacle_depth_min_m = 0.5;
  /// Lcm.Slam.TargetMinSpeed: a new FOLLOW_TARGET target must move at least this fast (m/s).
  double target_min_speed_mps = 0.15;
  /// Lcm.Slam.NewMapAfterLostS: tracking lost this long (frame timestamps, s) without
  /// relocalising -> the backend starts a new map (SlamBackend::new_map()): the robot needs its
  /// surroundings, not the old map, to follow, and a robot that stopped where it lost track may
  /// never see a place of the old map again. The planes of the old map are dropped with it.
  /// 0: never (the map is kept however long tracking is lost).
  double new_map_after_lost_s = 1.0;
  ObstacleOptions obstacle;  ///< Planes.Obstacle.*: the corridor ahead of the robot
  /// The first SLAM_MAP_POINTS request is seq_base + 1. -1: the stamp clock's microseconds at
  /// construction, so that a restarted slam_node never takes a late answer to its predecessor's
  /// request for its own.
  int64_t seq_base = -1;
  void validate() const;
  static SlamNodeOptions from_settings(const Settings& s);
};

/// Counters (all since start).
struct SlamNodeStats {
  uint64_t frames_received = 0;        ///< RGBD_FRAME messages decoded into the mailbox
  uint64_t frames_dropped = 0;         ///< replaced in the mailbox before the worker took them
  uint64_t frames_processed = 0;       ///< tracked (a SLAM_POSE each)
  uint64_t frames_undecodable = 0;     ///< JPEG/PNG that did not decode, or a wrong image size
  uint64_t frames_refused = 0;         ///< the backend refused them (e.g. other intrinsics)
  uint64_t map_requests = 0;           ///< SLAM_MAP_POINTS sent
  uint64_t map_answers = 0;            ///< SLAM_PLANES answering the outstanding request
  uint64_t map_timeouts = 0;           ///< requests given up after the timeout
  uint64_t stale_answers = 0;          ///< SLAM_PLANES with another seq (late or foreign)
  uint64_t obstacle_frames = 0;        ///< FOLLOW_TARGET with obstacle_ahead raised
  uint64_t obstacle_stale_frames = 0;  ///< FOLLOW_TARGET with obstacle_stale raised
  uint64_t input_stale_reports = 0;    ///< SLAM_POSE STATE_INPUT_STALE published
  uint64_t mobile_frames = 0;          ///< MOBILE_OBJECTS with at least one object
  uint64_t target_frames = 0;          ///< FOLLOW_TARGET with has_target
  uint64_t new_maps = 0;               ///< maps started after tracking was lost (new_map())
  double wait_ms_mean = 0;             ///< processed frames: receive -> worker start (mailbox), ms
  double decode_ms_mean = 0;           ///< processed frames: JPEG/PNG decoding (both images), ms
  double track_ms_mean = 0;            ///< processed frames: the backend's track() call, ms
  double depth_wait_ms_mean = 0;       ///< processed frames: of that, waiting for the depth, ms
  std::string last_refusal;            ///< why the backend refused the last refused frame
};

class SlamNode : public Node {
 public:
  SlamNode(std::shared_ptr<::lcm::LCM> lcm, const SlamNodeOptions& o,
           std::unique_ptr<SlamBackend> backend, Clock clock = steady_utime,
           Clock stamp = wall_utime);
  /// Stops the worker (if running) and shuts the backend down.
  ~SlamNode() override;

  /// Installs the mobile-object tracker hook (before start_worker()).
  void set_mobile_object_hook(MobileObjectHook hook) { hook_ = std::move(hook); }

  /// Worker step: waits up to `timeout_ms` for a frame, tracks the newest and publishes. Returns
  /// false when no frame came. Called by the worker thread, or directly by a test (without the
  /// threads it decodes the newest frame itself first).
  bool process_next(int timeout_ms);
  void start_worker();
  /// Lets the worker finish its frame and joins it; idempotent.
  void stop_worker();
  /// start_worker(), handles LCM until `stop` (or `duration_s` > 0), stop_worker().
  void run(const std::atomic<bool>& stop, double duration_s = 0);

  SlamNodeStats stats() const;
  /// The outstanding map-points request's seq, -1 when none.
  int64_t outstanding_request() const;
  /// The last published map-points seq (seq base before the first).
  int64_t last_request_seq() const;
  /// "frames N in, P processed, D dropped; map requests ..." for logs (thread-safe).
  std::string summary() const;

 private:
  struct PlanesAnswer {
    std::shared_ptr<const std::vector<Eigen::Vector3f>> points;
    PlaneSegmentation segmentation;
    int64_t recv_utime = 0;
  };
  struct RawFrame {  // a frame as received, waiting for the decoder
    motionslam_lcm::rgbd_frame_t msg;
    int64_t recv_utime = 0;
  };
  struct DecodedDepth {  // the result of a depth decode (empty depth: undecodable, see why)
    cv::Mat depth;
    std::string why;
    double ms = 0;  // time from the start of the frame's decoding
  };
  struct PendingFrame {  // a frame with its colour decoded, waiting for the worker
    int64_t utime = 0, seq = 0, recv_utime = 0;
    PinholeRgbd camera;
    cv::Mat color;
    std::shared_future<DecodedDepth> depth;  // decoding, or done
    double color_ms = 0;                     // colour decoding
  };
  bool on_frame(const motionslam_lcm::rgbd_frame_t& m, int64_t t);
  bool on_planes(const motionslam_lcm::planes_t& m, int64_t t);
  void process(const PendingFrame& m);
  /// Decoder step: the newest raw frame into frames_; false when none came.
  bool decode_next(int timeout_ms);
  void maybe_request_map(int64_t now);
  /// Worker: after the frame's state, starts a new map when tracking has been lost too long.
  void watch_lost(const SlamFrame& f, int64_t utime);
  /// The planes answer if one is younger than obstacle_max_age_s at `t`, else null.
  std::shared_ptr<const PlanesAnswer> fresh_answer(int64_t t) const;
  bool obstacle_ahead(const SlamFrame& f, const std::shared_ptr<const PlanesAnswer>& answer,
                      const std::vector<motionslam_lcm::mobile_object_t>& mobile,
                      const PendingFrame& frame, const cv::Mat& depth, double target_x_m);
  template <class Msg>
  void publish_locked(const std::string& channel, const Msg& m);

  SlamNodeOptions o_;
  ObstacleAheadOptions obstacle_options_;  ///< the obstacle rule's part of o_
  std::unique_ptr<SlamBackend> backend_;
  MobileObjectHook hook_;
  LatestMailbox<RawFrame> raw_;
  LatestMailbox<PendingFrame> frames_;
  PollingThreads workers_;  ///< the decoder (decode_next) and the SLAM worker (process_next)
  mutable std::mutex publish_mutex_;  // publishing (worker) vs the counters in stats_line()

  mutable std::mutex map_mutex_;  // the request state, shared by both threads
  bool map_dirty_ = false;
  int64_t seq_ = 0, outstanding_ = -1, sent_utime_ = 0, last_sent_utime_ = 0;
  bool sent_any_ = false;
  std::shared_ptr<const std::vector<Eigen::Vector3f>> pending_points_;
  std::shared_ptr<const PlanesAnswer> answer_;

  std::atomic<uint64_t> received_{0}, processed_{0}, undecodable_{0}, refused_{0};
  std::atomic<uint64_t> map_requests_{0}, map_answers_{0}, map_timeouts_{0}, stale_answers_{0};
  std::atomic<uint64_t> obstacle_frames_{0}, mobile_frames_{0}, target_frames_{0}, new_maps_{0};
  std::atomic<uint64_t> obstacle_stale_frames_{0};
  std::atomic<int64_t> last_frame_recv_utime_{-1};  ///< node clock; -1: no frame yet
  std::atomic<int64_t> last_frame_utime_{0};        ///< that frame's utime (camera clock)
  int64_t last_stale_report_utime_ = -1;            ///< worker thread only
  std::atomic<int64_t> last_seq_{-1}, last_map_id_{0};
  std::atomic<uint64_t> input_stale_reports_{0};
  /// Publishes SLAM_POSE STATE_INPUT_STALE when no frame came for input_stale_s (worker thread).
  void report_input_stale(int64_t now);
  int64_t lost_since_utime_ = -1;  // worker: first frame of the current loss (frame clock)
  mutable std::mutex timing_mutex_;
  double wait_ms_sum_ = 0, decode_ms_sum_ = 0, track_ms_sum_ = 0, depth_wait_ms_sum_ = 0;
  std::string last_refusal_;
};

}  // namespace lcmio
}  // namespace motionslam

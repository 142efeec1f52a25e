// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Plane segmentation over LCM (program plane_node): SLAM_MAP_POINTS requests in, SLAM_PLANES
/// answers out with the request's seq. The LCM thread only decodes and keeps the newest request
/// (newest-only mailbox: a request replaced before it was segmented is counted as dropped and
/// never answered); a worker thread segments (plane module's PlaneSegmenter) and answers. Memory
/// stays bounded under any burst: one request waiting, one being segmented.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "motionslam/core/polling_threads.h"
#include "motionslam/lcm/mailbox.h"
#include "motionslam/lcm/nested_types.h"
#include "motionslam/lcm/node.h"
#include "motionslam/plane/plane_segmenter.h"
#include "motionslam_lcm/map_points_t.hpp"

namespace motionslam {
class Settings;

namespace lcmio {

struct PlaneNodeOptions {
  PlaneOptions planes;           ///< Planes.*
  int64_t max_points = 1000000;  ///< Lcm.Planes.MaxPoints: larger requests are refused (malformed)
  void validate() const;
  static PlaneNodeOptions from_settings(const Settings& s);
};

/// A segmentation as SLAM_PLANES (labels, inliers as indices into the request, box extents as
/// full side lengths).
motionslam_lcm::planes_t to_lcm(const PlaneSegmentation& seg, int64_t seq, double time_ms,
                                int64_t utime);

struct PlaneNodeStats {
  uint64_t requests = 0;    ///< well-formed requests taken into the mailbox
  uint64_t dropped = 0;     ///< replaced by a newer one before being segmented
  uint64_t answered = 0;    ///< SLAM_PLANES published
  int64_t last_seq = -1;    ///< seq of the last answer
  int64_t newest_seq = -1;  ///< seq of the newest request taken (== last_seq once caught up)
  double last_ms = 0;       ///< its segmentation time
};

class PlaneNode : public Node {
 public:
  PlaneNode(std::shared_ptr<::lcm::LCM> lcm, const PlaneNodeOptions& o, Clock clock = steady_utime,
            Clock stamp = wall_utime);
  ~PlaneNode() override;

  /// Worker step: waits up to `timeout_ms` for a request, segments the newest and answers.
  /// False when none came. Called by the worker thread, or directly by a test.
  bool process_next(int timeout_ms);
  void start_worker();
  void stop_worker();
  /// start_worker(), handles LCM until `stop` (or `duration_s` > 0), stop_worker().
  void run(const std::atomic<bool>& stop, double duration_s = 0);

  PlaneNodeStats stats() const;
  std::string summary() const;

 private:
  PlaneNodeOptions o_;
  PlaneSegmenter segmenter_;
  LatestMailbox<motionslam_lcm::map_points_t> requests_;
  PollingThreads workers_;    ///< the segmentation thread (process_next)
  mutable std::mutex mutex_;  // publishing and the answer counters vs stats()/summary()
  std::atomic<uint64_t> received_{0};
  std::atomic<int64_t> newest_seq_{-1};
  uint64_t answered_ = 0;
  int64_t last_seq_ = -1;
  double last_ms_ = 0;
};

}  // namespace lcmio
}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Running a System over a TUM-layout sequence, as rgbd_slam and the benchmarks do: frame by
/// frame with per-stage timings, optionally timing OpenCV's ORB on the same frames as the
/// reference for speed ratios, then writing the trajectories, the map and timings.json.

#include <functional>
#include <string>

#include "motionslam/core/timing.h"
#include "motionslam/io/tum_sequence.h"
#include "motionslam/system/system.h"

namespace motionslam {

struct SequenceRunOptions {
  size_t max_frames = 0;  ///< 0: all
  /// Also time cv::ORB::detectAndCompute with the same nFeatures, levels and scale factor on
  /// the same grey frame (reference_orb), outside the tracking time.
  bool bench = false;
  /// > 0: the frames arrive as from a camera, at their colour timestamps divided by this factor
  /// (1: real time, 2: twice as fast), the first one when the run starts. The run tracks the
  /// newest frame that has arrived when it is ready for one; frames superseded before that are
  /// dropped (SequenceRunReport::dropped), and it sleeps while no new frame has arrived (the
  /// mapping thread gets that time, as on a robot). 0: every frame, as fast as possible.
  double realtime = 0;
  /// Called after every frame (frame index, total, result).
  std::function<void(size_t, size_t, const TrackResult&)> on_frame;
  /// Called after on_frame with the frame's images too (e.g. for a viewer).
  std::function<void(size_t, const RgbdImage&, const TrackResult&)> on_image;
};

struct SequenceRunReport {
  size_t frames = 0, tracked = 0, lost = 0, relocalizations = 0, keyframes_inserted = 0;
  size_t first_lost = SIZE_MAX;  ///< index of the first frame without a pose after the start
  /// Realtime runs: frames dropped because a newer one had arrived before tracking was ready
  /// (not tracked, no pose), and per tracked frame the time from its arrival to the start of its
  /// tracking (ms; reading the images included).
  size_t dropped = 0;
  /// Frames in which the moving-foreground test found a moving group, and frames with matches
  /// to points it had flagged moving.
  size_t moving_cluster_frames = 0, moving_match_frames = 0;
  /// Frames that could not start the map (too few static keypoints with depth), and the most
  /// such keypoints any of them had against how many were needed (0, 0: none failed).
  size_t frames_without_map = 0;
  int init_points_best = 0, init_needed = 0;
  TimingStats arrival_delay;
  double realtime = 0;  ///< the factor the run used (0: flat out)
  TimingStats orb_extraction, tracking, initial_pose, local_map_tracking, keyframe, mapping,
      reference_orb, image_io;
  /// Per frame: how long tracking waited for the map held by local mapping or loop closing.
  TimingStats map_wait;
  TimingStats mobile;  ///< mobile-object tracker (frames it ran on)
  /// Plane segmentation of the map, one sample per segmentation (Planes.*; either mode).
  TimingStats planes;
  /// Keypoint filters (frames with a filter only): filters, detector + segmenter, dense flow.
  TimingStats filter, inference, flow;
  /// Perception.Async: per result, the inference thread's time; per frame with a result, its
  /// age (ms); frames that had none (or only one older than Perception.MaxAgeS).
  TimingStats inference_worker, inference_age;
  size_t inference_results = 0, frames_without_inference = 0;
  TimingStats filter_removed;  ///< keypoints the filters marked dynamic, per frame
  TimingStats refill;          ///< Filters.Refill: the second extraction, per refilled frame (ms)
  size_t floor_frames = 0,
         floor_restored = 0;  ///< frames where the floor took verdicts back; how many
  double wall_s = 0;          ///< whole run
  double peak_rss_mb = 0;     ///< of the process, at the end of the run
  std::string error;          ///< non-empty when the run stopped at a bad frame
};

/// Tracks the frames of `seq` (stopping at the first frame that cannot be read: report.error).
/// Mapping is finished (System::shutdown) before returning.
SequenceRunReport run_sequence(System& slam, const TumSequence& seq,
                               const SequenceRunOptions& opt = {});

/// timings.json: per stage (orb_extraction, tracking, initial_pose, local_map_tracking, keyframe,
/// mapping,
/// reference_orb when timed, image_io; filter, inference, flow with a keypoint filter, and
/// filter_over_orb_extraction, the ratio of their medians) the count, median, mean, p95 and max in
/// ms, plus frame counts, peak RSS and, with reference_orb, the ratio of the medians.
std::string timings_json(const SequenceRunReport& r);

/// mapping.csv: one row per keyframe local mapping processed (System::mapping_steps()): ids,
/// the work counted when it started, what it did, each step's time (ms) and, on the modelled
/// clock, the frame times (s) it arrived, started and ended.
std::string mapping_csv(const std::vector<MappingStep>& steps);

/// Peak resident set size of this process (MB), from getrusage.
double peak_rss_mb();

}  // namespace motionslam

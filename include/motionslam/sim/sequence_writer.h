// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Writes one synthetic sequence in the TUM RGB-D layout plus ground truth and simulated
/// perception (the layout is listed in write_sequence()). Every file is written atomically and
/// summary.json comes last: a folder without summary.json is incomplete. Bytes depend only on
/// (scenario, seed, frame count), except the timings in summary.json. PNG encoding runs on
/// worker threads (one per core), which changes the speed only.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "motionslam/sim/scenario.h"

namespace motionslam::sim {

/// Ground-truth summary of a written sequence.
struct SequenceSummary {
  struct Object {
    int id = 0;
    std::string kind, class_name;
    double mean_speed_mps = 0, max_speed_mps = 0;
    double visible_frame_fraction = 0;  ///< frames where at least one pixel of it is seen
    double mean_visible_pixels = 0;     ///< over those frames
  };
  /// The real background of a composite (empty sequence: none).
  struct BackgroundInfo {
    std::string sequence;
    int first_index = 0, last_index = 0;  ///< background frames used (equal: still)
    std::string T_bw;                     ///< "tx ty tz qx qy qz qw": scenario world in its frame
    double camera_height_m = 0;           ///< mean camera centre above the scenario's floor
    std::string up, floor;                ///< where they came from (Background::up_source, ...)
  };
  struct Fraction {
    double mean = 0, min = 0, max = 0;
  };
  std::string scenario;
  int frames = 0;
  double fps = 0;
  double duration_s = 0;               ///< last timestamp minus first
  std::string camera_path;             ///< camera path type, or background / background_still
  double camera_path_length_m = 0;     ///< sum of frame-to-frame camera translations
  double camera_max_rotation_deg = 0;  ///< largest rotation from the first camera pose
  std::vector<Object> objects;
  BackgroundInfo background;
  Fraction dynamic_pixel_fraction;  ///< pixels of any moving object / all pixels, per frame
  Fraction person_pixel_fraction;   ///< pixels of people (person, cutout) / all pixels, per frame
  double render_ms = 0;  ///< mean rendering CPU time per frame (ms; a background: reading and
                         ///< compositing its frame too), no file writes
  double total_fps = 0;  ///< frames / wall time of rendering and writing all files (no setup)
  double setup_ms = 0;   ///< building the world (textures), before the first frame

  std::string to_json() const;
  /// A few human-readable lines (make_sequence prints them).
  std::string to_text() const;
};

/// Progress: frames done, frames in all, elapsed seconds.
using ProgressFn = std::function<void(int done, int total, double elapsed_s)>;

/// Timestamp of frame i: t0 + i / fps rounded to whole microseconds, as "1700000000.033333".
std::string frame_timestamp_text(const Scenario& s, int i);

/// Writes the sequence of `scenario` (validated here) into `out_dir`:
///   rgb/TS.png, depth/TS.png (TS: the frame's timestamp; uint16, depth_factor per metre, 0 =
///   none), rgb.txt, depth.txt, associations.txt, groundtruth.txt (T_wc), settings.yaml
///   (motionslam::Settings), scenario.yaml (as used), gt/instances.txt ("id class kind"),
///   gt/masks/TS.png (uint8 id), gt/boxes.txt ("timestamp id u0 v0 u1 v1 visible_pixels"),
///   gt/objects.txt ("timestamp id tx ty tz qx qy qz qw vx vy vz", body pose in the world and
///   linear velocity), perception/classes.txt, perception/detections.txt ("timestamp class
///   confidence u0 v0 u1 v1"), perception/segmentation/TS.png (uint8 class index), summary.json.
/// With a background (scenario.h) the objects are composited into its real frames (z-tested
/// against the real depth; masks and boxes hold only what is seen), the timestamps are the
/// background's, and every pose (groundtruth.txt, gt/objects.txt) is in the background's world
/// frame: groundtruth.txt is its ground truth; summary.json gives T_bw of the scenario's world.
/// `out_dir` may be missing, empty, or an earlier sequence (its files are replaced; anything
/// else in it is an error). Throws Error naming the path for an unwritable folder or a failed
/// write; what was written by then has no summary.json.
SequenceSummary write_sequence(const Scenario& scenario, const std::string& out_dir,
                               const ProgressFn& progress = {});

}  // namespace motionslam::sim

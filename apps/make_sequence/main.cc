// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// make_sequence: writes one synthetic RGB-D dynamic sequence (TUM layout + ground truth +
// simulated perception) from a scenario file, in a synthetic room or composited into a real
// static RGB-D sequence.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/sim/scenario.h"
#include "motionslam/sim/sequence_writer.h"

namespace {
using namespace motionslam;

const char* const kDescription =
    R"(Writes one synthetic RGB-D sequence of a dynamic scene, from a scenario file, in the TUM RGB-D
layout with ground truth and simulated perception beside it. The moving objects are rendered in
a synthetic room, or composited into a real static RGB-D sequence (a scenario with a background
section, e.g. the kitchen_* scenarios over ../shared's 7-Scenes frames):

  DIR/rgb/<ts>.png        colour (BGR PNG)         DIR/depth/<ts>.png  uint16, DepthMapFactor/m
  DIR/rgb.txt, depth.txt, associations.txt        DIR/groundtruth.txt  T_wc of the colour camera
  DIR/settings.yaml       camera settings for rgbd_slam      DIR/scenario.yaml  scenario as used
  DIR/gt/instances.txt    "id class kind"          DIR/gt/masks/<ts>.png  uint8 object id, 0 static
  DIR/gt/boxes.txt        "timestamp id u0 v0 u1 v1 visible_pixels" (inclusive bounds)
  DIR/gt/objects.txt      "timestamp id tx ty tz qx qy qz qw vx vy vz" (world, m, m/s)
  DIR/perception/classes.txt, detections.txt ("timestamp class confidence u0 v0 u1 v1"),
  DIR/perception/segmentation/<ts>.png  uint8 class index (simulated, with noise)
  DIR/summary.json        written last: a folder without it is incomplete

Timestamps are t0 + i/fps rounded to microseconds ("1700000000.033333"). The output depends only
on the scenario, the seed and the frame count (summary.json's timings aside).

With a background the camera follows the real sequence's ground truth (or repeats one real frame:
a still camera), its intrinsics default to 7-Scenes, the timestamps are the real ones (still: t0 +
i/fps), and every pose written (groundtruth.txt, gt/objects.txt) is in the real sequence's world
frame; summary.json gives T_bw, the scenario's world (x along the cameras' mean level viewing
direction, y left, z up, floor at z = 0, up and floor estimated from the real depth) in it. The
real colour and depth are kept; each object pixel is z-tested against the real depth (nearer, or
no real reading: the object's colour, its depth with the sensor's noise and dropout, and its id;
otherwise the real pixel), so masks and boxes hold only what is seen and real foreground hides
objects. Objects of kind cutout are people cut out of real RGB-D frames with their masks (e.g.
../shared's TUM walking_xyz frame), drawn as billboards with their real colour and depth relief.

Scenario file (OpenCV YAML, "%YAML:1.0"; every key optional unless noted; unknown keys and
values out of range are errors; full ranges in include/motionslam/sim/scenario.h):
  name, description, frames, fps, seed (noise only), t0, png_compression
  camera:      fx fy cx cy width height bf th_depth depth_factor   (default: config/synthetic.yaml;
               with a background: 7-Scenes, fx = fy = 585, cx 320, cy 240, 640x480, factor 1000)
  sensor:      depth_noise (x Kinect sigma(z) = 0.0012 + 0.0019 (z-0.4)^2 m; 0 = exact),
               depth_min_m depth_max_m max_incidence_deg edge_dropout edge_jump_m
               color_noise motion_blur_samples exposure_s
  room:        size [x y z], furniture standard|none, boxes [{position, size, yaw_deg}],
               texture_seed (all textures), texels_per_m
  background:  sequence (a TUM-layout folder with groundtruth.txt, relative to the scenario's
               folder), first (first frame), still_frame (-1, or one frame repeated), depth_factor
               (1000), up ([0,0,0] = estimated), camera_height_m (-1 = estimated), hole_fill_px
               (8: real depth holes this small still hide what is behind); then no camera_path
  camera_path: type still|static|xyz|rpy|halfsphere|loop|robot|follow, and per type:
               position look_at (still static xyz rpy halfsphere); jitter_m jitter_deg (static);
               amplitude_m period_s (xyz); amplitude_deg period_s (rpy); radius_m sweep_deg
               sweep_period_s (halfsphere); center radii_m height_m lap_s phase_deg pitch_deg
               look (loop); waypoints speed_mps repeat height_m pitch_deg start_time_s (robot);
               target distance_m height_m pitch_deg (follow: a ground robot behind a person)
  objects:     list; kind person|box|pushed_box|cutout (required), class, texture_seed, height_m
               (person) or size (boxes) or cutout {image depth mask mask_value component fx fy cx
               cy depth_factor max_relief_m scale} (cutout: a real person with its mask; source
               camera default TUM fr3, depth factor 5000), motion static|linear|waypoints|crossing
               and per motion:
               position yaw_deg (static, linear); velocity yaw_rate_dps start_time_s duration_s
               (linear); waypoints speed_mps repeat start_time_s elevation_m (waypoints);
               distance_m speed_mps cross_time_s direction elevation_m (crossing);
               pushed_by push_distance_m contact_m (pushed_box)
  perception:  miss_prob box_jitter_px confidence_min confidence_max false_positives_per_frame
               min_visible_px contour_px segmentation_miss_prob

Exit status: 0 on success, 1 on an error (one line on stderr), 2 on a usage error.)";

int list_scenarios() {
  bool any = false;
  for (const auto& dir : sim::scenario_search_dirs()) {
    const auto names = sim::list_scenarios(dir);
    if (names.empty()) continue;
    any = true;
    std::cout << dir << ":\n";
    for (const auto& n : names) {
      std::string desc;
      try {
        desc = sim::load_scenario(dir + "/" + n + ".yaml").description;
      } catch (const std::exception& e) {
        desc = std::string("(invalid: ") + e.what() + ")";
      }
      std::printf("  %-22s %s\n", n.c_str(), desc.c_str());
    }
  }
  if (!any) std::cout << "no scenario folders found (set MOTIONSLAM_SCENARIO_DIR)\n";
  return 0;
}

int run(int argc, char** argv) {
  ArgParser args("make_sequence", "--scenario NAME|FILE --out DIR [options] | --list | --help",
                 kDescription);
  args.option("scenario", "NAME|FILE",
              "a scenario file, or the name of one in config/scenarios (see --list)");
  args.option("out", "DIR", "output folder: new, empty, or an earlier sequence (replaced)");
  args.option("frames", "N", "number of frames (1..100000; default: the scenario's)");
  args.option("seed", "S", "seed of all noise (0..2147483647; default: the scenario's)");
  args.repeated("set", "KEY=VALUE",
                "override a scenario key before it is checked, e.g. --set "
                "objects.0.speed_mps=0.05 (dotted path; numbers index lists)");
  args.flag("quiet", "no progress lines (the summary is still printed)");
  args.flag("list", "names and descriptions of the shipped scenarios");
  if (!args.parse(argc, argv)) return 0;
  if (args.has("list")) return list_scenarios();
  const std::string scenario_arg = args.require("scenario"), out = args.require("out");
  const long long frames = args.has("frames") ? args.get_int("frames", 1, 100000) : -1;
  const long long seed = args.has("seed") ? args.get_int("seed", 0, 2147483647LL) : -1;
  const bool quiet = args.has("quiet");

  const std::string path = sim::resolve_scenario_path(scenario_arg);
  sim::Scenario s = sim::load_scenario(path, args.get_all("set"));
  if (frames > 0) s.frames = static_cast<int>(frames);
  if (seed >= 0) s.seed = static_cast<uint64_t>(seed);
  s.validate();
  std::cout << "make_sequence: scenario " << s.name << " (" << path << "), " << s.frames
            << " frames, seed " << s.seed << " -> " << out << "\n"
            << std::flush;
  int last_decile = 0;
  const auto progress = [&](int done, int total, double elapsed_s) {
    const int decile = done * 10 / total;
    if (quiet || (decile == last_decile && done != total)) return;
    last_decile = decile;
    std::printf("  frame %d/%d (%3d %%), %.1f s, %.1f frames/s\n", done, total, done * 100 / total,
                elapsed_s, elapsed_s > 0 ? done / elapsed_s : 0.0);
    std::fflush(stdout);
  };
  const sim::SequenceSummary sum = sim::write_sequence(s, out, progress);
  std::cout << sum.to_text() << "wrote " << out << "\n";
  return 0;
}

}  // namespace

// Exit status: 0 on success, 1 on an error, 2 on a usage error (one line on stderr).
int main(int argc, char** argv) {
  return run_main(
      "make_sequence", [&] { return run(argc, argv); }, 2);
}

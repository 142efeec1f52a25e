// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// rgbd_slam: RGB-D SLAM over a TUM-layout sequence; writes the trajectories, the map, timings
// and (with ground truth) ATE / RPE and a plot.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/settings_check.h"
#include "motionslam/core/settings_reference.h"
#include "motionslam/core/text.h"
#include "motionslam/eval/trajectory_eval.h"
#include "motionslam/eval/trajectory_plot.h"
#include "motionslam/motion/mobile_output.h"
#include "motionslam/perception/perception.h"
#include "motionslam/plane/map_planes.h"
#include "motionslam/system/sequence_run.h"
#include "motionslam/system/system.h"
#include "motionslam/viewer/viewer.h"
#include "plane_viz.h"

using namespace motionslam;
namespace fs = std::filesystem;

namespace {

bool looks_like_number(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// Why a frame did not start the map: "" when it did or the map exists.
std::string no_map(const TrackResult& r) {
  if (r.state != TrackingState::NotInitialized || r.init_points >= r.init_needed) return "";
  return cat("  (no map yet: ", r.init_points, " of ", r.init_needed, " keypoints with depth)");
}

// Says when the map could not start and why (once), when it started after all, and, at the end,
// when it never did. Printed also with --quiet: it explains an empty trajectory.
class InitLog {
 public:
  void frame(size_t i, const TrackResult& r) {
    if (started_) return;
    if (r.state != TrackingState::NotInitialized) {
      started_ = true;
      if (failed_ > 0)
        std::fprintf(stderr, "rgbd_slam: the map started at frame %zu, after %zu frames without\n",
                     i, failed_);
      return;
    }
    if (r.init_needed <= 0) return;
    ++failed_;
    best_ = std::max(best_, r.init_points);
    needed_ = r.init_needed;
    if (failed_ == 1)
      std::fprintf(stderr,
                   "rgbd_slam: frame %zu cannot start the map: %d static keypoints with depth, %d "
                   "needed (Tracking.MinInitPoints, or Tracking.MinInitFraction x "
                   "ORBextractor.nFeatures when it is 0); trying the next frames\n",
                   i, r.init_points, r.init_needed);
  }
  void finish() const {
    if (!started_ && failed_ > 0)
      std::fprintf(stderr,
                   "rgbd_slam: the map never started: at most %d static keypoints with depth in "
                   "any of %zu frames, %d needed\n",
                   best_, failed_, needed_);
  }

 private:
  bool started_ = false;
  size_t failed_ = 0;
  int best_ = 0, needed_ = 0;
};

// One status line: a bar on a terminal (rewritten in place), plain lines otherwise.
class Progress {
 public:
  explicit Progress(bool quiet) : tty_(!quiet && isatty(STDERR_FILENO)), quiet_(quiet) {}
  void update(size_t i, size_t n, const TrackResult& r) {
    if (quiet_) return;
    const double fps = (i + 1) / std::max(1e-9, clock_.elapsed_ms() / 1000.0);
    const bool last = i + 1 == n;
    if (tty_) {
      const int width = 30, done = static_cast<int>(width * (i + 1) / std::max<size_t>(n, 1));
      std::fprintf(stderr, "\r[%s%s] %zu/%zu  %5.1f fps  %-15s %4d points%s",
                   std::string(done, '#').c_str(), std::string(width - done, '.').c_str(), i + 1, n,
                   fps, to_string(r.state), r.matches, no_map(r).c_str());
      if (last) std::fputc('\n', stderr);
    } else if ((i + 1) % 100 == 0 || last || i == 0) {
      std::fprintf(stderr, "frame %zu/%zu  %.1f fps  %s  %d points%s\n", i + 1, n, fps,
                   to_string(r.state), r.matches, no_map(r).c_str());
    }
  }

 private:
  Stopwatch clock_;
  bool tty_, quiet_;
};

}  // namespace

int main(int argc, char** argv) {
  return run_main("rgbd_slam", [&]() {
    ArgParser args("rgbd_slam", "--settings FILE --sequence DIR [options]",
                   "RGB-D SLAM over a TUM-layout sequence (rgb.txt, depth.txt, optional\n"
                   "associations and groundtruth.txt). Writes CameraTrajectory.txt,\n"
                   "KeyFrameTrajectory.txt (TUM format), map.ply, timings.json and\n"
                   "mobile_objects.csv; with Planes.Enabled also planes.json (map.ply is\n"
                   "then coloured by plane label); with ground\n"
                   "truth also ate.json and trajectory.png.");
    args.option("settings", "FILE", "settings YAML (ORB-SLAM2 form, e.g. config/TUM3.yaml)");
    args.option("sequence", "DIR", "sequence folder");
    args.option("associations", "FILE",
                "associations file (default: DIR/associations.txt when present, else by "
                "timestamp; 'none' forces timestamps)");
    args.option("out", "DIR", "output folder", "slam_out");
    args.option("max-frames", "N", "track at most N frames (0: all)", "0");
    args.flag("deterministic", "same as --set System.Deterministic=1");
    args.flag("bench", "also time OpenCV's ORB on every frame (reference_orb in timings.json)");
    args.option("realtime", "FACTOR",
                "feed the frames as a camera would, at their timestamps / FACTOR (FACTOR may be "
                "left out: 1); frames that a newer one superseded before tracking was ready are "
                "dropped and counted (0: every frame, flat out)",
                "0");
    args.repeated("set", "KEY=VALUE", "override a setting (repeatable)");
    args.flag("quiet", "no progress output");
    args.option("viz", "DIR",
                "write mobile-object overlays (map points green, mobile-point trails, objects "
                "with velocity arrows, map planes shaded by label) as DIR/NNNNNN.png and "
                "DIR/contact_sheet.png");
    args.option("viz-every", "N", "with --viz: an overlay every N frames", "1");
    args.option("save-map", "FILE", "write the final map to FILE (binary map file)");
    args.option("load-map", "FILE", "start from the map in FILE (tracking relocalises in it)");
    args.flag("localize-only", "with --load-map: track against the map without changing it");
    args.option("viewer", "PORT",
                "serve the browser viewer on PORT while the run goes (0: any free port; the URL "
                "is printed)");
    args.option("viewer-bind", "ADDRESS", "address the viewer listens on", "127.0.0.1");
    args.flag("viewer-hold",
              "with --viewer: keep serving the final state after the run, until "
              "Ctrl-C");
    args.flag("no-viewer-record", "do not write the replay folder OUT/viewer");
    args.flag("print-settings",
              "print the reference of every settings key (type, default, range, meaning; as "
              "docs/settings.md) and exit");
    // --realtime takes an optional factor: without a number after it, 1.
    std::vector<std::string> argv_s(argv, argv + argc);
    for (size_t k = 0; k < argv_s.size(); ++k)
      if (argv_s[k] == "--realtime" &&
          (k + 1 == argv_s.size() || !looks_like_number(argv_s[k + 1])))
        argv_s.insert(argv_s.begin() + static_cast<std::ptrdiff_t>(k + 1), "1");
    std::vector<char*> argv_p;
    for (std::string& a : argv_s) argv_p.push_back(a.data());
    if (!args.parse(static_cast<int>(argv_p.size()), argv_p.data())) return 0;
    if (args.has("print-settings")) {
      std::fputs(settings_reference_markdown().c_str(), stdout);
      return 0;
    }

    Settings settings = Settings::load(args.require("settings"));
    for (const auto& kv : args.get_all("set")) settings.set_assignment(kv);
    for (const std::string& w : settings_warnings(settings))
      std::fprintf(stderr, "warning: %s\n", w.c_str());
    PerceptionOptions::default_data_dir(settings, args.require("sequence"));
    if (args.has("deterministic")) settings.set("System.Deterministic", "1");
    const size_t max_frames = static_cast<size_t>(args.get_int("max-frames", 0, 1LL << 40));

    TumSequenceOptions so;
    if (args.has("associations")) so.associations = args.get("associations");
    so.depth_factor = settings.get_real("DepthMapFactor");
    so.expected_width = settings.get_int("Camera.width");
    so.expected_height = settings.get_int("Camera.height");
    const TumSequence seq = TumSequence::open(args.require("sequence"), so);
    if (seq.size() == 0) throw Error(cat(args.get("sequence"), ": the sequence has no frames"));

    const fs::path out = args.get("out");
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw Error(cat(out.string(), ": cannot create the output folder: ", ec.message()));
    write_text_atomically((out / "settings_used.yaml").string(),
                          settings.to_yaml() + settings_warnings_as_comments(settings));

    if (args.has("localize-only") && !args.has("load-map"))
      throw UsageError("--localize-only needs --load-map FILE");
    if (args.has("viewer-hold") && !args.has("viewer"))
      throw UsageError("--viewer-hold needs --viewer PORT");
    System slam(settings);
    if (args.has("load-map")) slam.load_map(args.get("load-map"));
    if (args.has("localize-only")) slam.set_localize_only(true);
    Progress progress(args.has("quiet"));
    SequenceRunOptions ro;
    ro.max_frames = max_frames;
    ro.bench = args.has("bench");
    ro.realtime = args.get_double("realtime", 0, 1e6);
    std::string mobile_csv = mobile_objects_csv_header();
    const std::string viz_dir = args.has("viz") ? args.get("viz") : "";
    const size_t viz_every = static_cast<size_t>(args.get_int("viz-every", 1, 1LL << 40));
    if (!viz_dir.empty()) {
      fs::create_directories(viz_dir, ec);
      if (ec) throw Error(cat(viz_dir, ": cannot create the --viz folder: ", ec.message()));
    }
    std::vector<cv::Mat> sheet;
    InitLog init_log;
    ro.on_frame = [&](size_t i, size_t n, const TrackResult& r) {
      progress.update(i, n, r);
      init_log.frame(i, r);
      append_mobile_objects_csv(mobile_csv, r.timestamp, r.mobile_objects);
      append_mobile_objects_csv(mobile_csv, r.timestamp, r.mobile_ended);
      if (viz_dir.empty() || i % viz_every != 0) return;
      const RgbdImage img = seq.load(i);
      MobileOverlayInput ov;
      ov.bgr = &img.color;
      cv::Mat shaded;
      if (const std::shared_ptr<const MapPlanes> planes = slam.planes(); planes && r.has_pose) {
        shaded = shade_planes(img.color, *planes, slam.camera(), r.T_wc);
        ov.bgr = &shaded;
      }
      for (size_t k = 0; k < r.keypoints.size(); ++k)
        if (r.verdicts[k] == KeypointVerdict::Matched) ov.map_points.push_back(r.keypoints[k].pt);
      ov.mobile_points = slam.mobile_points();
      ov.objects = r.mobile_objects;
      ov.camera = &slam.camera();
      ov.T_wc = r.T_wc;
      ov.caption = cat("frame ", i, "  t=", format_number(r.timestamp), "  objects ",
                       r.mobile_objects.size());
      const cv::Mat out_img = draw_mobile_overlay(ov);
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", i);
      write_image_atomically((fs::path(viz_dir) / name).string(), out_img);
      const size_t step = std::max<size_t>(viz_every, (n / 12 / viz_every) * viz_every);
      if (i % step == 0 && sheet.size() < 12) sheet.push_back(out_img);
    };
    // The browser viewer: live with --viewer, and the replay folder OUT/viewer.
    std::unique_ptr<viewer::SystemViewer> view;
    if (args.has("viewer") || !args.has("no-viewer-record")) {
      viewer::ViewerOptions vo;
      vo.load(settings);
      vo.port = args.has("viewer") ? static_cast<int>(args.get_int("viewer", 0, 65535)) : -1;
      vo.bind = args.get("viewer-bind");
      if (!args.has("no-viewer-record")) vo.record_dir = (out / "viewer").string();
      const Trajectory no_gt;
      view = std::make_unique<viewer::SystemViewer>(
          slam, vo, max_frames ? std::min(max_frames, seq.size()) : seq.size(),
          seq.has_groundtruth() ? seq.groundtruth() : no_gt);
      if (vo.port >= 0) std::printf("viewer: %s\n", view->url().c_str());
      std::fflush(stdout);
      ro.on_image = [&](size_t i, const RgbdImage& img, const TrackResult& r) {
        view->frame(i, img, r);
      };
    }
    const SequenceRunReport rep = run_sequence(slam, seq, ro);
    init_log.finish();

    // Everything tracked so far is written, even when a bad frame stopped the run.
    slam.save_camera_trajectory((out / "CameraTrajectory.txt").string());
    slam.save_keyframe_trajectory((out / "KeyFrameTrajectory.txt").string());
    // The planes of the final map: they colour map.ply, whose vertex order planes.json indexes.
    if (settings.get_bool("Planes.Enabled")) {
      const std::shared_ptr<const MapPlanes> planes = slam.segment_planes();
      write_text_atomically((out / "planes.json").string(),
                            to_json(planes->segmentation, planes->time_ms));
    }
    slam.save_map_ply((out / "map.ply").string());
    write_text_atomically((out / "timings.json").string(), timings_json(rep));
    write_text_atomically((out / "mobile_objects.csv").string(), mobile_csv);
    write_text_atomically((out / "mapping.csv").string(), mapping_csv(slam.mapping_steps()));
    const LoopStats loops = slam.loop_stats();
    write_text_atomically((out / "loops.json").string(), loops_json(loops));
    if (args.has("save-map")) slam.save_map(args.get("save-map"));
    if (!sheet.empty())
      write_image_atomically((fs::path(viz_dir) / "contact_sheet.png").string(),
                             contact_sheet(sheet, 4, 0.5));
    // Last: the viewer's final state and its replay folder (a failure there loses nothing else).
    if (view) {
      write_text_atomically((out / "viewer_stats.json").string(), view->stats().json() + "\n");
      view->finish();
    }

    const MapSummary ms = slam.map_summary();
    std::printf(
        "frames %zu, tracked %zu, lost %zu, relocalisations %zu; keyframes %zu (%zu inserted, %zu "
        "culled), map points %zu (%zu fused)\n",
        rep.frames, rep.tracked, rep.lost, rep.relocalizations, ms.keyframes,
        rep.keyframes_inserted, ms.keyframes_culled, ms.points, ms.points_fused);
    std::printf(
        "tracking median %.2f ms (ORB extraction %.2f ms), local mapping median %.2f ms/keyframe",
        rep.tracking.median(), rep.orb_extraction.median(),
        rep.mapping.count() ? rep.mapping.median() : 0.0);
    if (rep.reference_orb.count())
      std::printf(", reference ORB %.2f ms (tracking / reference %.2f)", rep.reference_orb.median(),
                  rep.tracking.median() / rep.reference_orb.median());
    std::printf("; peak RSS %.0f MB\n", rep.peak_rss_mb);
    if (rep.realtime > 0)
      std::printf(
          "realtime x%s: %zu frames dropped (a newer one had arrived), arrival to tracking "
          "median %.2f ms, max %.2f ms\n",
          format_number(rep.realtime).c_str(), rep.dropped,
          rep.arrival_delay.count() ? rep.arrival_delay.median() : 0.0,
          rep.arrival_delay.count() ? rep.arrival_delay.max() : 0.0);
    std::printf("loops closed %zu", loops.loops.size());
    for (const LoopEvent& e : loops.loops) {
      std::printf(" [frame %llu with frame %llu, moved %.3f m",
                  static_cast<unsigned long long>(e.kf_frame_id),
                  static_cast<unsigned long long>(e.loop_frame_id), e.correction_m);
      if (e.global_ba)
        std::printf("; global BA %zu keyframes, %zu points, %.2f -> %.2f px", e.global_ba_keyframes,
                    e.global_ba_points, e.global_ba_rmse_px[0], e.global_ba_rmse_px[1]);
      else if (e.global_ba_aborted)
        std::printf("; global BA aborted");
      std::printf("]");
    }
    std::printf("\n");

    if (seq.has_groundtruth() && rep.tracked >= 3) {
      const Trajectory est = slam.camera_trajectory();
      const TrajectoryEvaluation ev = evaluate_trajectory(seq.groundtruth(), est);
      write_text_atomically((out / "ate.json").string(), to_json(ev));
      write_trajectory_plot((out / "trajectory.png").string(), seq.groundtruth(), est, ev,
                            "rgbd_slam");
      std::printf("ATE RMSE %.4f m (%zu poses), RPE %.4f m / %.3f deg per second\n",
                  ev.ate.trans.rmse, ev.pairs.size(), ev.rpe.trans.rmse, ev.rpe.rot_deg.rmse);
    }
    if (view) {
      const viewer::ViewerStats vs = view->stats();
      std::printf(
          "viewer: %zu of %zu frames built (median %.2f ms, on the tracking thread %.3f ms), %llu "
          "bytes to %llu browsers",
          vs.frames_built, vs.frames_offered, vs.build_ms.median(), vs.offer_ms.median(),
          static_cast<unsigned long long>(vs.bytes_sent),
          static_cast<unsigned long long>(vs.clients_connected));
      if (!args.has("no-viewer-record"))
        std::printf("; replay: open %s/index.html", (out / "viewer").string().c_str());
      std::printf("\n");
    }
    std::printf("results in %s\n", out.string().c_str());
    std::fflush(stdout);
    if (view && args.has("viewer-hold")) {
      std::printf("viewer: serving the final state at %s; Ctrl-C to stop\n", view->url().c_str());
      std::fflush(stdout);
      wait_for_interrupt();
    }
    if (!rep.error.empty()) throw Error(cat("stopped at frame ", rep.frames, ": ", rep.error));
    return 0;
  });
}

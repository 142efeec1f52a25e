// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// slam_bench: motionslam against OpenCV contrib's RGB-D odometry on the same frames, in one run.
//
//   slam_bench --settings config/sevenscenes.yaml --sequence DIR [--max-frames N] [--json OUT]
//
// For every frame: our tracking time (extraction included), our ORB extraction time, and the
// time of cv::ORB::detectAndCompute with the same nFeatures / levels / scale (reference_orb);
// then cv::rgbd::RgbdOdometry and RgbdICPOdometry, frame to frame and chained. ATE of all three
// by our evaluator (evo's conventions), peak RSS of the process after our run. Speed is reported
// as ratios of medians measured in this run, never as absolute pass/fail.
#include <cstdio>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>
#include <sstream>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/eval/trajectory_eval.h"
#include "motionslam/system/sequence_run.h"

using namespace motionslam;

namespace {

struct PeerResult {
  std::string name;
  Trajectory trajectory;
  TimingStats time;
  size_t failures = 0;  ///< frames where compute() returned false (pose held)
};

SE3 to_se3(const cv::Mat& Rt) {
  Mat4 M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = Rt.at<double>(r, c);
  return SE3::from_matrix(M);
}

// Chained frame-to-frame odometry: T_w_cur = T_w_prev * (T_cur_prev)^-1, OpenCV's Rt mapping
// the previous frame's points into the current one.
PeerResult run_peer(const std::string& name, const cv::Ptr<cv::rgbd::Odometry>& odo,
                    const TumSequence& seq, size_t n) {
  PeerResult res;
  res.name = name;
  cv::Mat prev_gray, prev_depth;
  SE3 T_wc;
  for (size_t i = 0; i < n; ++i) {
    const RgbdImage img = seq.load(i);
    cv::Mat gray;
    cv::cvtColor(img.color, gray, cv::COLOR_BGR2GRAY);
    cv::Mat depth = img.depth_m.clone();
    depth.setTo(std::numeric_limits<float>::quiet_NaN(), depth == 0);
    if (i > 0) {
      cv::Mat Rt;
      Stopwatch sw;
      const bool ok = odo->compute(prev_gray, prev_depth, cv::Mat(), gray, depth, cv::Mat(), Rt);
      res.time.add(sw.elapsed_ms());
      if (ok && !Rt.empty()) {
        const SE3 T_cur_prev = to_se3(Rt);
        if (T_cur_prev.is_finite()) T_wc = T_wc * T_cur_prev.inverse();
      } else {
        ++res.failures;
      }
    }
    res.trajectory.stamps.push_back(img.timestamp);
    res.trajectory.poses.push_back(T_wc);
    prev_gray = gray;
    prev_depth = depth;
  }
  return res;
}

std::string stats_json(const TimingStats& t) {
  if (t.count() == 0) return "null";
  return cat("{\"median\": ", format_number(t.median()), ", \"mean\": ", format_number(t.mean()),
             ", \"p95\": ", format_number(t.percentile(95)), "}");
}

}  // namespace

int main(int argc, char** argv) {
  return run_main("slam_bench", [&]() {
    ArgParser args("slam_bench", "--settings FILE --sequence DIR [options]",
                   "motionslam tracking against OpenCV's RgbdOdometry and RgbdICPOdometry on the\n"
                   "same frames, in one run: ATE of each, speed ratios, peak memory.");
    args.option("settings", "FILE", "settings YAML");
    args.option("sequence", "DIR", "TUM-layout sequence with groundtruth.txt");
    args.option("max-frames", "N", "frames to use (0: all)", "0");
    args.repeated("set", "KEY=VALUE", "override a setting");
    args.flag("no-peers", "skip the OpenCV odometries");
    args.option("json", "FILE", "write the results as JSON");
    args.option("opencv-threads", "N",
                "OpenCV's internal worker threads (resize, blur, FAST); 1 keeps tracking and the "
                "reference ORB on one thread, as the speed target is stated",
                "1");
    if (!args.parse(argc, argv)) return 0;
    cv::setNumThreads(static_cast<int>(args.get_int("opencv-threads", 0, 256)));

    Settings settings = Settings::load(args.require("settings"));
    for (const auto& kv : args.get_all("set")) settings.set_assignment(kv);
    TumSequenceOptions so;
    so.depth_factor = settings.get_real("DepthMapFactor");
    so.expected_width = settings.get_int("Camera.width");
    so.expected_height = settings.get_int("Camera.height");
    const TumSequence seq = TumSequence::open(args.require("sequence"), so);
    if (!seq.has_groundtruth()) throw Error(cat(args.get("sequence"), ": no groundtruth.txt"));
    size_t n = static_cast<size_t>(args.get_int("max-frames", 0, 1LL << 40));
    if (n == 0 || n > seq.size()) n = seq.size();

    // Ours first, so that peak RSS is ours (the peers keep two frames).
    System slam(settings);
    SequenceRunOptions ro;
    ro.max_frames = n;
    ro.bench = true;
    const SequenceRunReport rep = run_sequence(slam, seq, ro);
    if (!rep.error.empty()) throw Error(rep.error);
    const Trajectory ours = slam.camera_trajectory();
    const TrajectoryEvaluation ev = evaluate_trajectory(seq.groundtruth(), ours);

    std::vector<PeerResult> peers;
    if (!args.has("no-peers")) {
      const cv::Mat K = slam.camera().K();
      cv::Mat Kf;
      K.convertTo(Kf, CV_32F);
      peers.push_back(run_peer("RgbdOdometry", cv::rgbd::RgbdOdometry::create(Kf), seq, n));
      peers.push_back(run_peer("RgbdICPOdometry", cv::rgbd::ICPOdometry::create(Kf), seq, n));
    }

    const double ratio = rep.tracking.median() / rep.reference_orb.median();
    std::printf("sequence %s, %zu frames (%zu tracked, %zu lost), OpenCV threads %d\n\n",
                seq.dir().c_str(), n, rep.tracked, rep.lost, cv::getNumThreads());
    std::printf("| method | ATE RMSE (m) | poses | time per frame median (ms) |\n");
    std::printf("|---|---|---|---|\n");
    std::printf("| motionslam | %.4f | %zu | %.2f (tracking) |\n", ev.ate.trans.rmse,
                ev.pairs.size(), rep.tracking.median());
    std::ostringstream pj;
    for (const auto& p : peers) {
      const TrajectoryEvaluation pe = evaluate_trajectory(seq.groundtruth(), p.trajectory);
      std::printf("| OpenCV %s | %.4f | %zu | %.2f |\n", p.name.c_str(), pe.ate.trans.rmse,
                  pe.pairs.size(), p.time.median());
      pj << ",\n    {\"name\": \"" << p.name
         << "\", \"ate_rmse_m\": " << format_number(pe.ate.trans.rmse)
         << ", \"failures\": " << p.failures << ", \"time_ms\": " << stats_json(p.time) << "}";
    }
    std::printf(
        "\nORB extraction median %.2f ms, reference cv::ORB %.2f ms (ours / reference %.2f)\n",
        rep.orb_extraction.median(), rep.reference_orb.median(),
        rep.orb_extraction.median() / rep.reference_orb.median());
    std::printf(
        "tracking median %.2f ms = %.2f x reference ORB; local-map tracking %.2f ms; mapping "
        "%.1f ms per keyframe\n",
        rep.tracking.median(), ratio, rep.local_map_tracking.median(),
        rep.mapping.count() ? rep.mapping.median() : 0.0);
    std::printf("peak RSS %.0f MB\n", rep.peak_rss_mb);

    if (args.has("json")) {
      std::ostringstream o;
      o << "{\n  \"sequence\": \"" << seq.dir() << "\",\n  \"frames\": " << n
        << ",\n  \"tracked\": " << rep.tracked << ",\n  \"lost\": " << rep.lost
        << ",\n  \"ate_rmse_m\": " << format_number(ev.ate.trans.rmse)
        << ",\n  \"tracking_ms\": " << stats_json(rep.tracking)
        << ",\n  \"orb_extraction_ms\": " << stats_json(rep.orb_extraction)
        << ",\n  \"reference_orb_ms\": " << stats_json(rep.reference_orb)
        << ",\n  \"local_map_tracking_ms\": " << stats_json(rep.local_map_tracking)
        << ",\n  \"mapping_ms\": " << stats_json(rep.mapping)
        << ",\n  \"tracking_over_reference_orb\": " << format_number(ratio)
        << ",\n  \"peak_rss_mb\": " << format_number(rep.peak_rss_mb) << ",\n  \"peers\": [";
      std::string peers_text = pj.str();
      if (!peers_text.empty()) peers_text = peers_text.substr(1);
      o << peers_text << "\n  ]\n}\n";
      write_text_atomically(args.get("json"), o.str());
    }
    return 0;
  });
}

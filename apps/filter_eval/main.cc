// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// filter_eval: evaluates keypoint filters.
//   filter_eval run  --settings F --sequence DIR --out DIR [--set K=V]... : SLAM over a synthetic
//       sequence; keypoint precision / recall of "dynamic" against the ground-truth masks, ATE,
//       RPE, filter and inference time over ORB extraction; writes metrics.json and trajectories.
//   filter_eval real --settings F --data DIR --out DIR : detector + segmenter bbox_reduction on
//   real
//       frames with person masks (mask 0 = person); IoU, overlay images, inference times.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"
#include "motionslam/eval/trajectory_eval.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/filter/keypoint_filter.h"
#include "motionslam/perception/perception.h"
#include "motionslam/system/sequence_run.h"
#include "motionslam/system/system.h"

using namespace motionslam;
namespace fs = std::filesystem;

namespace {

std::string join_strings(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ",") + x;
  return out;
}

Settings load_settings(const ArgParser& args) {
  Settings s = Settings::load(args.require("settings"));
  for (const auto& kv : args.get_all("set")) s.set_assignment(kv);
  if (args.has("deterministic")) s.set("System.Deterministic", "1");
  return s;
}

int run_sequence_eval(const ArgParser& args) {
  Settings s = load_settings(args);
  const std::string dir = args.require("sequence");
  PerceptionOptions::default_data_dir(s, dir);
  TumSequenceOptions so;
  so.depth_factor = s.get_real("DepthMapFactor");
  const TumSequence seq = TumSequence::open(dir, so);
  const GroundTruthMasks gt(dir);
  const fs::path out = args.get("out");
  fs::create_directories(out);
  System slam(s);
  KeypointScore score;
  std::map<std::string, size_t> by_source;
  // Per source: marks on truly dynamic / truly static keypoints (where false positives come from).
  std::map<std::string, std::pair<size_t, size_t>> source_tp_fp;
  std::vector<int8_t> truth;
  SequenceRunOptions ro;
  ro.max_frames = static_cast<size_t>(args.get_int("max-frames", 0, 1LL << 40));
  // Per frame (frames.csv): what the filter marked and what reached the pose. "matched_moving"
  // are keypoints on a mover that the pose used: the ones that can drag the camera.
  std::ostringstream csv;
  csv << "frame,timestamp,state,keypoints,moving,tp,fp,fn,matched,matched_moving,"
         "position_outliers_moving,moving_cluster\n";
  ro.on_frame = [&](size_t i, size_t, const TrackResult& r) {
    std::vector<uint8_t> st(r.verdicts.size());
    for (size_t k = 0; k < st.size(); ++k) st[k] = r.verdicts[k] != KeypointVerdict::Dynamic;
    const KeypointScore before = score;
    score.add(r.keypoints, st, gt.moving_mask(r.timestamp), 2, &truth);
    size_t moving = 0, matched = 0, matched_moving = 0, outlier_moving = 0;
    for (size_t k = 0; k < r.verdicts.size() && k < truth.size(); ++k) {
      moving += truth[k] == 1;
      matched += r.verdicts[k] == KeypointVerdict::Matched;
      matched_moving += truth[k] == 1 && r.verdicts[k] == KeypointVerdict::Matched;
      outlier_moving += truth[k] == 1 && r.verdicts[k] == KeypointVerdict::PositionOutlier;
    }
    csv << i << ',' << format_number(r.timestamp) << ',' << to_string(r.state) << ','
        << r.keypoints.size() << ',' << moving << ',' << score.tp - before.tp << ','
        << score.fp - before.fp << ',' << score.fn - before.fn << ',' << matched << ','
        << matched_moving << ',' << outlier_moving << ',' << (r.moving_cluster ? 1 : 0) << '\n';
    for (size_t k = 0; k < r.dynamic_source.size(); ++k) {
      const FilterId f = r.dynamic_source[k];
      if (f == FilterId::None) continue;
      ++by_source[to_string(f)];
      auto& c = source_tp_fp[to_string(f)];
      if (k < truth.size() && truth[k] == 1) ++c.first;
      if (k < truth.size() && truth[k] == 0) ++c.second;
    }
  };
  const SequenceRunReport rep = run_sequence(slam, seq, ro);
  slam.save_camera_trajectory((out / "CameraTrajectory.txt").string());
  write_text_atomically((out / "timings.json").string(), timings_json(rep));
  write_text_atomically((out / "frames.csv").string(), csv.str());
  std::ostringstream j;
  j << "{\n  \"sequence\": \"" << fs::path(dir).filename().string() << "\",\n  \"filter\": \""
    << join_strings(s.get_strings("Filters.Type")) << "\",\n  \"frames\": " << rep.frames
    << ",\n  \"tracked\": " << rep.tracked << ",\n  \"lost\": " << rep.lost;
  double ate = -1;
  if (seq.has_groundtruth() && rep.tracked >= 3) {
    const TrajectoryEvaluation ev =
        evaluate_trajectory(seq.groundtruth(), slam.camera_trajectory());
    ate = ev.ate.trans.rmse;
    j << ",\n  \"ate_rmse_m\": " << format_number(ev.ate.trans.rmse)
      << ",\n  \"rpe_trans_rmse_m\": " << format_number(ev.rpe.trans.rmse)
      << ",\n  \"rpe_rot_rmse_deg\": " << format_number(ev.rpe.rot_deg.rmse)
      << ",\n  \"poses_evaluated\": " << ev.pairs.size();
  }
  j << ",\n  \"keypoints\": {\"tp\": " << score.tp << ", \"fp\": " << score.fp
    << ", \"fn\": " << score.fn << ", \"tn\": " << score.tn
    << ", \"ambiguous\": " << score.ambiguous
    << ", \"precision\": " << format_number(score.precision())
    << ", \"recall\": " << format_number(score.recall()) << "}";
  j << ",\n  \"dynamic_by_source\": {";
  bool first = true;
  for (const auto& [k, v] : by_source)
    j << (first ? "" : ", ") << "\"" << k << "\": " << v, first = false;
  j << "},\n  \"tp_fp_by_source\": {";
  first = true;
  for (const auto& [k, v] : source_tp_fp)
    j << (first ? "" : ", ") << "\"" << k << "\": [" << v.first << ", " << v.second << "]",
        first = false;
  j << "}";
  const double orb = rep.orb_extraction.median();
  j << ",\n  \"orb_extraction_median_ms\": " << format_number(orb);
  if (rep.filter.count() > 0 && orb > 0)
    j << ",\n  \"filter_median_ms\": " << format_number(rep.filter.median())
      << ",\n  \"filter_over_orb\": " << format_number(rep.filter.median() / orb)
      << ",\n  \"inference_over_orb\": " << format_number(rep.inference.median() / orb)
      << ",\n  \"flow_over_orb\": " << format_number(rep.flow.median() / orb);
  j << "\n}\n";
  write_text_atomically((out / "metrics.json").string(), j.str());
  std::printf("%s %s: ATE %.4f m, keypoints precision %.3f recall %.3f, tracked %zu/%zu\n",
              fs::path(dir).filename().c_str(), join_strings(s.get_strings("Filters.Type")).c_str(),
              ate, score.precision(), score.recall(), rep.tracked, rep.frames);
  if (!rep.error.empty()) throw Error(rep.error);
  return 0;
}

// Real frames: rgb/<ts>.png, mask/<ts>.png (0 = person).
int run_real(const ArgParser& args) {
  Settings s = load_settings(args);
  const fs::path data = args.require("data");
  const fs::path out = args.get("out");
  fs::create_directories(out);
  PerceptionOptions po = PerceptionOptions::from_settings(s);
  PerceptionNeeds needs;
  needs.detector = needs.segmenter = true;
  if (po.flow_type != "none") needs.flow = true;
  Perception perception(po, needs);
  const int thr = s.get_int("Filters.BboxReduction.ThresholdPx");
  OrbExtractor orb(OrbOptions::from_settings(s));
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(data / "rgb")) frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  if (frames.empty()) throw Error(cat(data.string(), "/rgb: no frames"));
  std::ostringstream j;
  j << "{\n  \"frames\": [\n";
  size_t inter_all = 0, union_all = 0;
  cv::Mat prev_gray;
  for (size_t f = 0; f < frames.size(); ++f) {
    const cv::Mat bgr = cv::imread(frames[f].string(), cv::IMREAD_COLOR);
    const cv::Mat mask =
        cv::imread((data / "mask" / frames[f].filename()).string(), cv::IMREAD_GRAYSCALE);
    if (bgr.empty() || mask.empty())
      throw Error(cat(frames[f].string(), ": image or mask unreadable"));
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    double t = 0;
    parse_number(frames[f].stem().string(), t);
    // Timing: ORB extraction and the networks on the same frame (3 rounds, median).
    std::vector<double> orb_ms, det_ms, seg_ms, flow_ms, red_ms;
    PerceptionResult seen;
    cv::Mat dyn;
    for (int round = 0; round < 3; ++round) {
      Stopwatch sw;
      const OrbFeatures feats = orb.extract(gray);
      orb_ms.push_back(sw.elapsed_ms());
      seen = perception.run(bgr, gray, prev_gray.empty() ? gray : prev_gray, t + round * 1e-3);
      det_ms.push_back(seen.detector_ms);
      seg_ms.push_back(seen.segmenter_ms);
      flow_ms.push_back(seen.flow_ms);
      sw.restart();
      dyn = bbox_reduction_mask(seen, bgr.size(), thr);
      red_ms.push_back(sw.elapsed_ms());
    }
    auto med = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const cv::Mat truth = mask == 0;
    const size_t inter = static_cast<size_t>(cv::countNonZero(dyn & truth));
    const size_t uni = static_cast<size_t>(cv::countNonZero(dyn | truth));
    inter_all += inter;
    union_all += uni;
    const double iou = uni ? static_cast<double>(inter) / uni : 0;
    // Overlay: dynamic pixels red, the provided mask's outline green, boxes yellow.
    cv::Mat overlay = bgr.clone();
    overlay.setTo(cv::Scalar(0, 0, 255), dyn);
    cv::addWeighted(bgr, 0.5, overlay, 0.5, 0, overlay);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(truth.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(overlay, contours, -1, cv::Scalar(0, 255, 0), 2);
    for (const auto& d : seen.detections)
      if (d.dynamic) cv::rectangle(overlay, d.box, cv::Scalar(0, 255, 255), 2);
    const std::string png = (out / ("overlay_" + frames[f].stem().string() + ".jpg")).string();
    cv::imwrite(png, overlay);
    int people = 0;
    for (const auto& d : seen.detections) people += d.dynamic;
    j << "    {\"frame\": \"" << frames[f].filename().string()
      << "\", \"iou\": " << format_number(iou) << ", \"dynamic_detections\": " << people
      << ", \"orb_ms\": " << format_number(med(orb_ms))
      << ", \"detector_ms\": " << format_number(med(det_ms))
      << ", \"segmenter_ms\": " << format_number(med(seg_ms))
      << ", \"flow_ms\": " << format_number(med(flow_ms))
      << ", \"bbox_reduction_mask_ms\": " << format_number(med(red_ms)) << "}"
      << (f + 1 < frames.size() ? "," : "") << "\n";
    std::printf(
        "%s: IoU %.3f (%d people boxes); ORB %.1f ms, detector %.1f ms (%.2fx), "
        "segmenter %.1f ms (%.2fx), flow %.1f ms (%.2fx)\n",
        frames[f].filename().c_str(), iou, people, med(orb_ms), med(det_ms),
        med(det_ms) / med(orb_ms), med(seg_ms), med(seg_ms) / med(orb_ms), med(flow_ms),
        med(flow_ms) / med(orb_ms));
    prev_gray = gray;
  }
  const double iou_all = union_all ? static_cast<double>(inter_all) / union_all : 0;
  j << "  ],\n  \"iou_all\": " << format_number(iou_all) << ",\n  \"detector\": \""
    << po.detector_model << "\",\n  \"segmenter\": \"" << po.segmenter_model
    << "\",\n  \"threshold_px\": " << thr << "\n}\n";
  write_text_atomically((out / "real_iou.json").string(), j.str());
  std::printf("IoU over all frames %.3f\n", iou_all);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return run_main("filter_eval", [&]() {
    ArgParser args(
        "filter_eval", "run|real [options]",
        "run: SLAM with the configured keypoint filter over a synthetic sequence; keypoint\n"
        "precision/recall against the ground-truth masks, ATE, RPE, cost (metrics.json).\n"
        "real: detector + segmenter bbox_reduction on real frames with person masks\n"
        "(DATA/rgb, DATA/mask, 0 = person): IoU, overlay PNGs, inference times.");
    args.positionals(1);
    args.option("settings", "FILE", "settings YAML");
    args.option("sequence", "DIR", "run: synthetic sequence folder (make_sequence)");
    args.option("data", "DIR", "real: folder with rgb/ and mask/");
    args.option("out", "DIR", "output folder", "filter_eval_out");
    args.option("max-frames", "N", "run: at most N frames (0: all)", "0");
    args.flag("deterministic", "same as --set System.Deterministic=1");
    args.repeated("set", "KEY=VALUE", "override a setting (repeatable)");
    if (!args.parse(argc, argv)) return 0;
    if (args.positional().size() != 1) throw Error("filter_eval: give 'run' or 'real'");
    const std::string cmd = args.positional()[0];
    if (cmd == "run") return run_sequence_eval(args);
    if (cmd == "real") return run_real(args);
    throw Error(cat("filter_eval: unknown command '", cmd, "' (run | real)"));
  });
}

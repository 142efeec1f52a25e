// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/system/sequence_run.h"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam {

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

SequenceRunReport run_sequence(System& slam, const TumSequence& seq,
                               const SequenceRunOptions& opt) {
  SequenceRunReport rep;
  const size_t n = opt.max_frames > 0 ? std::min(opt.max_frames, seq.size()) : seq.size();
  cv::Ptr<cv::ORB> ref_orb;
  if (opt.bench) {
    const Settings& s = slam.settings();
    ref_orb = cv::ORB::create(s.get_int("ORBextractor.nFeatures"),
                              static_cast<float>(s.get_real("ORBextractor.scaleFactor")),
                              s.get_int("ORBextractor.nLevels"), 31, 0, 2, cv::ORB::HARRIS_SCORE,
                              31, s.get_int("ORBextractor.iniThFAST"));
  }
  if (!(opt.realtime >= 0) || !std::isfinite(opt.realtime))
    throw Error("run_sequence: the realtime factor must be a finite number >= 0");
  rep.realtime = opt.realtime;
  Stopwatch wall;
  // Realtime: frame i arrives at (t_rgb(i) - t_rgb(0)) / factor seconds into the run.
  const auto arrival_ms = [&](size_t i) {
    return (seq.entry(i).t_rgb - seq.entry(0).t_rgb) * 1000.0 / opt.realtime;
  };
  bool started = false;
  for (size_t i = 0; i < n; ++i) {
    if (opt.realtime > 0) {
      // The newest frame that has arrived; the ones before it are gone, as from a camera.
      double now = wall.elapsed_ms();
      size_t newest = i;
      while (newest + 1 < n && arrival_ms(newest + 1) <= now) ++newest;
      rep.dropped += newest - i;
      i = newest;
      if (arrival_ms(i) > now) {
        std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(arrival_ms(i) - now));
        now = wall.elapsed_ms();
      }
      rep.arrival_delay.add(std::max(0.0, now - arrival_ms(i)));
    }
    RgbdImage img;
    Stopwatch io;
    try {
      img = seq.load(i);
    } catch (const Error& e) {
      rep.error = e.what();
      break;
    }
    rep.image_io.add(io.elapsed_ms());
    const TrackResult r = slam.track(img);
    ++rep.frames;
    rep.orb_extraction.add(r.timings.orb_extraction_ms);
    rep.tracking.add(r.timings.tracking_ms);
    if (r.timings.initial_pose_ms > 0) rep.initial_pose.add(r.timings.initial_pose_ms);
    if (r.timings.local_map_ms > 0) rep.local_map_tracking.add(r.timings.local_map_ms);
    if (r.timings.keyframe_ms > 0) rep.keyframe.add(r.timings.keyframe_ms);
    rep.map_wait.add(r.timings.map_wait_ms);
    if (r.timings.mobile_ms > 0) rep.mobile.add(r.timings.mobile_ms);
    if (r.timings.filter_ms > 0) {
      rep.filter.add(r.timings.filter_ms);
      rep.inference.add(r.timings.inference_ms);
      rep.flow.add(r.timings.flow_ms);
      rep.filter_removed.add(static_cast<double>(r.timings.filter_removed));
      rep.floor_frames += r.timings.filter_restored > 0;
      if (r.timings.refill_ms > 0) rep.refill.add(r.timings.refill_ms);
      rep.floor_restored += r.timings.filter_restored;
      if (r.timings.inference_worker_ms > 0) {
        ++rep.inference_results;
        rep.inference_worker.add(r.timings.inference_worker_ms);
      }
      if (r.timings.inference_age_ms >= 0)
        rep.inference_age.add(r.timings.inference_age_ms);
      else
        ++rep.frames_without_inference;
    }
    if (r.has_pose) {
      ++rep.tracked;
      started = true;
    } else if (started) {
      ++rep.lost;
      if (rep.first_lost == SIZE_MAX) rep.first_lost = i;
    }
    if (r.state == TrackingState::Relocalized) ++rep.relocalizations;
    if (r.new_keyframe) ++rep.keyframes_inserted;
    rep.moving_cluster_frames += r.moving_cluster;
    rep.moving_match_frames += r.moving_matches > 0;
    if (r.state == TrackingState::NotInitialized && r.init_points < r.init_needed) {
      ++rep.frames_without_map;
      rep.init_points_best = std::max(rep.init_points_best, r.init_points);
      rep.init_needed = r.init_needed;
    }
    if (ref_orb) {
      cv::Mat gray;
      cv::cvtColor(img.color, gray, cv::COLOR_BGR2GRAY);
      std::vector<cv::KeyPoint> kps;
      cv::Mat desc;
      Stopwatch sw;
      ref_orb->detectAndCompute(gray, cv::noArray(), kps, desc);
      rep.reference_orb.add(sw.elapsed_ms());
    }
    if (opt.on_frame) opt.on_frame(i, n, r);
    if (opt.on_image) opt.on_image(i, img, r);
  }
  slam.shutdown();
  // Per keyframe, from the mapper (threaded: measured there; deterministic: measured on the
  // calling thread, or the cost model's times with Mapping.ModelledTime).
  rep.mapping = slam.mapping_timings();
  rep.planes = slam.plane_timings();
  rep.wall_s = wall.elapsed_ms() / 1000.0;
  rep.peak_rss_mb = peak_rss_mb();
  return rep;
}

namespace {
void stage(std::ostringstream& o, const char* name, const TimingStats& t, bool comma) {
  o << "    \"" << name << "\": " << to_json(t) << (comma ? "," : "") << "\n";
}
}  // namespace

std::string timings_json(const SequenceRunReport& r) {
  std::ostringstream o;
  o << "{\n  \"unit\": \"ms\",\n  \"frames\": " << r.frames << ",\n  \"tracked\": " << r.tracked
    << ",\n  \"lost\": " << r.lost << ",\n  \"relocalizations\": " << r.relocalizations
    << ",\n  \"keyframes_inserted\": " << r.keyframes_inserted
    << ",\n  \"realtime\": " << format_number(r.realtime) << ",\n  \"dropped\": " << r.dropped
    << ",\n  \"moving_cluster_frames\": " << r.moving_cluster_frames
    << ",\n  \"moving_match_frames\": " << r.moving_match_frames
    << ",\n  \"frames_without_map\": " << r.frames_without_map
    << ",\n  \"init_points_best\": " << r.init_points_best
    << ",\n  \"init_needed\": " << r.init_needed << ",\n  \"wall_s\": " << format_number(r.wall_s)
    << ",\n  \"peak_rss_mb\": " << format_number(r.peak_rss_mb) << ",\n";
  if (r.reference_orb.count() > 0 && r.reference_orb.median() > 0)
    o << "  \"tracking_over_reference_orb\": "
      << format_number(r.tracking.median() / r.reference_orb.median()) << ",\n"
      << "  \"orb_extraction_over_reference_orb\": "
      << format_number(r.orb_extraction.median() / r.reference_orb.median()) << ",\n";
  if (r.filter.count() > 0 && r.orb_extraction.median() > 0)
    o << "  \"filter_over_orb_extraction\": "
      << format_number(r.filter.median() / r.orb_extraction.median()) << ",\n"
      << "  \"inference_over_orb_extraction\": "
      << format_number(r.inference.median() / r.orb_extraction.median()) << ",\n"
      << "  \"flow_over_orb_extraction\": "
      << format_number(r.flow.median() / r.orb_extraction.median()) << ",\n";
  if (r.filter.count() > 0)
    o << "  \"inference_results\": " << r.inference_results << ",\n  \"inference_rate_hz\": "
      << format_number(r.wall_s > 0 ? static_cast<double>(r.inference_results) / r.wall_s : 0)
      << ",\n  \"frames_without_inference\": " << r.frames_without_inference << ",\n"
      << "  \"filter_removed_keypoints\": {\"median\": " << format_number(r.filter_removed.median())
      << ", \"mean\": " << format_number(r.filter_removed.mean())
      << ", \"max\": " << format_number(r.filter_removed.max()) << "},\n"
      << "  \"floor_frames\": " << r.floor_frames << ",\n  \"floor_restored\": " << r.floor_restored
      << ",\n  \"refill_frames\": " << r.refill.count()
      << ",\n  \"refill_ms\": " << to_json(r.refill) << ",\n";
  if (r.mobile.count() > 0 && r.orb_extraction.median() > 0)
    o << "  \"mobile_over_orb_extraction\": "
      << format_number(r.mobile.median() / r.orb_extraction.median()) << ",\n";
  if (r.planes.count() > 0 && r.orb_extraction.median() > 0)
    o << "  \"planes_over_orb_extraction\": "
      << format_number(r.planes.median() / r.orb_extraction.median()) << ",\n";
  o << "  \"stages\": {\n";
  stage(o, "orb_extraction", r.orb_extraction, true);
  stage(o, "tracking", r.tracking, true);
  stage(o, "initial_pose", r.initial_pose, true);
  stage(o, "local_map_tracking", r.local_map_tracking, true);
  stage(o, "keyframe", r.keyframe, true);
  stage(o, "mapping", r.mapping, true);
  stage(o, "map_wait", r.map_wait, true);
  if (r.reference_orb.count() > 0) stage(o, "reference_orb", r.reference_orb, true);
  if (r.filter.count() > 0) {
    stage(o, "filter", r.filter, true);
    stage(o, "inference", r.inference, true);
    stage(o, "flow", r.flow, true);
    if (r.inference_worker.count() > 0) stage(o, "inference_worker", r.inference_worker, true);
    if (r.inference_age.count() > 0) stage(o, "inference_age", r.inference_age, true);
  }
  if (r.mobile.count() > 0) stage(o, "mobile", r.mobile, true);
  if (r.planes.count() > 0) stage(o, "planes", r.planes, true);
  if (r.arrival_delay.count() > 0) stage(o, "arrival_delay", r.arrival_delay, true);
  stage(o, "image_io", r.image_io, false);
  o << "  }\n}\n";
  return o.str();
}

std::string mapping_csv(const std::vector<MappingStep>& steps) {
  std::ostringstream o;
  o << "kf_id,frame_id,triangulation_pairs,fusion_points,ba_observations,neighbours,"
       "neighbours_triangulated,fused,adjusted,ba_aborted,ba_iterations,triangulation_ms,"
       "fusion_ms,ba_ms,total_ms,arrival_s,start_s,end_s\n";
  for (const MappingStep& m : steps)
    o << m.kf_id << ',' << m.frame_id << ',' << m.work.triangulation_pairs << ','
      << m.work.fusion_points << ',' << m.work.ba_observations << ',' << m.neighbours << ','
      << m.neighbours_triangulated << ',' << m.fused << ',' << m.adjusted << ',' << m.ba_aborted
      << ',' << m.ba_iterations << ',' << format_number(m.triangulation_ms) << ','
      << format_number(m.fusion_ms) << ',' << format_number(m.ba_ms) << ','
      << format_number(m.total_ms) << ',' << format_number(m.arrival_s) << ','
      << format_number(m.start_s) << ',' << format_number(m.end_s) << '\n';
  return o.str();
}

}  // namespace motionslam

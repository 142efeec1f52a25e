// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// pipeline_probe: a listener for the multi-process pipeline test and the latency figure. Counts
// the pipeline's channels and, at SIGINT/SIGTERM (or --duration), prints one "key value" per
// line: frames, frames with a pose, planes answers matching requests, motor commands, and the
// latency from RGBD_FRAME publish (its utime, the camera computer's wall clock) to the SLAM_POSE /
// FOLLOW_TARGET of that frame as received here, next to slam_node's tracking time of those
// frames. That latency is true only when the clocks agree; *_local_* latencies use this
// computer's clock alone (the frame's arrival here to its pose's or target's arrival here, matched
// by seq and utime), and camera_clock_ahead_ms is the median of utime minus arrival time (the
// camera's clock offset, less the transport time).
#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/lcm/channels.h"
#include "motionslam/lcm/nested_types.h"
#include "motionslam/lcm/node.h"
#include "motionslam_lcm/follow_target_t.hpp"
#include "motionslam_lcm/map_points_t.hpp"
#include "motionslam_lcm/mbot_motor_command_t.hpp"
#include "motionslam_lcm/rgbd_frame_t.hpp"
#include "motionslam_lcm/slam_pose_t.hpp"

using namespace motionslam;
using namespace motionslam::lcmio;

namespace {
class Probe : public Node {
 public:
  explicit Probe(std::shared_ptr<::lcm::LCM> lc) : Node(std::move(lc)) {
    subscribe<motionslam_lcm::rgbd_frame_t>(channels::kRgbdFrame,
                                            [this](const motionslam_lcm::rgbd_frame_t& m, int64_t) {
                                              const int64_t now = wall_utime();
                                              frame_transport_ms.push_back((now - m.utime) * 1e-3);
                                              arrival_by_seq.emplace(m.seq, now);
                                              arrival_by_utime.emplace(m.utime, now);
                                              return true;
                                            });
    subscribe<motionslam_lcm::slam_pose_t>(
        channels::kSlamPose, [this](const motionslam_lcm::slam_pose_t& m, int64_t) {
          const int64_t now = wall_utime();
          if (arrival_by_utime.count(m.utime)) pose_latency_ms.push_back((now - m.utime) * 1e-3);
          if (m.state != motionslam_lcm::slam_pose_t::STATE_INPUT_STALE) {
            const auto a = arrival_by_seq.find(m.frame_seq);
            if (a != arrival_by_seq.end()) pose_local_ms.push_back((now - a->second) * 1e-3);
          }
          tracking_ms.push_back(m.tracking_ms);
          if (m.state == motionslam_lcm::slam_pose_t::STATE_OK ||
              m.state == motionslam_lcm::slam_pose_t::STATE_RELOCALISED)
            posed.insert(m.frame_seq);
          frames_dropped = m.frames_dropped;
          maps = std::max(maps, m.map_id + 1);
          events.push_back(cat("pose ", wall_utime(), " ", int(m.state), " ", m.map_id));
          if (pose_samples.empty() || m.utime - pose_samples.back().utime >= 500000 ||
              m.state != pose_samples.back().state)
            pose_samples.push_back(m);
          return true;
        });
    subscribe<motionslam_lcm::follow_target_t>(
        channels::kFollowTarget, [this](const motionslam_lcm::follow_target_t& m, int64_t) {
          const int64_t now = wall_utime();
          if (arrival_by_utime.count(m.utime)) target_latency_ms.push_back((now - m.utime) * 1e-3);
          const auto a = arrival_by_utime.find(m.utime);
          if (a != arrival_by_utime.end()) target_local_ms.push_back((now - a->second) * 1e-3);
          ++targets;
          obstacles += m.obstacle_ahead;
          stale_obstacles += m.obstacle_stale;
          events.push_back(cat("target ", now, " ", int(m.obstacle_stale), " ",
                               int(m.obstacle_ahead), " ", int(m.has_target), " ", m.target_id, " ",
                               m.x, " ", m.y, " ", m.utime));
          if (target_samples.empty() || m.utime - target_samples.back().utime >= 2000000)
            target_samples.push_back(m);
          return true;
        });
    subscribe<motionslam_lcm::map_points_t>(channels::kSlamMapPoints,
                                            [this](const motionslam_lcm::map_points_t& m, int64_t) {
                                              requests.insert(m.seq);
                                              return true;
                                            });
    subscribe<motionslam_lcm::planes_t>(
        channels::kSlamPlanes, [this](const motionslam_lcm::planes_t& m, int64_t) {
          if (requests.count(m.seq)) ++answers;
          planes_last = m.n_planes;
          events.push_back(cat("planes ", wall_utime(), " ", m.n_planes));
          planes_last_seq = m.seq;
          return true;
        });
    subscribe<motionslam_lcm::mbot_motor_command_t>(
        channels::kMotorCommand, [this](const motionslam_lcm::mbot_motor_command_t& m, int64_t) {
          ++commands;
          moving += m.trans_v != 0 || m.angular_v != 0;
          events.push_back(
              cat("motor ", wall_utime(), " ", int(m.trans_v != 0 || m.angular_v != 0)));
          return true;
        });
  }
  std::set<int64_t> posed, requests;
  std::map<int64_t, int64_t> arrival_by_seq, arrival_by_utime;  // frame -> arrival here (us)
  std::vector<double> pose_local_ms, target_local_ms;           // this computer's clock only
  /// "pose T state map_id", "motor T moving", "target T obstacle_stale obstacle_ahead
  /// has_target id x y utime" and "planes T n_planes" lines, T = wall-clock receive time (us).
  std::vector<std::string> events;
  std::vector<double> pose_latency_ms, target_latency_ms, tracking_ms;
  int32_t maps = 0;                                       // maps SLAM_POSE named (map_id + 1)
  std::vector<motionslam_lcm::slam_pose_t> pose_samples;  // every 0.5 s and at state changes
  std::vector<double> frame_transport_ms;                 // RGBD_FRAME publish to its arrival here
  int64_t stale_obstacles = 0;
  int64_t targets = 0, obstacles = 0, answers = 0, commands = 0, moving = 0, planes_last = -1;
  int64_t planes_last_seq = -1;
  int64_t frames_dropped = 0;
  std::vector<motionslam_lcm::follow_target_t> target_samples;  // one FOLLOW_TARGET every 2 s
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * double(v.size() - 1) + 0.5))];
}

/// "NAME_LABEL_ms V" for each (label, quantile) of `v` (-1 when empty).
void print_quantiles(const std::string& name, const std::vector<double>& v,
                     const std::vector<std::pair<const char*, double>>& qs) {
  for (const auto& [label, q] : qs)
    std::printf("%s_%s_ms %.2f\n", name.c_str(), label, quantile(v, q));
}
}  // namespace

int main(int argc, char** argv) {
  return run_main(
      "pipeline_probe",
      [&]() {
        ArgParser args("pipeline_probe", "[options]", "Counts and latencies of the pipeline.");
        args.option("lcm-url", "URL", "LCM provider", kDefaultLcmUrl);
        args.option("duration", "S", "stop after S seconds (0: at SIGINT/SIGTERM)", "0");
        args.option("burst", "N", "after 0.5 s, publish N SLAM_MAP_POINTS as fast as possible",
                    "0");
        args.option("points", "P", "points per burst request", "2000");
        args.option("events", "FILE",
                    "write every SLAM_POSE and MBOT_MOTOR_COMMAND with its receive time (wall "
                    "clock, us) to FILE at the end",
                    "");
        args.option("garbage", "N",
                    "after 0.5 s, publish N random and N truncated messages on each pipeline "
                    "channel (never on MBOT_MOTOR_COMMAND)",
                    "0");
        if (!args.parse(argc, argv)) return 0;
        const long long burst = args.get_int("burst", 0, 1000000);
        const long long points = args.get_int("points", 0, 10000000);
        const long long garbage = args.get_int("garbage", 0, 1000000);
        install_stop_signals();
        auto lc = connect(args.get("lcm-url"));
        Probe p(lc);
        if (burst > 0 || garbage > 0) p.run(stop_requested(), 10.0, 0.5);
        if (garbage > 0) {
          std::mt19937 rng(7);
          const char* chans[] = {channels::kRgbdFrame,  channels::kSlamMapPoints,
                                 channels::kSlamPlanes, channels::kFollowTarget,
                                 channels::kEncoders,   channels::kSlamPose};
          motionslam_lcm::map_points_t mp{};
          mp.n = 1000;
          mp.xyz.assign(1000, {0.f, 0.f, 0.f});
          std::vector<uint8_t> real(static_cast<size_t>(mp.getEncodedSize()));
          mp.encode(real.data(), 0, static_cast<int>(real.size()));
          for (long long i = 0; i < garbage; ++i)
            for (const char* ch : chans) {
              std::vector<uint8_t> b(rng() % 3000);
              for (auto& x : b) x = static_cast<uint8_t>(rng());
              lc->publish(ch, b.data(), static_cast<unsigned>(b.size()));
              // A real message cut short: right fingerprint, missing tail.
              lc->publish(ch, real.data(), static_cast<unsigned>(rng() % real.size()));
            }
          std::printf("garbage_sent %lld\n", garbage * 2 * 6);
        }
        if (burst > 0) {
          // A plane (z = 0) and a wall (x = 2), the same points in every request.
          motionslam_lcm::map_points_t m{};
          for (long long i = 0; i < points; ++i) {
            const float a = float(i % 100) * 0.04f, b = float(i / 100 % 100) * 0.03f;
            m.xyz.push_back(i % 2 ? std::vector<float>{a - 2, b - 1.5f, 0.0f}
                                  : std::vector<float>{2.0f, a - 2, b});
          }
          m.n = static_cast<int32_t>(m.xyz.size());
          std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
          for (long long s = 1; s <= burst; ++s) {
            m.seq = s;
            m.utime = wall_utime();
            m.encode(buf.data(), 0, static_cast<int>(buf.size()));
            lc->publish(channels::kSlamMapPoints, buf.data(), static_cast<unsigned>(buf.size()));
          }
          std::printf("burst_sent %lld\n", burst);
        }
        p.run(stop_requested(), 10.0, args.get_double("duration", 0, 1e9));
        std::printf("frames %zu\nframes_with_pose %zu\nposes %zu\nframes_dropped %lld\n",
                    p.arrival_by_utime.size(), p.posed.size(), p.tracking_ms.size(),
                    static_cast<long long>(p.frames_dropped));
        std::printf("stale_obstacle_frames %lld\n", static_cast<long long>(p.stale_obstacles));
        std::printf("targets %lld\nobstacle_frames %lld\nmap_requests %zu\nplanes_answers %lld\n",
                    static_cast<long long>(p.targets), static_cast<long long>(p.obstacles),
                    p.requests.size(), static_cast<long long>(p.answers));
        std::printf("maps %d\n", p.maps);
        std::printf("planes_last_seq %lld\n", static_cast<long long>(p.planes_last_seq));
        std::printf("motor_commands %lld\nmoving_commands %lld\nmalformed %llu\n",
                    static_cast<long long>(p.commands), static_cast<long long>(p.moving),
                    static_cast<unsigned long long>(p.malformed_total()));
        const std::vector<std::pair<const char*, double>> mid = {
            {"median", 0.5}, {"p90", 0.9}, {"p95", 0.95}, {"min", 0}};
        print_quantiles("pose_latency", p.pose_latency_ms, mid);
        print_quantiles("target_latency", p.target_latency_ms, mid);
        print_quantiles("pose_latency_local", p.pose_local_ms, mid);
        print_quantiles("target_latency_local", p.target_local_ms, mid);
        print_quantiles("tracking", p.tracking_ms, mid);
        std::printf("frame_transport_median_ms %.2f\n", quantile(p.frame_transport_ms, 0.5));
        std::printf("camera_clock_ahead_ms %.2f\n", -quantile(p.frame_transport_ms, 0.5));
        std::printf("poses_matched_local %zu\ntargets_matched_local %zu\n", p.pose_local_ms.size(),
                    p.target_local_ms.size());
        if (!args.get("events").empty()) {
          std::string text;
          for (const std::string& e : p.events) text += e + "\n";
          write_text_atomically(args.get("events"), text);
        }
        // Seconds of the frames' clock since the first sample.
        for (const auto& m : p.target_samples)
          std::printf("target_sample %.3f has %d id %d x %.2f y %.2f vx %.2f vy %.2f obstacle %d\n",
                      (m.utime - p.target_samples.front().utime) * 1e-6, int(m.has_target),
                      int(m.target_id), m.x, m.y, m.vx, m.vy, int(m.obstacle_ahead));
        for (const auto& m : p.pose_samples)
          std::printf("pose_sample %.3f state %d map %d inliers %d tracking_ms %.1f dropped %d\n",
                      (m.utime - p.pose_samples.front().utime) * 1e-6, int(m.state), int(m.map_id),
                      int(m.n_inliers), m.tracking_ms, int(m.frames_dropped));
        // Tracking state over time (0 not initialised, 1 ok, 2 lost, 3 relocalised): the pose
        // samples hold every change (the first sample is the first pose).
        for (size_t i = 0; i < p.pose_samples.size(); ++i)
          if (i == 0 || p.pose_samples[i].state != p.pose_samples[i - 1].state)
            std::printf("state_change %.3f %d\n",
                        (p.pose_samples[i].utime - p.pose_samples.front().utime) * 1e-6,
                        int(p.pose_samples[i].state));
        return 0;
      },
      2);
}

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// segment_planes: multi-plane RANSAC segmentation of a point cloud (e.g. the map.ply rgbd_slam
// writes): prints the planes, optionally writes them as JSON and the cloud coloured by label.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"
#include "motionslam/io/ply.h"
#include "motionslam/plane/plane_segmenter.h"

using namespace motionslam;

namespace {

Eigen::Vector3f parse_up(const std::string& text, const std::string& option) {
  std::vector<double> v;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double x = 0;
    if (!parse_number(item, x))
      throw UsageError(cat(option, ": '", text, "' is not three numbers X,Y,Z"));
    v.push_back(x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 3) throw UsageError(cat(option, ": '", text, "' is not three numbers X,Y,Z"));
  const Eigen::Vector3f up = Eigen::Vector3d(v[0], v[1], v[2]).cast<float>();
  if (!(up.norm() > 0)) throw UsageError(cat(option, ": the direction must not be zero"));
  return up;
}

Eigen::Matrix<uint8_t, 3, 1> colour_of(PlaneLabel label) {
  switch (label) {
    case PlaneLabel::Ground:
      return {60, 170, 60};
    case PlaneLabel::Wall:
      return {70, 110, 220};
    case PlaneLabel::Horizontal:
      return {235, 150, 40};
    case PlaneLabel::Unlabelled:
      break;
  }
  return {180, 80, 180};
}

}  // namespace

int main(int argc, char** argv) {
  return run_main(
      "segment_planes",
      [&]() {
        ArgParser args(
            "segment_planes", "IN.ply [--up X,Y,Z] [--json OUT.json] [options]",
            "Finds the planes of a point cloud (PLY, e.g. the map.ply of rgbd_slam) with "
            "RANSAC and\nlabels them ground, wall, horizontal or unlabelled against the "
            "up direction.\nSettings: the Planes.* keys (and System.Seed) of --config, "
            "then --set.");
        args.positionals(1);
        args.option("up", "X,Y,Z",
                    "up direction in the cloud's frame (default: Planes.Up, else estimated); "
                    "maps of a level camera's first frame: 0,-1,0");
        args.option("up-hint", "X,Y,Z",
                    "rough up that the estimate refines when --up is not given (default: "
                    "Planes.UpHint); maps in a roughly level first camera frame: 0,-1,0");
        args.option("json", "FILE",
                    "write the planes as JSON (time_ms, planes[] with normal, d, label, inliers, "
                    "inlier_indices)");
        args.option("ply", "FILE",
                    "write the cloud coloured by label, with the plane index (-1: none) as label");
        args.option("config", "FILE", "settings file (Planes.*)");
        args.repeated("set", "KEY=VALUE", "override a settings key, e.g. --set Planes.MaxPlanes=5");
        if (!args.parse(argc, argv)) return 0;
        if (args.positional().size() != 1) throw UsageError("expected one input file IN.ply");
        const std::string in = args.positional()[0];

        Settings settings = args.has("config") ? Settings::load(args.get("config")) : Settings();
        for (const auto& a : args.get_all("set")) settings.set_assignment(a);
        PlaneOptions options = PlaneOptions::from_settings(settings);
        if (args.has("up")) options.up = parse_up(args.get("up"), "--up");
        if (args.has("up-hint")) options.up_hint = parse_up(args.get("up-hint"), "--up-hint");
        const PlaneSegmenter segmenter(options);

        PointCloud cloud = read_ply(in);
        Stopwatch sw;
        const PlaneSegmentation seg = segmenter.segment(cloud.xyz);
        const double time_ms = sw.elapsed_ms();

        std::printf("%s: %zu points (%zu invalid), %zu planes, %zu non-planar, %.2f ms\n",
                    in.c_str(), cloud.size(), seg.invalid.size(), seg.planes.size(),
                    seg.non_planar.size(), time_ms);
        std::printf("up %s (%s)\n",
                    seg.up.norm() > 0
                        ? cat(format_number(seg.up.x()), ",", format_number(seg.up.y()), ",",
                              format_number(seg.up.z()))
                              .c_str()
                        : "unknown",
                    seg.up_estimated ? "estimated" : "given");
        std::printf("%4s %-11s %8s %26s %9s %26s %18s\n", "#", "label", "inliers", "normal",
                    "d (m)", "centroid (m)", "extent (m)");
        for (size_t k = 0; k < seg.planes.size(); ++k) {
          const Plane& p = seg.planes[k];
          std::printf(
              "%4zu %-11s %8zu (%7.4f, %7.4f, %7.4f) %9.4f (%7.3f, %7.3f, %7.3f) %8.3f x %-8.3f\n",
              k, to_string(p.label), p.inliers.size(), p.normal.x(), p.normal.y(), p.normal.z(),
              p.d, p.centroid.x(), p.centroid.y(), p.centroid.z(), 2 * p.box.half_size.x(),
              2 * p.box.half_size.y());
        }

        if (args.has("json")) write_text_atomically(args.get("json"), to_json(seg, time_ms));
        if (args.has("ply")) {
          const std::vector<int> plane_of = seg.point_plane(cloud.size());
          cloud.label.assign(plane_of.begin(), plane_of.end());
          cloud.rgb.assign(cloud.size(), Eigen::Matrix<uint8_t, 3, 1>(128, 128, 128));
          for (size_t i = 0; i < cloud.size(); ++i)
            if (plane_of[i] >= 0) cloud.rgb[i] = colour_of(seg.planes[plane_of[i]].label);
          write_ply(args.get("ply"), cloud, "segment_planes: colour by plane label");
        }
        return 0;
      },
      2);
}

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The table of every settings key. A module that reads a new key adds it here (with type,
// default, range and a one-line meaning), which is what makes unknown keys detectable and the
// effective settings printable.
#include <algorithm>

#include "motionslam/core/settings.h"
#include "settings_schema_parts.h"

namespace motionslam {
using schema_detail::kInf;
using schema_detail::number;
using schema_detail::required_real;

namespace {
std::vector<KeySpec> base_schema() {
  using K = ValueKind;
  return {
      // ---- ORB-SLAM2 keys (same names, same meaning) ----
      required_real("Camera.fx", 1e-6, 1e6, "focal length x (pixels)"),
      required_real("Camera.fy", 1e-6, 1e6, "focal length y (pixels)"),
      required_real("Camera.cx", -1e6, 1e6, "principal point x (pixels)"),
      required_real("Camera.cy", -1e6, 1e6, "principal point y (pixels)"),
      number("Camera.k1", K::Real, "0", -kInf, kInf, "radial distortion k1"),
      number("Camera.k2", K::Real, "0", -kInf, kInf, "radial distortion k2"),
      number("Camera.p1", K::Real, "0", -kInf, kInf, "tangential distortion p1"),
      number("Camera.p2", K::Real, "0", -kInf, kInf, "tangential distortion p2"),
      number("Camera.k3", K::Real, "0", -kInf, kInf, "radial distortion k3"),
      number("Camera.width", K::Int, "640", 16, 16384, "image width (pixels)"),
      number("Camera.height", K::Int, "480", 16, 16384, "image height (pixels)"),
      number("Camera.fps", K::Real, "30", 0.1, 1000, "frame rate (frames/s)"),
      required_real("Camera.bf", 1e-6, 1e7,
                    "virtual stereo baseline times fx (m * pixels), for u_r = u - bf / z"),
      number("Camera.RGB", K::Int, "1", 0, 1,
             "1: colour handed over through the API is RGB, 0: BGR (files are read as BGR)"),
      number("ThDepth", K::Real, "40", 1e-3, 1e4,
             "close/far depth threshold in baselines (close if z < ThDepth * bf / fx)"),
      number("DepthMapFactor", K::Real, "5000", 1e-6, 1e7,
             "raw depth units per metre (TUM 5000, 7-Scenes 1000)"),
      number("Camera.MaxDepthM", K::Real, "20", 0.1, 1000,
             "depth readings beyond this are no readings (m); a raw 65535 is never a reading"),
      number("ORBextractor.nFeatures", K::Int, "1000", 16, 100000, "ORB features per image"),
      number("ORBextractor.scaleFactor", K::Real, "1.2", 1.001, 4.0, "pyramid scale factor"),
      number("ORBextractor.nLevels", K::Int, "8", 1, 32, "pyramid levels"),
      number("ORBextractor.iniThFAST", K::Int, "20", 1, 255, "FAST threshold, first try"),
      number("ORBextractor.minThFAST", K::Int, "7", 1, 255, "FAST threshold, fallback"),
      // ---- motionslam's own sections ----
      number("System.Deterministic", K::Bool, "0", 0, 1,
             "1: run mapping and loop closing in order on the calling thread, so that the same "
             "input gives a bit-identical trajectory"),
      number("System.Seed", K::Int, "0", 0, 4294967295.0,
             "seed of every random choice (RANSAC, sampling)"),
      // ---- the browser viewer (rgbd_slam --viewer, the viewer program) ----
      number("Viz.Browser.MapIntervalS", K::Real, "0.2", 0.01, 60,
             "wall time between the viewer's map snapshots (s; each holds the map lock briefly)"),
      number("Viz.Browser.ImageScale", K::Real, "0.5", 0.05, 1,
             "size of the frame image the viewer sends and records, relative to the camera's"),
      number("Viz.Browser.JpegQuality", K::Int, "70", 1, 100, "JPEG quality of that image"),
      number("Viz.Browser.MaxRateHz", K::Real, "10", 0.1, 1000,
             "at most this many updates a second to each browser (a slow one gets fewer)"),
  };
}
}  // namespace

const std::vector<KeySpec>& settings_schema() {
  static const std::vector<KeySpec> schema = [] {
    std::vector<KeySpec> all = base_schema();
    for (const auto& part : {schema_part_tracking(), schema_part_planes(), schema_part_control(),
                             schema_part_filters(), schema_part_loop()})
      all.insert(all.end(), part.begin(), part.end());
    const auto mobile = schema_part_mobile();
    all.insert(all.end(), mobile.begin(), mobile.end());
    return all;
  }();
  return schema;
}

const KeySpec* find_key_spec(const std::string& key) {
  const auto& s = settings_schema();
  auto it = std::find_if(s.begin(), s.end(), [&](const KeySpec& k) { return k.key == key; });
  return it == s.end() ? nullptr : &*it;
}

const std::vector<std::string>& own_sections() {
  static const std::vector<std::string> sections = {
      "System", "Filters", "Perception", "MobileObjects", "Planes",  "Lcm",
      "Viz",    "Loop",    "Tracking",   "Mapping",       "Control", "MBot"};
  return sections;
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include <cmath>
#include <sstream>

#include "motionslam/core/text.h"
#include "motionslam/plane/plane_segmenter.h"

namespace motionslam {
namespace {

std::string num(double v) {
  return std::isfinite(v) ? format_number(v) : "null";
}

std::string vec(const Eigen::Vector3f& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

}  // namespace

std::string to_json(const PlaneSegmentation& seg, double time_ms) {
  std::ostringstream os;
  os << "{\n  \"time_ms\": " << num(time_ms) << ",\n  \"up\": " << vec(seg.up)
     << ",\n  \"up_estimated\": " << (seg.up_estimated ? "true" : "false")
     << ",\n  \"ground_height_m\": " << num(seg.ground_height_m)
     << ",\n  \"non_planar\": " << seg.non_planar.size()
     << ",\n  \"invalid\": " << seg.invalid.size() << ",\n  \"planes\": [";
  for (size_t k = 0; k < seg.planes.size(); ++k) {
    const Plane& p = seg.planes[k];
    os << (k ? "," : "") << "\n    {\"normal\": " << vec(p.normal) << ", \"d\": " << num(p.d)
       << ", \"label\": \"" << to_string(p.label) << "\", \"inliers\": " << p.inliers.size()
       << ", \"rms_m\": " << num(p.rms_m) << ", \"centroid\": " << vec(p.centroid)
       << ",\n     \"box\": {\"center\": " << vec(p.box.center) << ", \"axes\": ["
       << vec(p.box.axes.col(0)) << ", " << vec(p.box.axes.col(1)) << ", " << vec(p.box.axes.col(2))
       << "], \"half_size\": " << vec(p.box.half_size) << "},\n"
       << "     \"inlier_indices\": [";
    for (size_t i = 0; i < p.inliers.size(); ++i) os << (i ? "," : "") << p.inliers[i];
    os << "]}";
  }
  os << (seg.planes.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return os.str();
}

}  // namespace motionslam

// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/trajectory.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "text_lines.h"

namespace motionslam {

Trajectory read_tum_trajectory(const std::string& path, const TrajectoryReadOptions& opt) {
  const auto lines = io_detail::read_text_lines(path);
  if (lines.empty()) throw Error::at(path, 0, "no poses (empty trajectory file)");
  struct Row {
    double t;
    SE3 T;
    int line;
  };
  std::vector<Row> rows;
  rows.reserve(lines.size());
  for (const auto& l : lines) {
    if (l.fields.size() != 8)
      throw Error::at(path, l.number,
                      cat("expected 8 numbers 'timestamp tx ty tz qx qy qz qw', found ",
                          l.fields.size(), " fields"));
    double v[8];
    for (int i = 0; i < 8; ++i)
      if (!parse_number(l.fields[i], v[i]))
        throw Error::at(path, l.number,
                        cat("field ", i + 1, " '", l.fields[i], "' is not a finite number"));
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const double n = q.norm();
    if (!(n > 1e-6))
      throw Error::at(path, l.number, "quaternion has zero length (qx qy qz qw all ~0)");
    if (std::abs(n - 1.0) > 0.1)
      throw Error::at(path, l.number,
                      cat("quaternion is far from unit length (|q| = ", n,
                          "); are the columns in the order tx ty tz qx qy qz qw?"));
    rows.push_back({v[0], SE3(q, Vec3(v[1], v[2], v[3])), l.number});
  }
  if (opt.allow_unsorted)
    std::stable_sort(rows.begin(), rows.end(),
                     [](const Row& a, const Row& b) { return a.t < b.t; });
  for (size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].t == rows[i - 1].t) {
      const std::string msg = cat("duplicate timestamp ", format_number(rows[i].t),
                                  " (also on line ", rows[i - 1].line, ")");
      if (!opt.allow_duplicates) throw Error::at(path, rows[i].line, msg);
      if (opt.warnings)
        opt.warnings->push_back(cat(path, ":", rows[i].line, ": ", msg, ", both kept"));
    } else if (rows[i].t < rows[i - 1].t) {
      throw Error::at(
          path, rows[i].line,
          cat("timestamp ", format_number(rows[i].t), " is earlier than the one on line ",
              rows[i - 1].line, " (timestamps must increase)"));
    }
  }
  Trajectory traj;
  for (const auto& r : rows) traj.push_back(r.t, r.T);
  return traj;
}

std::string format_tum_pose(double t, const SE3& T) {
  const auto& q = T.rotation();
  const auto& p = T.translation();
  std::string s = format_number(t);
  for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) s += " " + format_number(v);
  return s;
}

void write_tum_trajectory(const std::string& path, const Trajectory& traj,
                          const std::string& header_comment) {
  if (traj.stamps.size() != traj.poses.size())
    throw Error::at(path, 0, "internal: trajectory has different numbers of stamps and poses");
  std::ostringstream os;
  if (!header_comment.empty()) {
    std::istringstream hs(header_comment);
    std::string line;
    while (std::getline(hs, line)) os << "# " << line << "\n";
  }
  os << "# timestamp tx ty tz qx qy qz qw\n";
  for (size_t i = 0; i < traj.size(); ++i) {
    if (!std::isfinite(traj.stamps[i]) || !traj.poses[i].is_finite())
      throw Error::at(
          path, 0,
          cat("pose ", i, " (timestamp ", traj.stamps[i], ") is not finite; nothing was written"));
    os << format_tum_pose(traj.stamps[i], traj.poses[i]) << "\n";
  }
  write_text_atomically(path, os.str());
}

}  // namespace motionslam

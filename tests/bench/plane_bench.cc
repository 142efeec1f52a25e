// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Plane segmentation speed and accuracy, the source report's Figs. 4 and 5 redone: time against
// points per plane (1 plane, 1k..100k points, 1 cm noise, 20 % outliers) and against the number of
// planes (1..10 planes of 10k points each), with the normal angle error and the inlier precision,
// recall and F1 against the generated ground truth. Scenes: tests/plane/plane_scenes.h.
// Run: build/bench/plane_bench [--reps N] [--csv FILE] [--markdown FILE]   (scripts/plane_bench.sh)
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/cli.h"
#include "motionslam/core/timing.h"
#include "motionslam/plane/plane_segmenter.h"
#include "plane_scenes.h"

using namespace motionslam;

namespace {

// CPU time of this thread (ms): what the segmentation itself used, also when other processes
// share the cores (wall time then includes waiting).
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

struct Row {
  std::string sweep;  // "points" or "planes"
  int planes = 0, per_plane = 0;
  size_t points = 0;
  double median_ms = 0, min_ms = 0, cpu_median_ms = 0;
  size_t found = 0;
  double worst_normal_deg = 0, worst_precision = 1, worst_recall = 1, worst_f1 = 1;
};

Row measure(const std::string& sweep, int planes, int per_plane, int reps) {
  const testing::SyntheticCloud cloud = testing::benchmark_cloud(planes, per_plane, 0.2, 2026);
  const PlaneSegmenter segmenter;  // default options (Planes.* defaults)
  TimingStats t, cpu;
  PlaneSegmentation seg;
  segmenter.segment(cloud.points);  // warm-up (first use of PCL, page faults)
  for (int r = 0; r < reps; ++r) {
    const double c0 = thread_cpu_ms();
    Stopwatch sw;
    seg = segmenter.segment(cloud.points);
    t.add(sw.elapsed_ms());
    cpu.add(thread_cpu_ms() - c0);
  }
  Row row;
  row.sweep = sweep;
  row.planes = planes;
  row.per_plane = per_plane;
  row.points = cloud.points.size();
  row.median_ms = t.median();
  row.min_ms = *std::min_element(t.samples().begin(), t.samples().end());
  row.cpu_median_ms = cpu.median();
  row.found = seg.planes.size();
  for (int k = 0; k < planes; ++k) {
    const testing::PlaneMatch m = testing::match_plane(cloud, seg, k);
    row.worst_normal_deg = std::max(row.worst_normal_deg, m.normal_error_deg);
    row.worst_precision = std::min(row.worst_precision, m.precision);
    row.worst_recall = std::min(row.worst_recall, m.recall);
    row.worst_f1 = std::min(row.worst_f1, m.f1);
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  return run_main("plane_bench", [&]() {
    ArgParser args("plane_bench", "[--reps N] [--csv FILE] [--markdown FILE]",
                   "Plane segmentation time and accuracy on synthetic planes (1 cm noise, 20 %\n"
                   "outliers) against points per plane and against the number of planes.");
    args.option("reps", "N", "timed repetitions per scene (median reported)", "15");
    args.option("csv", "FILE", "write the rows as CSV");
    args.option("markdown", "FILE", "write the table as Markdown");
    if (!args.parse(argc, argv)) return 0;
    const int reps = static_cast<int>(args.get_int("reps", 1, 100000));

    std::vector<Row> rows;
    for (int n : {1000, 2000, 5000, 10000, 20000, 50000, 100000})
      rows.push_back(measure("points", 1, n, reps));
    for (int p = 1; p <= 10; ++p) rows.push_back(measure("planes", p, 10000, reps));

    std::string csv =
        "sweep,planes,points_per_plane,points,median_ms,min_ms,cpu_median_ms,found,"
        "worst_normal_error_deg,worst_precision,worst_recall,worst_f1\n";
    std::string md =
        "| sweep | planes | points/plane | points (with outliers) | median ms | min ms "
        "| median CPU ms | CPU ms per 10k points | planes found | worst normal error (deg) "
        "| worst precision | worst recall | worst F1 |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    char line[512];
    for (const Row& r : rows) {
      std::snprintf(line, sizeof line, "%s,%d,%d,%zu,%.4f,%.4f,%.4f,%zu,%.4f,%.5f,%.5f,%.5f\n",
                    r.sweep.c_str(), r.planes, r.per_plane, r.points, r.median_ms, r.min_ms,
                    r.cpu_median_ms, r.found, r.worst_normal_deg, r.worst_precision, r.worst_recall,
                    r.worst_f1);
      csv += line;
      std::snprintf(line, sizeof line,
                    "| %s | %d | %d | %zu | %.2f | %.2f | %.2f | %.2f | %zu | %.3f | %.4f | %.4f "
                    "| %.4f |\n",
                    r.sweep.c_str(), r.planes, r.per_plane, r.points, r.median_ms, r.min_ms,
                    r.cpu_median_ms, r.cpu_median_ms * 1e4 / static_cast<double>(r.points), r.found,
                    r.worst_normal_deg, r.worst_precision, r.worst_recall, r.worst_f1);
      md += line;
    }
    std::fputs(md.c_str(), stdout);
    if (args.has("csv")) write_text_atomically(args.get("csv"), csv);
    if (args.has("markdown")) write_text_atomically(args.get("markdown"), md);
    return 0;
  });
}

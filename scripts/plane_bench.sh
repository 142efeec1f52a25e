#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/plane_bench.sh [--build-dir DIR] [--out DIR] [--reps N]
#
# Builds plane_bench (Release) and runs it: plane segmentation time against points per plane and
# against the number of planes, with normal error and inlier precision/recall/F1. Writes
# OUT/plane_bench.md (table + machine), OUT/plane_bench.csv and, when matplotlib is available
# (BUILD_DIR/venv or build/venv from scripts/setup_deps.sh, else the system python3), the plots
# OUT/plane_time_vs_points.png, OUT/plane_time_vs_planes.png and OUT/plane_accuracy.png.
#   --build-dir DIR   build folder (default build/); configured Release if it is not yet
#   --out DIR         output folder (default docs/planes)
#   --reps N          timed repetitions per scene, median reported (default 15)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=$root/build
out=$root/docs/planes
reps=15
while (($#)); do
  case $1 in
    --build-dir) build_dir=$2; shift ;;
    --out) out=$2; shift ;;
    --reps) reps=$2; shift ;;
    -h | --help) sed -n '4,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "plane_bench.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done

if [[ ! -f $build_dir/CMakeCache.txt ]]; then
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build_dir/CMakeCache.txt")
if [[ $build_type != Release ]]; then
  echo "plane_bench.sh: warning: $build_dir is a '$build_type' build; timings want Release" >&2
fi
cmake --build "$build_dir" --target plane_bench
mkdir -p "$out"

table=$(mktemp)
trap 'rm -f "$table"' EXIT
"$build_dir/bench/plane_bench" --reps "$reps" --csv "$out/plane_bench.csv" --markdown "$table"
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)
{
  echo "Measured $(date -u +%Y-%m-%d) on ${cpu:-unknown CPU} ($(nproc) cores, load average"
  echo "$(cut -d' ' -f1-3 /proc/loadavg) at the start), $build_type build, one thread, median of $reps runs. Wall time waits while"
  echo "other processes hold the cores; CPU time (this thread) does not."
  echo "Scenes: 2 m x 2 m squares with 1 cm noise along the normal, random orientations, 3 m apart;"
  echo "outliers are 20 % of all points, uniform in the bounding box. Worst = over the planes of a scene."
  echo
  cat "$table"
} >"$out/plane_bench.md"
cat "$out/plane_bench.md"

python=python3
for venv in "$build_dir/venv" "$root/build/venv"; do
  if [[ -x $venv/bin/python3 ]] && "$venv/bin/python3" -c "import matplotlib" 2>/dev/null; then
    python=$venv/bin/python3
    break
  fi
done
if ! "$python" -c "import matplotlib" 2>/dev/null; then
  echo "plane_bench.sh: no matplotlib (run scripts/setup_deps.sh for the venv); plots skipped" >&2
  exit 0
fi
"$python" - "$out" <<'PY'
import csv, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "plane_bench.csv"))))
pts = [r for r in rows if r["sweep"] == "points"]
pls = [r for r in rows if r["sweep"] == "planes"]

def time_plot(rs, key, xlabel, target, target_label, name, title):
    x = [int(r[key]) for r in rs]
    y = [float(r["median_ms"]) for r in rs]
    fig, ax = plt.subplots(figsize=(6, 4), dpi=110)
    ax.plot(x, y, "o-", label="wall time (median)")
    ax.plot(x, [float(r["cpu_median_ms"]) for r in rs], "s--", ms=4, label="CPU time (median)")
    ax.axhline(target[1], color="grey", ls="--", lw=1)
    ax.plot([target[0]], [target[1]], "x", color="red", label=target_label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("time (ms)")
    ax.set_title(title)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, name))

time_plot(pts, "points_per_plane", "points in the plane (+25 % outliers)", (10000, 5),
          "target: 10k-point plane <= 5 ms", "plane_time_vs_points.png",
          "Time against points per plane (report Fig. 4: ~250 ms at 10k)")
time_plot(pls, "planes", "planes of 10k points (+20 % outliers)", (10, 60),
          "target: ten planes <= 60 ms", "plane_time_vs_planes.png",
          "Time against number of planes (report Fig. 5)")

fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6), dpi=110)
for rs, key, lab in ((pts, "points_per_plane", "points per plane (1 plane)"),
                     (pls, "planes", "planes (10k points each)")):
    ax = a1 if key == "points_per_plane" else a2
    x = [int(r[key]) for r in rs]
    ax.plot(x, [float(r["worst_f1"]) for r in rs], "o-", label="worst F1")
    ax.plot(x, [float(r["worst_precision"]) for r in rs], "s--", ms=3, label="worst precision")
    ax.plot(x, [float(r["worst_recall"]) for r in rs], "^--", ms=3, label="worst recall")
    ax.axhline(0.95, color="grey", ls=":", lw=1)
    ax.set_ylim(0.9, 1.001)
    ax.set_xlabel(lab)
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(x, [float(r["worst_normal_error_deg"]) for r in rs], "d-", color="C3",
             label="worst normal error (deg)")
    ax2.set_ylim(0, 1.0)
    ax2.set_ylabel("normal error (deg)", color="C3")
    if ax is a1:
        ax.set_xscale("log")
        ax.set_ylabel("inlier F1 / precision / recall")
        ax.legend(loc="lower left", fontsize=7)
        ax2.legend(loc="lower right", fontsize=7)
fig.suptitle("Accuracy (targets: F1 >= 0.95, normal error <= 1 deg)")
fig.tight_layout()
fig.savefig(os.path.join(out, "plane_accuracy.png"))
print("plane_bench.sh: plots in", out)
PY

#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/bench.sh [--frames N] [--runs R] [--threaded] [--real-runs R] [--out DIR]
#
# Tracking benchmarks, every figure a ratio or a comparison measured in one run:
#  1. slam_bench on ../shared/data/sevenscenes_redkitchen (config/sevenscenes.yaml): motionslam
#     (deterministic mode: mapping in order after each frame's tracking, so the figures repeat;
#     --threaded for the default mapping thread) against OpenCV's RgbdOdometry and
#     RgbdICPOdometry on the same frames (ATE), tracking time over cv::ORB time of the same
#     frames (both on one thread), peak RSS (also from /usr/bin/time -v);
#  2. orb_bench: our ORB extractor against cv::ORB on a real frame;
#  3. determinism: R runs of rgbd_slam --deterministic on the same sequence, byte-compared;
#  4. real_bench: both real 7-Scenes segments, each with --real-runs paced threaded runs
#     (--realtime 1), as many flat-out threaded runs, interleaved, and one deterministic run,
#     against ORB-SLAM2's median ATE (../shared/data/peers): real_bench.{json,md} (0: skip).
# Results (JSON, text) in DIR (default build/bench-results).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
frames=300
runs=3
real_runs=5
out=$root/build/bench-results
deterministic=1
while (($#)); do
  case $1 in
    --threaded) deterministic=0 ;;
    --frames) frames=$2; shift ;;
    --runs) runs=$2; shift ;;
    --real-runs) real_runs=$2; shift ;;
    --out) out=$2; shift ;;
    -h | --help) sed -n '4,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
seq=$root/../shared/data/sevenscenes_redkitchen
if [[ ! -f $seq/rgb.txt ]]; then
  echo "bench.sh: $seq is missing (see ../shared/README.md)" >&2
  exit 1
fi

"$root/scripts/setup_deps.sh" "$root/build"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --target slam_bench orb_bench rgbd_slam -j "$(nproc 2>/dev/null || echo 2)"
mkdir -p "$out"

echo "== slam_bench: 7-Scenes redkitchen, $frames frames =="
/usr/bin/time -v -o "$out/slam_bench.time" "$root/build/bench/slam_bench" \
  --settings "$root/config/sevenscenes.yaml" --sequence "$seq" --max-frames "$frames" \
  --set "System.Deterministic=$deterministic" --json "$out/slam_bench.json" \
  | tee "$out/slam_bench.txt"
grep -E "Maximum resident set size" "$out/slam_bench.time" | sed 's/^\s*/\/usr\/bin\/time: /'

echo
echo "== orb_bench =="
"$root/build/bench/orb_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  | tee "$out/orb_bench.txt"

echo
echo "== determinism: $runs runs of rgbd_slam --deterministic =="
for ((i = 1; i <= runs; i++)); do
  "$root/build/bin/rgbd_slam" --settings "$root/config/sevenscenes.yaml" --sequence "$seq" \
    --max-frames "$frames" --deterministic --quiet --out "$out/det$i" >/dev/null
  sha256sum "$out/det$i/CameraTrajectory.txt" | awk -v r="$i" '{print "run " r ": " $1}'
done | tee "$out/determinism.txt"
if [[ $(awk '{print $3}' "$out/determinism.txt" | sort -u | wc -l) -eq 1 ]]; then
  echo "determinism: all $runs CameraTrajectory.txt identical"
else
  echo "determinism: runs differ" >&2
  exit 1
fi

if ((real_runs > 0)); then
  echo
  echo "== real_bench: both 7-Scenes segments, $real_runs paced + $real_runs flat-out threaded runs, 1 deterministic =="
  "$root/build/venv/bin/python" "$root/scripts/real_bench.py" --bin "$root/build/bin/rgbd_slam" \
    --settings "$root/config/sevenscenes.yaml" --out "$out/real" --runs "$real_runs" \
    "$seq:0.0286" "$root/../shared/data/sevenscenes_redkitchen_300-599:0.0329"
fi

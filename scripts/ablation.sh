#!/usr/bin/env bash
# Keypoint-filter ablation on the synthetic dynamic sequences (the report's tables, plus ours):
# for each scenario and each filter, filter_eval runs SLAM and scores the trajectory (ATE, RPE
# translational and rotational) and the keypoints (precision / recall of "dynamic" against the
# ground-truth masks). Tables (best and mean over the runs) as Markdown and a bar chart PNG.
#
#   scripts/ablation.sh [--runs N] [--deterministic] [--frames N] [--scenarios "a b"]
#                       [--filters "none bbox ..."] [--out DIR] [--build DIR] [--no-build]
#
# --frames N tracks the first N frames of each 300-frame sequence (0: all). Sequences are
# written once into OUT/sequences (make_sequence; again when the scenario file or make_sequence
# is newer), runs into OUT/runs (a finished cell is kept).
#
# Threaded mode (default, N = 10 runs per cell): local mapping on its own thread, so runs differ
# (as ORB-SLAM2's do; the report took the best and the mean of 100). --deterministic runs each
# cell once (System.Deterministic = 1: bit-identical, so more runs would repeat the same numbers)
# and the tables say so. Detector and segmenter are the simulator's (perception/ of each
# sequence: ground truth plus noise: missed detections, jittered boxes, contours missed by 3 px);
# dense flow is OpenCV DIS ultrafast; oracle uses the ground-truth masks of moving objects.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
runs=10
deterministic=0
frames=0
scenarios="walking_xyz walking_static walking_rpy walking_halfsphere box_push"
filters="none semantic bbox bbox_reduction flow_median flow_rigid epipolar combined oracle"
build="$here/build"
out=""
do_build=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --deterministic) deterministic=1; shift ;;
    --frames) frames="$2"; shift 2 ;;
    --scenarios) scenarios="$2"; shift 2 ;;
    --filters) filters="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "ablation.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "ablation.sh: --runs must be a positive integer" >&2; exit 2; }
[[ $deterministic == 1 ]] && runs=1
out=${out:-$build/ablation}
mkdir -p "$out"
if [[ $do_build == 1 ]]; then
  [[ -f "$build/build.ninja" ]] || cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build" --target make_sequence filter_eval
fi
py="$build/venv/bin/python3"
[[ -x "$py" ]] || py="$here/build/venv/bin/python3"
[[ -x "$py" ]] || { echo "ablation.sh: no Python venv (run scripts/setup_deps.sh)" >&2; exit 1; }

for sc in $scenarios; do
  seq="$out/sequences/$sc"
  # A sequence older than its scenario file or than make_sequence (whose defaults its
  # settings.yaml records) is made again, and its runs are dropped.
  scen="$here/config/scenarios/$sc.yaml"
  if [[ ! -f "$seq/summary.json" || "$scen" -nt "$seq/summary.json" ||
        "$build/bin/make_sequence" -nt "$seq/summary.json" ]]; then
    echo "== generating $sc"
    rm -rf "$seq" "$out/runs/$sc"
    "$build/bin/make_sequence" --scenario "$sc" --out "$seq" >/dev/null
  fi
done
# Cheap filters first, the unfiltered tracker (slowest: a keyframe almost every frame) last.
order=""
for f in $filters; do [[ $f != none ]] && order+=" $f"; done
[[ " $filters " == *" none "* ]] && order+=" none"
for f in $order; do
  for sc in $scenarios; do
    seq="$out/sequences/$sc"
    for ((r = 0; r < runs; r++)); do
      cell="$out/runs/$sc/$f/$r"
      [[ -f "$cell/metrics.json" ]] && continue
      mkdir -p "$cell"
      set=(--set "Filters.Type=$f" --set Perception.Detector.Type=sim
           --set Perception.Segmenter.Type=sim --set Perception.Flow.Type=dis_ultrafast
           --set "System.Deterministic=$deterministic" --set "System.Seed=$r")
      if ! "$build/bin/filter_eval" run --settings "$seq/settings.yaml" --sequence "$seq" \
          --out "$cell" --max-frames "$frames" "${set[@]}" > "$cell/log.txt" 2>&1; then
        echo "{\"failed\": true, \"sequence\": \"$sc\", \"filter\": \"$f\"}" > "$cell/metrics.json"
      fi
      tail -1 "$cell/log.txt"
    done
  done
done
mode=threaded
[[ $deterministic == 1 ]] && mode=deterministic
"$py" "$here/scripts/ablation_report.py" --runs-dir "$out/runs" --out "$out" --mode "$mode" \
  --runs "$runs" --scenarios $scenarios --filters $filters
echo "tables: $out/ablation.md, chart: $out/ablation_ate.png"

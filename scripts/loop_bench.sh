#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/loop_bench.sh [--build DIR] [--out DIR] [--skip-drift] [--threaded] [--no-build]
#
# Loop closing, relocalisation and map files, every figure from one run of this script
# (rgbd_slam in deterministic mode unless --threaded; analysis in scripts/loop_bench.py):
#  1. loop_drift (config/scenarios/loop_drift.yaml, 1201 frames): ATE with System.LoopClosing 1
#     against 0, the frame the loop closed at and the revisit frame (ground-truth view overlap);
#  2. false loops: every loop closed on walking_xyz, walking_static, walking_rpy,
#     walking_halfsphere, box_push (300 frames) and 300 frames of ../shared/data/
#     sevenscenes_redkitchen, checked against ground truth (view overlap of the two frames);
#  3. relocalisation: a lap of the loop scenario (300 frames, lap_s 10) with frames 150..164
#     blacked out (black colour, no depth): frames until tracking is back;
#  4. map files: static_room mapped and saved (--save-map), then tracked again with --load-map
#     --localize-only: largest pose difference between the two runs; the same lap twice with
#     loop closing, byte-compared (determinism);
#  5. retrieval: apps/place_eval, the vocabulary (Loop.Database bow) against FLANN LSH (lsh) on
#     loop_drift (database frames 0..899, queries 1040..1200) and 7-Scenes (first half against
#     the second), scored by loop_bench.py retrieval against the ground-truth view overlap.
# The runs of one section go in parallel. --no-build: use the programs already in BUILD/bin.
# Results in DIR (default BUILD/loop-bench); sequences are generated once into DIR/seq.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
out=
skip_drift=0
det=(--deterministic)
rebuild=1
while (($#)); do
  case $1 in
    --build) build=$2; shift ;;
    --out) out=$2; shift ;;
    --skip-drift) skip_drift=1 ;;
    --threaded) det=() ;;
    --no-build) rebuild=0 ;;
    -h | --help) sed -n '4,25p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "loop_bench.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
out=${out:-$build/loop-bench}
py=$root/build/venv/bin/python
[[ -x $py ]] || py=python3
if ((rebuild)); then
  [[ -f $build/build.ninja ]] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" --target rgbd_slam make_sequence place_eval -j "$(nproc 2>/dev/null || echo 2)" >/dev/null
fi
bin=$build/bin
seq=$out/seq
mkdir -p "$seq" "$out/runs"
status=0

gen() {  # gen NAME SCENARIO [make_sequence args...]
  local name=$1 scenario=$2
  shift 2
  [[ -f $seq/$name/summary.json ]] ||
    "$bin/make_sequence" --scenario "$scenario" --out "$seq/$name" --quiet "$@" >/dev/null
}
slam() {  # slam RUN SEQDIR [rgbd_slam args...]
  local run=$1 dir=$2
  shift 2
  "$bin/rgbd_slam" --settings "$dir/settings.yaml" --sequence "$dir" --quiet "${det[@]}" \
    --out "$out/runs/$run" "$@" >"$out/runs/$run.log"
  grep -E "^(frames|loops|ATE)" "$out/runs/$run.log" | sed "s/^/  [$run] /"
}
check() { "$py" "$root/scripts/loop_bench.py" "$@" || status=1; }

if ((!skip_drift)); then
  echo "== 1. loop closing on loop_drift (1201 frames) =="
  gen loop_drift loop_drift
  slam drift_on "$seq/loop_drift" --set System.LoopClosing=1 >"$out/runs/drift_on.txt" &
  slam drift_off "$seq/loop_drift" --set System.LoopClosing=0 >"$out/runs/drift_off.txt" &
  wait
  cat "$out/runs/drift_on.txt" "$out/runs/drift_off.txt"
  check closing "$seq/loop_drift" "$out/runs/drift_on" "$out/runs/drift_off"
fi

echo
echo "== 2. false loop closures =="
false_run() {
  gen "$1" "$1" --frames 300
  slam "$1" "$seq/$1"
  "$py" "$root/scripts/loop_bench.py" false "$seq/$1" "$out/runs/$1" || echo "FAILED"
}
names=(walking_xyz walking_static walking_rpy walking_halfsphere box_push)
for s in "${names[@]}"; do false_run "$s" >"$out/runs/false_$s.txt" 2>&1 & done
k7=$root/../shared/data/sevenscenes_redkitchen
if [[ -f $k7/rgb.txt ]]; then
  mkdir -p "$seq/sevenscenes"
  for f in rgb.txt depth.txt associations.txt groundtruth.txt rgb depth; do ln -sfn "$k7/$f" "$seq/sevenscenes/$f"; done
  cp "$root/config/sevenscenes.yaml" "$seq/sevenscenes/settings.yaml"
  (slam sevenscenes "$seq/sevenscenes" --max-frames 300 &&
    "$py" "$root/scripts/loop_bench.py" false "$seq/sevenscenes" "$out/runs/sevenscenes" ||
    echo "FAILED") >"$out/runs/false_sevenscenes.txt" 2>&1 &
  names+=(sevenscenes)
else
  echo "  $k7 is missing: 7-Scenes skipped"
fi
wait
for s in "${names[@]}"; do
  cat "$out/runs/false_$s.txt"
  grep -q FAILED "$out/runs/false_$s.txt" && status=1
done

echo
echo "== 3. relocalisation after frames 150..164 blacked out; 4. map files; determinism =="
gen lap loop --frames 300 --set camera_path.lap_s=10
gap=$seq/lap_gap
if [[ ! -f $gap/summary.json ]]; then
  rm -rf "$gap"
  cp -r "$seq/lap" "$gap"
  "$py" - "$gap" <<'PY'
import sys
from PIL import Image
d = sys.argv[1]
rows = [l.split() for l in open(d + '/associations.txt') if l.strip() and not l.startswith('#')]
for r in rows[150:165]:  # lens covered: black colour, no depth
    Image.new('RGB', (640, 480)).save(d + '/' + r[1])
    Image.new('I;16', (640, 480)).save(d + '/' + r[3])
PY
fi
gen static_room static_room
slam lap_gap "$gap" >"$out/runs/lap_gap.txt" &
slam lap_a "$seq/lap" >"$out/runs/lap_a.txt" &
slam lap_b "$seq/lap" >"$out/runs/lap_b.txt" &
slam room_map "$seq/static_room" --save-map "$out/runs/static_room.msmap" >"$out/runs/room_map.txt"
slam room_localize "$seq/static_room" --load-map "$out/runs/static_room.msmap" --localize-only \
  >"$out/runs/room_localize.txt"
wait
cat "$out/runs/lap_gap.txt"
echo "relocalisation (the loop lap, one lap in 300 frames):"
check gap "$gap" "$out/runs/lap_gap" 150 165
cat "$out/runs/room_map.txt" "$out/runs/room_localize.txt"
echo "map saved, loaded, localisation only (static_room):"
check same "$out/runs/room_map" "$out/runs/room_localize"
cat "$out/runs/lap_a.txt" "$out/runs/lap_b.txt"
if cmp -s "$out/runs/lap_a/CameraTrajectory.txt" "$out/runs/lap_b/CameraTrajectory.txt"; then
  echo "determinism: the two runs' CameraTrajectory.txt are identical ($(grep -c . "$out/runs/lap_a/CameraTrajectory.txt") poses)"
else
  echo "determinism: the two runs differ"
  ((${#det[@]})) && status=1
fi

echo
echo "== 5. retrieval: vocabulary (bow) against FLANN LSH (lsh) =="
if [[ -f $seq/loop_drift/summary.json ]]; then
  "$bin/place_eval" --vocabulary "$root/config/orb_vocabulary.msv" --sequence "$seq/loop_drift" --db 0:899:10 --queries 1040:1200:8 --top 20 \
    --lsh-probes 0,1 --out "$out/runs/place_drift.csv"
  check retrieval "$seq/loop_drift" "$out/runs/place_drift.csv" 0:899:10
fi
if [[ -d $seq/sevenscenes ]]; then
  "$bin/place_eval" --vocabulary "$root/config/orb_vocabulary.msv" --sequence "$seq/sevenscenes" --db 0:149:5 --queries 150:299:5 --top 20 \
    --lsh-probes 0,1 --out "$out/runs/place_k7.csv"
  check retrieval "$seq/sevenscenes" "$out/runs/place_k7.csv" 0:149:5
fi
exit $status

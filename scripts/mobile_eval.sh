#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
# Mobile-object evaluation on synthetic sequences (the report's Table I and Table II protocols,
# the Fig. 3 case, the cost with three objects and ATE with the tracker on / off).
#
#   scripts/mobile_eval.sh [--build DIR] [--out DIR] [--trials N] [--jobs N] [--only LIST]
#
#   table1  mobile_sensitivity.yaml (camera 2 cm/s forward, box 1 cm/s across), seeds 1..N;
#           each sequence tracked 4 times: sources rot_pos / pos x DescriptorThreshold 100 / 50
#   table2  box_cross.yaml, still camera, speeds 1 2 5 10 25 50 100 cm/s at 1 m and 3 m, seeds 1..N
#   fig3    box_large.yaml (box ~30 % of the view) crossing at 1 5 10 25 50 cm/s: camera drift
#   cost    mobile_three.yaml (three boxes in view): mobile tracker time / ORB extraction time
#   ate     mobile_three.yaml tracked deterministically with MobileObjects.Enabled 1 and 0
#   real    (= real_table1 real_cross real_fig3 real_seq; each may be named alone)
#           real 7-Scenes frames with objects composited in (needs ../shared): kitchen_box_cross
#           (1 m) and kitchen_box_cross_far (2.5 m) at 1 2 5 10 25 50 100 cm/s, seeds 1..N; the
#           Fig. 3 case there (a 0.45 x 0.5 m box face, ~30 % of the view at 1 m, 1-50 cm/s); Table
#           I there (the real hand-held camera of frames 0-179, a box 1.5 m ahead at 1 cm/s, the four
#           source/threshold conditions, seeds 1..N); the
#           person in front of the still camera (kitchen_walking_still); the walking people and
#           the pushed box with the real moving camera (kitchen_walking[_b], kitchen_box_push[_b])
#           with Filters.Type none and combined (these with config/sevenscenes.yaml, the real
#           networks of ../shared/models). Every true mover is scored from the instance masks
#           (mobile_eval.py objects): detection, false objects, id switches, delay, velocity error
#
# Results: OUT/results.jsonl (one line per trial), OUT/tables.md, table1.md, table2.md, fig3.md,
# table2.png, real_table1.md, real_cross.md, real_fig3.md, real_seq.md, summary.json, cost.json,
# ate.txt. Sequences are rendered to OUT/work and deleted
# after each trial. Trials run in seed order over all cells, so a partial run has the same
# number of trials in every cell.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build
out=$here/build/mobile_eval
trials=10
jobs=2
only="table1 table2 fig3 cost ate real"
while [[ $# -gt 0 ]]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --trials) trials=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    -h|--help) sed -n 2,30p "$0"; exit 0 ;;
    *) echo "mobile_eval.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
bin=$build/bin
py=$build/venv/bin/python3
[[ -x $py ]] || py=$here/build/venv/bin/python3
for b in make_sequence rgbd_slam; do
  [[ -x $bin/$b ]] || { echo "mobile_eval.sh: $bin/$b missing (build it first)" >&2; exit 1; }
done
[[ -x $py ]] || { echo "mobile_eval.sh: no python venv (scripts/setup_deps.sh)" >&2; exit 1; }
mkdir -p "$out/work"
scen=$here/config/scenarios

# One task per line: protocol name seed speed_cms distance_m frames
tasks=$out/tasks.txt
: >"$tasks"
has() { [[ " $only " == *" $1 "* ]]; }
frames_for() {  # slow objects need a longer history before their motion is significant
  case $1 in 1) echo 180 ;; 2) echo 120 ;; 5) echo 90 ;; *) echo 60 ;; esac
}
for seed in $(seq 1 "$trials"); do
  has table1 && echo "table1 s$seed $seed 1 1.5 180" >>"$tasks"
  if has table2; then
    for d in 1.0 3.0; do
      for s in 1 2 5 10 25 50 100; do
        echo "table2 v${s}_d${d}_s$seed $seed $s $d $(frames_for "$s")" >>"$tasks"
      done
    done
  fi
done
shared=$(cd "$here/.." && pwd)/shared
has real && only="$only real_table1 real_cross real_fig3 real_seq"
if [[ " $only " == *" real_"* && ! -d $shared/data/sevenscenes_redkitchen ]]; then
  echo "mobile_eval.sh: $shared/data/sevenscenes_redkitchen missing: no real protocol" >&2
  only=$(printf '%s\n' $only | grep -v '^real' | tr '\n' ' ')
fi
if has real_table1; then
  for seed in $(seq 1 "$trials"); do echo "real_table1 s$seed $seed 1 1.5 180" >>"$tasks"; done
fi
if has real_cross; then
  for seed in $(seq 1 "$trials"); do
    for d in 1.0 2.5; do
      for s in 1 2 5 10 25 50 100; do
        f=150; [[ $s -le 5 ]] && f=300
        echo "real_cross v${s}_d${d}_s$seed $seed $s $d $f" >>"$tasks"
      done
    done
  done
fi
if has real_fig3; then
  for s in 1 5 10 25 50; do echo "real_fig3 v$s 1 $s 1.0 150" >>"$tasks"; done
fi
if has real_seq; then
  echo "real_seq kitchen_walking_still 0 0 0 300 none" >>"$tasks"
  for sc in kitchen_walking kitchen_walking_b kitchen_box_push kitchen_box_push_b; do
    for filt in none combined; do echo "real_seq $sc 0 0 0 300 $filt" >>"$tasks"; done
  done
fi
if has fig3; then
  for s in 1 5 10 25 50; do echo "fig3 v$s 1 $s 1.55 150" >>"$tasks"; done
fi

# Table I's four conditions on one sequence: sources rot_pos / pos x DescriptorThreshold 100 / 50,
# each scored by `mobile_eval.py MODE` (trial or objects) into one JSON line.
four_conditions() {
  local seq=$1 protocol=$2 mode=$3 seed=$4 src th
  for src in rot_pos pos; do
    for th in 100 50; do
      "$bin/rgbd_slam" --settings "$seq/settings.yaml" --sequence "$seq" --out "$seq.out_${src}_$th" \
        --deterministic --quiet --set MobileObjects.Sources=$src \
        --set MobileObjects.DescriptorThreshold=$th >/dev/null
      "$py" "$here/scripts/mobile_eval.py" "$mode" "$seq" "$seq.out_${src}_$th" |
        "$py" -c "import json,sys; r=json.load(sys.stdin); r.update(protocol='$protocol', seed=$seed, sources='$src', threshold=$th); print(json.dumps(r))"
    done
  done
}

run_task() {
  local protocol=$1 name=$2 seed=$3 speed=$4 dist=$5 frames=$6 filter=${7:-none}
  local seq=$out/work/$protocol-$name
  local mps
  mps=$(awk "BEGIN{print $speed/100}")
  rm -rf "$seq" "$seq.out"*
  case $protocol in
    table1)
      "$bin/make_sequence" --scenario "$scen/mobile_sensitivity.yaml" --out "$seq" --set seed="$seed" \
        --set frames="$frames" >/dev/null
      four_conditions "$seq" table1 trial "$seed"
      ;;
    table2|fig3)
      local scenario=box_cross
      [[ $protocol == fig3 ]] && scenario=box_large
      "$bin/make_sequence" --scenario "$scen/$scenario.yaml" --out "$seq" --set seed="$seed" \
        --set frames="$frames" --set png_compression=0 --set objects.0.speed_mps="$mps" \
        --set objects.0.distance_m="$dist" >/dev/null
      "$bin/rgbd_slam" --settings "$seq/settings.yaml" --sequence "$seq" --out "$seq.out" \
        --deterministic --quiet >/dev/null
      "$py" "$here/scripts/mobile_eval.py" trial "$seq" "$seq.out" |
        "$py" -c "import json,sys; r=json.load(sys.stdin); r.update(protocol='$protocol', seed=$seed, speed_cms=$speed, distance_m=$dist); print(json.dumps(r))"
      ;;
    real_table1)
      # Table I on the real background: the real hand-held camera of frames 0-179 (1.2 m, 26 deg)
      # instead of the 2 cm/s robot, the box 1.5 m ahead crossing at 1 cm/s.
      "$bin/make_sequence" --scenario "$scen/kitchen_box_cross.yaml" --out "$seq" --set seed="$seed" \
        --set frames="$frames" --set background.still_frame=-1 --set objects.0.speed_mps="$mps" \
        --set objects.0.distance_m="$dist" >/dev/null
      four_conditions "$seq" real_table1 objects "$seed"
      ;;
    real_cross|real_fig3)
      local scenario=kitchen_box_cross size=()
      [[ $dist == 2.5 ]] && scenario=kitchen_box_cross_far
      # Fig. 3 on the real background: a box covering ~30 % of the still camera's view at 1 m.
      [[ $protocol == real_fig3 ]] && size=(--set "objects.0.size=[0.45,0.3,0.5]")
      "$bin/make_sequence" --scenario "$scen/$scenario.yaml" --out "$seq" --set seed="$seed" \
        --set frames="$frames" --set objects.0.speed_mps="$mps" "${size[@]}" >/dev/null
      "$bin/rgbd_slam" --settings "$seq/settings.yaml" --sequence "$seq" --out "$seq.out" \
        --deterministic --quiet >/dev/null
      "$py" "$here/scripts/mobile_eval.py" objects "$seq" "$seq.out" |
        "$py" -c "import json,sys; r=json.load(sys.stdin); r.update(protocol='$protocol', seed=$seed, speed_cms=$speed, distance_m=$dist, ate_m=json.load(open('$seq.out/ate.json'))['ate']['rmse']); print(json.dumps(r))"
      ;;
    real_seq)
      seq=$out/work/$protocol-$name-$filter
      rm -rf "$seq" "$seq.out"*
      "$bin/make_sequence" --scenario "$scen/$name.yaml" --out "$seq" >/dev/null
      MOTIONSLAM_MODELS=${MOTIONSLAM_MODELS:-$shared/models} "$bin/rgbd_slam" \
        --settings "$here/config/sevenscenes.yaml" \
        --sequence "$seq" --out "$seq.out" --deterministic --quiet --set Filters.Type="$filter" >/dev/null
      "$py" "$here/scripts/mobile_eval.py" objects "$seq" "$seq.out" |
        "$py" -c "import json,sys; r=json.load(sys.stdin); a=json.load(open('$seq.out/ate.json'))['ate']['rmse']; r.update(protocol='real_seq', scenario='$name', filter='$filter', ate_m=a); print(json.dumps(r))"
      ;;
  esac
  mkdir -p "$out/csv"
  for o in "$seq".out*; do
    [[ -f $o/mobile_objects.csv ]] && cp "$o/mobile_objects.csv" "$out/csv/$(basename "$o").csv"
  done
  rm -rf "$seq" "$seq.out"*
}
export -f run_task four_conditions
export out bin py here scen shared

if [[ -s $tasks ]]; then
  xargs -P "$jobs" -L 1 bash -c 'run_task "$@" >>"$out/results.jsonl" 2>>"$out/errors.log" || echo "task failed: $*" >>"$out/errors.log"' _ <"$tasks"
fi

if has cost || has ate; then
  seq=$out/work/three
  "$bin/make_sequence" --scenario "$scen/mobile_three.yaml" --out "$seq" >/dev/null
  for on in 1 0; do
    "$bin/rgbd_slam" --settings "$seq/settings.yaml" --sequence "$seq" --out "$out/three_on$on" \
      --deterministic --quiet --set MobileObjects.Enabled=$on >"$out/three_on$on.log"
  done
  cp "$out/three_on1/timings.json" "$out/cost.json"
  "$py" - "$out" <<'EOF' | tee "$out/ate.txt"
import json, sys, filecmp
out = sys.argv[1]
t = json.load(open(f"{out}/three_on1/timings.json"))
m, o = t["stages"]["mobile"], t["stages"]["orb_extraction"]
print(f"cost: mobile median {m['median']:.3f} ms (p95 {m['p95']:.3f}, max {m['max']:.3f}) vs ORB "
      f"extraction median {o['median']:.3f} ms: ratio of medians {m['median'] / o['median']:.4f}, "
      f"p95 mobile / median ORB {m['p95'] / o['median']:.4f}")
rows = [l.split(",") for l in open(f"{out}/three_on1/mobile_objects.csv").read().split()[1:]]
rows = [r for r in rows if len(r) < 14 or r[13] == "reported"]
per = {}
for r in rows:
    per.setdefault(r[0], set()).add(r[1])
print(f"frames with >= 3 objects reported: {sum(len(v) >= 3 for v in per.values())} of {t['frames']}")
a1 = json.load(open(f"{out}/three_on1/ate.json"))["ate"]["rmse"]
a0 = json.load(open(f"{out}/three_on0/ate.json"))["ate"]["rmse"]
same = filecmp.cmp(f"{out}/three_on1/CameraTrajectory.txt", f"{out}/three_on0/CameraTrajectory.txt", shallow=False)
print(f"ATE RMSE tracker on {a1:.6f} m, off {a0:.6f} m (change {100 * (a1 - a0) / a0:+.3f} %); "
      f"CameraTrajectory.txt identical: {same}")
EOF
  rm -rf "$seq"
fi

[[ -s $out/results.jsonl ]] && "$py" "$here/scripts/mobile_eval.py" tables "$out/results.jsonl" "$out"
[[ -s $out/errors.log ]] && { echo "mobile_eval.sh: errors, see $out/errors.log" >&2; tail -5 "$out/errors.log" >&2; }
echo "results in $out"

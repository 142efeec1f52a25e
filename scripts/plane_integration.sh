#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/plane_integration.sh [--build-dir DIR] [--out DIR] [--frames N]
#
# The System's plane stage measured on real and synthetic sequences, deterministic mode:
#   1. rgbd_slam on ../shared/data/sevenscenes_redkitchen (config/sevenscenes.yaml) and on the
#      synthetic static_room (make_sequence), each with Planes.Enabled 0 and 1;
#   2. ATE of both runs and whether CameraTrajectory.txt is byte-identical; two control runs with
#      Planes.Enabled 1: Planes.MobileExclusion none (the planes reach nothing else, so the
#      trajectory must equal the Planes.Enabled 0 one) and a repeat (must equal the first);
#   3. plane segmentation time per map update against ORB extraction in the same run
#      (timings.json planes_over_orb_extraction: median segmentation / median extraction) and the
#      planes of the final map (planes.json).
# Writes OUT/plane_integration.md (default docs/planes/) and keeps the runs under OUT/runs/.
#   --build-dir DIR   build folder with rgbd_slam and make_sequence (default build/)
#   --frames N        frames of the 7-Scenes run (default 0 = all)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=$root/build
out=$root/docs/planes
frames=0
while (($#)); do
  case $1 in
    --build-dir) build_dir=$2; shift ;;
    --out) out=$2; shift ;;
    --frames) frames=$2; shift ;;
    -h | --help) sed -n '4,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "plane_integration.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
bin=$build_dir/bin
for b in rgbd_slam make_sequence; do
  [[ -x $bin/$b ]] || { echo "plane_integration.sh: $bin/$b not built" >&2; exit 1; }
done
runs=$out/runs
mkdir -p "$runs"
seven=$root/../shared/data/sevenscenes_redkitchen
[[ -d $runs/static_room_seq ]] ||
  "$bin/make_sequence" --scenario static_room --out "$runs/static_room_seq" >/dev/null

run() {  # name settings sequence planes [suffix extra-set]
  local o=$runs/$1_planes$4${5:-}
  "$bin/rgbd_slam" --settings "$2" --sequence "$3" --out "$o" --deterministic --quiet \
    --max-frames "$frames" --set "Planes.Enabled=$4" ${6:+--set "$6"} >"$o.log"
}
report=$out/plane_integration.md
{
  echo "# Plane stage in the System (scripts/plane_integration.sh)"
  echo
  echo "Deterministic mode (System.Deterministic 1), Planes.* as in the settings file; $(nproc) cores,"
  echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the start (times are ratios within one run)."
  echo
  echo "| sequence | ATE planes 0 (m) | ATE planes 1 (m) | trajectory identical | exclusion none = planes 0 | repeat identical | map points | segmentations | segmentation median (ms) | ORB extraction median (ms) | planes / ORB extraction | planes in final map (ground, wall, horizontal, unlabelled) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
} >"$report"
for case in "sevenscenes_redkitchen $root/config/sevenscenes.yaml $seven" \
            "static_room $runs/static_room_seq/settings.yaml $runs/static_room_seq"; do
  read -r name settings seq <<<"$case"
  run "$name" "$settings" "$seq" 0
  run "$name" "$settings" "$seq" 1
  run "$name" "$settings" "$seq" 1 _exclusion_none Planes.MobileExclusion=none
  run "$name" "$settings" "$seq" 1 _repeat
  a=$runs/${name}_planes0 b=$runs/${name}_planes1
  same() { cmp -s "$1/CameraTrajectory.txt" "$2/CameraTrajectory.txt" && echo yes || echo no; }
  python3 - "$a" "$b" "$name" "$(same "$a" "$b")" "$(same "$a" "${b}_exclusion_none")" \
    "$(same "$b" "${b}_repeat")" >>"$report" <<'PY'
import json, sys
a, b, name, same, control, repeat = sys.argv[1:7]
ate = lambda d: json.load(open(d + "/ate.json"))["ate"]["rmse"]
t = json.load(open(b + "/timings.json"))
pl = t["stages"].get("planes", {})
orb = t["stages"]["orb_extraction"]
planes = json.load(open(b + "/planes.json"))
labels = [p["label"] for p in planes["planes"]]
count = ", ".join(str(labels.count(l)) for l in ("ground", "wall", "horizontal", "unlabelled"))
npts = sum(p["inliers"] for p in planes["planes"]) + planes["non_planar"] + planes["invalid"]
print(f"| {name} | {ate(a):.4f} | {ate(b):.4f} | {same} | {control} | {repeat} | {npts} | {pl.get('count', 0)} | "
      f"{pl.get('median', 0):.2f} | {orb['median']:.2f} | "
      f"{t.get('planes_over_orb_extraction', 0):.3f} | {count} |")
PY
done
cat "$report"

#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/demo.sh [--scenario NAME] [--frames N] [--seed S] [--out DIR]
#
# Installs what is missing, builds the programs (Release, build/), generates the built-in
# synthetic dynamic sequence (default: walking_xyz, 300 frames) into build/demo/NAME, runs
# rgbd_slam on it twice and prints the ATE / RPE of each:
#   1. the combined keypoint filter (deterministic mode), with the simulated detector and
#      segmenter standing in for the networks (the real ones: docs/filters) and DIS flow;
#   2. the same tracker unfiltered (threaded), which takes the walking people for the world.
# Results in build/demo/NAME-slam and build/demo/NAME-unfiltered. Idempotent.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scenario=walking_xyz
frames=300
seed=1
out=
while (($#)); do
  case $1 in
    --scenario) scenario=$2; shift ;;
    --frames) frames=$2; shift ;;
    --seed) seed=$2; shift ;;
    --out) out=$2; shift ;;
    -h | --help) sed -n '4,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "demo.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
out=${out:-$root/build/demo/$scenario}
scenario_file=$root/config/scenarios/$scenario.yaml
if [[ ! -f $scenario_file ]]; then
  echo "demo.sh: no scenario $scenario (config/scenarios/: $(cd "$root/config/scenarios" && ls *.yaml | sed 's/\.yaml//' | tr '\n' ' '))" >&2
  exit 2
fi

"$root/scripts/setup_deps.sh" "$root/build"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --target make_sequence evaluate rgbd_slam -j "$(nproc 2>/dev/null || echo 2)"

echo "demo: generating synthetic sequence '$scenario' ($frames frames, seed $seed) into $out"
"$root/build/bin/make_sequence" --scenario "$scenario_file" --out "$out" --frames "$frames" --seed "$seed"
echo
echo
echo "demo: rgbd_slam on $out, combined keypoint filter (deterministic)"
"$root/build/bin/rgbd_slam" --settings "$out/settings.yaml" --sequence "$out" --out "$out-slam" \
  --deterministic --set Filters.Type=combined --set Perception.Detector.Type=sim \
  --set Perception.Segmenter.Type=sim --set Perception.Flow.Type=dis_ultrafast
echo
echo "demo: rgbd_slam on $out, unfiltered (threaded), for comparison"
"$root/build/bin/rgbd_slam" --settings "$out/settings.yaml" --sequence "$out" \
  --out "$out-unfiltered"
echo
echo "demo: trajectories, map.ply, timings.json, ate.json and trajectory.png in $out-slam"
echo "      (filtered) and $out-unfiltered"

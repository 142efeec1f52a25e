#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/demo.sh [--scenario NAME] [--frames N] [--seed S] [--out DIR]
#
# Installs what is missing, builds the programs (Release, build/), generates the built-in
# synthetic dynamic sequence (default: walking_xyz, 300 frames) into build/demo/NAME and prints
# its ground-truth summary. Idempotent.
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
    -h | --help) sed -n '4,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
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
cmake --build "$root/build" --target make_sequence evaluate -j "$(nproc 2>/dev/null || echo 2)"

echo "demo: generating synthetic sequence '$scenario' ($frames frames, seed $seed) into $out"
"$root/build/bin/make_sequence" --scenario "$scenario_file" --out "$out" --frames "$frames" --seed "$seed"
echo
echo "demo: sequence ready in $out (TUM layout: rgb/ depth/ rgb.txt depth.txt associations.txt"
echo "      groundtruth.txt settings.yaml; ground truth in gt/, simulated perception in perception/)"

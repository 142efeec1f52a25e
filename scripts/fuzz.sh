#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/fuzz.sh [SECONDS] [--only TARGET] [--jobs N] [--seeds] [--replay] [--build-dir DIR]
#
# libFuzzer on every reader and decoder (tests/fuzz: TUM lists, trajectories, settings, PLY, .flo,
# images, map files, every LCM type and the RGB-D frame codec), built with Clang, ASan and UBSan
# in build-fuzz/ (only the modules they need). Installs what is missing (scripts/setup_deps.sh).
#   SECONDS       fuzz each target this long (default 60); 0: only replay the corpus
#   --only T      one target (tum_sequence, trajectory, settings, ply, flo, image, map_file, lcm)
#   --jobs N      targets fuzzed at once (default: the number of cores)
#   --seeds       (re)write the seed inputs in tests/fuzz/corpus/ first (binary ones by
#                 fuzz_make_seeds, text ones from config/ and ../shared/data), then stop
#   --replay      replay tests/fuzz/corpus/ only (ctest -L fuzz in the build folder)
# Every target first replays tests/fuzz/corpus/<target>/ (seeds and the regression inputs of
# every bug found), then fuzzes from it into build-fuzz/fuzz-work/<target>/ (new inputs stay
# there; the committed corpus is never written). A finding stops that target; its input is in
# build-fuzz/fuzz-artifacts/<target>/ and the script exits 1 naming it. Fix the bug, then copy the
# input into tests/fuzz/corpus/<target>/ as a regression input.
# A table (target, seconds, executions, executions/s, new coverage inputs, findings) is printed
# and written to build-fuzz/fuzz-results.txt.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=$root/build-fuzz
seconds=60
only=""
jobs=$(nproc)
seeds=0
replay=0
while (($#)); do
  case $1 in
    --only) only=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --seeds) seeds=1 ;;
    --replay) replay=1 ;;
    --build-dir) build_dir=$2; shift ;;
    -h | --help) sed -n '4,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    [0-9]*) seconds=$1 ;;
    *) echo "fuzz.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
targets=(tum_sequence trajectory settings ply flo image map_file lcm)
if [[ -n $only ]]; then
  if [[ ! " ${targets[*]} " =~ " $only " ]]; then
    echo "fuzz.sh: no target $only (targets: ${targets[*]})" >&2
    exit 2
  fi
  targets=("$only")
fi

"$root/scripts/setup_deps.sh" "$root/build" >/dev/null
if [[ ! -f $build_dir/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMOTIONSLAM_FUZZ=ON -DMOTIONSLAM_FAST_LINK=OFF >/dev/null
fi
cmake --build "$build_dir" -j"$(nproc)"

corpus=$root/tests/fuzz/corpus
if ((seeds)); then
  "$build_dir/fuzz/fuzz_make_seeds" "$corpus"
  mkdir -p "$corpus"/{settings,trajectory,tum_sequence}
  cp "$root"/config/*.yaml "$corpus/settings/"
  for seq in "$root"/../shared/data/*/; do
    [[ -f $seq/rgb.txt ]] || continue
    name=$(basename "$seq")
    {
      head -n 8 "$seq/rgb.txt"; printf '\n---\n'; head -n 8 "$seq/depth.txt"
      if [[ -f $seq/groundtruth.txt ]]; then printf '\n---\n'; head -n 8 "$seq/groundtruth.txt"; fi
    } >"$corpus/tum_sequence/$name"
    if [[ -f $seq/groundtruth.txt ]]; then
      { printf '\0'; head -n 12 "$seq/groundtruth.txt"; } >"$corpus/trajectory/$name"
    fi
  done
  echo "fuzz.sh: seeds written to $corpus"
  exit 0
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if ((replay || seconds == 0)); then
  ctest --test-dir "$build_dir" -L fuzz --output-on-failure -j"$jobs"
  exit
fi

results=$build_dir/fuzz-results.txt
log_dir=$build_dir/fuzz-logs
mkdir -p "$log_dir"
run_one() {
  local t=$1 work=$build_dir/fuzz-work/$1 art=$build_dir/fuzz-artifacts/$1/
  rm -rf "$art"
  mkdir -p "$work" "$art"
  # -rss_limit_mb: a decoder that allocates without limit is a finding, not a swapping machine.
  "$build_dir/fuzz/fuzz_$t" "$work" "$corpus/$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=262144 -print_final_stats=1 \
    -artifact_prefix="$art" >"$log_dir/$t.log" 2>&1
}
pids=()
names=()
for t in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= jobs)); do sleep 1; done
  run_one "$t" &
  pids+=($!)
  names+=("$t")
done
failed=()
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || failed+=("${names[$i]}")
done

{
  printf '%-14s %8s %12s %10s %10s %s\n' target seconds executions "exec/s" "new inputs" findings
  for t in "${targets[@]}"; do
    log=$log_dir/$t.log
    execs=$(awk '/^stat::number_of_executed_units:/ {n = $2} END {print n}' "$log")
    # A target that found a bug prints no "Done" line: no match is not an error here.
    took=$({ grep -o 'Done [0-9]* runs in [0-9]* second' "$log" || true; } | awk '{print $5}' | tail -1)
    new=$(awk '/^stat::new_units_added:/ {n = $2} END {print n}' "$log")
    finds=$(find "$build_dir/fuzz-artifacts/$t" -type f | wc -l)
    execs=${execs:-0}
    took=${took:-$seconds}
    printf '%-14s %8s %12s %10s %10s %s\n' "$t" "$took" "$execs" "$((execs / (took > 0 ? took : 1)))" \
      "${new:-0}" "$finds"
  done
} | tee "$results"
if ((${#failed[@]})); then
  for t in "${failed[@]}"; do
    echo "fuzz.sh: $t found a bug; input(s): $(find "$build_dir/fuzz-artifacts/$t" -type f | tr '\n' ' ')" >&2
    grep -m1 -E "ERROR: |runtime error|SUMMARY" "$log_dir/$t.log" >&2 || true
  done
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, no findings"

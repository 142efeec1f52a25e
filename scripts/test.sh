#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/test.sh [--sanitize | --tsan] [--build-dir DIR] [--label LABEL] [--jobs N]
#
# Installs what is missing (scripts/setup_deps.sh), configures and builds motionslam, and runs the
# ctest suite. Idempotent.
#   (default)     Release build in build/, every test (labels unit, integration, slow).
#   --sanitize    AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/: the unit tests
#                 and those labelled sanitize (system/system, system/accuracy on the static room).
#   --tsan        ThreadSanitizer build in build-tsan/, the tests labelled threads (the threaded
#                 System, loop closing, planes thread, the LCM nodes); any report fails.
#   --label L     run only the tests with ctest label L.
# With CI=true (CI systems set it; .ci/run does) a test that cannot run here (no unshare -n, no
# evo venv, ../shared absent, a program not built) fails naming what is missing instead of
# skipping, so that a green CI run ran every test.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sanitize=0
tsan=0
build_dir=
label=
jobs=$(nproc 2>/dev/null || echo 2)
while (($#)); do
  case $1 in
    --sanitize) sanitize=1 ;;
    --tsan) tsan=1 ;;
    --build-dir) build_dir=$2; shift ;;
    --label) label=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    -h | --help) sed -n '4,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done

start=$(date +%s)
if ((sanitize && tsan)); then
  echo "test.sh: --sanitize and --tsan exclude each other" >&2
  exit 2
fi
if ((tsan)); then
  build_dir=${build_dir:-$root/build-tsan}
  label=${label:-threads}
  config=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DMOTIONSLAM_SANITIZE_THREAD=ON
    -DMOTIONSLAM_BUILD_BENCHMARKS=OFF -DMOTIONSLAM_BUILD_APPS=OFF -DMOTIONSLAM_THREAD_TESTS_ONLY=ON)
  # exitcode 66 on any report; the suppressions name third-party code only.
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:exitcode=66:second_deadlock_stack=1:suppressions=$root/scripts/tsan.supp}
  # OpenCV's parallel_for on one thread: its TBB pool hands work over in uninstrumented code, and
  # every OpenCV call would look racy; our own threads are what this run checks.
  export OPENCV_FOR_THREADS_NUM=${OPENCV_FOR_THREADS_NUM:-1}
elif ((sanitize)); then
  build_dir=${build_dir:-$root/build-asan}
  label=${label:-unit|sanitize}
  # Only what the unit tests need, at -O1 with line tables only (-g1: sanitizer reports still name
  # file:line; full -g doubled the compile time of an Eigen-heavy file).
  config=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DMOTIONSLAM_SANITIZE=ON
    -DMOTIONSLAM_BUILD_BENCHMARKS=OFF -DMOTIONSLAM_BUILD_APPS=OFF -DMOTIONSLAM_UNIT_TESTS_ONLY=ON)
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/scripts/lsan.supp:print_suppressions=0}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$root/scripts/ubsan.supp}
else
  build_dir=${build_dir:-$root/build}
  config=(-DCMAKE_BUILD_TYPE=Release)
fi

"$root/scripts/setup_deps.sh" "$root/build"
cmake -S "$root" -B "$build_dir" -G Ninja "${config[@]}"
cmake --build "$build_dir" -j "$jobs"
ctest_args=(--test-dir "$build_dir" --output-on-failure -j "$jobs" --timeout 900)
[[ -n $label ]] && ctest_args+=(-L "$label")
if ((sanitize || tsan)); then
  # The sanitized tests find the evo venv and ../shared exactly as the normal build does.
  ln -sfn "$root/build/venv" "$build_dir/venv"
fi
ctest "${ctest_args[@]}"
echo "test.sh: passed in $(($(date +%s) - start)) s ($build_dir${label:+, label $label})"

#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# bad_input_matrix.sh BIN_DIR WORK_DIR
#
# Every program that reads files, on every kind of bad input: rgbd_slam, camera_driver (the LCM
# program that reads sequences; memq://, no network), evaluate, segment_planes and make_sequence,
# with missing, empty, truncated and corrupt files, 8-bit depth, a wrong image size, an image
# header that declares 100000 x 100000 pixels, NaN / unsorted / duplicate timestamps, NaN poses,
# huge declared counts, a bad settings key, a map file from another camera, and a full disk (a
# 128 KB tmpfs in a private mount namespace, where unshare -m is allowed). Each run must:
#   - exit non-zero (not by a signal, not by the 60 s timeout: no crash, no hang);
#   - print a message that names the file (and line) or the settings key;
#   - leave no half-written output (no temporary file; every file there complete);
#   - with a bad frame k of a sequence: have written the k frames before it (CameraTrajectory.txt
#     holds exactly k poses).
# The LCM programs' message decoding (truncated, oversized, corrupt images, decompression bombs)
# is tested in-process (tests/lcm/*_node_test.cc) and by the fuzzers (tests/fuzz).
set -uo pipefail

bin=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
failures=0
cases=0
K=6       # the bad frame of a sequence
FRAMES=12 # frames of the sequence

fail() {
  echo "FAIL [$1]: $2"
  failures=$((failures + 1))
}

# No temporary file of write_atomically (".NAME.tmpPID_N.EXT") or elsewhere; every JSON parses;
# every TUM trajectory has 8 numbers a line.
check_outputs_complete() {
  local name=$1 dir=$2
  [[ -d $dir ]] || return 0
  local tmp
  tmp=$(find "$dir" -name '.*.tmp*' -o -name '*.tmp' -o -name '*.part' | head -3)
  [[ -z $tmp ]] || fail "$name" "half-written output left: $tmp"
  local f
  for f in $(find "$dir" -name '*.json'); do
    python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$f" 2>/dev/null ||
      fail "$name" "$f is not complete JSON"
  done
  for f in $(find "$dir" -name '*Trajectory.txt'); do
    awk '!/^#/ && NF != 8 {bad = 1} END {exit bad}' "$f" || fail "$name" "$f has an incomplete line"
  done
}

# expect NAME REGEX OUTDIR -- COMMAND...: COMMAND must exit 1..123 with output matching REGEX.
expect() {
  local name=$1 regex=$2 outdir=$3
  shift 4
  cases=$((cases + 1))
  local out rc
  out=$(timeout 60 bash -c '"$@"' bash "$@" 2>&1)
  rc=$?
  if ((rc == 124)); then
    fail "$name" "hung (killed after 60 s)"
  elif ((rc >= 128)); then
    fail "$name" "died of signal $((rc - 128)): $(printf '%s' "$out" | tail -3)"
  elif ((rc == 0)); then
    fail "$name" "exit code 0 on bad input"
  elif ! printf '%s\n' "$out" | grep -Eq -- "$regex"; then
    fail "$name" "message does not match '$regex': $(printf '%s' "$out" | grep -v '^frame ' | tail -3)"
  else
    echo "ok   [$name] exit $rc: $(printf '%s' "$out" | grep -Ei 'error|cannot|invalid' | head -1)"
  fi
  [[ $outdir == - ]] || check_outputs_complete "$name" "$outdir"
}

# poses OUTDIR N: CameraTrajectory.txt holds exactly N poses.
poses() {
  local n
  n=$(grep -cv '^#' "$1/CameraTrajectory.txt" 2>/dev/null || echo 0)
  ((n == $2)) || fail "$(basename "$1")" "CameraTrajectory.txt holds $n poses, $2 expected"
}

# PNG writer (standard library only): png PATH WIDTH HEIGHT BITS CHANNELS [--header-only]
png() {
  python3 - "$@" <<'EOF'
import struct, sys, zlib
path, w, h, bits, ch = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
ctype = {1: 0, 3: 2}[ch]
out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bits, ctype, 0, 0, 0))
if len(sys.argv) < 7:
    row = b"\x00" + bytes(w * ch * bits // 8)
    out += chunk(b"IDAT", zlib.compress(row * h)) + chunk(b"IEND", b"")
open(path, "wb").write(out)
EOF
}

# ---- a good sequence, and one run on it -------------------------------------------------------
good=$work/good
"$bin/make_sequence" --scenario static_room --frames $FRAMES --out "$good" --quiet >/dev/null ||
  { echo "FAIL: make_sequence on a good scenario"; exit 1; }
settings=$good/settings.yaml
slam() { "$bin/rgbd_slam" --settings "$settings" --deterministic --quiet "$@"; }
export bin settings
export -f slam
slam --sequence "$good" --out "$work/good_out" --save-map "$work/good.msmap" >/dev/null ||
  { echo "FAIL: rgbd_slam on the good sequence"; exit 1; }
poses "$work/good_out" $FRAMES
check_outputs_complete good "$work/good_out"

# variant NAME: a copy of the good sequence to break (images hard-linked: cheap, replaced whole).
variant() {
  local d=$work/$1
  cp -al "$good" "$d"
  echo "$d"
}
# nth_image DIR LIST K: the image path of line K (0-based, comments skipped) of DIR/LIST, column 2.
nth_image() {
  awk -v k="$3" '!/^#/ && NF { if (n++ == k) { print $2; exit } }' "$1/$2"
}
# break_file PATH: unlink first (the file may be a hard link to the good sequence's).
break_file() { rm -f "$1"; }

# ---- rgbd_slam and camera_driver on bad sequences ----------------------------------------------
# NAME REGEX MUTATE-FUNCTION POSES: MUTATE is called with the variant folder and frame K's colour
# image; POSES is what CameraTrajectory.txt must hold (K: the frames before the bad one; 0: the
# sequence is refused when it is opened, e.g. a listed file that does not exist).
bad_frame_case() {
  local name=$1 regex=$2 mutate=$3 want=$4
  local d
  d=$(variant "$name")
  local img
  img=$(nth_image "$d" associations.txt $K)
  $mutate "$d" "$d/$img"
  expect "rgbd_slam $name" "$regex" "$d.out" -- slam --sequence "$d" --out "$d.out"
  poses "$d.out" "$want"
  expect "camera_driver $name" "$regex" - -- "$bin/camera_driver" --lcm-url memq:// \
    --settings "$settings" --rate 100 "$d"
}
m_missing() { break_file "$2"; }
m_empty() { break_file "$2"; : >"$2"; }
m_truncated() { local b; b=$(stat -c %s "$2"); head -c $((b / 2)) "$good/${2#"$1"/}" >"$2.x"; break_file "$2"; mv "$2.x" "$2"; }
m_corrupt() { break_file "$2"; head -c 5000 /dev/urandom >"$2"; }
m_wrong_size() { break_file "$2"; png "$2" 32 24 8 3; }
m_bomb() { break_file "$2"; png "$2" 100000 100000 8 3 --header-only; }
depth_of() { awk -v k=$K '!/^#/ && NF { if (n++ == k) { print $4; exit } }' "$1/associations.txt"; }
m_depth8() { local p; p=$1/$(depth_of "$1"); break_file "$p"; png "$p" 640 480 8 1; }
m_depth_missing() { local p; p=$1/$(depth_of "$1"); break_file "$p"; }

bad_frame_case missing_image "associations.txt:[0-9]+: image file .*rgb/[0-9.]+\.png does not exist" \
  m_missing 0
bad_frame_case empty_image "rgb/[0-9.]+\.png.*(no image bytes|cannot read)" m_empty $K
bad_frame_case truncated_image "rgb/[0-9.]+\.png.*(truncated|corrupt|cannot)" m_truncated $K
bad_frame_case corrupt_image "rgb/[0-9.]+\.png.*(neither a PNG nor a JPEG|cannot)" m_corrupt $K
bad_frame_case wrong_size "rgb/[0-9.]+\.png.*32x24" m_wrong_size $K
bad_frame_case huge_declared_image "rgb/[0-9.]+\.png.*100000x100000" m_bomb $K
bad_frame_case depth_8bit "depth/[0-9.]+\.png.*8-bit" m_depth8 $K
bad_frame_case missing_depth "associations.txt:[0-9]+: image file .*depth/[0-9.]+\.png does not exist" \
  m_depth_missing 0

# Timestamps: the list is refused as a whole, naming its line.
list_case() {  # NAME REGEX AWK-PROGRAM (rewrites associations.txt)
  local d
  d=$(variant "$1")
  awk "$3" "$good/associations.txt" >"$d/associations.txt.new"
  rm -f "$d/associations.txt"
  mv "$d/associations.txt.new" "$d/associations.txt"
  expect "rgbd_slam $1" "$2" "$d.out" -- slam --sequence "$d" --out "$d.out"
  expect "camera_driver $1" "$2" - -- "$bin/camera_driver" --lcm-url memq:// \
    --settings "$settings" --rate 100 "$d"
}
list_case nan_timestamp "associations.txt:[0-9]+" '!/^#/ && NF && ++n == 4 {$1 = "nan"} {print}'
list_case unsorted_timestamps "associations.txt:[0-9]+.*(earlier|order|sorted|increase)" \
  '!/^#/ && NF && ++n == 4 {held = $0; next} {print} n == 5 && held != "" {print held; held = ""}'
list_case duplicate_timestamps "associations.txt:[0-9]+.*(twice|duplicate|equal|order)" \
  '!/^#/ && NF && ++n == 4 {print; print; next} {print}'
list_case empty_list "(no frames|empty)" '0'
list_case short_line "associations.txt:[0-9]+" '!/^#/ && NF && ++n == 3 {print $1; next} {print}'

d=$(variant nan_pose)
awk '!/^#/ && NF && ++n == 5 {$3 = "nan"} {print}' "$good/groundtruth.txt" >"$d/gt.new"
rm -f "$d/groundtruth.txt"
mv "$d/gt.new" "$d/groundtruth.txt"
expect "rgbd_slam nan_pose" "groundtruth.txt:[0-9]+" "$d.out" -- slam --sequence "$d" --out "$d.out"

expect "rgbd_slam missing_sequence" "nowhere.*does not exist" "$work/nowhere.out" -- \
  slam --sequence "$work/nowhere" --out "$work/nowhere.out"
cp "$settings" "$work/bad_key.yaml"
printf 'System.Bogus: 1\n' >>"$work/bad_key.yaml"
expect "rgbd_slam bad_settings_key" "System.Bogus" "$work/bad_key.out" -- \
  "$bin/rgbd_slam" --settings "$work/bad_key.yaml" --sequence "$good" --out "$work/bad_key.out"
expect "rgbd_slam bad_settings_value" "Camera.fx" "$work/bad_value.out" -- \
  slam --sequence "$good" --out "$work/bad_value.out" --set Camera.fx=-3

# Map files: from another camera, truncated, absent.
expect "rgbd_slam map_other_camera" "good.msmap.*another camera" "$work/map_cam.out" -- \
  slam --sequence "$good" --out "$work/map_cam.out" --load-map "$work/good.msmap" \
  --set Camera.fx=500
head -c 3000 "$work/good.msmap" >"$work/trunc.msmap"
expect "rgbd_slam map_truncated" "trunc.msmap.*(truncated|too early)" "$work/map_trunc.out" -- \
  slam --sequence "$good" --out "$work/map_trunc.out" --load-map "$work/trunc.msmap"

# ---- evaluate and segment_planes ------------------------------------------------------------
gt=$good/groundtruth.txt
est=$work/good_out/CameraTrajectory.txt
ev() { "$bin/evaluate" "$@"; }
export -f ev
expect "evaluate missing_gt" "none.txt" - -- ev --gt "$work/none.txt" --est "$est"
: >"$work/empty.txt"
expect "evaluate empty_est" "empty.txt" - -- ev --gt "$gt" --est "$work/empty.txt"
awk '!/^#/ && NF && ++n == 3 {$5 = "nan"} {print}' "$est" >"$work/nan_est.txt"
expect "evaluate nan_pose" "nan_est.txt:[0-9]+" - -- ev --gt "$gt" --est "$work/nan_est.txt"
awk '!/^#/ && NF && ++n == 3 {held = $0; next} {print} n == 4 && held != "" {print held; held = ""}' \
  "$est" >"$work/unsorted_est.txt"
expect "evaluate unsorted" "unsorted_est.txt:[0-9]+" - -- ev --gt "$gt" --est "$work/unsorted_est.txt"
awk '!/^#/ && NF && ++n == 3 {print $1, $2, $3; next} {print}' "$est" >"$work/short_est.txt"
expect "evaluate short_line" "short_est.txt:[0-9]+" - -- ev --gt "$gt" --est "$work/short_est.txt"
mkdir -p "$work/ev_out"
expect "evaluate json_into_missing_folder" "nofolder" - -- \
  ev --gt "$gt" --est "$est" --json "$work/nofolder/x/ate.json"

ply=$work/good_out/map.ply
sp() { "$bin/segment_planes" "$@"; }
export -f sp
expect "segment_planes missing" "none.ply" - -- sp "$work/none.ply"
head -c $(($(stat -c %s "$ply") / 2)) "$ply" >"$work/trunc.ply"
expect "segment_planes truncated" "trunc.ply" - -- sp "$work/trunc.ply"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n' \
  >"$work/huge.ply"
expect "segment_planes huge_count" "huge.ply" - -- sp "$work/huge.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\nx\n' >"$work/bad.ply"
expect "segment_planes corrupt" "bad.ply" - -- sp "$work/bad.ply"

# ---- make_sequence ----------------------------------------------------------------------------
expect "make_sequence bad_key" "bogus" "$work/ms_bad" -- \
  "$bin/make_sequence" --scenario static_room --frames 3 --out "$work/ms_bad" --set bogus.key=1 --quiet
expect "make_sequence bad_frames" "frames" "$work/ms_frames" -- \
  "$bin/make_sequence" --scenario static_room --frames 0 --out "$work/ms_frames" --quiet
expect "make_sequence missing_scenario" "nosuch" "$work/ms_none" -- \
  "$bin/make_sequence" --scenario "$work/nosuch.yaml" --out "$work/ms_none" --quiet

# ---- a full disk: a 128 KB tmpfs in a private mount namespace ---------------------------------
if unshare -m --propagation private true 2>/dev/null; then
  full=$work/full
  mkdir -p "$full"
  # inside: mount, run, and copy what was written out for the checks (the mount goes with it)
  in_full() {
    unshare -m --propagation private sh -c \
      'mount -t tmpfs -o size=128k tmpfs "$1" && shift && "$@"; rc=$?; exit $rc' sh "$full" "$@"
  }
  export full
  export -f in_full
  expect "rgbd_slam disk_full" "full/out/[a-z_./A-Z]+: write failed: No space left on device" - -- \
    in_full sh -c '"$1" --settings "$2" --deterministic --quiet --sequence "$3" --out "$4/out"; rc=$?; cp -a "$4/out" "$5" 2>/dev/null; exit $rc' \
    sh "$bin/rgbd_slam" "$settings" "$good" "$full" "$work/full_slam"
  check_outputs_complete "rgbd_slam disk_full" "$work/full_slam"
  expect "make_sequence disk_full" "full/seq/.*: write failed: No space left on device" - -- \
    in_full sh -c '"$1" --scenario static_room --frames 40 --out "$2/seq" --quiet; rc=$?; cp -a "$2/seq" "$3" 2>/dev/null; exit $rc' \
    sh "$bin/make_sequence" "$full" "$work/full_seq"
  check_outputs_complete "make_sequence disk_full" "$work/full_seq"
  [[ ! -f $work/full_seq/summary.json ]] || fail "make_sequence disk_full" "summary.json written (the folder claims to be complete)"
  expect "evaluate disk_full" "full/ate.(json|png): write failed: No space left on device" - -- \
    in_full sh -c 'head -c 131072 /dev/zero > "$1/filler" 2>/dev/null; "$2" --gt "$3" --est "$4" --json "$1/ate.json" --plot "$1/ate.png"; rc=$?; rm -f "$1/filler"; cp -a "$1" "$5"; exit $rc' \
    sh "$full" "$bin/evaluate" "$gt" "$est" "$work/full_ev"
  check_outputs_complete "evaluate disk_full" "$work/full_ev"
else
  if [[ ${CI:-} == true || ${CI:-} == 1 ]]; then
    fail "disk_full" "CI=true and unshare -m is not permitted here: the full-disk cases cannot run"
  else
    echo "skip [disk_full]: unshare -m is not permitted here"
  fi
fi

echo "bad_input_matrix: $cases cases, $failures failures"
((failures == 0))

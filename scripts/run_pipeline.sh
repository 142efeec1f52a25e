#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/run_pipeline.sh [options]
#
# Starts the whole LCM pipeline and records it with lcm-logger:
#   camera_driver (a TUM-layout sequence) -> slam_node -> plane_node -> mbot_follower -> mbot_sim
# or, with --sim-camera, mbot_sim renders the robot camera itself (the closed camera loop; no
# camera_driver). Every program's output goes to OUT/<program>.log, the recording to
# OUT/pipeline.lcmlog (renamed from pipeline.lcmlog.part once the logger has closed it).
#
# Options:
#   --sequence DIR    TUM-layout folder for camera_driver (e.g. from make_sequence)
#   --sim-camera      no camera_driver: mbot_sim --perception camera (slam_node then runs the
#                     flow_rigid keypoint filter with DIS ultrafast flow, Refine and RelativeError
#                     0.1, and mbot_follower turns at 0.8 rad/s at most, Explore at 0.6, unless
#                     --set or --settings names Filters.Type, Filters.FlowRigid.*,
#                     Control.MaxAngularSpeed, Control.ExploreTurnRate)
#   --sim-compressed  --sim-camera frames JPEG/PNG-16 encoded (default raw: everything runs on this
#                     machine over loopback, where encoding and decoding a noisy rendered depth
#                     PNG took about a fifth of the two cores' time, next to rendering and SLAM)
#   --sim-duration S  mbot_sim stops after S simulated seconds and the pipeline with it; prints
#                     mbot_sim's final "target_distance D" and "target_distance_mean10 D" (m)
#   --sim-speed X     mbot_sim's simulated seconds per real second (default 1)
#   --settings FILE   settings for every program (camera_driver needs Camera.*; default
#                     DIR/settings.yaml when the sequence has one)
#   --set KEY=VALUE   passed to every program (repeatable)
#   --duration S      stop everything after S seconds (default: when camera_driver ends, or 60)
#   --rate X          camera_driver replay speed (default 1)
#   --raw-depth       camera_driver sends JPEG colour and raw depth (no PNG on the latency path)
#   --loop            camera_driver starts the sequence over (needs --duration or Ctrl-C)
#   --preload         camera_driver reads and decodes the sequence before the first frame (on
#                     one machine, replaying the files otherwise takes about a core at 30 Hz)
#   --netns           run everything inside a private network namespace (unshare -n; loopback
#                     only, multicast routed to it): nothing leaves the namespace
#   --hosts           the robot's three computers, simulated (root): inside a private network
#                     namespace, three more for pi (camera_driver), laptop (slam_node,
#                     plane_node, lcm-logger, --also commands) and mbot (mbot_follower, mbot_sim),
#                     joined by a Linux bridge through veth pairs, addresses 169.254.76.11-13/24,
#                     MTU 1500, multicast routed to each host's eth0; default URL with ttl=1.
#                     A fourth host, guest (169.254.76.14), runs nothing: another computer on
#                     the robot's network, for fault tests (--also-on guest CMD). Each host's
#                     namespace is held by the process in OUT/host-<name>.pid (nsenter -t PID -n).
#                     At the end, every host's IP/UDP counters (/proc/net/snmp) are printed as
#                     "net HOST udp_in N udp_rcvbuf_errors N reasm_fails N reasm_ok N".
#                     Nothing touches the machine's own network
#   --url URL         LCM provider (default udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304)
#   --bin DIR         the programs (default build/bin)
#   --out DIR         logs and recording (default pipeline-<date>)
#   --no-log          no lcm-logger
#   --mcap            also convert the recording to OUT/pipeline.mcap (scripts/lcm_to_mcap.py with
#                     build/venv's Python; scripts/setup_deps.sh makes the venv)
#   --also CMD        one more command to run alongside (same namespace, with --hosts on the
#                     laptop; stopped like the others; repeatable). Every program's PID is in
#                     OUT/<program>.pid, so that such a command can inject faults (kill one)
#   --also-on HOST CMD  the same on one host of --hosts (pi, laptop, mbot or guest)
#   --camera-clock-offset S  camera_driver's wall clock runs S seconds ahead (negative: behind),
#                     through Debian's libfaketime (package faketime; CLOCK_MONOTONIC is left
#                     alone): the utime it stamps into frames is off, as on a computer without NTP
#   --sequence-stamps camera_driver stamps frames with the sequence's own times (a replay at any
#                     --rate keeps the recording's speeds; deterministic runs repeat exactly)
#
# Prints "alive <program> 1|0" and "rc <program> N" for every program at the end, and exits
# non-zero when a program died before the end or exited with an error.
set -u

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=$root/build/bin
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
raw_depth=0 preload=0 sequence="" sim_camera=0 sim_compressed=0 sim_duration="" sim_speed=1 settings="" duration="" rate=1 loop=0 netns=0 out="" log=1
sets=() also=() also_on=()
clock_offset="" sequence_stamps=0 mcap=0
url_given=0
orig_args=("$@")

usage() { sed -n '3,/^set -u/p' "${BASH_SOURCE[0]}" | grep '^#' | sed 's/^# \{0,1\}//'; }
die() { echo "run_pipeline: error: $*" >&2; exit 2; }

while (($#)); do
  case $1 in
    --sequence) sequence=${2:?--sequence needs a folder}; shift ;;
    --sim-camera) sim_camera=1 ;;
    --sim-compressed) sim_compressed=1 ;;
    --sim-duration) sim_duration=${2:?--sim-duration needs seconds}; shift ;;
    --sim-speed) sim_speed=${2:?--sim-speed needs a factor}; shift ;;
    --settings) settings=${2:?--settings needs a file}; shift ;;
    --set) sets+=(--set "${2:?--set needs KEY=VALUE}"); shift ;;
    --duration) duration=${2:?--duration needs seconds}; shift ;;
    --rate) rate=${2:?--rate needs a factor}; shift ;;
    --loop) loop=1 ;;
    --raw-depth) raw_depth=1 ;;
    --preload) preload=1 ;;
    --netns) netns=1 ;;
    --in-netns) netns=2 ;;  # internal: already inside the namespace
    --hosts) netns=3 ;;
    --in-hosts) netns=4 ;;  # internal: inside the outer namespace of --hosts
    --url) url=${2:?--url needs a URL}; url_given=1; shift ;;
    --bin) bin=${2:?--bin needs a folder}; shift ;;
    --out) out=${2:?--out needs a folder}; shift ;;
    --no-log) log=0 ;;
    --mcap) mcap=1 ;;
    --also) also+=("${2:?--also needs a command}"); also_on+=(laptop); shift ;;
    --also-on)
      case ${2:-} in pi | laptop | mbot | guest) ;; *) die "--also-on needs a host: pi, laptop, mbot or guest" ;; esac
      also_on+=("$2"); also+=("${3:?--also-on needs HOST and a command}"); shift 2 ;;
    --camera-clock-offset) clock_offset=${2:?--camera-clock-offset needs seconds}; shift ;;
    --sequence-stamps) sequence_stamps=1 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown option $1 (see --help)" ;;
  esac
  shift
done

[[ -n $sequence || $sim_camera = 1 ]] || die "give --sequence DIR or --sim-camera"
[[ -n $sequence && $sim_camera = 1 ]] && die "--sequence and --sim-camera exclude each other"
[[ -z $sequence || -d $sequence ]] || die "no sequence folder $sequence"
if [[ -z $settings && -n $sequence && -f $sequence/settings.yaml ]]; then
  settings=$sequence/settings.yaml
fi
[[ -z $settings || -f $settings ]] || die "no settings file $settings"
for p in slam_node plane_node mbot_follower mbot_sim; do
  [[ -x $bin/$p ]] || die "$bin/$p not built (cmake --build build)"
done
[[ $sim_camera = 1 || -x $bin/camera_driver ]] || die "$bin/camera_driver not built"
[[ $loop = 0 || -n $duration ]] || echo "run_pipeline: --loop without --duration: stop with Ctrl-C"
((log == 0)) || command -v lcm-logger >/dev/null || die "lcm-logger not found (liblcm-bin)"
venv_python=$root/build/venv/bin/python3
if ((mcap)); then
  ((log)) || die "--mcap converts the recording: not with --no-log"
  "$venv_python" -c "import mcap" 2>/dev/null ||
    die "--mcap needs $venv_python with the mcap package (scripts/setup_deps.sh makes it)"
fi
if [[ -n $clock_offset ]]; then
  [[ $clock_offset =~ ^[-+]?[0-9]+(\.[0-9]+)?$ ]] || die "--camera-clock-offset: '$clock_offset' is not a number of seconds"
  faketime_lib=$(ls /usr/lib/*/faketime/libfaketimeMT.so.1 /usr/lib/faketime/libfaketimeMT.so.1 2>/dev/null | head -n 1)
  [[ -n $faketime_lib ]] || die "--camera-clock-offset needs libfaketime (apt-get install faketime)"
  [[ $sim_camera = 0 ]] || die "--camera-clock-offset applies to camera_driver (not with --sim-camera)"
fi
((sequence_stamps == 0)) || [[ $sim_camera = 0 && -z $clock_offset ]] ||
  die "--sequence-stamps applies to camera_driver's wall clock stamps (not with --sim-camera or --camera-clock-offset)"
if ((netns != 3 && netns != 4)); then
  for h in "${also_on[@]}"; do [[ $h = laptop ]] || die "--also-on $h needs --hosts"; done
fi
[[ -n $out ]] || out=pipeline-$(date +%Y%m%d-%H%M%S)

if ((netns == 1)); then
  # Re-run this script inside a new network namespace (root: unshare -n; else a user namespace).
  command -v unshare >/dev/null || die "unshare not found (util-linux)"
  if [[ $(id -u) = 0 ]]; then ns=(unshare -n); else ns=(unshare -rn); fi
  exec "${ns[@]}" bash "${BASH_SOURCE[0]}" "${orig_args[@]/#--netns/--in-netns}"
fi
if ((netns == 3)); then
  [[ $(id -u) = 0 ]] || die "--hosts needs root (veth pairs, a bridge and nsenter)"
  command -v unshare >/dev/null && command -v nsenter >/dev/null || die "unshare/nsenter not found (util-linux)"
  exec unshare -n bash "${BASH_SOURCE[0]}" "${orig_args[@]/#--hosts/--in-hosts}"
fi
declare -A host_pid=()
if ((netns == 4)); then
  [[ $(ip -o link | wc -l) = 1 ]] || die "--in-hosts: this is not a fresh network namespace"
  ((url_given)) || url='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
  ip link set lo up && ip link add br0 type bridge mcast_snooping 0 && ip link set br0 up ||
    die "cannot create the bridge"
  i=11
  for h in pi laptop mbot guest; do
    # Each host: a network namespace held by a waiting process (no /run/netns entry anywhere)
    # that ends with this script, however this script ends.
    unshare -n sh -c "while kill -0 $$ 2>/dev/null; do sleep 1; done" &
    host_pid[$h]=$!
    sleep 0.1
    ip link add "v-$h" type veth peer name "e-$h" && ip link set "e-$h" netns "${host_pid[$h]}" &&
      ip link set "v-$h" master br0 up || die "cannot create the veth pair of $h"
    nsenter -t "${host_pid[$h]}" -n sh -c "ip link set lo up && ip link set e-$h name eth0 &&
      ip addr add 169.254.76.$i/24 dev eth0 && ip link set eth0 mtu 1500 up &&
      ip route add 224.0.0.0/4 dev eth0" || die "cannot configure host $h"
    i=$((i + 1))
  done
  echo "run_pipeline: hosts pi 169.254.76.11, laptop .12, mbot .13, guest .14 on a bridge; $url"
fi
host_of() {  # the --hosts computer a program runs on
  case $1 in
    camera_driver) echo pi ;;
    mbot_follower | mbot_sim) echo mbot ;;
    *) echo laptop ;;
  esac
}
if ((netns == 2)); then
  [[ $(ip -o link | wc -l) = 1 ]] || die "--in-netns: this is not a fresh network namespace"
  ip link set lo up && ip route add 224.0.0.0/4 dev lo || die "cannot set up loopback multicast"
fi

mkdir -p "$out" || die "cannot create $out"
# --hosts: the outer namespace (bridge and veth ends, e.g. v-pi) for fault injection:
# nsenter -t $(cat OUT/outer.pid) -n ip link set v-pi down
if ((netns == 4)); then
  echo $$ >"$out/outer.pid"
  for h in "${!host_pid[@]}"; do echo "${host_pid[$h]}" >"$out/host-$h.pid"; done
fi
common=(--lcm-url "$url")
[[ -n $settings ]] && common+=(--settings "$settings")
common+=("${sets[@]}")

names=() pids=()
start() {  # start NAME CMD...: in the background, output to OUT/NAME.log (--hosts: on its host)
  local name=$1; shift
  local on=()
  if ((netns == 4)); then
    local h
    h=$(host_of "$name")
    [[ -n ${start_on:-} ]] && h=$start_on
    on=(nsenter -t "${host_pid[$h]}" -n --)
    echo "host $name $h"
  fi
  "${on[@]}" "$@" >"$out/$name.log" 2>&1 &
  names+=("$name"); pids+=($!)
  echo $! >"$out/$name.pid"  # for fault injection (--also commands)
}

stop_all() {
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -TERM "${pids[i]}" 2>/dev/null; done
}
trap 'echo "run_pipeline: stopping"; stopping=1; stop_all' INT TERM
stopping=0

if ((log)); then
  start lcm-logger lcm-logger --lcm-url="$url" -f "$out/pipeline.lcmlog.part"
fi
for i in "${!also[@]}"; do start_on=${also_on[i]} start "also$((i + 1))" bash -c "exec ${also[i]}"; done
start plane_node "$bin/plane_node" "${common[@]}" --stats-interval 5
slam=("$bin/slam_node") follower=("$bin/mbot_follower")
named() {  # named KEY: a --set or the --settings file gives KEY
  [[ " ${sets[*]} " == *" $1="* ]] || { [[ -n $settings ]] && grep -q "^${1//./\\.}:" "$settings"; }
}
if ((sim_camera)); then
  # The simulated camera rides 0.2 m above the floor behind the person it follows, who fills much
  # of the view: unfiltered, SLAM locks onto the person (offline on the robot_follow scenario: ATE
  # 1.15 m and two false loop closures; with flow_rigid 6 mm). Detector-free, so it works on
  # rendered frames; DIS ultrafast flow costs about half of dis_fast (0.6 against 1.1 times the
  # ORB extraction, robot_follow at 15 frames/s; ATE 5.8 against 5.0 mm). Left out when a --set
  # or the --settings file names Filters.Type.
  named Filters.Type || slam+=(--set Filters.Type=flow_rigid --set Perception.Flow.Type=dis_ultrafast)
  # SLAM gets only some of the 30 Hz frames (dropped ones in between): flow_rigid's test against
  # the motion model's constant-velocity prediction then marked most keypoints dynamic (offline,
  # robot_follow at 15 frames/s: 93 of 150 frames lost); refining the camera motion on the flow
  # tracks all 150 (person found in 94, ATE 17 mm).
  named Filters.FlowRigid.Refine || slam+=(--set Filters.FlowRigid.Refine=1)
  # With two or more frames dropped in between, the fixed 1.5 px tolerance of the rigid test
  # still marked most of the background moving: offline, robot_follow at 10 frames/s lost track
  # in 98 of 200 frames; with 0.1 px per pixel of predicted motion none (person found in 77
  # frames against 39, ATE 6.7 mm), at 15 and 30 frames/s as before (143 of 300, 457 of 600).
  named Filters.FlowRigid.RelativeError || slam+=(--set Filters.FlowRigid.RelativeError=0.1)
  # Next to the renderer, SLAM gets 10-25 frames/s on two cores; turning at the follower's
  # default 2 rad/s, it lost track within 15 s of a 60 s run (0.1-0.2 rad between the frames it
  # got) and never relocalised while the stopped robot waited. Left out when given.
  named Control.MaxAngularSpeed || follower+=(--set Control.MaxAngularSpeed=0.8)
  named Control.ExploreTurnRate || follower+=(--set Control.ExploreTurnRate=0.6)
fi
start slam_node "${slam[@]}" "${common[@]}" --stats-interval 5
start mbot_follower "${follower[@]}" "${common[@]}" --stats-interval 5
sim=("$bin/mbot_sim" "${common[@]}" --speed "$sim_speed" --stats-interval 5)
[[ -n $sim_duration ]] && sim+=(--duration "$sim_duration")
if ((sim_camera)); then
  ((sim_compressed)) || sim+=(--raw)
  start mbot_sim "${sim[@]}" --perception camera
else
  start mbot_sim "${sim[@]}" --perception none
fi
sim_pid=${pids[-1]}
sleep 1  # let the subscribers come up before the first frame
camera_pid=""
if ((!sim_camera)); then
  cam=("$bin/camera_driver" "${common[@]}" --rate "$rate" "$sequence")
  if [[ -n $clock_offset ]]; then
    # libfaketime preloaded into camera_driver itself (the faketime program forks and would
    # not pass SIGTERM on): CLOCK_REALTIME is offset, CLOCK_MONOTONIC is left alone.
    sign=+
    [[ $clock_offset = [-+]* ]] && sign=""
    cam=(env "LD_PRELOAD=$faketime_lib" "FAKETIME=$sign$clock_offset" FAKETIME_DONT_FAKE_MONOTONIC=1
      "${cam[@]}")
  fi
  ((loop)) && cam+=(--loop)
  ((raw_depth)) && cam+=(--raw-depth)
  ((preload)) && cam+=(--preload)
  ((sequence_stamps)) && cam+=(--sequence-stamps)
  start camera_driver "${cam[@]}"
  camera_pid=${pids[-1]}
fi

# Run until --duration, or until the camera driver has published its sequence.
t0=$SECONDS
limit=${duration:-60}
[[ -z $duration && -n $camera_pid ]] && limit=1000000000
[[ -z $duration && -n $sim_duration ]] && limit=1000000000
while ((!stopping)); do
  if [[ -n $sim_duration ]] && ! kill -0 "$sim_pid" 2>/dev/null; then
    break  # the simulation has run its simulated seconds
  fi
  if [[ -n $camera_pid && -z $duration ]] && ! kill -0 "$camera_pid" 2>/dev/null; then
    sleep 2  # the last frames through SLAM, the last answer from plane_node
    break
  fi
  ((SECONDS - t0 >= limit)) && break
  sleep 0.2
done

status=0
declare -A alive
for i in "${!pids[@]}"; do
  if kill -0 "${pids[i]}" 2>/dev/null; then alive[${names[i]}]=1; else alive[${names[i]}]=0; fi
done
stop_all
for i in "${!pids[@]}"; do
  wait "${pids[i]}"
  rc=$?
  n=${names[i]}
  echo "alive $n ${alive[$n]}"
  echo "rc $n $rc"
  # camera_driver may end on its own (end of the sequence), mbot_sim with --sim-duration;
  # everything else must run to the end.
  ended_ok=0
  [[ $n = camera_driver ]] && ended_ok=1
  [[ $n = mbot_sim && -n $sim_duration ]] && ended_ok=1
  if [[ $ended_ok = 0 && ${alive[$n]} = 0 && $stopping = 0 ]]; then status=1; fi
  if ((rc != 0)); then status=1; fi
done
# Each host's IP and UDP counters: datagrams in, dropped for a full receive buffer, reassembly
# of fragmented datagrams failed (a lost fragment loses the whole datagram) and done.
net_counters() {  # net_counters NAME: /proc/net/snmp of the current namespace, one line
  awk -v h="$1" '$1 == "Ip:" && !ip { for (i = 2; i <= NF; i++) k[i] = $i; ip = 1; next }
    $1 == "Ip:" { for (i = 2; i <= NF; i++) v[k[i]] = $i; next }
    $1 == "Udp:" && !udp { for (i = 2; i <= NF; i++) u[i] = $i; udp = 1; next }
    $1 == "Udp:" { for (i = 2; i <= NF; i++) w[u[i]] = $i }
    END { printf "net %s udp_in %d udp_rcvbuf_errors %d reasm_fails %d reasm_ok %d\n", h,
          w["InDatagrams"], w["RcvbufErrors"], v["ReasmFails"], v["ReasmOKs"] }' /proc/net/snmp
}
if ((netns == 4)); then
  for h in pi laptop mbot guest; do
    nsenter -t "${host_pid[$h]}" -n bash -c "$(declare -f net_counters); net_counters $h"
  done
elif ((netns == 2)); then
  net_counters lo
fi
for h in "${!host_pid[@]}"; do kill "${host_pid[$h]}" 2>/dev/null; done
if ((log)) && [[ -f $out/pipeline.lcmlog.part ]]; then
  mv -f "$out/pipeline.lcmlog.part" "$out/pipeline.lcmlog" && echo "recording $out/pipeline.lcmlog"
  if ((mcap)); then
    "$venv_python" "$root/scripts/lcm_to_mcap.py" "$out/pipeline.lcmlog" "$out/pipeline.mcap" ||
      { echo "run_pipeline: converting the recording to MCAP failed" >&2; status=1; }
  fi
fi
if [[ -n $sim_duration ]]; then
  # mbot_sim's last summary: "target distance D m (mean of last 10 s M m)"
  line=$(grep 'target distance' "$out/mbot_sim.log" | tail -n 1)
  d=$(sed -n 's/.*target distance \([-0-9.naif]*\) m (mean of last 10 s \([-0-9.naif]*\) m).*/\1 \2/p' <<<"$line")
  echo "target_distance ${d% *}"
  echo "target_distance_mean10 ${d#* }"
fi
echo "logs $out"
exit $status

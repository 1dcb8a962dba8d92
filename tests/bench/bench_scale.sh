#!/usr/bin/env bash
# Benchmark (prints figures, asserts nothing; docs/benchmarks.md): many compensated loops on one
# machine, process per node against composed (nodelets), on a master of its own.
#   tests/bench/bench_scale.sh [--quick] [--duration S] [--max-process-loops N] [--raw FILE]
#                              [--png FILE] [--part scale|dds]
# --part scale (default): N loops loop_0..loop_{N-1} (loop.launch, the paper scenario, compensated
#   actuators, passthrough proxies: zero injected delay; composed: all in one loop_manager, with
#   loop.launch manager:=/loop_manager start_manager:=false) at 100 Hz for N = 1 5 10 20 50 100 and at
#   1 kHz for N = 1 2 5 10, each mode stopping after the first N that fails (a miss, or a loop that
#   did not run); process mode at most --max-process-loops loops (default 20: five processes a
#   loop). Each point: a window of --duration S (default 3; --quick: N = 1 only, 1 s) measured by
#   tests/bench/scale_probe.cpp, and at 1 kHz a bare SCHED_FIFO timer thread
#   (tests/bench/timer_probe.cpp) over the same window. Then the floor under a composed loop's CPU:
#   tests/bench/hop_probe.cpp at 100 Hz and 1 kHz with 1 and 7 hops. Tables and the PNG:
#   scale_table.py.
# --part dds: one loop at 1 kHz over Cyclone DDS (transport:=dds), Cyclone's own threads inherited
#   from the node (SCHED_FIFO priority − 10) or realtime at the loop threads' priority
#   (launch_scripts/cyclonedds/unicast.xml, NCS_DDS_THREAD_CLASS), waitset or listener delivery
#   (dds/delivery), against TCPROS; the bare timer; ddsperf ping-pong on loopback and, as root,
#   across a veth pair between two network namespaces.
set -euo pipefail
ROOT="$(cd -P "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"  # -P: catkin runs it via catkin_ws/src/tests
WS="$ROOT/catkin_ws"
# The devel space to run from (ncs test --sanitize points NCS_DEVEL at devel_sanitize).
DEVEL="${NCS_DEVEL:-$WS/devel}"
BIN="$DEVEL/lib/ncs_tests"
HERE="$ROOT/tests/bench"
PY=/usr/bin/python3
QUICK=0 DURATION="" MAX_PROC=20 PART=scale
RAW=/tmp/ncs_bench_scale_raw.txt PNG="$ROOT/results/bench_scale.png"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1; shift ;;
    --duration) DURATION="$2"; shift 2 ;;
    --max-process-loops) MAX_PROC="$2"; shift 2 ;;
    --raw) RAW="$2"; shift 2 ;;
    --png) PNG="$2"; shift 2 ;;
    --part)
      case "${2:-}" in scale|dds) PART="$2" ;; *) echo "bench_scale: --part must be scale or dds" >&2; exit 2 ;; esac
      shift 2 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_scale: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$DURATION" ] || { DURATION=3; [ "$QUICK" = 1 ] && DURATION=1; }
awk -v d="$DURATION" 'BEGIN{exit !(d > 0 && d <= 600)}' ||
  { echo "bench_scale: --duration must be in (0, 600] s, got '$DURATION'" >&2; exit 2; }
[[ "$MAX_PROC" =~ ^[0-9]+$ ]] && [ "$MAX_PROC" -ge 1 ] && [ "$MAX_PROC" -le 100 ] ||
  { echo "bench_scale: --max-process-loops must be in 1..100, got '$MAX_PROC'" >&2; exit 2; }
[ -x "$BIN/bench_scale_probe" ] || { echo "bench_scale: build first (./launch_scripts/ncs build)" >&2; exit 1; }
set +u; source "$DEVEL/setup.bash"; set -u
# Its own master (NCS_BENCH_PORT, default 11392) and DDS domain (NCS_BENCH_DDS_DOMAIN, default 37).
PORT=${NCS_BENCH_PORT:-11392}
export ROS_MASTER_URI=http://localhost:$PORT
WORK="$(mktemp -d)"
PIDS=()
cleanup() {
  # roslaunch's children too: a roslaunch stopped while it was still starting nodes leaves some.
  for p in "${PIDS[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 2
  for p in "${PIDS[@]}"; do pkill -9 -P "$p" 2>/dev/null || true; kill -9 "$p" 2>/dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
: >"$RAW"
roscore -p "$PORT" >"$WORK/roscore.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done

PHASE="$(sed -n 's/^actuator_phase: *//p' "$ROOT/ncs_compensation/config/paper_scenario.yaml")"
PASS="$ROOT/ncs_compensation/config/proxy_passthrough.yaml"
START_TIMEOUT=30  # per point: 20 s + 2 s a loop for every loop to send its first sample

# launch_file N PERIOD COMPOSED TRANSPORT DELIVERY: N loops in namespaces loop_0..loop_{N-1}.
launch_file() {
  local n=$1 period=$2 composed=$3 transport=$4 delivery=$5 i f="$WORK/scale.launch"
  local steps
  steps=$(awk -v d="$DURATION" -v t="$period" -v s="$START_TIMEOUT" 'BEGIN{printf "%d", (d + s + 10) / t}')
  {
    echo "<launch>"
    echo "  <rosparam file=\"$ROOT/ncs_compensation/config/paper_scenario.yaml\" command=\"load\" ns=\"scenario\"/>"
    echo "  <param name=\"scenario/sampling_period_s\" value=\"$period\" type=\"double\"/>"
    echo "  <param name=\"scenario/steps\" value=\"$steps\" type=\"int\"/>"
    # Composed: one manager for the host's loops (loop.launch manager:=, start_manager:=false).
    [ "$composed" = true ] &&
      echo "  <node pkg=\"ncs_compensation\" type=\"loop_manager\" name=\"loop_manager\"/>"
    for ((i = 0; i < n; i++)); do
      echo "  <include file=\"$ROOT/launch_scripts/launch/loop.launch\">"
      echo "    <arg name=\"ns\" value=\"loop_$i\"/> <arg name=\"composed\" value=\"$composed\"/>"
      echo "    <arg name=\"manager\" value=\"/loop_manager\"/> <arg name=\"start_manager\" value=\"false\"/>"
      echo "    <arg name=\"transport\" value=\"$transport\"/> <arg name=\"dds_domain_id\" value=\"${NCS_BENCH_DDS_DOMAIN:-0}\"/>"
      echo "    <arg name=\"proxy_measurement_config\" value=\"$PASS\"/> <arg name=\"proxy_control_config\" value=\"$PASS\"/>"
      echo "  </include>"
      if [ -n "$delivery" ]; then
        for node in plant controller actuator proxy_measurement proxy_control; do
          echo "  <param name=\"loop_$i/$node/dds/delivery\" value=\"$delivery\"/>"
        done
      fi
    done
    echo "</launch>"
  } >"$f"
  echo "$f"
}

# point LABEL N PERIOD COMPOSED [TRANSPORT [DELIVERY [RECEIPTS]]]: one run; appends its ROW lines.
point() {
  local label=$1 n=$2 period=$3 composed=$4 transport=${5:-ros} delivery=${6:-} receipts=${7:-false}
  local f lp pp
  START_TIMEOUT=$((20 + 2 * n))
  f=$(launch_file "$n" "$period" "$composed" "$transport" "$delivery")
  roslaunch "$f" >"$WORK/$label.log" 2>&1 &
  lp=$!
  PIDS+=("$lp")
  "$BIN/bench_scale_probe" _label:="$label" _launch_pid:="$lp" _loops:="$n" _duration_s:="$DURATION" \
    _start_timeout_s:="$START_TIMEOUT" _receipts:="$receipts" >"$WORK/$label.probe" 2>>"$WORK/probe.err" &
  pp=$!
  # At 1 kHz: the machine's own limit over the same window, late beyond θT.
  if awk -v t="$period" 'BEGIN{exit !(t < 0.005)}'; then
    for _ in $(seq $((START_TIMEOUT * 10))); do
      grep -q 'window open' "$WORK/$label.probe" 2>/dev/null && break
      kill -0 "$pp" 2>/dev/null || break
      sleep 0.1
    done
    if grep -q 'window open' "$WORK/$label.probe"; then
      [ "$transport" = dds ] && echo "ROW threads $label $(threads_of "$lp")" >>"$RAW"
      "$BIN/bench_timer_probe" "$label" "$(awk -v t="$period" 'BEGIN{print 1/t}')" "$DURATION" \
        "$(awk -v p="$PHASE" -v t="$period" 'BEGIN{print p*t}')" >>"$RAW" || true
    fi
  fi
  wait "$pp" || true
  grep '^ROW' "$WORK/$label.probe" >>"$RAW" || true
  echo "bench_scale: $label: $(grep -h '^ROW scale\|only' "$WORK/$label.probe" | cut -c1-160)" >&2
  local kids
  kids=$(pgrep -P "$lp" | tr '\n' ' ') || true
  kill -INT "$lp" 2>/dev/null || true
  wait "$lp" 2>/dev/null || true
  # None is left unless roslaunch was stopped while still starting nodes.
  for p in $kids; do kill -9 "$p" 2>/dev/null || true; done
}

# Which scheduling Cyclone's threads of the loop's controller (a child of roslaunch LP) got:
# "comm class rtprio; ..." (ps: FF = SCHED_FIFO, TS = time-shared).
threads_of() {
  local pid
  pid=$(pgrep -P "$1" -f "__name:=controller" | head -1) || true
  [ -n "$pid" ] && ps -L -o comm=,cls=,rtprio= -p "$pid" |
    awk '$1 ~ /^(recv|dq\.|tev)/ {printf "%s %s %s; ", $1, $2, $3}'
  return 0
}

# A point fails when a loop did not run or any miss was counted.
failed() {
  local row; row=$(grep "^ROW scale $1 " "$RAW" | head -1)
  [ -z "$row" ] && return 0
  local loops ran per
  loops=$(sed 's/.* loops=\([0-9]*\).*/\1/' <<<"$row"); ran=$(sed 's/.*loops_ran=\([0-9]*\).*/\1/' <<<"$row")
  per=$(sed 's/.*per1e4=\([0-9.]*\).*/\1/' <<<"$row")
  [ "$ran" != "$loops" ] || awk -v p="$per" 'BEGIN{exit !(p > 0)}'
}

if [ "$PART" = scale ]; then
  if [ "$QUICK" = 1 ]; then R100=(1); R1K=(1); else R100=(1 5 10 20 50 100); R1K=(1 2 5 10); fi
  for mode in process composed; do
    composed=false; [ "$mode" = composed ] && composed=true
    for n in "${R100[@]}"; do
      [ "$mode" = process ] && [ "$n" -gt "$MAX_PROC" ] && { echo "ROW capped ${mode}_100Hz_$n" >>"$RAW"; break; }
      point "${mode}_100Hz_$n" "$n" 0.01 "$composed"
      failed "${mode}_100Hz_$n" && break
    done
    for n in "${R1K[@]}"; do
      [ "$mode" = process ] && [ "$n" -gt "$MAX_PROC" ] && { echo "ROW capped ${mode}_1kHz_$n" >>"$RAW"; break; }
      point "${mode}_1kHz_$n" "$n" 0.001 "$composed"
      failed "${mode}_1kHz_$n" && break
    done
  done
  # The floor: roscpp's intra-process delivery and two wake-ups, no loop code (hop_probe.cpp).
  for rate in 100Hz:100 1kHz:1000; do
    for hops in 1 7; do
      "$BIN/bench_hop_probe" "hop_${rate%%:*}_$hops" "${rate#*:}" "$DURATION" "$hops" 2>>"$WORK/probe.err" |
        grep '^ROW' >>"$RAW" || echo "bench_scale: hop_probe $rate Hz $hops hops failed" >&2
    done
  done
  "$PY" "$HERE/scale_table.py" --part scale --raw "$RAW" --png "$PNG" --duration "$DURATION" \
    --max-process-loops "$MAX_PROC"
fi

if [ "$PART" = dds ]; then
  # The shipped unicast configuration (loop.launch does not set it; paper.launch does), on a
  # domain of its own unless the caller chose one.
  export CYCLONEDDS_URI="file://$ROOT/launch_scripts/cyclonedds/unicast.xml"
  export NCS_BENCH_DDS_DOMAIN=${NCS_BENCH_DDS_DOMAIN:-37}
  # rtt_row LINK FILE: ddsperf's per-second round-trip percentiles (µs) as one ROW line.
  rtt_row() {
    awk -v link="$1" '/ size .* 50% /{for(i=1;i<=NF;i++) if($i=="50%"||$i=="99%"||$i=="max"){v=$(i+1); sub("us","",v); a[$i]=a[$i] " " v}}
      END{printf "ROW ddsperf %s rtt_us p50:%s p99:%s max:%s\n", link, a["50%"], a["99%"], a["max"]}' "$2" >>"$RAW"
  }
  dds_point() {
    local label=$1 class=$2 delivery=$3
    (
      [ -n "$class" ] && export NCS_DDS_THREAD_CLASS="$class" NCS_DDS_THREAD_PRIORITY=default
      point "$label" 1 0.001 false dds "$delivery" true
    )
  }
  point tcpros_1kHz 1 0.001 false ros "" true
  # Cyclone's threads inherit the node process's policy (SCHED_FIFO NCS_REALTIME_PRIORITY - 10),
  # or are set by the XML to realtime at the loop threads' priority (the default of a node).
  dds_point dds_waitset_inherited default waitset
  dds_point dds_waitset_realtime "" waitset
  dds_point dds_listener_inherited default listener
  dds_point dds_listener_realtime "" listener
  # One DDS hop without ROS: ddsperf ping-pong, 1 kHz, 128 B, both ends SCHED_FIFO at the loop
  # threads' priority (round trip / 2 = one hop including serialization).
  if command -v ddsperf >/dev/null; then
    rt=${NCS_REALTIME_PRIORITY:-50}
    (
      export NCS_DDS_THREAD_CLASS=realtime NCS_DDS_THREAD_PRIORITY="$rt"
      timeout $((${DURATION%.*} + 12)) chrt -f "$rt" ddsperf -D $((${DURATION%.*} + 4)) -i "$NCS_BENCH_DDS_DOMAIN" pong >/dev/null 2>&1 &
      sleep 1
      timeout $((${DURATION%.*} + 10)) chrt -f "$rt" ddsperf -D "$((${DURATION%.*} + 1))" -i "$NCS_BENCH_DDS_DOMAIN" ping 1000Hz size 128 >"$WORK/ping.txt" 2>&1 || true
      wait || true
    )
    rtt_row lo "$WORK/ping.txt"
    # The same across a veth pair between two network namespaces (root only; the multi-host
    # test's layout, tests/scripts/test_multihost_dds.sh, with addresses of its own).
    if [ "$(id -u)" -eq 0 ] && command -v ip >/dev/null; then
      A=ncs_bench_p B=ncs_bench_c
      ip netns del $A 2>/dev/null || true; ip netns del $B 2>/dev/null || true
      if ip netns add $A && ip netns add $B &&
          ip link add ncs_bveth_p netns $A type veth peer name ncs_bveth_c netns $B &&
          ip -n $A addr add 10.213.1.1/30 dev ncs_bveth_p && ip -n $B addr add 10.213.1.2/30 dev ncs_bveth_c &&
          ip -n $A link set lo up && ip -n $B link set lo up &&
          ip -n $A link set ncs_bveth_p up && ip -n $B link set ncs_bveth_c up; then
        (
          export NCS_DDS_THREAD_CLASS=realtime NCS_DDS_THREAD_PRIORITY="$rt"
          NCS_DDS_INTERFACE=ncs_bveth_c NCS_DDS_SELF=10.213.1.2 NCS_DDS_PEER=10.213.1.1 \
            timeout $((${DURATION%.*} + 12)) ip netns exec $B chrt -f "$rt" ddsperf -D $((${DURATION%.*} + 4)) -i "$NCS_BENCH_DDS_DOMAIN" pong >/dev/null 2>&1 &
          sleep 1
          NCS_DDS_INTERFACE=ncs_bveth_p NCS_DDS_SELF=10.213.1.1 NCS_DDS_PEER=10.213.1.2 \
            timeout $((${DURATION%.*} + 10)) ip netns exec $A chrt -f "$rt" ddsperf -D "$((${DURATION%.*} + 1))" -i "$NCS_BENCH_DDS_DOMAIN" ping 1000Hz size 128 >"$WORK/ping_veth.txt" 2>&1 || true
          wait || true
        )
        rtt_row veth "$WORK/ping_veth.txt"
      fi
      ip netns del $A 2>/dev/null || true; ip netns del $B 2>/dev/null || true
    fi
  fi
  "$PY" "$HERE/scale_table.py" --part dds --raw "$RAW" --duration "$DURATION"
fi

#!/usr/bin/env bash
# Benchmark (prints figures, asserts nothing; docs/benchmarks.md): the ROS loop and its bare
# transports, side by side in one run, on a master of its own (port 11391).
#   tests/bench/bench_loop.sh [--quick] [--raw FILE]
# Rows: loop at 100 Hz and 1 kHz with tcpNoDelay and without (zero injected delay: passthrough
# proxies), DDS when the nodes accept transport:=dds, the loop at 1 kHz with the paper's Markov
# age on the control proxy (proxy release accuracy); bare roscpp pairs (same message, same rates);
# Cyclone ddsperf ping-pong at 1 kHz; the loop with NCS_REALTIME_PRIORITY=0 (all time-shared);
# the machine baseline (timer_probe.cpp) and the vCPU steal time. Every figure comes from the
# "ROW" lines of tests/bench/{loop_probe,bare_pair,timer_probe}.cpp (kept in --raw FILE).
set -euo pipefail
ROOT="$(cd -P "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
WS="$ROOT/catkin_ws"
BIN="$WS/devel/lib/ncs_tests"
HERE="$ROOT/tests/bench"
QUICK=0
RAW=/tmp/ncs_bench_loop_raw.txt
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1; shift ;;
    --raw) RAW="$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_loop: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$BIN/bench_loop_probe" ] || { echo "bench_loop: build first (./launch_scripts/ncs build)" >&2; exit 1; }
set +u; source "$WS/devel/setup.bash"; set -u
export ROS_MASTER_URI=http://localhost:11391
if [ "$QUICK" = 1 ]; then S100=300; S1K=2000; BARE=1000; DDS_S=3; else S100=3000; S1K=10000; BARE=5000; DDS_S=10; fi
WORK="$(mktemp -d)"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
: >"$RAW"
roscore -p 11391 >"$WORK/roscore.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done

DDS=0
grep -q 'name="transport"' "$ROOT/launch_scripts/launch/loop.launch" && DDS=1

# The probe and the bare pairs run at the priority of the nodes' roscpp threads (runNode: SCHED_FIFO
# NCS_REALTIME_PRIORITY − 10), so that they measure what the loop's subscribers see; with
# NCS_REALTIME_PRIORITY=0 (the "time-shared" rows) everything is time-shared.
# (A prefix, not a wrapper function: "$!" of a backgrounded command must be the binary's pid.)
rt_prefix() {
  local rt=${NCS_REALTIME_PRIORITY:-50}
  [ "$rt" -gt 0 ] && echo "chrt -f $((rt > 10 ? rt - 10 : 1))"
  return 0
}
# loop LABEL PERIOD STEPS NODELAY PROXY_CONFIG [EXTRA roslaunch args]
loop() {
  local label=$1 period=$2 steps=$3 nodelay=$4 proxy=$5; shift 5
  roslaunch "$HERE/bench_loop.launch" sampling_period_s:="$period" steps:="$steps" \
    tcp_nodelay:="$nodelay" proxy_control_config:="$proxy" "$@" >"$WORK/$label.log" 2>&1 &
  local lp=$!
  PIDS+=("$lp")
  $(rt_prefix) "$BIN/bench_loop_probe" _label:="$label" _launch_pid:="$lp" _variant:=bench _sampling_period_s:="$period" \
    _actuator_phase:="$(sed -n 's/^actuator_phase: *//p' "$ROOT/ncs_compensation/config/paper_scenario.yaml")" \
    _steps:="$steps" _tcp_nodelay:="$nodelay" \
    _timeout_s:="$(awk -v s="$steps" -v t="$period" 'BEGIN{print s*t+60}')" >>"$RAW" 2>>"$WORK/probe.err" || true
  kill -INT "$lp" 2>/dev/null || true
  wait "$lp" 2>/dev/null || true
}
# bare LABEL RATE COUNT NODELAY
bare() {
  local label=$1 rate=$2 count=$3 nodelay=$4
  $(rt_prefix) "$BIN/bench_bare_pair" _mode:=pub _rate_hz:="$rate" _u_size:=4 _tcp_nodelay:="$nodelay" >/dev/null 2>&1 &
  local pp=$!
  PIDS+=("$pp")
  $(rt_prefix) "$BIN/bench_bare_pair" _mode:=sub _count:="$count" _label:="$label" _tcp_nodelay:="$nodelay" \
    _timeout_s:=120 | grep '^ROW' >>"$RAW" || true
  kill -INT "$pp" 2>/dev/null || true
  wait "$pp" 2>/dev/null || true
}

# Machine baseline (tests/bench/timer_probe.cpp): a bare real-time thread's wake-up lateness, idle
# and while the 100 Hz loop runs, and the vCPU steal time over the whole benchmark.
TIMER_S=30; [ "$QUICK" = 1 ] && TIMER_S=3
steal_ms() { awk -v hz="$(getconf CLK_TCK)" '/^cpu[0-9]/{s+=$9} END{printf "%.0f", 1000*s/hz}' /proc/stat; }
STEAL0=$(steal_ms); T0=$(date +%s)
"$BIN/bench_timer_probe" idle_1kHz 1000 "$TIMER_S" >>"$RAW" || true

PASS="$ROOT/ncs_compensation/config/proxy_passthrough.yaml"
AGE="$ROOT/ncs_compensation/config/proxy_paper_age.yaml"
echo "bench_loop: bare pairs, then the loop ($S100 steps at 100 Hz, $S1K at 1 kHz)" >&2
bare tcpros_100Hz_nodelay 100 $((BARE / 10)) true
bare tcpros_100Hz_nagle 100 $((BARE / 10)) false
bare tcpros_1kHz_nodelay 1000 "$BARE" true
bare tcpros_1kHz_nagle 1000 "$BARE" false
"$BIN/bench_timer_probe" during_loop_1kHz 1000 "$(awk -v s="$S100" 'BEGIN{print s*0.01}')" >>"$RAW" &
TP=$!
loop tcpros_100Hz_nodelay 0.01 "$S100" true "$PASS"
wait "$TP" || true
loop tcpros_100Hz_nagle 0.01 "$S100" false "$PASS"
loop tcpros_1kHz_nodelay 0.001 "$S1K" true "$PASS"
loop tcpros_1kHz_nagle 0.001 "$S1K" false "$PASS"
if [ "$DDS" = 1 ]; then
  loop dds_100Hz 0.01 "$S100" true "$PASS" transport:=dds
  loop dds_1kHz 0.001 "$S1K" true "$PASS" transport:=dds
fi
loop markov_1kHz 0.001 "$S1K" true "$AGE"
NCS_REALTIME_PRIORITY=0 loop timeshared_100Hz_nodelay 0.01 "$S100" true "$PASS"
NCS_REALTIME_PRIORITY=0 loop timeshared_1kHz_nodelay 0.001 "$S1K" true "$PASS"

STEAL1=$(steal_ms); T1=$(date +%s)

# Cyclone DDS ping-pong, 1 kHz, 128-byte samples (the ControlPacket is ~110 bytes): round trip.
DDSPERF=""
if command -v ddsperf >/dev/null; then
  timeout $((DDS_S + 10)) ddsperf -D $((DDS_S + 2)) pong >/dev/null 2>&1 &
  PIDS+=($!)
  sleep 0.5
  timeout $((DDS_S + 10)) ddsperf -D "$DDS_S" ping 1000Hz size 128 >"$WORK/ping.txt" 2>&1 || true
  # One line per second: median over the seconds of p50 and of p99, max of max.
  col() { awk -v k="$1" '/ size .* 50% /{for(i=1;i<=NF;i++) if($i==k){v=$(i+1); sub("us","",v); printf "%.3f\n", v/1000}}' "$WORK/ping.txt" | sort -g; }
  n=$(col 50% | wc -l)
  if [ "$n" -gt 0 ]; then
    mid=$(( (n + 1) / 2 ))
    DDSPERF="$n seconds, p50 $(col 50% | sed -n "${mid}p") / p99 $(col 99% | sed -n "${mid}p") / max $(col max | tail -1)"
  fi
fi

# Tables from the ROW lines.
field() { sed -n "s/^ROW $1 $2 .*$3=\([^ ]*\).*/\1/p" "$RAW" | head -1; }
trip() { local p50 p99 mx; p50=$(field "$1" "$2" p50); p99=$(field "$1" "$2" p99); mx=$(field "$1" "$2" max);
  [ -n "$p50" ] && echo "$p50 / $p99 / $mx" || echo "n/a"; }
echo "### Loop latency and jitter (ms, p50 / p99 / max)"
echo
echo "Latency: sample_stamp → receipt of the control packet at actuator/control (4 TCPROS hops:"
echo "plant → proxy → controller → proxy → actuator), zero injected delay. Jitter: AppliedControl"
echo "stamp − (t_k + θT). Bare: one hop, a roscpp pair with the same ControlPacket (4 doubles)."
echo
echo "| transport | rate | loop latency | bare pair one hop | loop − 4 × bare p50 | jitter | misses / 10^4 | CPU per node (% of one core) |"
echo "|---|---|---|---|---|---|---|---|"
for row in tcpros_100Hz_nodelay tcpros_100Hz_nagle tcpros_1kHz_nodelay tcpros_1kHz_nagle dds_100Hz dds_1kHz \
  timeshared_100Hz_nodelay timeshared_1kHz_nodelay; do
  rate=100Hz; [[ $row == *1kHz* ]] && rate=1kHz
  tr="${row%%_*}"; [[ $row == *nagle ]] && tr="TCPROS, no tcpNoDelay"; [[ $row == *nodelay ]] && tr="TCPROS, tcpNoDelay"
  [[ $row == timeshared* ]] && tr="TCPROS, tcpNoDelay, no real-time priority"
  if [[ $row == dds* ]]; then
    tr="DDS"
    if [ "$DDS" = 0 ]; then echo "| DDS | $rate | not available in this build | — | — | — | — | — |"; continue; fi
  fi
  bare_row=${row/timeshared/tcpros}
  lat=$(trip latency "$row"); b=$(trip bare "$bare_row")
  lp=$(field latency "$row" p50); bp=$(field bare "$bare_row" p50)
  add="n/a"; [ -n "$lp" ] && [ -n "$bp" ] && add=$(awk -v l="$lp" -v b="$bp" 'BEGIN{printf "%.3f", l-4*b}')
  mis=$(sed -n "s/^ROW misses $row .*per1e4=\([^ ]*\).*/\1/p" "$RAW" | head -1)
  st=$(sed -n "s/^ROW misses $row .*steps=\([^ ]*\).*/\1/p" "$RAW" | head -1)
  cpu=$(sed -n "s/^ROW cpu $row //p" "$RAW" | head -1 | sed 's|/bench/||g')
  echo "| $tr | $rate | $lat | $b | $add | $(trip jitter "$row") | ${mis:-n/a} (of ${st:-0}) | ${cpu:-n/a} |"
done
echo
echo "Cyclone DDS bare pair (ddsperf ping/pong, 1 kHz, 128 B, round trip, ms; median over seconds): ${DDSPERF:-ddsperf not installed}"
echo
timer() { local r; r=$(sed -n "s/^ROW timer $1 //p" "$RAW" | head -1); [ -n "$r" ] && echo "$r" || echo "n/a"; }
echo "### Machine baseline (no ROS): wake-up lateness of a bare real-time thread, ms"
echo
echo "tests/bench/timer_probe.cpp: clock_nanosleep to absolute instants at 1 kHz, SCHED_FIFO at the"
echo "loop threads' priority; over1ms / over5ms count wake-ups later than 1 / 5 ms."
echo
echo "- idle, ${TIMER_S} s: $(timer idle_1kHz)"
echo "- while the 100 Hz TCPROS loop runs: $(timer during_loop_1kHz)"
echo "- vCPU steal time (/proc/stat, both vCPUs) over the loop benchmark: $((STEAL1 - STEAL0)) ms in $((T1 - T0)) s"
echo
echo "### Delay proxy release accuracy (1 kHz, paper Markov age on the control channel)"
echo
echo "|t_out − (t_in + intended_delay_s)| over every released packet of both proxies, ms:"
echo "p50 / p99 / max = $(trip proxy markov_1kHz) ($(field proxy markov_1kHz n) packets);"
echo "zero-delay proxies at 1 kHz for comparison: $(trip proxy tcpros_1kHz_nodelay)."
echo "Markov run: jitter $(trip jitter markov_1kHz), misses / 10^4 $(sed -n 's/^ROW misses markov_1kHz .*per1e4=\([^ ]*\).*/\1/p' "$RAW" | head -1)."

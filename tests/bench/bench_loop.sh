#!/usr/bin/env bash
# Benchmark (prints figures, asserts nothing; README "Benchmarks"): the ROS loop and its bare
# transports, side by side in one run, on a master of its own (port 11391).
#   tests/bench/bench_loop.sh [--quick] [--raw FILE]
# Rows: loop at 100 Hz and 1 kHz with tcpNoDelay and without (zero injected delay: passthrough
# proxies), DDS when the nodes accept transport:=dds, the loop at 1 kHz with the paper's Markov
# age on the control proxy (proxy release accuracy); bare roscpp pairs (same message, same rates);
# Cyclone ddsperf ping-pong at 1 kHz. Every figure comes from tests/bench/loop_probe.cpp or
# bare_pair.cpp "ROW" lines (kept in --raw FILE).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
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

# loop LABEL PERIOD STEPS NODELAY PROXY_CONFIG [EXTRA roslaunch args]
loop() {
  local label=$1 period=$2 steps=$3 nodelay=$4 proxy=$5; shift 5
  roslaunch "$HERE/bench_loop.launch" sampling_period_s:="$period" steps:="$steps" \
    tcp_nodelay:="$nodelay" proxy_control_config:="$proxy" "$@" >"$WORK/$label.log" 2>&1 &
  local lp=$!
  PIDS+=("$lp")
  "$BIN/bench_loop_probe" _label:="$label" _launch_pid:="$lp" _variant:=bench _sampling_period_s:="$period" \
    _actuator_phase:="$(sed -n 's/^actuator_phase: *//p' "$ROOT/ncs_compensation/config/paper_scenario.yaml")" \
    _steps:="$steps" _tcp_nodelay:="$nodelay" \
    _timeout_s:="$(awk -v s="$steps" -v t="$period" 'BEGIN{print s*t+60}')" >>"$RAW" 2>>"$WORK/probe.err" || true
  kill -INT "$lp" 2>/dev/null || true
  wait "$lp" 2>/dev/null || true
}
# bare LABEL RATE COUNT NODELAY
bare() {
  local label=$1 rate=$2 count=$3 nodelay=$4
  "$BIN/bench_bare_pair" _mode:=pub _rate_hz:="$rate" _u_size:=4 _tcp_nodelay:="$nodelay" >/dev/null 2>&1 &
  local pp=$!
  PIDS+=("$pp")
  "$BIN/bench_bare_pair" _mode:=sub _count:="$count" _label:="$label" _tcp_nodelay:="$nodelay" \
    _timeout_s:=120 | grep '^ROW' >>"$RAW" || true
  kill -INT "$pp" 2>/dev/null || true
  wait "$pp" 2>/dev/null || true
}

PASS="$ROOT/ncs_compensation/config/proxy_passthrough.yaml"
AGE="$ROOT/ncs_compensation/config/proxy_paper_age.yaml"
echo "bench_loop: bare pairs, then the loop ($S100 steps at 100 Hz, $S1K at 1 kHz)" >&2
bare tcpros_100Hz_nodelay 100 $((BARE / 10)) true
bare tcpros_100Hz_nagle 100 $((BARE / 10)) false
bare tcpros_1kHz_nodelay 1000 "$BARE" true
bare tcpros_1kHz_nagle 1000 "$BARE" false
loop tcpros_100Hz_nodelay 0.01 "$S100" true "$PASS"
loop tcpros_100Hz_nagle 0.01 "$S100" false "$PASS"
loop tcpros_1kHz_nodelay 0.001 "$S1K" true "$PASS"
loop tcpros_1kHz_nagle 0.001 "$S1K" false "$PASS"
if [ "$DDS" = 1 ]; then
  loop dds_100Hz 0.01 "$S100" true "$PASS" transport:=dds
  loop dds_1kHz 0.001 "$S1K" true "$PASS" transport:=dds
fi
loop markov_1kHz 0.001 "$S1K" true "$AGE"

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
for row in tcpros_100Hz_nodelay tcpros_100Hz_nagle tcpros_1kHz_nodelay tcpros_1kHz_nagle dds_100Hz dds_1kHz; do
  rate=100Hz; [[ $row == *1kHz* ]] && rate=1kHz
  tr="${row%%_*}"; [[ $row == *nagle ]] && tr="TCPROS, no tcpNoDelay"; [[ $row == *nodelay ]] && tr="TCPROS, tcpNoDelay"
  if [[ $row == dds* ]]; then
    tr="DDS"
    if [ "$DDS" = 0 ]; then echo "| DDS | $rate | not available in this build | — | — | — | — | — |"; continue; fi
  fi
  lat=$(trip latency "$row"); b=$(trip bare "$row")
  lp=$(field latency "$row" p50); bp=$(field bare "$row" p50)
  add="n/a"; [ -n "$lp" ] && [ -n "$bp" ] && add=$(awk -v l="$lp" -v b="$bp" 'BEGIN{printf "%.3f", l-4*b}')
  mis=$(sed -n "s/^ROW misses $row .*per1e4=\([^ ]*\).*/\1/p" "$RAW" | head -1)
  st=$(sed -n "s/^ROW misses $row .*steps=\([^ ]*\).*/\1/p" "$RAW" | head -1)
  cpu=$(sed -n "s/^ROW cpu $row //p" "$RAW" | head -1 | sed 's|/bench/||g')
  echo "| $tr | $rate | $lat | $b | $add | $(trip jitter "$row") | ${mis:-n/a} (of ${st:-0}) | ${cpu:-n/a} |"
done
echo
echo "Cyclone DDS bare pair (ddsperf ping/pong, 1 kHz, 128 B, round trip, ms; median over seconds): ${DDSPERF:-ddsperf not installed}"
echo
echo "### Delay proxy release accuracy (1 kHz, paper Markov age on the control channel)"
echo
echo "|t_out − (t_in + intended_delay_s)| over every released packet of both proxies, ms:"
echo "p50 / p99 / max = $(trip proxy markov_1kHz) ($(field proxy markov_1kHz n) packets);"
echo "zero-delay proxies at 1 kHz for comparison: $(trip proxy tcpros_1kHz_nodelay)."
echo "Markov run: jitter $(trip jitter markov_1kHz), misses / 10^4 $(sed -n 's/^ROW misses markov_1kHz .*per1e4=\([^ ]*\).*/\1/p' "$RAW" | head -1)."

#!/usr/bin/env bash
# Benchmark (prints, asserts nothing): the delay monitor's false alarms per hour on the paper's
# stationary age chain and its detection delay when the chain switches (docs/monitor.md), by
# evaluate_delay_monitor on simulated ages (T = 0.5 s, config/delay_monitor.yaml with one key
# changed per row).
#   tests/bench/bench_monitor.sh [HOURS_PER_SEED] [SEEDS]   (defaults 100 and 10; 100 switch runs)
# Needs a built workspace (./launch_scripts/ncs build).
set -euo pipefail
ROOT="$(cd -P "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TOOL="$ROOT/catkin_ws/devel/lib/ncs_compensation/evaluate_delay_monitor"
CONFIG="$ROOT/ncs_compensation/config"
HOURS="${1:-100}"
SEEDS="${2:-10}"
[ -x "$TOOL" ] || { echo "bench_monitor: build first (./launch_scripts/ncs build)" >&2; exit 1; }
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
# The chains after the switch, over the paper's ages 1, 2, 3.
echo "transition_matrix: [[0.3, 0.7, 0.0], [0.1, 0.3, 0.6], [0.1, 0.2, 0.7]]" >"$WORK/worse.yaml"
echo "transition_matrix: [[0.4, 0.6, 0.0], [0.2, 0.4, 0.4], [0.2, 0.4, 0.4]]" >"$WORK/mild.yaml"
with() {  # with KEY VALUE: the monitor's config with KEY set to VALUE
  sed "s/^$1: .*/$1: $2/" "$CONFIG/delay_monitor.yaml" >"$WORK/c.yaml"
  echo "$WORK/c.yaml"
}
run() { "$TOOL" --scenario "$CONFIG/paper_scenario.yaml" "$@"; }

echo "== false alarms per hour by target (window 600 s, test every 10 s), $SEEDS x $HOURS h"
for fa in 0.01 0.1 1 10; do
  echo "target $fa/h: $(run --config "$(with false_alarms_per_hour "$fa")" --hours "$HOURS" --seeds "$SEEDS" | grep '^stationary')"
done
echo "== false alarms per hour by window (target 0.1/h)"
for w in 120 300 600 1200; do
  echo "window $w s: $(run --config "$(with window_s "$w")" --hours "$HOURS" --seeds "$SEEDS" | grep '^stationary')"
done
echo "== detection delay by window (target 0.1/h, switch after one window, 100 runs, 1 h after)"
for w in 120 300 600 1200; do
  for chain in worse mild; do
    run --config "$(with window_s "$w")" --hours 1 --seeds 100 --switch-to "$WORK/$chain.yaml" --after-s 3600 |
      grep -E '^(switch|delay)' | sed "s|^|window $w s, $chain: |"
  done
done

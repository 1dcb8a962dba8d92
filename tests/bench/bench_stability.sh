#!/usr/bin/env bash
# Benchmark (prints, asserts nothing): wall time of one CSDP solve of the LMI (18) margin for
# m = 1..6 on the paper plant, min/median/max over REPEATS runs (default 5).
#   tests/bench/bench_stability.sh [REPEATS]
# Needs a built workspace (./launch_scripts/ncs build). For m != 3 the delay chain over ages 1..m
# is row i uniform over the reachable ages 1..min(i+1, m) (the paper's own P^r for m = 3 is not
# defined for other m). The time is that of the isolated solve (fork, CSDP, result) as the tool
# reports it in stability.yaml (lmi.solve_time_s).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TOOL="$ROOT/catkin_ws/devel/lib/ncs_compensation/check_stability"
PAPER="$ROOT/ncs_compensation/config/paper_scenario.yaml"
REPEATS="${1:-5}"
[ -x "$TOOL" ] || { echo "bench_stability: build first (./launch_scripts/ncs build)" >&2; exit 1; }
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

echo "LMI (18) margin solve time, paper plant, $REPEATS repeats ($(nproc) cores, $(uname -m))"
printf "%3s %5s %10s %10s %10s %10s %13s %s\n" m N variables min_s median_s max_s "t*" status
for m in 1 2 3 4 5 6; do
  scenario="$WORK/m$m.yaml"
  /usr/bin/python3 - "$PAPER" "$scenario" "$m" <<'PY'
import sys, yaml
src, dst, m = sys.argv[1], sys.argv[2], int(sys.argv[3])
s = yaml.safe_load(open(src))
s["controller"]["m"] = m
s["controller"]["horizon"] = m
s["warmup_steps"] = m + 1
if m != 3:
    rows = []
    for i in range(1, m + 1):
        top = min(i + 1, m)
        rows.append([1.0 / top if j <= top else 0.0 for j in range(1, m + 1)])
    s["delay"] = {"states": list(range(1, m + 1)), "transition_matrix": rows}
yaml.safe_dump(s, open(dst, "w"))
PY
  times=()
  for r in $(seq "$REPEATS"); do
    "$TOOL" --scenario "$scenario" --no-robustness --mc-paths 1 --mc-steps 1 --output "$WORK/out.yaml" >/dev/null
    times+=("$(sed -n 's/^  solve_time_s: //p' "$WORK/out.yaml")")
  done
  sorted=($(printf "%s\n" "${times[@]}" | sort -g))
  vars="$(sed -n 's/^  variables: //p' "$WORK/out.yaml")"
  margin="$(sed -n 's/^  margin: //p' "$WORK/out.yaml")"
  status="$(sed -n 's/^  status: //p' "$WORK/out.yaml")"
  printf "%3d %5d %10s %10.3f %10.3f %10.3f %13.4g %s\n" "$m" $((2 * (m + 1))) "$vars" \
    "${sorted[0]}" "${sorted[$((REPEATS / 2))]}" "${sorted[$((REPEATS - 1))]}" "$margin" "$status"
done

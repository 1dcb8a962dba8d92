#!/usr/bin/env bash
# Smoke test of the benchmark binaries (docs/benchmarks.md): each starts and prints its header.
# Measures nothing. Usage: test_bench_smoke.sh JUNIT_XML BIN_DIR (registered with
# catkin_run_tests_target).
set -uo pipefail
xml="$1"
bin="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JUNIT_SUITE=bench_smoke
# shellcheck source=junit_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/junit_checks.sh"
# One short Google Benchmark case: the header and the case's row must be printed.
check compute_prints_rows bash -c "'$bin/bench_compute' --benchmark_filter='predict/n:2/m:3' \
  --benchmark_min_time=0.01 2>&1 | grep -q 'predict/n:2/m:3'"
check compute_lists_all_sizes bash -c "test \$('$bin/bench_compute' --benchmark_list_tests | wc -l) -eq 18"
# The ROS binaries without a master: they print their header before waiting for one.
check bare_pair_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_bare_pair' | grep -q 'bare_pair: ready'"
check loop_probe_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_loop_probe' | grep -q 'loop_probe: ready'"
# The machine baseline: 100 wake-ups at 1 kHz are all counted; a bad rate is refused.
check timer_probe_counts_wakeups bash -c "'$bin/bench_timer_probe' smoke 1000 0.1 | grep -q '^ROW timer smoke n=100 '"
check timer_probe_refuses_bad_rate bash -c "'$bin/bench_timer_probe' smoke 0 1; test \$? -eq 2"
check bench_loop_help bash -c "'$here/bench/bench_loop.sh' --help | grep -q 'bench_loop.sh'"
write_junit "$xml" bench_smoke

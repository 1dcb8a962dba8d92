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
# 18 predict/tick sizes + 40 worst-age ticks (5 n x 4 H x 2 modes) + 4 estimator sizes.
check compute_lists_all_sizes bash -c "test \$('$bin/bench_compute' --benchmark_list_tests | wc -l) -eq 62"
check compute_estimator_step_prints_row bash -c "'$bin/bench_compute' \
  --benchmark_filter='estimatorStep/n:6/p:3' --benchmark_min_time=0.01 2>&1 | \
  grep -q 'estimatorStep/n:6/p:3'"
check compute_consistent_tick_prints_row bash -c "'$bin/bench_compute' \
  --benchmark_filter='actuatorWorstAge/n:2/H:3/consistent:1' --benchmark_min_time=0.01 2>&1 | \
  grep -q 'actuatorWorstAge/n:2/H:3/consistent:1'"
# The ROS binaries without a master: they print their header before waiting for one.
check bare_pair_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_bare_pair' | grep -q 'bare_pair: ready'"
check loop_probe_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_loop_probe' | grep -q 'loop_probe: ready'"
# The machine baseline: 100 wake-ups at 1 kHz are all counted; a bad rate is refused.
check timer_probe_counts_wakeups bash -c "'$bin/bench_timer_probe' smoke 1000 0.1 | grep -q '^ROW timer smoke n=100 '"
check timer_probe_refuses_bad_rate bash -c "'$bin/bench_timer_probe' smoke 0 1; test \$? -eq 2"
check bench_loop_help bash -c "'$here/bench/bench_loop.sh' --help | grep -q 'bench_loop.sh'"
check scale_probe_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_scale_probe' | grep -q 'scale_probe: ready'"
# With a threshold (θT) the late wake-ups beyond it are counted too; a bad one is refused.
check timer_probe_counts_over_threshold bash -c "'$bin/bench_timer_probe' smoke 1000 0.1 0.0005 | grep -q ' over_thr=[0-9]*\$'"
check timer_probe_refuses_bad_threshold bash -c "'$bin/bench_timer_probe' smoke 1000 0.1 0; test \$? -eq 2"
# The floor probe without a master prints its header; bad arguments are refused (exit 2).
check hop_probe_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_hop_probe' smoke 100 1 2 | grep -q 'hop_probe: ready'"
check hop_probe_refuses_bad_hops bash -c "'$bin/bench_hop_probe' smoke 100 1 0; test \$? -eq 2"
check hop_probe_refuses_fractional_hops bash -c "'$bin/bench_hop_probe' smoke 100 1 2.5; test \$? -eq 2"
check bench_scale_help bash -c "'$here/bench/bench_scale.sh' --help | grep -q 'bench_scale.sh'"
check bench_scale_refuses_bad_duration bash -c "'$here/bench/bench_scale.sh' --duration 0; test \$? -eq 2"
# The tables and goals from known ROW lines (scale_table.py): the largest N, the verdicts, the ratio.
scale_table_from_rows() {
  local raw out
  raw="$(mktemp)"
  cat >"$raw" <<'ROWS'
ROW scale composed_100Hz_50 loops=50 loops_ran=50 window_s=3.00 samples=15000 plant_misses=0 late_ticks=0 per1e4=0.00 cpu_us_per_sample=80.0 rss_mb=900 procs=300 lat{n=14900 p50=5.010 p99=5.200 max=6.000} rcv{n=0}
ROW scale composed_100Hz_100 loops=100 loops_ran=99 window_s=3.00 samples=29000 plant_misses=3 late_ticks=0 per1e4=1.03 cpu_us_per_sample=90.0 rss_mb=1800 procs=600 lat{n=28000 p50=5.010 p99=9.000 max=20.000} rcv{n=0}
ROW scale process_100Hz_20 loops=20 loops_ran=20 window_s=3.00 samples=6000 plant_misses=0 late_ticks=0 per1e4=0.00 cpu_us_per_sample=300.0 rss_mb=1000 procs=100 lat{n=5900 p50=5.010 p99=5.300 max=6.000} rcv{n=0}
ROW capped process_100Hz_50
ROW scale composed_100Hz_20 loops=20 loops_ran=20 window_s=3.00 samples=6000 plant_misses=0 late_ticks=0 per1e4=0.00 cpu_us_per_sample=70.0 rss_mb=400 procs=120 lat{n=5900 p50=5.010 p99=5.100 max=6.000} rcv{n=0} thr{plant step=40.0;actuator tick=20.0;loop_manager=10.0}
ROW hop hop_100Hz_1 hops=1 samples=300 delivered=300 cpu_us_per_sample=70.0 rt=1
ROW hop hop_100Hz_7 hops=7 samples=300 delivered=300 cpu_us_per_sample=100.0 rt=1
ROW timer composed_1kHz_5 n=3000 p50=0.060 p99=0.200 max=1.000 over1ms=0 over5ms=0 steal_ms=0 rt=1 over_thr=3
ROW scale composed_1kHz_5 loops=5 loops_ran=5 window_s=3.00 samples=15000 plant_misses=2 late_ticks=0 per1e4=1.33 cpu_us_per_sample=50.0 rss_mb=100 procs=30 lat{n=14000 p50=0.510 p99=0.900 max=2.000} rcv{n=0}
ROWS
  out="$(/usr/bin/python3 "$here/bench/scale_table.py" --part scale --raw "$raw" --max-process-loops 20)" || return 1
  rm -f "$raw"
  grep -q '^- composed, 100Hz: 50$' <<<"$out" &&
    grep -q '^- process, 100Hz: 20$' <<<"$out" &&
    grep -q '^- 100 Hz, composed: .*: met (N = 50)$' <<<"$out" &&
    grep -q '^- 100 Hz, process: .*: not met$' <<<"$out" &&
    grep -q '| composed | 1kHz | 5 | .* | 10.00 | 0.13 |$' <<<"$out" &&
    grep -q 'N = 5 met' <<<"$out" &&
    grep -q 'not run: process mode capped at 20 loops' <<<"$out" &&
    grep -q '^| composed | 100Hz | 20 | 70.0 | plant step 40.0, actuator tick 20.0, loop_manager 10.0 |$' <<<"$out" &&
    grep -q '^| 100Hz | 70.0 | 100.0 | 5.0 | 65.0 | 95.0 |$' <<<"$out" || { echo "$out"; return 1; }
}
check scale_table_from_rows scale_table_from_rows
# One loop per mode and rate for a second (bench_scale.sh --quick): every point reports a row.
check bench_scale_quick_runs bash -c "out=\$('$here/bench/bench_scale.sh' --quick --raw /tmp/ncs_bench_scale_smoke.txt --png /tmp/ncs_bench_scale_smoke.png 2>/dev/null) &&
  for l in process_100Hz_1 process_1kHz_1 composed_100Hz_1 composed_1kHz_1; do grep -q \"^ROW scale \$l loops=1 \" /tmp/ncs_bench_scale_smoke.txt || exit 1; done &&
  grep -q 'Largest N with 0 misses' <<<\"\$out\" && test -s /tmp/ncs_bench_scale_smoke.png"
write_junit "$xml" bench_smoke

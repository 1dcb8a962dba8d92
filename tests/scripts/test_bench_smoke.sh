#!/usr/bin/env bash
# Smoke test of the benchmark binaries (README "Benchmarks"): each starts and prints its header.
# Measures nothing. Usage: test_bench_smoke.sh JUNIT_XML BIN_DIR (registered with
# catkin_run_tests_target).
set -uo pipefail
xml="$1"
bin="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cases=()
check() {  # name, command...
  local name="$1"; shift
  local out
  if out="$("$@" 2>&1)"; then
    cases+=("<testcase classname=\"bench_smoke\" name=\"$name\"/>")
    echo "PASS $name"
  else
    out="$(echo "$out" | tail -5 | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g')"
    cases+=("<testcase classname=\"bench_smoke\" name=\"$name\"><failure message=\"$name failed\">$out</failure></testcase>")
    echo "FAIL $name: $out"
  fi
}
# One short Google Benchmark case: the header and the case's row must be printed.
check compute_prints_rows bash -c "'$bin/bench_compute' --benchmark_filter='predict/n:2/m:3' \
  --benchmark_min_time=0.01 2>&1 | grep -q 'predict/n:2/m:3'"
check compute_lists_all_sizes bash -c "test \$('$bin/bench_compute' --benchmark_list_tests | wc -l) -eq 18"
# The ROS binaries without a master: they print their header before waiting for one.
check bare_pair_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_bare_pair' | grep -q 'bare_pair: ready'"
check loop_probe_prints_header bash -c "ROS_MASTER_URI=http://localhost:1 timeout 3 '$bin/bench_loop_probe' | grep -q 'loop_probe: ready'"
check bench_loop_help bash -c "'$here/bench/bench_loop.sh' --help | grep -q 'bench_loop.sh'"
failures=0
for c in "${cases[@]}"; do [[ "$c" == *"<failure"* ]] && failures=$((failures + 1)); done
mkdir -p "$(dirname "$xml")"
{
  echo "<?xml version=\"1.0\" encoding=\"UTF-8\"?>"
  echo "<testsuite name=\"bench_smoke\" tests=\"${#cases[@]}\" failures=\"$failures\" errors=\"0\">"
  printf '%s\n' "${cases[@]}"
  echo "</testsuite>"
} > "$xml"
[ "$failures" -eq 0 ]

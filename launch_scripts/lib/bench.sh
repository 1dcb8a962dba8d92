# ncs bench: the benchmarks (tests/bench), printed and written to docs/benchmarks.md (sourced by
# launch_scripts/ncs). Benchmarks print figures and assert nothing; `ncs test` never runs them.

cmd_bench() {
  local quick=0 cartpole=0 only="" duration=() scale_args=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --quick) quick=1; shift ;;
      --cartpole) cartpole=1; shift ;;
      --scale) only=scale; shift ;;
      --dds) only=dds; shift ;;
      --duration) [ $# -ge 2 ] || die_usage "bench: --duration needs seconds"; duration=(--duration "$2"); shift 2 ;;
      -h|--help) echo "ncs bench [--quick] [--cartpole] [--scale|--dds] [--duration S]: loop latency/jitter, proxy accuracy, compute, fit, stability, many loops, DDS at 1 kHz"
        echo "  --scale / --dds: only the many-loops section / only DDS at 1 kHz (results/bench_*.md)"
        echo "  --cartpole: also the four variants on the example cart-pole over ROS (tests/bench/bench_cartpole.py)"
        return 0 ;;
      *) die_usage "bench: unknown option '$1' (ncs bench [--quick] [--cartpole] [--scale|--dds] [--duration S])" ;;
    esac
  done
  [ "$quick" = 1 ] && scale_args+=(--quick)
  scale_args+=("${duration[@]}")
  if [ -n "$only" ]; then
    prepare
    mkdir -p "$ROOT/results"
    local part_out="$ROOT/results/bench_$only.md"
    "$ROOT/tests/bench/bench_scale.sh" --part "$only" "${scale_args[@]}" \
      --raw "$ROOT/results/bench_${only}_raw.txt" --png "$ROOT/results/bench_scale.png" | tee "$part_out"
    log "wrote $part_out (raw rows: $ROOT/results/bench_${only}_raw.txt)"
    return 0
  fi
  prepare
  local out="$ROOT/docs/benchmarks.md" tmp
  mkdir -p "$ROOT/results"
  tmp="$(mktemp)"
  local loop_args=() fit_sizes="1000000 10000000" reps=5 gb_reps=5
  local stab_args=()
  [ "$quick" = 1 ] && { loop_args=(--quick); fit_sizes="1000000"; reps=2; gb_reps=2;
    stab_args=(--max-m 6 --max-m-old 4 --gamma-max-m 2 --sizes-m 2); }
  {
    echo "# Benchmarks"
    echo
    echo "Written by \`./launch_scripts/ncs bench $*\` (benchmarks print figures and assert nothing; each"
    echo "section names the script that makes it)."
    echo
    echo "- machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -1), kernel $(uname -r)"
    echo "- load before: $(uptime | sed 's/.*load average/load average/')"
    echo
    echo "## 1-2. ROS loop vs bare transports"
    echo
    "$ROOT/tests/bench/bench_loop.sh" "${loop_args[@]}" --raw "$ROOT/results/bench_loop_raw.txt"
    echo
    echo "- load after the loop runs: $(uptime | sed 's/.*load average/load average/')"
    echo
    echo "## 3. Compute (Google Benchmark, $gb_reps repetitions: mean / median / stddev, µs)"
    echo
    echo '```'
    "$DEVEL/lib/ncs_tests/bench_compute" --benchmark_repetitions="$gb_reps" \
      --benchmark_report_aggregates_only=true 2>&1 | grep -v '_cv ' | grep -v '^\*\*\*'
    echo '```'
    echo
    echo "## 4. Fit throughput (tests/bench/bench_fit.sh)"
    echo
    echo '```'
    "$ROOT/tests/bench/bench_fit.sh" --sizes "$fit_sizes" 2>&1
    echo '```'
    echo
    echo "## 5. Stability tool, reduced vs compact LMI form (tests/bench/bench_stability.sh ${stab_args[*]})"
    echo
    "$ROOT/tests/bench/bench_stability.sh" "${stab_args[@]}" 2>&1
    echo
    echo "## 6. Many loops on one machine, process per node vs composed (tests/bench/bench_scale.sh --part scale ${scale_args[*]})"
    echo
    echo "Alone: \`./launch_scripts/ncs bench --scale\` (PNG: results/bench_scale.png)."
    echo
    "$ROOT/tests/bench/bench_scale.sh" --part scale "${scale_args[@]}" \
      --raw "$ROOT/results/bench_scale_raw.txt" --png "$ROOT/results/bench_scale.png"
    echo
    echo "## 7. DDS at 1 kHz: Cyclone's threads and delivery (tests/bench/bench_scale.sh --part dds ${scale_args[*]})"
    echo
    echo "Alone: \`./launch_scripts/ncs bench --dds\`."
    echo
    "$ROOT/tests/bench/bench_scale.sh" --part dds "${scale_args[@]}" --raw "$ROOT/results/bench_dds_raw.txt"
    echo
    if [ "$cartpole" = 1 ]; then
      echo "## 8. Consistent mode on the example cart-pole over ROS (tests/bench/bench_cartpole.py)"
      echo
      echo '```'
      "$ROOT/tests/bench/bench_cartpole.py" 2>&1
      echo '```'
      echo
    fi
    echo "- load at the end: $(uptime | sed 's/.*load average/load average/')"
  } | tee "$tmp"
  mv "$tmp" "$out"
  log "wrote $out (raw loop rows: $ROOT/results/bench_loop_raw.txt)"
}

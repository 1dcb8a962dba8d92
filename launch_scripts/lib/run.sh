# ncs run, report, watch and the tool pass-throughs (fit, stability) (sourced by
# launch_scripts/ncs).

cmd_run() {
  local scenario="$PKG/config/paper_scenario.yaml" out="$ROOT/results/latest" period=0.02
  local offline=0 sim_args=() transport=ros
  while [ $# -gt 0 ]; do
    case "$1" in
      --scenario) scenario="$(realpath "$2")"; shift 2 ;;
      --out) out="$(realpath -m "$2")"; shift 2 ;;
      --sampling-period) period="$2"; shift 2 ;;
      --offline) offline=1; shift ;;
      --transport)
        case "${2:-}" in ros|dds) transport="$2" ;; *) die_usage "run: --transport '${2:-}': must be ros or dds" ;; esac
        shift 2 ;;
      --seed|--seeds) sim_args+=("$1" "$2"); shift 2 ;;
      -h|--help) usage; return 0 ;;
      *) die_usage "run: unknown option '$1' (see ncs --help)" ;;
    esac
  done
  [ -f "$scenario" ] || die_io "run: scenario file '$scenario' does not exist"
  prepare
  rm -rf "$out"
  mkdir -p "$out"
  cp "$scenario" "$out/scenario.yaml"
  if [ "$offline" -eq 1 ]; then
    "$DEVEL/lib/ncs_compensation/simulate_scenario" --scenario "$scenario" --out "$out" "${sim_args[@]}"
    echo; cat "$out/summary.md"; log "results in $out"; return 0
  fi
  # The offline simulator's run of the same scenario and seed, for comparison.
  "$DEVEL/lib/ncs_compensation/simulate_scenario" --scenario "$scenario" --out "$out/offline" \
    "${sim_args[@]}" >/dev/null
  log "running the ROS loop (T = $period s, transport $transport): four variants side by side, recording $out/ncs.bag"
  local started=$SECONDS
  # roslaunch starts a master when none runs (and stops it afterwards).
  roslaunch ncs_launch paper.launch scenario:="$scenario" output_dir:="$out" \
    sampling_period_s:="$period" transport:="$transport" >"$out/roslaunch.log" 2>&1 ||
    { tail -30 "$out/roslaunch.log" >&2; die "the ROS run failed (log: $out/roslaunch.log)"; }
  [ -f "$out/summary.csv" ] || { tail -30 "$out/roslaunch.log" >&2; die "the run logger wrote no results"; }
  log "ROS run took $((SECONDS - started)) s"
  echo
  cat "$out/summary.md"
  echo
  echo "Offline loop simulator, same scenario and seed ($out/offline/summary.csv):"
  column -s, -t "$out/offline/summary.csv"
  echo
  # A replay that differs (deadline misses under load) still gets its verdicts and report.
  local replay_rc=0
  "$DEVEL/lib/ncs_compensation/replay_check" --scenario "$scenario" --results "$out" | tee "$out/replay.txt" ||
    replay_rc=$?
  local verdicts_rc=0
  run_verdicts "$scenario" "$out" || verdicts_rc=$?
  report_of "$out" "$out/report" "$scenario" "$period"
  log "results in $out (bag: $out/ncs.bag); report: $out/report/summary.md"
  [ "$replay_rc" -eq 0 ] || die "the replay of the ROS run differs from the simulator (see $out/replay.txt)"
  [ "$verdicts_rc" -eq 0 ] || die "the fit or a stability verdict failed (see above)"
}

# The end of `ncs run`: the chain fitted from the run's own bag (the compensated variant's
# applied ages r_k for the logged rows k = 0..N-1: the bag also holds the warm-up, whose first
# ages are clipped by the start-up, and the actuator's ticks after the plant stopped; states
# 1..m, an age above m, from a late packet under load, is a censored observation of m) and the
# stability verdicts for the paper's chain and the fitted one. The robustness bisection is
# skipped to keep the run short (ncs stability computes it). A step that fails is reported and
# the report is still written; the run then exits non-zero.
run_verdicts() {
  local scenario="$1" out="$2" bin="$DEVEL/lib/ncs_compensation" m n failed=0
  read -r m n <<<"$(scenario_values "$scenario" controller.m steps)"
  echo
  if "$bin/fit_delay_chain" --input "$out/ncs.bag" --structure age --states "1-$m" --k-range "0:$((n - 1))" \
      --output "$out/fit.yaml" >"$out/fit.txt" 2>&1; then
    log "fitted the delay chain from the run's bag: $out/fit.yaml"
  else
    cat "$out/fit.txt" >&2; log "error: fit_delay_chain failed on $out/ncs.bag"; failed=1
  fi
  "$bin/check_stability" --scenario "$scenario" --no-robustness --compare-modes --cost --output "$out/stability.yaml" \
    >"$out/stability.txt" 2>&1 || { cat "$out/stability.txt" >&2; log "error: check_stability failed (paper chain)"; failed=1; }
  if [ -f "$out/fit.yaml" ]; then
    "$bin/check_stability" --scenario "$scenario" --chain "$out/fit.yaml" --no-robustness \
      --output "$out/stability_fitted.yaml" >"$out/stability_fitted.txt" 2>&1 ||
      { cat "$out/stability_fitted.txt" >&2; log "error: check_stability failed (fitted chain)"; failed=1; }
  fi
  grep -h '^Verdict' "$out/stability.txt" 2>/dev/null | sed 's/^/paper chain:  /' || true
  grep -h '^Verdict' "$out/stability_fitted.txt" 2>/dev/null | sed 's/^/fitted chain: /' || true
  return $failed
}

# report_of PATH OUT SCENARIO PERIOD [NS:ROLE...]: bag -> contract (bag_to_results, loops
# NS:ROLE or the default three), fit, plots and summary.md.
report_of() {
  local path="$1" out="$2" scenario="$3" period="$4" bin="$DEVEL/lib/ncs_compensation"
  shift 4
  local dir bag="" results loop_args=() spec fit_topic=() fit_ns=""
  for spec in "$@"; do loop_args+=(--loop "$spec"); done
  # The chain is fitted from a loop with delays: the first compensated loop, else the first
  # uncompensated one (fit_delay_chain's default topic is /compensated/actuator/applied).
  for role in compensated uncompensated; do
    for spec in "$@"; do
      if [ -z "$fit_ns" ] && [ "${spec##*:}" = "$role" ]; then fit_ns="${spec%:*}"; fi
    done
  done
  if [ -n "$fit_ns" ]; then fit_topic=(--topic "/${fit_ns#/}/actuator/applied"); fi
  if [ -d "$path" ]; then
    dir="$path"; [ -f "$path/ncs.bag" ] && bag="$path/ncs.bag"
  elif [ -f "$path" ]; then
    dir="$(dirname "$path")"; bag="$path"
  else
    die_io "report: '$path' is neither a results directory nor a bag"
  fi
  [ -n "$scenario" ] || { scenario="$PKG/config/paper_scenario.yaml";
                          [ -f "$dir/scenario.yaml" ] && scenario="$dir/scenario.yaml"; }
  mkdir -p "$out"
  results="$dir"
  if [ -n "$bag" ]; then
    "$bin/bag_to_results" --bag "$bag" --scenario "$scenario" --sampling-period "$period" --output "$out" \
      "${loop_args[@]}" ||
      die "report: bag_to_results failed on $bag"
    results="$out"
  fi
  local fit="$dir/fit.yaml"
  if [ ! -f "$fit" ] && [ -n "$bag" ] && { [ $# -eq 0 ] || [ -n "$fit_ns" ]; }; then
    fit="$out/fit.yaml"
    local m n
    read -r m n <<<"$(scenario_values "$scenario" controller.m steps)"
    "$bin/fit_delay_chain" --input "$bag" "${fit_topic[@]}" --structure age --progress --states "1-$m" \
      --k-range "0:$((n - 1))" \
      --output "$fit" >"$out/fit.txt" || { cat "$out/fit.txt" >&2; die "report: fit_delay_chain failed"; }
  fi
  "$PY" "$ROOT/launch_scripts/scripts/ncs_plots.py" --results "$results" --out "$out" --scenario "$scenario" \
    --fit "$fit" --stability "paper chain=$dir/stability.yaml" \
    --stability "chain fitted from this run=$dir/stability_fitted.yaml" || die "report: ncs_plots.py failed"
  log "report: $out/summary.md"
}

cmd_report() {
  local path="" out="" scenario="" period=0.02 build=1 loops=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --loop) [ $# -ge 2 ] || die "report: --loop needs NS:ROLE"; loops+=("$2"); shift 2 ;;
      --out) out="$(realpath -m "$2")"; shift 2 ;;
      --no-build) build=0; shift ;;
      --scenario) scenario="$(realpath "$2")"; shift 2 ;;
      --sampling-period) period="$2"; shift 2 ;;
      -h|--help) usage; return 0 ;;
      -*) die_usage "report: unknown option '$1' (see ncs --help)" ;;
      *) [ -z "$path" ] || die_usage "report: one PATH only (got '$path' and '$1')"; path="$(realpath -m "$1")"; shift ;;
    esac
  done
  [ -n "$path" ] || die_usage "report: give PATH, a results directory or a bag (e.g. results/latest)"
  [ -n "$out" ] || { if [ -d "$path" ]; then out="$path/report"; else out="$(dirname "$path")/report"; fi; }
  if [ "$build" -eq 1 ]; then prepare; else ros_env; fi
  report_of "$path" "$out" "$scenario" "$period" "${loops[@]}"
}

# Live view (no build: it runs beside a run that is going on).
cmd_watch() {
  ros_env
  exec "$PY" "$ROOT/launch_scripts/scripts/ncs_watch.py" "$@"
}

# Pass-through to check_stability (docs/stability.md); its exit code is ours.
cmd_stability() {
  local defaults=(--scenario "$PKG/config/paper_scenario.yaml") a
  for a in "$@"; do
    case "$a" in --scenario|--help) defaults=() ;; esac
  done
  prepare
  "$DEVEL/lib/ncs_compensation/check_stability" "${defaults[@]}" "$@"
}

# Pass-through to fit_delay_chain (docs/fit.md); its exit code is ours.
cmd_fit() {
  prepare
  # Paths in ARGS are the caller's: the build ran in a subshell, the working directory is unchanged.
  exec "$DEVEL/lib/ncs_compensation/fit_delay_chain" "$@"
}

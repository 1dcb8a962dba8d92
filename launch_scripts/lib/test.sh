# ncs test [--sanitize] [TARGET...]: build and run the tests, one target at a time, and print
# "N passed, N failed" (sourced by launch_scripts/ncs; docs/testing.md).

# The leaf test targets of a build tree (run_tests_<package>_<kind>_<name>), sorted: new tests
# are picked up without listing them here. The aggregates are run_tests, run_tests_<package> and
# run_tests_<package>_<kind> (a kind is one word: gtest, rostest, a script test's type); a leaf's
# name may start with another's (test_scenario and test_scenario_estimator are both leaves), so
# a leaf is told by its shape, with the packages' names from the package.xml files of the
# build's source tree.
leaf_test_targets() {
  local src packages
  src="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$1/CMakeCache.txt")"
  packages="$(grep -h -m1 -o '<name>[^<]*</name>' "$src"/*/package.xml | sed 's|</*name>||g' |
    tr '\n' ' ')"
  make -C "$1" help | awk -v packages="$packages" '
    BEGIN { n = split(packages, pkg, " ") }
    $1 == "..." && $2 ~ /^run_tests_/ {
      t = substr($2, length("run_tests_") + 1)
      for (i = 1; i <= n; i++)
        if (index(t, pkg[i] "_") == 1 && index(substr(t, length(pkg[i]) + 2), "_") > 0) print $2
    }' | LC_ALL=C sort -u
}

# select_targets BUILD PASS FILTER [TARGET...]: the targets a pass runs, one per line: the named
# ones (each must be a leaf target of BUILD that FILTER accepts: usage error otherwise), or with
# none named every leaf target FILTER accepts.
select_targets() {
  local build=$1 pass=$2 filter=$3 t
  shift 3
  local targets=()
  mapfile -t targets < <(leaf_test_targets "$build")
  if [ $# -eq 0 ]; then
    for t in "${targets[@]}"; do "$filter" "$t" && echo "$t"; done
    return 0
  fi
  for t in "$@"; do
    [[ " ${targets[*]} " == *" $t "* ]] && "$filter" "$t" ||
      die_usage "$pass: '$t' is not a leaf test target this pass runs (make -C $build help lists the targets; docs/testing.md)"
    echo "$t"
  done
}
any_target() { true; }

# One test target of a build tree (BUILD: build or build_sanitize; PASS: the pass's name, as
# printed), with its time in the log. A real-time rostest (a _rostest_ target) that failed is run
# once more, and the second run's results are the ones counted: its timing checks allow a few
# late instants (tests/rostest/late_instants.h), and a host that keeps the loop off the CPU for
# longer is the machine's doing (docs/testing.md "Real-time checks and re-runs"). The first
# run's results are kept in BUILD/test_results_first_run/TARGET, and the re-run and its first
# run's failures are printed.
run_test_target() {
  local build=$1 pass=$2 t=$3 mark="$1/.run_mark" start=$SECONDS status=0 first
  touch "$mark"
  make -C "$build" -j1 "$t" || status=$?
  echo "ncs: $pass: $t took $((SECONDS - start)) s (exit $status)"
  [[ "$t" == *_rostest_* ]] || return $status
  # This run's result files; count_results.py decides, by the rule it counts with, whether any failed.
  mapfile -t first < <(find "$build/test_results" -name '*.xml' -newer "$mark")
  if [ "$status" -eq 0 ] && { [ ${#first[@]} -eq 0 ] ||
      "$PY" "$ROOT/tests/scripts/count_results.py" --failures-only "${first[@]}" >/dev/null; }; then
    return 0
  fi
  local keep="$build/test_results_first_run/$t"
  mkdir -p "$keep"
  [ ${#first[@]} -eq 0 ] || mv -t "$keep" "${first[@]}"
  echo "ncs: $pass: re-ran $t: its first run failed (results: $keep):"
  "$PY" "$ROOT/tests/scripts/count_results.py" --failures-only "$keep" | sed "s/^/ncs: $pass: re-ran   /" || true
  status=0
  start=$SECONDS
  make -C "$build" -j1 "$t" || status=$?
  echo "ncs: $pass: $t (re-run) took $((SECONDS - start)) s (exit $status)"
  return $status
}

# Targets that run nothing in real time, which may share the CPU: every gtest that is not a
# rostest, and the script tests their CMakeLists mark PARALLEL (BUILD/ncs_parallel_tests.txt).
parallel_target() {
  local build=$1 t=$2
  [[ "$t" =~ _gtest_ ]] && [[ "$t" != *_rostest_* ]] && return 0
  grep -qx "$t" "$build/ncs_parallel_tests.txt" 2>/dev/null
}

# run_parallel BUILD PASS LOG TARGET...: the targets $(nproc) at a time, each with its own log,
# appended to LOG in the targets' order; non-zero when one failed.
run_parallel() {
  local build=$1 pass=$2 out=$3 i=0 status=0
  shift 3
  for t in "$@"; do
    while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n || true; done
    {
      local rc=0
      run_test_target "$build" "$pass" "$t" || rc=$?
      echo "$rc" >"$out.$i.rc"
    } >"$out.$i" 2>&1 &
    i=$((i + 1))
  done
  wait
  for ((i = 0; i < $#; i++)); do
    cat "$out.$i"
    [ "$(cat "$out.$i.rc")" -eq 0 ] || status=1
    rm -f "$out.$i" "$out.$i.rc"
  done
  return $status
}

# run_targets BUILD PASS LOG TARGET...: the targets that run nothing in real time first, side by
# side, then the others one at a time (the whole-loop tests are real-time and must not share the
# CPU), and the counts of the XML results as the last line. A run target's exit status does not
# say whether its tests failed; the XML results do.
run_targets() {
  local build=$1 pass=$2 out=$3 rc=0 t
  shift 3
  local side=() alone=()
  for t in "$@"; do
    if parallel_target "$build" "$t"; then side+=("$t"); else alone+=("$t"); fi
  done
  rm -rf "$build/test_results" "$build/test_results_first_run"
  log "$pass: running $# test targets, ${#side[@]} side by side and ${#alone[@]} one at a time (log: $out)"
  (
    status=0
    [ ${#side[@]} -eq 0 ] || run_parallel "$build" "$pass" "$out.side" "${side[@]}" || status=1
    for t in "${alone[@]}"; do run_test_target "$build" "$pass" "$t" || status=1; done
    exit $status
  ) >"$out" 2>&1 || rc=$?
  grep "^ncs: $pass: re-ran" "$out" || true  # on the console: CI shows it
  [ "$pass" != sanitize ] ||
    "$PY" "$ROOT/tests/scripts/sanitizer_reports.py" "$SAN_BUILD/sanitizer_logs" \
      "$build/test_results/sanitizer/sanitizer-reports.xml" || true
  "$PY" "$ROOT/tests/scripts/count_results.py" "$build/test_results" "$out" "$rc" || rc=1
  return $rc
}

cmd_test() {
  if [ "${1:-}" = --sanitize ]; then shift; cmd_test_sanitize "$@"; return; fi
  prepare
  local fuzzers=() run=()
  # The clang fuzz harnesses are the fuzz target's dependency: built here with every core, not
  # at -j1 inside the test run. (grep reads all of make's output: with -q and pipefail, make's
  # SIGPIPE would fail the check.)
  make -C "$WS/build" help 2>/dev/null | grep -x '\.\.\. ncs_fuzzers' >/dev/null && fuzzers=(ncs_fuzzers)
  if ! catkin_make_ws tests "${fuzzers[@]}" -j"$(nproc)" >"$WS/test_build.log" 2>&1; then
    grep -E "error" -A3 "$WS/test_build.log" | head -60
    echo "ncs: error: building the tests failed (full log: $WS/test_build.log)"
    echo "0 passed, 1 failed"
    return 1
  fi
  local list
  list="$(select_targets "$WS/build" test any_target "$@")" || exit $?
  mapfile -t run <<<"$list"
  [ -n "$list" ] || { echo "ncs: error: no test targets in $WS/build"; echo "0 passed, 1 failed"; return 1; }
  run_targets "$WS/build" test "$WS/test.log" "${run[@]}"
}

# ncs test --sanitize (docs/testing.md "Sanitizers"): the unit and tool tests built with ASan+UBSan
# (build.sh: sanitized_target) and run against that build. A sanitizer report fails the run even
# when the process that had it was a tool whose exit code a test did not check: the report files
# are counted (tests/scripts/sanitizer_reports.py).
cmd_test_sanitize() {
  cmd_setup
  cmd_build_sanitize
  local logs="$SAN_BUILD/sanitizer_logs" run=()
  rm -rf "$logs"
  mkdir -p "$logs"
  local list
  list="$(select_targets "$SAN_BUILD" sanitize sanitized_target "$@")" || exit $?
  mapfile -t run <<<"$list"
  [ -n "$list" ] || { echo "ncs: error: no test targets in $SAN_BUILD"; echo "0 passed, 1 failed"; return 1; }
  (
    export NCS_DEVEL="$SAN_DEVEL"
    ros_env_of "$SAN_DEVEL"
    # halt_on_error: the first report ends the process (and fails its test); log_path: each
    # process writes its reports to its own file, found even when a test swallowed the tool's
    # exit code. LeakSanitizer runs at every normal exit, with the committed suppressions.
    export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:log_path=$logs/asan:log_exe_name=1"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$logs/ubsan:log_exe_name=1"
    export LSAN_OPTIONS="suppressions=$ROOT/tests/sanitize/lsan.supp:print_suppressions=1"
    cd "$WS"
    run_targets "$SAN_BUILD" sanitize "$WS/test_sanitize.log" "${run[@]}"
  )
}

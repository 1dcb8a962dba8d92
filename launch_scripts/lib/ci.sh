# The CI's passes and their processes (sourced by .ci/run and tests/scripts/test_ci_processes.sh).
# A pass runs in a session of its own with NCS_RUN_MARK=<mark> in its environment; every process
# it starts inherits the mark, also the nodes roslaunch starts in sessions of their own (roslaunch
# runs each node under setsid, so the pass's process group alone does not hold them). A process
# without the mark, such as a user's own roscore, is never touched.

# marked_pids MARK: the PIDs of the running processes with NCS_RUN_MARK=MARK, one per line.
marked_pids() {
  local mark=$1 environ pid
  # One grep over every environment (NUL-separated entries); a process may end or hide its
  # environment meanwhile, and the shell that asks is not one of them.
  while read -r environ; do
    pid=${environ#/proc/}
    pid=${pid%/environ}
    [ "$pid" = "$$" ] || [ "$pid" = "$BASHPID" ] || echo "$pid"
  done < <(grep -lzx "NCS_RUN_MARK=$mark" /proc/[0-9]*/environ 2>/dev/null)
  return 0
}

# stop_marked MARK: SIGTERM to every marked process, SIGKILL to those left after 2 s; prints what
# it stopped and returns 1 when there was any (0 when none ran).
stop_marked() {
  local mark=$1 pids
  mapfile -t pids < <(marked_pids "$mark")
  [ ${#pids[@]} -gt 0 ] || return 0
  ps -o pid=,etime=,args= -p "$(IFS=,; echo "${pids[*]}")" | cut -c1-200
  kill -TERM "${pids[@]}" 2>/dev/null || true
  sleep 2
  mapfile -t pids < <(marked_pids "$mark")
  [ ${#pids[@]} -eq 0 ] || kill -KILL "${pids[@]}" 2>/dev/null || true
  return 1
}

# The CI's passes (.ci/run): the totals of every pass run so far.
passed=0 failed=0 skipped=0 status=0
# pass NAME COMMAND...: runs one pass in a session of its own, marked (above), adds its
# "N passed, N failed[, N skipped]" line to the totals; processes of the pass still running when
# it has ended (a test that failed to stop its nodes) are listed, counted as a failure and
# stopped, so that they do not load the next pass. Nothing else on the machine is touched.
pass() {
  local name=$1 out line rc mark="ncs-ci-$$-$1"
  shift
  out="$(mktemp)"
  NCS_RUN_MARK="$mark" setsid --wait "$@" 2>&1 | tee "$out"
  rc=${PIPESTATUS[0]}
  line="$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$out" | tail -1)"
  rm -f "$out"
  if ! stop_marked "$mark" >"$out.left"; then
    echo "ci: process(es) of the $name pass left running after it (a failure; stopped now):"
    cat "$out.left"
    failed=$((failed + 1)); status=1
  fi
  rm -f "$out.left"
  if [ -z "$line" ]; then
    echo "ci: '$*' printed no result line (exit $rc)"; failed=$((failed + 1)); status=1; return
  fi
  [[ "$line" =~ ^([0-9]+)\ passed,\ ([0-9]+)\ failed(,\ ([0-9]+)\ skipped)? ]]
  passed=$((passed + BASH_REMATCH[1])); failed=$((failed + BASH_REMATCH[2]))
  skipped=$((skipped + ${BASH_REMATCH[4]:-0}))
  [ "$rc" -eq 0 ] || status=1
}

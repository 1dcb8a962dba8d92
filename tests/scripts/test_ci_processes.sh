#!/usr/bin/env bash
# CI stops only what it started (docs/testing.md "CI"): a roscore started beforehand on a port of
# its own survives a CI pass whose leftovers (a node under setsid, as roslaunch starts them, and a
# process named like a master) are found by their mark, reported, counted as a failure and
# stopped. Usage: test_ci_processes.sh JUNIT_XML
set -u
xml="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
JUNIT_SUITE=ci_processes
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
# shellcheck source=../../launch_scripts/lib/ci.sh
source "$here/../../launch_scripts/lib/ci.sh"
work="$(mktemp -d)"
port=$((20000 + RANDOM % 20000))
# The user's roscore: not marked by the pass below (env -u: not even by an outer CI pass's mark).
env -u NCS_RUN_MARK roscore -p "$port" >"$work/roscore.log" 2>&1 &
roscore_pid=$!
cleanup() { kill -INT "$roscore_pid" 2>/dev/null; wait "$roscore_pid" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
for _ in $(seq 100); do
  ROS_MASTER_URI="http://localhost:$port" rosnode list >/dev/null 2>&1 && break
  sleep 0.1
done
master_pids() { pgrep -P "$roscore_pid" | sort; }  # by parent PID: rosmaster and rosout
before="$(master_pids)"
check user_roscore_started [ -n "$before" ]

# A pass that succeeds but leaves a node in a session of its own and a fake "rosmaster" behind.
cat >"$work/leaky_pass.sh" <<'PASS'
#!/usr/bin/env bash
setsid bash -c 'exec -a rosmaster sleep 300' </dev/null >/dev/null 2>&1 &
setsid bash -c 'sleep 300 & wait' </dev/null >/dev/null 2>&1 &
echo "3 passed, 0 failed"
PASS
chmod +x "$work/leaky_pass.sh"
pass leaky "$work/leaky_pass.sh" >"$work/pass.out" 2>&1
check pass_counted_its_result [ "$passed" -eq 3 ]
check leftovers_are_a_failure test "$failed" -eq 1 -a "$status" -eq 1
check leftovers_are_listed grep -q "left running after it" "$work/pass.out"
mark="ncs-ci-$$-leaky"
check leftovers_are_stopped [ -z "$(marked_pids "$mark")" ]
check user_roscore_survives [ "$(master_pids)" = "$before" ]
check user_roscore_answers env ROS_MASTER_URI="http://localhost:$port" rosnode list

# A clean pass leaves nothing and adds no failure.
failed=0 status=0
pass clean bash -c 'echo "2 passed, 0 failed"' >"$work/clean.out" 2>&1
check clean_pass_no_failure test "$failed" -eq 0 -a "$status" -eq 0
write_junit "$xml" ci_processes

#!/usr/bin/env bash
# Every shipped launch file (launch_scripts/launch/*.launch, tests/bench/*.launch) and rostest
# file (tests/rostest/*.test), found by glob so new ones are checked too, passes two checks:
#   <name>_lists_nodes:      `roslaunch --nodes FILE` resolves every include, arg and $(find) and
#                            lists at least one node (required args get a placeholder value);
#   <name>_roslaunch_check:  roslaunch-check (roslaunch's own validator, as
#                            roslaunch_add_file_check runs it) finds every node executable and
#                            every package used in the package's package.xml (test_depend counts
#                            for .test files);
#   <name>_takes_use_sim_time: a launch file (not a .test) has the arg use_sim_time and with
#                            use_sim_time:=true sets /use_sim_time to true (docs/ros_loop.md);
#   <name>_scenario_source_file: a launch file that loads a scenario sets its source_file;
#   <name>_setpoint_topic:   a launch file's controllers subscribe their set-point on the
#                            documented <ns>/controller/setpoint (launch_setpoint_topic.py).
# Usage: test_launch_files.sh JUNIT_XML SOURCE_ROOT (needs the workspace environment).
set -u
xml="$1"
root="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
JUNIT_SUITE=launch_files
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
work="$(mktemp -d /tmp/ncs_launch_files.XXXXXX)"
trap 'rm -rf "$work"' EXIT
# Debian's ROS tools run under Debian's python; the default python3 may be another one.
PY=/usr/bin/python3
check_script=/usr/share/roslaunch/scripts/roslaunch-check
# roslaunch --nodes needs no master; this keeps it from touching one of the user's.
export ROS_MASTER_URI=http://localhost:11422

# required_args FILE: "name:=placeholder" for every arg without a default. roslaunch --ros-args
# also lists the args that have a fixed value= (computed inside the file) and those whose default
# is empty: the first are not the caller's to give, and a placeholder would replace the computed
# value; the second have their default.
required_args() {
  local fixed
  fixed="$(grep -o '<arg name="[^"]*" \(value\|default\)=' "$1" | sed 's/<arg name="\([^"]*\)".*/\1/' |
    tr '\n' ' ')"
  roslaunch --ros-args "$1" 2>/dev/null |
    awk -v fixed=" $fixed " '/^Required Arguments:/ { on = 1; next } /^Optional Arguments:/ { on = 0 }
         on && $1 ~ /:$/ { name = substr($1, 1, length($1) - 1);
                           if (index(fixed, " " name " ") == 0) print name ":=" "/tmp/ncs_placeholder_" name }'
}
# The checks below take the file and its required args (required_args, computed once per file:
# each call is a roslaunch start-up).
lists_nodes() {  # file, args...
  local file="$1" out
  shift
  out="$(roslaunch --nodes "$file" "$@" 2>&1)" || { echo "$out"; return 1; }
  echo "$out" | grep -q '^/' || { echo "no node listed: $out"; return 1; }
}
dump_params() {  # file, args...: its parameters with use_sim_time:=true, as roslaunch sets them
  local file="$1"
  shift
  roslaunch --dump-params "$file" use_sim_time:=true "$@"
}
takes_use_sim_time() {  # dumped parameters
  grep -qx '/use_sim_time: true' "$1" ||
    { echo "use_sim_time:=true does not set /use_sim_time: true (no arg use_sim_time?)"; return 1; }
}
# A file that loads a scenario onto the parameter server also sets its source_file, against
# whose folder a relative controller.K: {file: ...} resolves (config/paper_scenario.yaml).
sets_scenario_source_file() {  # dumped parameters
  local loaded
  loaded="$(grep -o '^/\([^ :]*/\)\?scenario/name:' "$1" | sed 's|name:$||')"
  [ -n "$loaded" ] || { echo "no scenario loaded"; return 0; }
  local ns
  for ns in $loaded; do
    grep -q "^${ns}source_file: /" "$1" ||
      { echo "${ns} is loaded without ${ns}source_file (add <param name=\"scenario/source_file\" value=\"\$(arg scenario)\"/>)"; return 1; }
  done
}
setpoint_topic() {  # file, args...
  "$PY" "$here/launch_setpoint_topic.py" "$@"
}
roslaunch_check() {  # file, options...
  local file="$1"; shift
  local out report
  report="$(mktemp "$work/check.XXXXXX")"  # one per job: the checks run side by side
  out="$("$PY" "$check_script" "$@" -o "$report" "$file" 2>&1)" || { echo "$out"; return 1; }
}

files=()
for f in "$root"/launch_scripts/launch/*.launch "$root"/tests/bench/*.launch "$root"/tests/rostest/*.test; do
  [ -e "$f" ] && files+=("$f")
done
[ ${#files[@]} -gt 0 ] || { check found_launch_files false; write_junit "$xml" launch_files; exit; }
# A file's checks in a job of their own, $(nproc) at a time (each is a few Python start-ups
# and nothing here runs in real time); the cases are recorded afterwards, in file order.
one_file() {  # file, name
  local args
  mapfile -t args < <(required_args "$1")
  lists_nodes "$1" "${args[@]}" >"$work/$2.nodes.out" 2>&1
  echo $? >"$work/$2.nodes.rc"
  local opts=(-i)
  [[ "$1" == *.test ]] && opts+=(-t)
  roslaunch_check "$1" "${opts[@]}" >"$work/$2.check.out" 2>&1
  echo $? >"$work/$2.check.rc"
  if [[ "$1" == *.launch ]]; then
    if dump_params "$1" "${args[@]}" >"$work/$2.params" 2>&1; then
      takes_use_sim_time "$work/$2.params" >"$work/$2.sim.out" 2>&1
      echo $? >"$work/$2.sim.rc"
      sets_scenario_source_file "$work/$2.params" >"$work/$2.source.out" 2>&1
      echo $? >"$work/$2.source.rc"
    else
      cp "$work/$2.params" "$work/$2.sim.out"; echo 1 >"$work/$2.sim.rc"
      cp "$work/$2.params" "$work/$2.source.out"; echo 1 >"$work/$2.source.rc"
    fi
    setpoint_topic "$1" "${args[@]}" >"$work/$2.setpoint.out" 2>&1
    echo $? >"$work/$2.setpoint.rc"
  fi
}
names=()
for f in "${files[@]}"; do
  name="$(echo "${f#"$root"/}" | tr ./ __)"
  names+=("$name")
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n; done
  one_file "$f" "$name" &
done
wait
recorded() { cat "$1.out"; return "$(cat "$1.rc")"; }
for name in "${names[@]}"; do
  check "${name}_lists_nodes" recorded "$work/$name.nodes"
  check "${name}_roslaunch_check" recorded "$work/$name.check"
  [ ! -e "$work/$name.sim.rc" ] || check "${name}_takes_use_sim_time" recorded "$work/$name.sim"
  [ ! -e "$work/$name.source.rc" ] || check "${name}_scenario_source_file" recorded "$work/$name.source"
  [ ! -e "$work/$name.setpoint.rc" ] || check "${name}_setpoint_topic" recorded "$work/$name.setpoint"
done

# lab_loop.launch's variant is any ROS name: the nodes run under it and the logger logs that loop.
lab_variant() {
  local file="$root/launch_scripts/launch/lab_loop.launch" params nodes
  params="$(roslaunch --dump-params "$file" variant:=lab/arm1 2>&1)" || { echo "$params"; return 1; }
  nodes="$(roslaunch --nodes "$file" variant:=lab/arm1 2>&1)" || { echo "$nodes"; return 1; }
  echo "$params" | grep -qx -- '- namespace: /lab/arm1' ||
    { echo "variant:=lab/arm1: the logger does not log /lab/arm1:"; echo "$params" | grep -A3 loops; return 1; }
  echo "$nodes" | grep -qx '/lab/arm1/sensor' || { echo "variant:=lab/arm1: nodes $nodes"; return 1; }
}
check lab_loop_variant_is_any_ros_name lab_variant
write_junit "$xml" launch_files

#!/usr/bin/env bash
# Every shipped launch file (launch_scripts/launch/*.launch, tests/bench/*.launch) and rostest
# file (tests/rostest/*.test), found by glob so new ones are checked too, passes two checks:
#   <name>_lists_nodes:      `roslaunch --nodes FILE` resolves every include, arg and $(find) and
#                            lists at least one node (required args get a placeholder value);
#   <name>_roslaunch_check:  roslaunch-check (roslaunch's own validator, as
#                            roslaunch_add_file_check runs it) finds every node executable and
#                            every package used in the package's package.xml (test_depend counts
#                            for .test files).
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
lists_nodes() {  # file
  local args out
  mapfile -t args < <(required_args "$1")
  out="$(roslaunch --nodes "$1" "${args[@]}" 2>&1)" || { echo "$out"; return 1; }
  echo "$out" | grep -q '^/' || { echo "no node listed: $out"; return 1; }
}
roslaunch_check() {  # file, options...
  local file="$1"; shift
  local out
  out="$("$PY" "$check_script" "$@" -o "$work/check.xml" "$file" 2>&1)" || { echo "$out"; return 1; }
}

files=()
for f in "$root"/launch_scripts/launch/*.launch "$root"/tests/bench/*.launch "$root"/tests/rostest/*.test; do
  [ -e "$f" ] && files+=("$f")
done
[ ${#files[@]} -gt 0 ] || { check found_launch_files false; write_junit "$xml" launch_files; exit; }
for f in "${files[@]}"; do
  name="$(echo "${f#"$root"/}" | tr ./ __)"
  check "${name}_lists_nodes" lists_nodes "$f"
  opts=(-i)
  [[ "$f" == *.test ]] && opts+=(-t)
  check "${name}_roslaunch_check" roslaunch_check "$f" "${opts[@]}"
done

write_junit "$xml" launch_files

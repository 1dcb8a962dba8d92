#!/usr/bin/env bash
# Every YAML file of the source tree (*.yaml, *.yml; found by walking it, so new ones are checked
# too; the catkin workspace and .git are not the tree's) loads with PyYAML, which rosparam load,
# roslaunch's <rosparam> and the Python tools use; yaml-cpp, which the nodes use, accepts more
# (e.g. a second document without "---"). One case per file: <path>_loads_with_pyyaml.
# Usage: test_yaml_files.sh JUNIT_XML SOURCE_ROOT
set -u
xml="$1"
# The physical tree: catkin passes a path through catkin_ws/src's symlinks, which find would not
# enter.
root="$(readlink -f "$2")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
JUNIT_SUITE=yaml_files
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
# Debian's PyYAML, the one ROS's tools import.
PY=/usr/bin/python3
work="$(mktemp -d /tmp/ncs_yaml_files.XXXXXX)"
trap 'rm -rf "$work"' EXIT
# One Python for every file: a line "path<TAB>error" per file that does not load, nothing else.
mapfile -t files < <(cd "$root" && find . \( -name catkin_ws -o -name .git \) -prune -o \
  -type f \( -name '*.yaml' -o -name '*.yml' \) -print | sed 's|^\./||' | LC_ALL=C sort)
[ ${#files[@]} -gt 0 ] || { check found_yaml_files false; write_junit "$xml" yaml_files; exit; }
(cd "$root" && "$PY" -c '
import sys, yaml
for path in sys.argv[1:]:
    try:
        with open(path, encoding="utf-8") as f:
            list(yaml.safe_load_all(f))
    except Exception as e:
        print("%s\t%s" % (path, " ".join(str(e).split())))
' "${files[@]}") >"$work/errors" || { check pyyaml_runs false; write_junit "$xml" yaml_files; exit; }
loads() {  # path
  local err
  err="$(awk -F'\t' -v p="$1" '$1 == p { print $2 }' "$work/errors")"
  [ -z "$err" ] || { echo "$1: not valid YAML for PyYAML: $err"; return 1; }
}
for f in "${files[@]}"; do
  check "$(echo "$f" | tr ./- ___)_loads_with_pyyaml" loads "$f"
done
write_junit "$xml" yaml_files

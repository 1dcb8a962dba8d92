#!/usr/bin/env bash
# catkin_lint (Debian's catkin-lint) over the four packages at warning level 1, every warning an
# error (docs/testing.md "Lint"); the level-2 notices are style (sorted lists, ${PROJECT_NAME},
# folder names that differ from package names) and not checked.
# Usage: test_catkin_lint.sh JUNIT_XML
set -u
xml="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/../.."
JUNIT_SUITE=lint
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
for pkg in ncs_compensation ncs_plant launch_scripts tests; do
  # Each package alone (its dependencies among the four are found by --package-path).
  check "catkin_lint_$pkg" bash -c "catkin_lint -W1 --strict -q --package-path '$root' '$root/$pkg' 2>&1 |
    grep -v '^catkin_lint: \(cannot load rosdep database\|unknown dependencies will be ignored\)'; exit \${PIPESTATUS[0]}"
done
write_junit "$xml" lint

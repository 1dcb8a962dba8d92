#!/usr/bin/env bash
# Docs that cannot drift (docs/testing.md "Docs checks"): tests/scripts/check_docs.py's checks,
# one JUnit case each. Usage: test_docs.sh JUNIT_XML BUILD_DIR
set -u
xml="$1" build="$2"
# The physical tree: make runs the script through catkin_ws/src's symlinks, whose ../.. is not
# the repository.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"
root="$(cd "$here/../.." && pwd -P)"
JUNIT_SUITE=docs
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
# shellcheck source=../../launch_scripts/lib/test.sh
source "$root/launch_scripts/lib/test.sh"  # leaf_test_targets: the targets ncs test runs
targets="$(mktemp)"
trap 'rm -f "$targets"' EXIT
# Called from make: the outer make's jobserver is not this make's business.
MAKEFLAGS="" leaf_test_targets "$build" >"$targets"
for c in no-hashes commands versions; do
  check "docs_$c" /usr/bin/python3 "$here/check_docs.py" "$root" "$c"
done
check docs_claims_name_every_target /usr/bin/python3 "$here/check_docs.py" "$root" claims "$targets"
out="$(/usr/bin/python3 "$here/check_docs.py" "$root" changelog-hashes 2>&1)"
case $? in
  0) check docs_changelog_hashes true ;;
  77) skip docs_changelog_hashes "$out" ;;
  *) check docs_changelog_hashes bash -c 'echo "$1"; exit 1' _ "$out" ;;
esac
write_junit "$xml" docs

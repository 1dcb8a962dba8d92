#!/usr/bin/env bash
# Style (docs/testing.md "Style"): `ncs format --check` passes: every C++ file is as clang-format
# (the repository's .clang-format) writes it and no line is longer than 100 columns.
# Usage: test_format.sh JUNIT_XML
set -u
xml="$1"
# Physical path: run from catkin_ws/src/tests (a symlink), ../.. would be catkin_ws/src, whose
# tracked files are the packages' symlinks, not the sources.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"
JUNIT_SUITE=format
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
check "ncs_format_check" "$here/../../launch_scripts/ncs" format --check
write_junit "$xml" format

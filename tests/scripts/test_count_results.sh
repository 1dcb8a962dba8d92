#!/usr/bin/env bash
# count_results.py (the last line of `ncs test`) on hand-made result trees: every real test case
# counts once, rostest's wrapper XML (rostest-*.xml) adds no pass of its own but its failures
# count, and an empty tree or a failed run_tests is a failure.
# Usage: test_count_results.sh JUNIT_XML
set -u
xml="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
JUNIT_SUITE=count_results
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
work="$(mktemp -d /tmp/ncs_count_results.XXXXXX)"
trap 'rm -rf "$work"' EXIT
count="$here/count_results.py"

# A rostest wrapper as rostest writes it (rostest-*.xml, one case per <test> tag), optionally failed.
wrapper() {  # file, failure message or ""
  local body=""
  [ -n "$2" ] && body="<failure message=\"$2\" type=\"\"/>"
  cat > "$1" <<XML
<?xml version="1.0" encoding="utf-8"?><testsuite errors="0" failures="$([ -n "$2" ] && echo 1 || echo 0)" name="unittest.suite.TestSuite" tests="1" time="1.0"><testcase classname="rostest.runner.RosTest" name="testx" time="1.0">$body</testcase></testsuite>
XML
}
gtest_xml() {  # file, passed, failed
  {
    echo '<?xml version="1.0" encoding="UTF-8"?><testsuites><testsuite name="S">'
    local i
    for i in $(seq "$2"); do echo "<testcase name=\"p$i\" status=\"run\" classname=\"S\"/>"; done
    for i in $(seq "$3"); do echo "<testcase name=\"f$i\" status=\"run\" classname=\"S\"><failure message=\"m\">x</failure></testcase>"; done
    echo '</testsuite></testsuites>'
  } > "$1"
}
# expect_last DIR STATUS "LINE" [RUN_STATUS]: count_results exits STATUS and ends with LINE.
expect_last() {
  local out rc=0
  out="$(/usr/bin/python3 "$count" "$1" "$work/test.log" "${4:-0}")" || rc=$?
  [ "$rc" -eq "$2" ] || { echo "exit $rc, expected $2: $out"; return 1; }
  [ "$(echo "$out" | tail -1)" = "$3" ] || { echo "last line '$(echo "$out" | tail -1)', expected '$3'"; return 1; }
}

d="$work/passing_rostest"; mkdir -p "$d/ncs_tests"
wrapper "$d/ncs_tests/rostest-rostest_x.xml" ""
gtest_xml "$d/ncs_tests/rosunit-test_x.xml" 3 0
gtest_xml "$d/ncs_tests/gtest-test_y.xml" 2 0
check passing_wrapper_adds_no_pass expect_last "$d" 0 "5 passed, 0 failed"

d="$work/failing_case_in_rostest"; mkdir -p "$d/ncs_tests"
wrapper "$d/ncs_tests/rostest-rostest_x.xml" ""
gtest_xml "$d/ncs_tests/rosunit-test_x.xml" 2 1
check gtest_failure_inside_a_rostest_counts_once expect_last "$d" 1 "2 passed, 1 failed"

d="$work/crashed_test_node"; mkdir -p "$d/ncs_tests"
wrapper "$d/ncs_tests/rostest-rostest_x.xml" "test [test_x] did not generate test results"
gtest_xml "$d/ncs_tests/gtest-test_y.xml" 4 0
check failed_wrapper_counts_as_failure expect_last "$d" 1 "4 passed, 1 failed"

d="$work/empty"; mkdir -p "$d"
check no_results_is_a_failure expect_last "$d" 1 "0 passed, 1 failed"

d="$work/run_tests_failed"; mkdir -p "$d/ncs_tests"
gtest_xml "$d/ncs_tests/gtest-test_y.xml" 1 0
check failed_run_tests_is_a_failure expect_last "$d" 1 "1 passed, 1 failed" 2

# A failure's values, not only its file:line, reach the FAILED line (CI prints nothing else).
d="$work/failure_message"; mkdir -p "$d/ncs_tests"
cat > "$d/ncs_tests/gtest-test_z.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?><testsuites><testsuite name="S"><testcase name="f" status="run" classname="S"><failure message="/src/t.cpp:58&#x0A;Expected equality of these values:&#x0A;  row.at(7)&#x0A;    Which is: &quot;3&quot;">x</failure></testcase></testsuite></testsuites>
XML
failed_line_has_values() {
  local out
  out="$(/usr/bin/python3 "$count" "$d")"
  echo "$out" | grep -qxF 'FAILED: S.f (gtest-test_z.xml): /src/t.cpp:58 | Expected equality of these values: | row.at(7) | Which is: "3"' ||
    { echo "got: $out"; return 1; }
}
check failed_line_keeps_the_values failed_line_has_values
only_failures() {
  local out rc=0
  out="$(/usr/bin/python3 "$count" --failures-only "$d")" || rc=$?
  [ "$rc" -eq 1 ] && [ "$(echo "$out" | wc -l)" -eq 1 ] && [[ "$out" == FAILED:* ]] ||
    { echo "exit $rc: $out"; return 1; }
}
check failures_only_prints_no_totals only_failures
# Given result files, as the sanitize pass gives one run's: a passing file is exit 0, silent.
passing_file_is_silent() {
  local out rc=0
  out="$(/usr/bin/python3 "$count" --failures-only "$work/passing_rostest/ncs_tests/gtest-test_y.xml")" || rc=$?
  [ "$rc" -eq 0 ] && [ -z "$out" ] || { echo "exit $rc: $out"; return 1; }
}
check failures_only_on_a_passing_file passing_file_is_silent

write_junit "$xml" count_results

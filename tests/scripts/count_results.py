#!/usr/bin/python3
"""Counts the JUnit XML results of a catkin test run and prints 'N passed, N failed'.

Usage: count_results.py RESULTS_DIR [TEST_LOG [RUN_TESTS_STATUS]]
Exit status 1 when any test failed or errored, when a test binary left no result (catkin writes a
MISSING-RESULT failure for it), or when no test ran at all.

Only real test cases count. rostest writes two files per .test: the test node's own gtest XML
(rosunit-<test>.xml, one case per TEST) and its wrapper (rostest-<file>.xml, one case per <test>
tag, which passes whenever the test node ran and wrote results, whatever they say). A passing
wrapper case is not a test of its own and is not counted; a failing or erroring one is (the test
node crashed, timed out, wrote no results, or a fixture node failed to launch).
"""
import os
import sys
import xml.etree.ElementTree as ET


def is_rostest_wrapper(name):
    """The wrapper XML of a rostest: catkin's add_rostest names it rostest-<path>.xml."""
    return name.startswith("rostest-")


def main():
    results_dir = sys.argv[1]
    log = sys.argv[2] if len(sys.argv) > 2 else None
    # `catkin_make run_tests` stops early when a test target cannot run: the results on disk are
    # then incomplete, and that must not read as green.
    run_status = int(sys.argv[3]) if len(sys.argv) > 3 else 0
    passed = failed = skipped = 0
    failures = []
    files = 0
    for root, _dirs, names in os.walk(results_dir):
        for name in sorted(names):
            if not name.endswith(".xml"):
                continue
            files += 1
            path = os.path.join(root, name)
            try:
                tree = ET.parse(path)
            except ET.ParseError as error:
                failed += 1
                failures.append("%s: unreadable result (%s)" % (path, error))
                continue
            wrapper = is_rostest_wrapper(name)
            cases = tree.getroot().iter("testcase")
            for case in cases:
                label = "%s.%s" % (case.get("classname", "?"), case.get("name", "?"))
                if case.find("failure") is not None or case.find("error") is not None:
                    failed += 1
                    node = case.find("failure")
                    if node is None:
                        node = case.find("error")
                    text = (node.get("message") or node.text or "").strip().splitlines()
                    failures.append("%s (%s): %s" % (label, name, text[0] if text else ""))
                elif wrapper:
                    continue  # its test node's own XML holds the cases
                elif case.find("skipped") is not None or case.get("status") == "notrun":
                    skipped += 1
                else:
                    passed += 1
    if run_status != 0:
        failed += 1
        failures.append("catkin_make run_tests exited with status %d (see %s)" % (run_status, log))
    for line in failures:
        print("FAILED: " + line)
    if files == 0 or passed + failed == 0:
        print("no test results found in %s%s" % (results_dir, " (see %s)" % log if log else ""))
        failed += 1
    tail = ", %d skipped" % skipped if skipped else ""
    print("%d passed, %d failed%s" % (passed, failed, tail))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Counts the JUnit XML results of a catkin test run and prints 'N passed, N failed'.

Usage: count_results.py RESULTS_DIR [TEST_LOG [RUN_TESTS_STATUS]]
       count_results.py --failures-only PATH...   (result files or directories)
--failures-only: print the FAILED lines and no totals; exit 1 when there is one (the sanitize pass
uses it to decide whether a rostest's run failed, and to show the first run of a re-run one).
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


def result_files(paths):
    """The .xml files among PATHS: a file as given, a directory walked (sorted, per directory)."""
    for path in paths:
        if not os.path.isdir(path):
            yield path
            continue
        for root, _dirs, names in os.walk(path):
            for name in sorted(names):
                if name.endswith(".xml"):
                    yield os.path.join(root, name)


def failure_text(node, limit=300):
    """A failure's message in one line: gtest puts file:line first and the values after it, and
    CI shows only this line, so the values are kept (up to LIMIT characters)."""
    lines = [l.strip() for l in (node.get("message") or node.text or "").splitlines() if l.strip()]
    text = " | ".join(lines)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def main():
    args = sys.argv[1:]
    failures_only = bool(args) and args[0] == "--failures-only"
    if failures_only:
        paths, log, run_status = args[1:], None, 0
    else:
        paths = args[:1]
        log = args[1] if len(args) > 1 else None
        # The test run stops early when a test target cannot run: the results on disk
        # are then incomplete, and that must not read as green.
        run_status = int(args[2]) if len(args) > 2 else 0
    passed = failed = skipped = 0
    failures = []
    files = 0
    for path in result_files(paths):
        name = os.path.basename(path)
        files += 1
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
                failures.append("%s (%s): %s" % (label, name, failure_text(node)))
            elif wrapper:
                continue  # its test node's own XML holds the cases
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
    if run_status != 0:
        failed += 1
        failures.append("the test run exited with status %d (see %s)" % (run_status, log))
    for line in failures:
        print("FAILED: " + line)
    if failures_only:
        return 1 if failed else 0
    if files == 0 or passed + failed == 0:
        print("no test results found in %s%s" % (paths[0], " (see %s)" % log if log else ""))
        failed += 1
    tail = ", %d skipped" % skipped if skipped else ""
    print("%d passed, %d failed%s" % (passed, failed, tail))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

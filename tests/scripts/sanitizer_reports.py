#!/usr/bin/python3
"""Turns the sanitizer log files of an `ncs test --sanitize` run into JUnit test cases.

Usage: sanitizer_reports.py LOG_DIR JUNIT_XML

Every process of the run writes its ASan/UBSan/LSan reports to LOG_DIR (ASAN_OPTIONS and
UBSAN_OPTIONS log_path, one file per process: <tool>.<executable>.<pid>). A node launched by
rostest may have died of a report without its test noticing, so each report found here is one
failed test case (named after the executable and the kind of report); with no report the file
holds one passing case saying how many log files were read. "Suppressions used" tables (LSan's
print_suppressions) are not reports: they are summed and printed, so a stale suppression shows.
Exit status 1 when a report was found.
"""
import os
import re
import sys
from xml.sax.saxutils import escape, quoteattr

# The first line of a report: ASan/LSan "==[EXE==]PID==ERROR: <Tool>Sanitizer: <kind>", UBSan
# "file:line:col: runtime error: <what>".
REPORT_START = re.compile(r"^(==(?:[^=\s]+==)?\d+==ERROR: (\w+Sanitizer): (.*)|(.*): runtime error: (.*))$")
SUMMARY = re.compile(r"^SUMMARY: (\w+Sanitizer): (.*)$")
SUPPRESSION = re.compile(r"^\s*(\d+)\s+(\d+)\s+(\S+)\s*$")  # count, bytes, template


def reports_of(path):
    """The reports in one log file (kind, what, lines) and the suppressions it used."""
    with open(path, errors="replace") as log:
        lines = log.read().splitlines()
    reports, suppressions, current, in_table = [], {}, None, False
    for line in lines:
        if line.startswith("Suppressions used:"):
            in_table = True
            continue
        if in_table:
            entry = SUPPRESSION.match(line)
            if entry:
                suppressions[entry.group(3)] = suppressions.get(entry.group(3), 0) + int(entry.group(1))
            elif line.startswith("---"):
                in_table = False
            continue
        start = REPORT_START.match(line)
        if start:
            current = {"kind": start.group(2) or "UndefinedBehaviorSanitizer",
                       "what": start.group(3) or start.group(5), "lines": [line]}
            reports.append(current)
        elif current is not None:
            current["lines"].append(line)
            if SUMMARY.match(line):
                current = None
    return reports, suppressions


def our_frame(text):
    """The first stack frame in this repository's sources (where to look first), if any."""
    root = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
    for line in text:
        # "#N 0xADDR in FUNCTION FILE:LINE[:COLUMN]"; a frame without sources ends in "(MODULE+0x...)".
        source = re.search(r"\s(/\S+?):\d+(:\d+)?$", line)
        if line.lstrip().startswith("#") and source and os.path.realpath(source.group(1)).startswith(root):
            return line.strip()
    return ""


def main():
    log_dir, xml = sys.argv[1], sys.argv[2]
    names = sorted(os.listdir(log_dir)) if os.path.isdir(log_dir) else []
    cases, used = [], {}
    for name in names:
        path = os.path.join(log_dir, name)
        reports, suppressions = reports_of(path)
        for key, count in suppressions.items():
            used[key] = used.get(key, 0) + count
        # <tool>.<executable>.<pid> (log_exe_name=1)
        parts = name.split(".")
        exe = parts[1] if len(parts) >= 3 else name
        for index, report in enumerate(reports):
            label = "%s_%s_%s" % (exe, re.sub(r"\W+", "_", report["what"].split(" on ")[0])[:60],
                                  parts[-1] + ("_%d" % index if index else ""))
            frame = our_frame(report["lines"])
            message = "%s in %s: %s%s (log %s)" % (report["kind"], exe, report["what"],
                                                  ("; first frame in our code: " + frame) if frame else "",
                                                  path)
            body = "\n".join(report["lines"][:60])
            cases.append('<testcase classname="sanitizer" name=%s><failure message=%s>%s</failure></testcase>'
                         % (quoteattr(label), quoteattr(message), escape(body)))
            print("SANITIZER REPORT: " + message)
    if not cases:
        cases.append('<testcase classname="sanitizer" name=%s/>'
                     % quoteattr("no_reports_in_%d_log_files" % len(names)))
    for key, count in sorted(used.items()):
        print("sanitizer: suppression %s matched %d time(s)" % (key, count))
    failures = sum(1 for c in cases if "<failure" in c)
    os.makedirs(os.path.dirname(os.path.abspath(xml)), exist_ok=True)
    with open(xml, "w") as out:
        out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        out.write('<testsuite name="sanitizer" tests="%d" failures="%d" errors="0">\n' % (len(cases), failures))
        out.write("\n".join(cases) + "\n</testsuite>\n")
    print("sanitizer: %d log file(s) in %s, %d report(s)" % (len(names), log_dir, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Checks that the documentation cannot drift from the code (docs/testing.md "Docs checks").

check_docs.py ROOT CHECK [TARGETS_FILE], CHECK one of:
  no-hashes       README.md and docs/*.md cite no commit hash (a figure comes with the command
                  that reproduces it; history belongs in CHANGELOG.rst)
  changelog-hashes every commit hash CHANGELOG.rst names exists in the repository's history
  claims          every leaf test target (one run_tests_* name per line in TARGETS_FILE) is named
                  in a table row of docs/testing_claims.md
  commands        every `./launch_scripts/ncs COMMAND` shown in README.md or docs/*.md is a
                  command the ncs script has
  versions        every package.xml has the same version, and it is the newest released section
                  of CHANGELOG.rst
Prints each finding as FILE:LINE: what; exit 1 when there is one, 0 when none, 2 on bad usage,
77 when the check cannot run here (changelog-hashes in a shallow clone).
"""
import glob
import os
import re
import subprocess
import sys

# A commit hash as written in prose: 7 to 40 hex digits with a letter and a digit, not part of a
# number (1.0626327229126449e-24) or of a longer word.
HASH = re.compile(r"(?<![\w.])[0-9a-f]{7,40}(?![\w.])")


# A message's md5 (rosbag's message definition checksum) is 32 hex digits named as such: not a
# commit.
MD5 = re.compile(r"md5\W{0,3}$")


def hashes_in(text):
    for m in HASH.finditer(text):
        token = m.group(0)
        if len(token) == 32 and MD5.search(text[max(0, m.start() - 8):m.start()]):
            continue
        if re.search(r"[a-f]", token) and re.search(r"[0-9]", token):
            yield m


def doc_files(root):
    return [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def check_no_hashes(root):
    findings = []
    for path in doc_files(root):
        text = open(path, encoding="utf-8").read()
        for m in hashes_in(text):
            findings.append("%s:%d: commit hash %s (give the command that reproduces the figure; "
                            "history goes in CHANGELOG.rst)"
                            % (os.path.relpath(path, root), line_of(text, m.start()), m.group(0)))
    return findings


def git(root, *args):
    return subprocess.run(["git", "-C", root] + list(args), capture_output=True, text=True)


def check_changelog_hashes(root):
    if git(root, "rev-parse", "--is-shallow-repository").stdout.strip() == "true":
        print("a shallow clone has not the whole history: cannot check CHANGELOG.rst's hashes")
        sys.exit(77)
    path = os.path.join(root, "CHANGELOG.rst")
    text = open(path, encoding="utf-8").read()
    findings = []
    for m in hashes_in(text):
        if git(root, "cat-file", "-e", m.group(0) + "^{commit}").returncode != 0:
            findings.append("CHANGELOG.rst:%d: %s is not a commit of this repository"
                            % (line_of(text, m.start()), m.group(0)))
    return findings


def short_name(target):
    """The name docs/testing_claims.md uses for a run_tests_* target."""
    m = re.match(r"run_tests_\w+?_gtest_(\w+)$", target)
    if m:
        return m.group(1)
    m = re.match(r"run_tests_\w+?_rostest_rostest_(\w+)\.test$", target)
    if m:
        return m.group(1)
    m = re.match(r"run_tests_ncs_tests_(\w+)$", target)
    if m:
        return m.group(1)
    return target


def check_claims(root, targets_file):
    targets = [t.strip() for t in open(targets_file, encoding="utf-8") if t.strip()]
    if not targets:
        return ["%s: no test targets to check" % targets_file]
    text = open(os.path.join(root, "docs", "testing_claims.md"), encoding="utf-8").read()
    named = set(re.findall(r"^\| `([^`]+)`", text, re.M))
    return ["docs/testing_claims.md: test target %s (`%s`) is not in a table" % (t, short_name(t))
            for t in targets if short_name(t) not in named]


def ncs_commands(root):
    text = open(os.path.join(root, "launch_scripts", "ncs"), encoding="utf-8").read()
    body = text[text.index("main() {"):]
    return set(re.findall(r"^\s+([a-z][a-z-]*)\)", body, re.M))


def check_commands(root):
    commands = ncs_commands(root)
    findings = []
    for path in doc_files(root):
        text = open(path, encoding="utf-8").read()
        for m in re.finditer(r"(?:\./)?launch_scripts/ncs +([a-z][a-z-]*)", text):
            if m.group(1) not in commands:
                findings.append("%s:%d: ./launch_scripts/ncs %s: ncs has no such command (it has %s)"
                                % (os.path.relpath(path, root), line_of(text, m.start()),
                                   m.group(1), ", ".join(sorted(commands))))
    return findings


def check_versions(root):
    versions = {}
    for path in sorted(glob.glob(os.path.join(root, "*", "package.xml"))):
        m = re.search(r"<version>([^<]+)</version>", open(path, encoding="utf-8").read())
        versions[os.path.relpath(path, root)] = m.group(1) if m else None
    findings = []
    if len(set(versions.values())) != 1:
        findings.append("package.xml versions differ: %s"
                        % ", ".join("%s %s" % kv for kv in versions.items()))
    text = open(os.path.join(root, "CHANGELOG.rst"), encoding="utf-8").read()
    released = re.findall(r"^(\d+\.\d+\.\d+) \(.*\)\n=+$", text, re.M)
    if not released:
        findings.append("CHANGELOG.rst: no released section ('X.Y.Z (date or subject)' over '===')")
    else:
        for path, version in versions.items():
            if version != released[0]:
                findings.append("%s: version %s, but the newest released section of CHANGELOG.rst "
                                "is %s" % (path, version, released[0]))
    return findings


def main():
    if len(sys.argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    root, check = sys.argv[1], sys.argv[2]
    checks = {"no-hashes": check_no_hashes, "changelog-hashes": check_changelog_hashes,
              "commands": check_commands, "versions": check_versions}
    if check == "claims":
        if len(sys.argv) != 4:
            sys.stderr.write("usage: check_docs.py ROOT claims TARGETS_FILE\n")
            return 2
        findings = check_claims(root, sys.argv[3])
    elif check in checks:
        findings = checks[check](root)
    else:
        sys.stderr.write("check_docs.py: unknown check '%s'\n%s" % (check, __doc__))
        return 2
    for f in findings:
        print(f)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())

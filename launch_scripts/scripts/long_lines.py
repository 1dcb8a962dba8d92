#!/usr/bin/env python3
"""Lists the lines longer than a limit: long_lines.py LIMIT FILE... (ncs format --check).

Prints FILE:LINE: N columns (limit LIMIT) for each; exit 0 either way (the caller decides).
"""
import sys


def main():
    limit = int(sys.argv[1])
    for path in sys.argv[2:]:
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f.read().split("\n"), 1):
                if len(line) > limit:
                    print("%s:%d: %d columns (limit %d)" % (path, number, len(line), limit))
    return 0


if __name__ == "__main__":
    sys.exit(main())

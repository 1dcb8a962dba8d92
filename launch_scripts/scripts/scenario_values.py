#!/usr/bin/env python3
"""Prints the values of dotted keys of a scenario YAML on one line: scenario_values.py FILE KEY...

Used by the ncs script (e.g. `controller.m steps` for the fit's states and k range). Exit 3 when a
key is missing or the file is not a mapping, 4 when the file cannot be read.
"""
import sys

import yaml


def main():
    if len(sys.argv) < 3:
        sys.stderr.write("usage: scenario_values.py FILE KEY...\n")
        return 2
    try:
        with open(sys.argv[1], encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        sys.stderr.write("%s: %s\n" % (sys.argv[1], e.strerror))
        return 4
    values = []
    for key in sys.argv[2:]:
        node = doc
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                sys.stderr.write("%s: %s is missing\n" % (sys.argv[1], key))
                return 3
            node = node[part]
        values.append(str(node))
    print(" ".join(values))
    return 0


if __name__ == "__main__":
    sys.exit(main())

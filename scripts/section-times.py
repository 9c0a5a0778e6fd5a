#!/usr/bin/env python3
"""The test command's section times as a Markdown table (docs/testing.md), from its output.

Usage: ./tests/run-all.sh 2>&1 | tee run.log; scripts/section-times.py run.log
"""
import re
import sys


def main(args):
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    text = open(args[0], encoding="utf-8", errors="replace").read()
    rows = re.findall(r"^\((.+): (\d+) s\)$", text, re.M)
    total = re.findall(r"^total: (\d+) s$", text, re.M)
    print("| section | wall time |")
    print("|---|---|")
    for name, seconds in rows:
        s = int(seconds)
        print(f"| {name} | {s} s ({s / 60:.1f} min) |" if s >= 60 else f"| {name} | {s} s |")
    if total:
        t = int(total[-1])
        print(f"| **total** | **{t} s ({t / 60:.1f} min)** |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""The Markdown table of scripts/dem-grid.sh's runs beside Ouhbi et al.'s Table 3.

Usage: scripts/dem-grid-table.py OUT (the folder dem-grid.sh wrote)."""
import glob
import json
import os
import re
import sys

# Ouhbi et al. (2017), Table 3: rho, z1, z2, z3, x0 (the "all modes" rows are for 800 grains).
PAPER = {
    ("11", "0"): "0.690, 4.36, 3.77, 0.32, 0 %",
    ("all", "0"): "0.697, 3.88, 1.00, 0.43, 0 % (800)",
    ("1", "0.3"): "0.590, 3.05, 0.76, 0.21, 7.6 %",
    ("11", "0.3"): "0.594, 2.89, 1.44, 0.28, 7.3 %",
    ("all", "0.3"): "0.602, 2.87, 1.59, 0.33, 5.1 % (800)",
    ("1", "0.8"): "0.566, 1.89, 0.86, 0.08, 26.6 %",
    ("11", "0.8"): "0.567, 1.89, 0.98, 0.08, 26.3 %",
    ("all", "0.8"): "0.567, 1.88, 0.98, 0.09, 22.4 % (800)",
}


def main(out):
    runs = {}
    for f in glob.glob(os.path.join(out, "run_N*_mu*", "result.json")):
        n, mu = re.search(r"run_N(\d+)_mu([\d.]+)", f).groups()
        runs[(int(n), mu)] = json.load(open(f))
    modes = sorted({n for n, _ in runs})
    top = max(modes, default=0)
    print("| N modes | μ | ρ | z1 | z2 | z3 | z1–z3 as LMGC90 classes them | x0 (no force) "
          "| < 2 contacts | equilibrium t (s), steps | deposition s | compression s "
          "| Table 3: ρ, z1, z2, z3, x0 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for mu in ["0", "0.3", "0.8"]:
        for n in modes:
            key = ("all" if n == top and n > 11 else str(n), mu)
            label = f"{n} (all)" if key[0] == "all" else str(n)
            r = runs.get((n, mu))
            if r is None:
                print(f"| {label} | {mu} | not run |" + " |" * 9 + f" {PAPER.get(key, '–')} |")
                continue
            zl = ", ".join(f"{x:.2f}" for x in r["z_lmgc90"])
            eq = "" if r["equilibrium"] else " (not at equilibrium)"
            dep = r.get("deposition") or {}
            print(f"| {label} | {mu} | {r['solid_fraction']:.3f} | {r['z1']:.2f} | {r['z2']:.2f} "
                  f"| {r['z3']:.2f} | {zl} | {100 * r['rattler_fraction']:.1f} % "
                  f"| {100 * r['rattler_fraction_below_two']:.1f} % | {r['time']:.2f}{eq}, "
                  f"{r['steps']} | {dep.get('wall_seconds', float('nan')):.0f} "
                  f"| {r['benchmark']['wall_seconds']:.0f} | {PAPER.get(key, '–')} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "grid")

#!/usr/bin/env python3
"""The pipeline page's table (docs/pipeline.md) from the runs' summary.json files.

Usage: scripts/pipeline-table.py LABEL=OUT [LABEL=OUT ...]
  e.g. grainkit pipeline --out /tmp/builtin && grainkit pipeline --example nist-gravel --out /tmp/nist
       scripts/pipeline-table.py "built-in crushed (default)=/tmp/builtin" \\
           "NIST gravel (\\`--example nist-gravel\\`)=/tmp/nist"
Prints a Markdown table, one column per run.
"""
import json
import pathlib
import sys

SHORT = {"aspect_ratio": "S/L", "flatness": "S/I", "elongation": "I/L", "large_faces": "large faces",
         "mean_radius": "mean radius", "zeta_lf": "ζ_LF", "obb_b_over_c": "B/C",
         "obb_a_over_c": "A/C"}


def column(s):
    d = s["dem"]
    cell = d["cell"]
    worst = min(s["ks"].items(), key=lambda kv: kv[1]["p"])
    stage = {st["stage"].split(" (")[0].split(":")[0]: st["seconds"] for st in s["stages"]}
    z = f"{d['z1']:.2f} / {d['z2']:.2f} / {d['z3']:.2f}"
    return [
        f"{s['grains']} → {s['generated']} → {d['grains']}",
        f"{s['delta1']:.3f}, {s['modes']}",
        f"{worst[1]['p']:.3f} ({SHORT.get(worst[0], worst[0])})",
        f"{cell['diameter'] * 1e3:.1f} mm, {cell['side'] * 1e2:.1f} cm, {cell['force']:.1f} N, "
        f"{cell['grains_per_d2']:.2f}",
        f"{d['solid_fraction']:.3f}, {z}, {100 * d['rattler_fraction']:.1f} %",
        (f"t = {d['time']:.2f} s" if d["equilibrium"] else f"NOT at equilibrium (t = {d['time']:.2f} s)"),
        "none" if not s["warnings"] else f"{len(s['warnings'])}: " + "; ".join(map(str, s["warnings"])),
        f"{s['seconds']:.0f} s ({stage['scans → surfaces']:.1f}, {stage['meshing']:.1f}, "
        f"{stage['DEM compression']:.1f} s)",
    ]


ROWS = ["grains scanned → generated → DEM", "POD δ1, k for ε ≤ 5 %",
        "smallest KS p of the 12 descriptors (generated vs scanned at k)",
        "DEM cell: D, side, force, grains per D²", "ρ, z1 / z2 / z3, x0", "equilibrium at",
        "warnings", "wall time (surfaces, meshing, DEM)"]


def main(args):
    if not args or any("=" not in a for a in args):
        print(__doc__, file=sys.stderr)
        return 2
    runs = [a.split("=", 1) for a in args]
    cols = [column(json.loads((pathlib.Path(out) / "summary.json").read_text())) for _, out in runs]
    print("| | " + " | ".join(label for label, _ in runs) + " |")
    print("|---" * (len(runs) + 1) + "|")
    for i, name in enumerate(ROWS):
        print(f"| {name} | " + " | ".join(c[i] for c in cols) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""The generation study's figure and table (docs/generation.md) from its JSON.

Usage: grainkit study generation --methods kde-faces --json > study.json
       scripts/generation-figure.py study.json --svg docs/generation.svg [--method kde-faces]
Prints a Markdown table (per population and n, per k: descriptors with median p_k > 0.05,
the lowest, the worst seed's copies) and writes an SVG: one panel per population size, the
median KS p against the scanned grains at k modes of each descriptor against k (log axes),
the 0.05 line dashed.
"""
import argparse
import json
import math

SHORT = {"volume": "V", "area": "S", "mean_radius": "r̄", "sphericity": "sph", "convexity": "conv",
         "flatness": "S/I", "elongation": "I/L", "aspect_ratio": "S/L", "large_faces": "LF",
         "zeta_lf": "ζ_LF"}
# obb_ac and obb_bc are elongation and aspect ratio again (the study's twelve columns).
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf"]


def groups(study, method):
    out = {}
    for m in study["medians"]:
        if m["method"] != method:
            continue
        label = f"{m['grains']} crushed" if m["population"] == "crushed" else f"{m['grains']} NIST"
        out.setdefault(label, []).append(m)
    for v in out.values():
        v.sort(key=lambda m: m["modes"])
    return out


def table(g):
    rows = ["| grains | k | median p_k > 0.05 | lowest median p_k | worst seed's copies |",
            "|---|---|---|---|---|"]
    for label, cells in g.items():
        for m in cells:
            lowest = min(m["descriptors"], key=lambda r: r["p_k"])
            fails = [SHORT.get(r["descriptor"], r["descriptor"]) for r in m["descriptors"]
                     if r["p_k"] <= 0.05 and r["descriptor"] in SHORT]
            rows.append(f"| {label} | {m['modes']} | {m['bar']['passing']}/12"
                        f"{' (' + ', '.join(fails) + ')' if fails else ''} | "
                        f"{lowest['p_k']:.3f} ({SHORT.get(lowest['descriptor'], lowest['descriptor'])}) | "
                        f"{100 * m['bar']['copies']:.1f} % |")
    return "\n".join(rows)


def svg(g, path):
    w, h, pad = 300, 240, 46
    panels = list(g.items())
    width = w * len(panels) + 150
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{h + 30}" '
           f'font-family="sans-serif" font-size="11">']
    lo = 1e-4
    for i, (label, cells) in enumerate(panels):
        x0 = i * w + pad
        ks = [m["modes"] for m in cells]
        kmin, kmax = min(ks) / 1.2, max(ks) * 1.2
        px = lambda k: x0 + (w - pad - 10) * (math.log(k) - math.log(kmin)) / (math.log(kmax) - math.log(kmin))
        py = lambda p: 20 + (h - 40) * (1 - (math.log10(max(p, lo)) - math.log10(lo)) / -math.log10(lo))
        out.append(f'<rect x="{x0}" y="20" width="{w - pad - 10}" height="{h - 40}" fill="none" stroke="#444"/>')
        out.append(f'<text x="{x0 + (w - pad) / 2}" y="14" text-anchor="middle">{label} grains</text>')
        for p in (1e-4, 1e-3, 1e-2, 1e-1, 1):
            out.append(f'<text x="{x0 - 4}" y="{py(p) + 4}" text-anchor="end">{p:g}</text>')
        for k in ks:
            out.append(f'<text x="{px(k)}" y="{h - 6}" text-anchor="middle">{k}</text>')
        out.append(f'<line x1="{x0}" x2="{x0 + w - pad - 10}" y1="{py(0.05)}" y2="{py(0.05)}" '
                   f'stroke="#000" stroke-dasharray="4 3"/>')
        for c, name in enumerate(SHORT):
            pts = [(px(m["modes"]), py(next(r["p_k"] for r in m["descriptors"] if r["descriptor"] == name)))
                   for m in cells]
            d = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
            out.append(f'<polyline points="{d}" fill="none" stroke="{COLOURS[c]}" stroke-width="1.5"/>')
            out += [f'<circle cx="{x:.1f}" cy="{y:.1f}" r="2.5" fill="{COLOURS[c]}"/>' for x, y in pts]
    out.append(f'<text x="{pad}" y="{h + 22}">median KS p (generated vs scanned at k modes) against k; '
               f'dashed: 0.05; values below 1e-4 drawn at 1e-4</text>')
    for c, name in enumerate(SHORT):
        y = 30 + 16 * c
        out.append(f'<line x1="{width - 140}" x2="{width - 120}" y1="{y}" y2="{y}" stroke="{COLOURS[c]}" stroke-width="2"/>')
        out.append(f'<text x="{width - 114}" y="{y + 4}">{SHORT[name]}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    a = argparse.ArgumentParser()
    a.add_argument("study")
    a.add_argument("--svg")
    a.add_argument("--method", default="kde-faces")
    o = a.parse_args()
    g = groups(json.load(open(o.study)), o.method)
    print(table(g))
    if o.svg:
        svg(g, o.svg)


if __name__ == "__main__":
    main()

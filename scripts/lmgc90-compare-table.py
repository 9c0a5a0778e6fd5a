#!/usr/bin/env python3
"""The table of scripts/lmgc90-compare.sh: for each run folder of OUT (n*_s*_mu*), grainkit's
`dem compress --json` beside LMGC90's lmgc90_result.json on the same deck, then the mean and
standard deviation of each code over the seeds and of the paired difference."""
import json
import math
import pathlib
import sys

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else '.')
keys = [('solid_fraction', 'ρ', 3), ('rattler_fraction', 'x0', 3),
        ('window.rattler_fraction', 'x0 (window)', 3),
        ('rattler_fraction_below_two', 'x<2', 3), ('time', 't_eq (s)', 2)]


def get(r, k):
    """r[k], with 'a.b' for r['a']['b']."""
    for part in k.split('.'):
        r = r[part]
    return r


rows = []
for d in sorted(out.glob('n*_s*_mu*')):
    try:
        g = json.loads((d / 'grainkit.json').read_text())
        m = json.loads((d / 'deck' / 'lmgc90_result.json').read_text())
    except (OSError, ValueError):
        continue
    rows.append((d.name, g, m))


def z(r, k):
    return '/'.join(f'{x:.2f}' for x in r[k])


print('| run | code | equilibrium | ' + ' | '.join(k[1] for k in keys)
      + ' | z1/z2/z3 (LMGC90 classes) | s/step | points/step | NLGS it./step |')
print('|---' * (len(keys) + 7) + '|')
for name, g, m in rows:
    for code, r in (('grainkit', g), ('LMGC90', m)):
        b = r['benchmark']
        print(f'| {name} | {code} | {r["equilibrium"]} | '
              + ' | '.join(f'{get(r, k):.{p}f}' for k, _, p in keys)
              + f' | {z(r, "z_lmgc90")} | {b["seconds_per_step"]:.4f} | '
              f'{b["contact_points_per_step"]:.0f} | {b["nlgs_iterations_per_step"]:.0f} |')


def stats(v):
    n = len(v)
    mean = sum(v) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (n - 1)) if n > 1 else float('nan')
    return mean, sd


if rows:
    print(f'\nover {len(rows)} decks: mean ± standard deviation')
    for k, label, p in keys:
        a = [get(g, k) for _, g, _ in rows]
        b = [get(m, k) for _, _, m in rows]
        d = [y - x for x, y in zip(a, b)]
        (ma, sa), (mb, sb), (md, sd) = stats(a), stats(b), stats(d)
        print(f'{label}: grainkit {ma:.{p}f} ± {sa:.{p}f}, LMGC90 {mb:.{p}f} ± {sb:.{p}f}, '
              f'LMGC90 − grainkit {md:+.{p}f} ± {sd:.{p}f}')

#!/usr/bin/env python3
"""scipy reference values for grainkit's spherical harmonics (tests/sh.rs).

Writes sh_reference.json: Y_n^m(theta, phi) from scipy.special.sph_harm_y (complex, orthonormal,
Condon-Shortley phase; theta polar, phi azimuth) for degrees up to 100, and r(theta, phi) of the
NIST particle IN-coarse-anm-00005 summed with those functions.
"""
import json

import numpy as np
from scipy.special import sph_harm_y

rng = np.random.default_rng(2026)
ylm = []
for n in [0, 1, 2, 3, 5, 10, 17, 30, 50, 75, 100]:
    for m in sorted({0, 1, -1, n // 2, -(n // 2), n, -n}):
        if abs(m) > n:
            continue
        for theta, phi in [(0.0, 0.0), (np.pi, 1.0), *rng.uniform([0, 0], [np.pi, 2 * np.pi], (3, 2))]:
            y = complex(sph_harm_y(n, m, theta, phi))
            ylm.append({"n": n, "m": int(m), "theta": float(theta), "phi": float(phi), "re": y.real, "im": y.imag})

coef = {}
for line in open("nist-anm/IN-coarse-anm-00005.dat"):
    n, m, re, im = line.split()
    coef[(int(n), int(m))] = complex(float(re), float(im))
radius = []
for theta, phi in rng.uniform([0, 0], [np.pi, 2 * np.pi], (20, 2)):
    r = sum(a * sph_harm_y(n, m, theta, phi) for (n, m), a in coef.items())
    radius.append({"theta": float(theta), "phi": float(phi), "r": float(r.real)})

with open("sh_reference.json", "w") as f:
    json.dump({"ylm": ylm, "radius_00005": radius}, f, indent=0)
print(len(ylm), "basis values,", len(radius), "radii")

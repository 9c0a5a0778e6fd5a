#!/usr/bin/env python3
"""Benchmark: SH evaluation for a dense mesh of a degree-30 NIST particle, grainkit (through
the C ABI with ctypes) against numpy/scipy (scipy.special.sph_harm_y), same directions, one run.

    cargo build --release && python3 benches/sh_vs_scipy.py [frequency]

frequency k gives a geodesic mesh with 20 k^2 triangles (default 90: 162,000).
"""
import ctypes as C
import pathlib
import sys
import time

import numpy as np
from scipy.special import sph_harm_y

ROOT = pathlib.Path(__file__).resolve().parents[1]
lib = C.CDLL(str(ROOT / "target" / "release" / "libgrainkit.so"))
P, D, S = C.c_void_p, C.POINTER(C.c_double), C.c_size_t
lib.gk_last_error.restype = C.c_char_p
for name, args in {
    "gk_sh_read": [C.c_char_p, C.POINTER(P)],
    "gk_sh_mesh_dense": [P, S, C.POINTER(P)],
    "gk_sh_radii": [P, D, S, D],
    "gk_mesh_get_vertices": [P, D, S, C.POINTER(S)],
    "gk_mesh_face_count": [P, C.POINTER(S)],
}.items():
    getattr(lib, name).argtypes = args
    getattr(lib, name).restype = C.c_int32
lib.gk_mesh_free.argtypes = [P]
lib.gk_sh_free.argtypes = [P]


def ok(status):
    if status != 0:
        raise RuntimeError(lib.gk_last_error().decode())


def best(f, repeat=3):
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        t.append(time.perf_counter() - t0)
    return min(t), out


k = int(sys.argv[1]) if len(sys.argv) > 1 else 90
anm = ROOT / "tests" / "data" / "nist-anm" / "IN-coarse-anm-00005.dat"
sh = P()
ok(lib.gk_sh_read(str(anm).encode(), C.byref(sh)))


def dense():
    m = P()
    ok(lib.gk_sh_mesh_dense(sh, k, C.byref(m)))
    return m


t_mesh, mesh = best(dense)
nf = S()
ok(lib.gk_mesh_face_count(mesh, C.byref(nf)))
n = S()
ok(lib.gk_mesh_get_vertices(mesh, None, 0, C.byref(n)))
xyz = np.empty(n.value)
ok(lib.gk_mesh_get_vertices(mesh, xyz.ctypes.data_as(D), n.value, C.byref(n)))
xyz = xyz.reshape(-1, 3)
theta = np.arctan2(np.hypot(xyz[:, 0], xyz[:, 1]), xyz[:, 2])
phi = np.mod(np.arctan2(xyz[:, 1], xyz[:, 0]), 2 * np.pi)
tp = np.ascontiguousarray(np.column_stack([theta, phi]))
radii = np.empty(len(theta))
t_gk, _ = best(lambda: ok(lib.gk_sh_radii(sh, tp.ctypes.data_as(D), len(theta), radii.ctypes.data_as(D))))

coef = [(int(a), int(b), complex(float(c), float(d))) for a, b, c, d in (l.split() for l in open(anm))]


def scipy_eval():
    r = np.zeros(len(theta))
    for nn, m, a in coef:
        r += (a * sph_harm_y(nn, m, theta, phi)).real
    return r


t_sp, r_sp = best(scipy_eval, repeat=1)
err = np.max(np.abs(r_sp - radii))
print(f"particle IN-coarse-anm-00005 (degree 30), geodesic frequency {k}: {nf.value} triangles, {len(theta)} vertices")
print(f"grainkit dense mesh (directions + radii + mesh)  {t_mesh * 1e3:9.1f} ms")
print(f"grainkit radii at the vertices                    {t_gk * 1e3:9.1f} ms")
print(f"scipy sph_harm_y sum at the same directions       {t_sp * 1e3:9.1f} ms")
print(f"speed-up (scipy / grainkit radii)                 {t_sp / t_gk:9.1f}x   max |r diff| {err:.2e} mm")
lib.gk_mesh_free(mesh)
lib.gk_sh_free(sh)

#!/usr/bin/env python3
"""Benchmark: the POD fit's thin SVD of a 1000 x 800 radii matrix, grainkit (gk_pod_fit through
ctypes: mean, A = R - mean, nalgebra SVD, sorting) against numpy (mean + np.linalg.svd with
full_matrices=False), same matrix, one run.   cargo build --release && python3 benches/svd_vs_numpy.py
"""
import ctypes as C
import pathlib
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
lib = C.CDLL(str(ROOT / "target" / "release" / "libgrainkit.so"))
D = C.POINTER(C.c_double)
lib.gk_pod_fit.argtypes = [D, C.c_size_t, D, D, C.c_size_t, C.POINTER(C.c_void_p)]
lib.gk_pod_model_free.argtypes = [C.c_void_p]
n, d = 1000, 800
rng = np.random.default_rng(0)
i = np.arange(d) + 0.5
z = 1 - 2 * i / d
t = np.pi * (3 - np.sqrt(5)) * np.arange(d)
dirs = np.ascontiguousarray(np.column_stack([np.sqrt(1 - z * z) * np.cos(t), np.sqrt(1 - z * z) * np.sin(t), z]))
radii = np.ascontiguousarray(10 + rng.normal(0, 1, (n, d)) @ np.diag(np.linspace(1, 0.01, d)) * 0.1 + 0.0)


def gk():
    m = C.c_void_p()
    assert lib.gk_pod_fit(radii.ctypes.data_as(D), n, dirs.ctypes.data_as(D), None, d, C.byref(m)) == 0
    lib.gk_pod_model_free(m)


def np_svd():
    a = radii - radii.mean(axis=0)
    return np.linalg.svd(a, full_matrices=False)


def best(f, k=3):
    ts = []
    for _ in range(k):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return min(ts)


tg, tn = best(gk), best(np_svd)
print(f"POD fit / thin SVD of {n} x {d}: grainkit {tg:.3f} s, numpy {tn:.3f} s, grainkit/numpy {tg / tn:.2f}x")

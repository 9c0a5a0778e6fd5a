#!/usr/bin/env python3
"""Benchmark: grainkit descriptors (C ABI via ctypes) against the Python stack on the same
inputs, in one run.

  local: normals + surface variation + DBSCAN faces for grains of 800 points
         (grainkit gk_points_local_features vs scikit-learn NearestNeighbors + numpy eigh + DBSCAN)
  global: volume, area, OBB for meshes of 20,480 triangles
         (grainkit gk_mesh_descriptors with faces skipped vs trimesh mass properties +
          bounding_box_oriented)

    cargo build --release && python3 benches/descriptors_vs_python.py [GRAINS] [PY_MESHES]

GRAINS (default 1000) grains go through grainkit; the Python stack gets the first PY_MESHES
(default 50) meshes for the global part (trimesh's OBB is slow) and all grains for the local part.
"""
import ctypes as C
import pathlib
import sys
import time

import numpy as np
import scipy.sparse as sp
import trimesh
from sklearn.cluster import DBSCAN
from sklearn.neighbors import NearestNeighbors

ROOT = pathlib.Path(__file__).resolve().parents[1]
lib = C.CDLL(str(ROOT / "target" / "release" / "libgrainkit.so"))
P, D, S = C.c_void_p, C.POINTER(C.c_double), C.c_size_t
lib.gk_last_error.restype = C.c_char_p


class Options(C.Structure):
    _fields_ = [("k", S), ("epsilon", C.c_double), ("min_points", S), ("large_face_points", S),
                ("edge_sigma", C.c_double), ("skip_faces", C.c_bool)]


class Descriptors(C.Structure):
    _fields_ = [(n, C.c_double) for n in ["volume", "area", "mean_radius", "sphericity", "convexity",
                                          "equivalent_diameter"]] + \
               [(n, C.c_double * 3) for n in ["dims_pca", "dims_obb", "dims_caliper"]] + \
               [(n, C.c_double) for n in ["flatness", "elongation", "aspect_ratio", "obb_ac", "obb_bc"]] + \
               [("large_faces", C.c_int64), ("zeta_lf", C.c_double)]


def ok(s):
    if s != 0:
        raise RuntimeError(lib.gk_last_error().decode())


GRAINS = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
PY_MESHES = int(sys.argv[2]) if len(sys.argv) > 2 else 50
files = sorted((ROOT / "tests" / "data" / "nist-anm").glob("IN-coarse-anm-*.dat"))
shs = []
for f in files:
    h = P()
    ok(lib.gk_sh_read(str(f).encode(), C.byref(h)))
    shs.append(h)

# 800 Fibonacci directions; grain g = particle g % 16 scaled by a per-grain factor.
d = 800
i = np.arange(d) + 0.5
theta = np.arccos(1 - 2 * i / d)
phi = np.mod(np.pi * (3 - np.sqrt(5)) * np.arange(d), 2 * np.pi)
tp = np.ascontiguousarray(np.column_stack([theta, phi]))
u = np.column_stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)])
clouds = []
for g in range(GRAINS):
    r = np.empty(d)
    ok(lib.gk_sh_radii(shs[g % len(shs)], tp.ctypes.data_as(D), d, r.ctypes.data_as(D)))
    clouds.append(np.ascontiguousarray(u * (r * (1 + 0.001 * g))[:, None]))

opts = Options()
ok(lib.gk_descriptor_options_default(C.byref(opts)))
large = S()
zeta = C.c_double()
t0 = time.perf_counter()
gk_faces = []
for p in clouds:
    ok(lib.gk_points_local_features(p.ctypes.data_as(D), d, None, C.byref(opts), None, None, None, None,
                                    C.byref(large), C.byref(zeta)))
    gk_faces.append(large.value)
t_gk_local = time.perf_counter() - t0


def python_local(p):
    nn = NearestNeighbors(n_neighbors=9).fit(p)
    _, idx = nn.kneighbors(p)
    q = p[idx] - p[idx].mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", q, q)
    w, v = np.linalg.eigh(cov)
    n = v[:, :, 0]
    n *= np.sign(np.einsum("ni,ni->n", n, p - p.mean(axis=0)))[:, None]
    sigma = w[:, 0] / w.sum(axis=1)
    rows = np.repeat(np.arange(len(p)), 9)
    cols = idx.ravel()
    dist = np.linalg.norm(n[rows] - n[cols], axis=1)
    keep = (rows != cols) & (dist <= opts.epsilon)
    g = sp.csr_matrix((dist[keep] + 1e-300, (rows[keep], cols[keep])), shape=(len(p), len(p)))
    g = g.maximum(g.T)
    labels = DBSCAN(eps=opts.epsilon, min_samples=opts.min_points, metric="precomputed").fit(g).labels_
    sizes = np.bincount(labels[labels >= 0]) if (labels >= 0).any() else np.array([])
    return int((sizes > opts.large_face_points).sum()), sigma


t0 = time.perf_counter()
py_faces = [python_local(p)[0] for p in clouds]
t_py_local = time.perf_counter() - t0
agree = np.mean(np.array(py_faces) == np.array(gk_faces))

# Global descriptors of dense meshes (geodesic frequency 32: 20,480 triangles).
meshes = []
for g in range(GRAINS):
    m = P()
    ok(lib.gk_sh_mesh_dense(shs[g % len(shs)], 32, C.byref(m)))
    meshes.append(m)
opts.skip_faces = True
out = Descriptors()
t0 = time.perf_counter()
gk_vol = []
for m in meshes:
    ok(lib.gk_mesh_descriptors(m, C.byref(opts), C.byref(out)))
    gk_vol.append((out.volume, out.dims_obb[0] * out.dims_obb[1] * out.dims_obb[2]))
t_gk_global = time.perf_counter() - t0


def arrays(m):
    n = S()
    ok(lib.gk_mesh_get_vertices(m, None, 0, C.byref(n)))
    v = np.empty(n.value)
    ok(lib.gk_mesh_get_vertices(m, v.ctypes.data_as(D), n.value, C.byref(n)))
    ok(lib.gk_mesh_get_faces(m, None, 0, C.byref(n)))
    f = np.empty(n.value, dtype=np.uint32)
    ok(lib.gk_mesh_get_faces(m, f.ctypes.data_as(C.POINTER(C.c_uint32)), n.value, C.byref(n)))
    return v.reshape(-1, 3), f.reshape(-1, 3)


tri = [trimesh.Trimesh(*arrays(m), process=False) for m in meshes[:PY_MESHES]]
t0 = time.perf_counter()
py_vol = []
for t in tri:
    t._cache.clear()
    py_vol.append((t.volume, t.area, t.bounding_box_oriented.volume))
t_py_global = time.perf_counter() - t0
obb_ratio = np.array([g[1] for g in gk_vol[:PY_MESHES]]) / np.array([p[2] for p in py_vol])

per = lambda t, n: 1e3 * t / n
print(f"local features + DBSCAN faces, {GRAINS} grains x {d} points")
print(f"  grainkit {t_gk_local:8.2f} s ({per(t_gk_local, GRAINS):.2f} ms/grain)   "
      f"scikit-learn {t_py_local:8.2f} s ({per(t_py_local, GRAINS):.2f} ms/grain)   ratio {t_py_local / t_gk_local:.1f}x"
      f"   same large-face count on {100 * agree:.1f}% of grains")
print(f"global descriptors (volume, area, sphericity, convexity, pca/obb/caliper), meshes of 20,480 triangles")
print(f"  grainkit {per(t_gk_global, GRAINS):.1f} ms/mesh ({GRAINS} meshes, {t_gk_global:.1f} s)   "
      f"trimesh (mass + bounding_box_oriented) {per(t_py_global, PY_MESHES):.1f} ms/mesh ({PY_MESHES} meshes)   "
      f"ratio {per(t_py_global, PY_MESHES) / per(t_gk_global, GRAINS):.1f}x")
print(f"  OBB volume grainkit / trimesh: min {obb_ratio.min():.4f}, max {obb_ratio.max():.4f}")
for m in meshes:
    lib.gk_mesh_free(C.c_void_p(m.value))

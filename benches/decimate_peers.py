"""Decimation against every peer a user might pick, side by side in one run, one thread each:
MeshLab (pymeshlab's quadric edge collapse, its defaults), grainkit's default (the collapse
and its fit to the input), grainkit with fit_iterations=0 (MeshLab's algorithm alone),
grainkit's fast preset (collapses in passes) alone and with the default's fit,
meshoptimizer (meshopt_simplify), fast-simplification (Fast-Quadric-Mesh-Simplification) and
open3d (simplify_quadric_decimation) where installed. Each is given the same arrays in
memory and timed on its call alone (best of `REPEATS`). Inputs: the dense spherical-harmonic
meshes of the first six NIST gravel particles (tests/data/nist-anm) at K = 32 and 90 (20,480 and
162,000 triangles), decimated to 100 and 1000 faces. Error: the symmetric Hausdorff distance
measured by MeshLab (50,000 samples each way) over the input's bounding-box diagonal.
Printed per row: each method's median time and mean error as ratios of MeshLab's on the same
meshes, the largest error ratio, and the faces reached.

Run after `cargo build --release` with the Python binding installed (bindings/python):
  python3 benches/decimate_peers.py [--grains N] [--repeats R]"""
import argparse
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pymeshlab  # noqa: E402

import grainkit  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
BIN = ROOT / "target" / "release" / "grainkit"
PARTICLES = sorted(p.name[len("IN-coarse-anm-"):-4] for p in (ROOT / "tests" / "data" / "nist-anm").glob("IN-coarse-anm-*.dat"))


def optional(name):
    try:
        return __import__(name)
    except ImportError:
        print(f"SKIPPED: {name} (pip install {name.replace('_', '-')})")
        return None


meshopt = optional("meshoptimizer")
fast = optional("fast_simplification")
o3d = optional("open3d")


def best(f, repeats):
    t, out = 1e30, None
    for _ in range(repeats):
        start = time.perf_counter()
        out = f()
        t = min(t, time.perf_counter() - start)
    return t, out


def meshlab(v, f, target):
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(v, f))
    ms.meshing_decimation_quadric_edge_collapse(targetfacenum=target)
    m = ms.current_mesh()
    return m.vertex_matrix(), m.face_matrix()


def grainkit_decimate(mesh, target, **options):
    out, _ = mesh.decimate(target, **options)
    return out.vertices, out.faces


def meshoptimizer(v, f, target):
    idx = f.astype(np.uint32).ravel()
    dest = np.zeros_like(idx)
    n = meshopt.simplify(dest, idx, v.astype(np.float32), target_index_count=3 * target, target_error=1.0)
    tri = dest[:n].reshape(-1, 3)
    used, inverse = np.unique(tri, return_inverse=True)
    return v[used], inverse.reshape(-1, 3)


def fast_simplification(v, f, target):
    return fast.simplify(v.astype(np.float32), f.astype(np.int64), target_count=target)


def open3d(v, f, target):
    m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(v), o3d.utility.Vector3iVector(f))
    d = m.simplify_quadric_decimation(target_number_of_triangles=target)
    return np.asarray(d.vertices), np.asarray(d.triangles)


def hausdorff(v, f, dv, df):
    """Symmetric Hausdorff distance by MeshLab, 50,000 samples each way, over the diagonal."""
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(v, f))
    ms.add_mesh(pymeshlab.Mesh(np.asarray(dv, float), np.asarray(df, np.int32)))
    a = ms.get_hausdorff_distance(sampledmesh=0, targetmesh=1, samplenum=50000)
    b = ms.get_hausdorff_distance(sampledmesh=1, targetmesh=0, samplenum=50000)
    return max(a["max"], b["max"]) / a["diag_mesh_0"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--grains", type=int, default=6)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--resolutions", default="32,90")
    ap.add_argument("--targets", default="100,1000")
    a = ap.parse_args()
    methods = [("grainkit", None), ("grainkit fit 0", None), ("grainkit fast", None), ("grainkit fast, fit 8", None)]
    methods += [(n, None) for n, mod in (("meshoptimizer", meshopt), ("fast-simplification", fast),
                                         ("open3d", o3d)) if mod is not None]
    with tempfile.TemporaryDirectory() as tmp:
        for k in map(int, a.resolutions.split(",")):
            meshes = []
            for p in PARTICLES[: a.grains]:
                out = pathlib.Path(tmp) / f"{p}_{k}.ply"
                anm = ROOT / "tests" / "data" / "nist-anm" / f"IN-coarse-anm-{p}.dat"
                subprocess.run([str(BIN), "sh", "mesh", str(anm), "--resolution", str(k), "--out", str(out)],
                               check=True, capture_output=True)
                m = grainkit.Mesh.read(out)
                meshes.append((m, m.vertices, m.faces.astype(np.int32)))
            for target in map(int, a.targets.split(",")):
                ratios = {n: ([], []) for n, _ in methods}
                reached = {n: [] for n, _ in methods}
                ml_t, ml_e = [], []
                for m, v, f in meshes:
                    t0, (mv, mf) = best(lambda: meshlab(v, f, target), a.repeats)
                    e0 = hausdorff(v, f, mv, mf)
                    ml_t.append(t0)
                    ml_e.append(e0)
                    runs = {
                        "grainkit": lambda: grainkit_decimate(m, target),
                        "grainkit fit 0": lambda: grainkit_decimate(m, target, fit_iterations=0),
                        "grainkit fast": lambda: grainkit_decimate(m, target, preset="fast"),
                        "grainkit fast, fit 8": lambda: grainkit_decimate(m, target, preset="fast", fit_iterations=8),
                        "meshoptimizer": lambda: meshoptimizer(v, f, target),
                        "fast-simplification": lambda: fast_simplification(v, f, target),
                        "open3d": lambda: open3d(v, f, target),
                    }
                    for name, _ in methods:
                        t, (dv, df) = best(runs[name], a.repeats)
                        ratios[name][0].append(t / t0)
                        ratios[name][1].append(hausdorff(v, f, dv, df) / e0)
                        reached[name].append(len(df))
                print(f"\n{len(f)} faces -> {target}: MeshLab {min(ml_t) * 1e3:.0f}-{max(ml_t) * 1e3:.0f} ms, "
                      f"error {statistics.mean(ml_e):.2e} of the diagonal (mean over {len(meshes)} grains)")
                print(f"  {'method':<20} {'time / MeshLab':>15} {'error / MeshLab':>16} {'max':>6} {'faces':>12}")
                for name, _ in methods:
                    t, e = ratios[name]
                    print(f"  {name:<20} {statistics.median(t):>15.3f} {statistics.mean(e):>16.2f} {max(e):>6.2f} "
                          f"{min(reached[name]):>5}-{max(reached[name]):<6}")


if __name__ == "__main__":
    main()

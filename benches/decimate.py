"""Decimation against every peer a user might pick, side by side in one run: MeshLab
(pymeshlab's quadric edge collapse, its defaults), OpenMesh (DecimaterT + ModQuadricT, timed
by tests/cpp/build/bench_decimate), open3d (simplify_quadric_decimation), meshoptimizer
(meshopt_simplify), fast-simplification (Fast-Quadric-Mesh-Simplification) and grainkit's
default (collapses in passes and the fit), quality preset (MeshLab's greedy collapse and the
fit on every input vertex), quality with fit 0 (MeshLab's algorithm alone) and fast preset
(collapses in passes, no fit).

Inputs: the dense spherical-harmonic meshes of the NIST gravel particles (tests/data/nist-anm)
at K = 32 and 90 (20,480 and 162,000 triangles), decimated to 18, 100, 200 and 1000 faces.
Every method gets the same arrays in memory and is timed on its call alone (best of
`--repeats`); the peers run on one thread, grainkit on each of `--threads` (a worker process
per thread count, since rayon reads RAYON_NUM_THREADS once; its outputs are the same bits on
every count, which the run checks). Error: the symmetric Hausdorff distance measured by MeshLab
(50,000 samples each way) over the input's bounding-box diagonal.

Printed and written (`--table`, Markdown: a row per method, a column per input size and
target): each method's median time and mean error as ratios of MeshLab's on the same meshes,
and in brackets the worst grain's error ratio. `--svg`: the speed–error plane (log axes), one point per method and row.

Run after `cargo build --release`, the CMake build of tests/cpp (tests/run-all.sh does both)
and with the Python binding installed (bindings/python); `pip install meshoptimizer
fast-simplification open3d` adds those peers (each is SKIPPED when missing):
  python3 benches/decimate.py [--grains 16] [--repeats 2] [--threads 1,2]
      [--table decimation.md] [--svg decimation.svg]
Quick look: --grains 4 --resolutions 32 --targets 100,1000 --threads 1."""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
BIN = ROOT / "target" / "release" / "grainkit"
OPENMESH = ROOT / "tests" / "cpp" / "build" / "bench_decimate"
GRAINKIT = {
    "grainkit": {},
    "grainkit quality": {"preset": "quality"},
    "grainkit fit 0": {"preset": "quality", "fit_iterations": 0},
    "grainkit fast": {"preset": "fast"},
}


def best(f, repeats):
    t, out = 1e30, None
    for _ in range(repeats):
        start = time.perf_counter()
        out = f()
        t = min(t, time.perf_counter() - start)
    return t, out


def worker(job):
    """Times grainkit's methods on the thread count this process was started with and writes
    the outputs; one JSON line per (mesh, target, method)."""
    import grainkit
    for path in job["meshes"]:
        m = grainkit.Mesh.read(path)
        for target in job["targets"]:
            for name, options in GRAINKIT.items():
                t, (out, _) = best(lambda: m.decimate(target, **options), job["repeats"])
                dest = pathlib.Path(job["out"]) / f"{pathlib.Path(path).stem}_{target}_{name.replace(' ', '_').replace(',', '')}_{job['threads']}.ply"
                out.write(dest)
                print(json.dumps({"mesh": path, "target": target, "method": name, "seconds": t,
                                  "out": str(dest)}), flush=True)


def optional(name):
    try:
        return __import__(name)
    except ImportError:
        print(f"SKIPPED: {name} (pip install {name.replace('_', '-')})")
        return None


def peers(np):
    """The in-process peers: name → function (vertices, faces, target) → (vertices, faces)."""
    import pymeshlab
    out = {}

    def meshlab(v, f, target):
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(v, f))
        ms.meshing_decimation_quadric_edge_collapse(targetfacenum=target)
        m = ms.current_mesh()
        return m.vertex_matrix(), m.face_matrix()
    out["MeshLab"] = meshlab
    o3d = optional("open3d")
    if o3d is not None:
        def open3d(v, f, target):
            m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(v), o3d.utility.Vector3iVector(f))
            d = m.simplify_quadric_decimation(target_number_of_triangles=target)
            return np.asarray(d.vertices), np.asarray(d.triangles)
        out["open3d"] = open3d
    meshopt = optional("meshoptimizer")
    if meshopt is not None:
        def meshoptimizer(v, f, target):
            idx = f.astype(np.uint32).ravel()
            dest = np.zeros_like(idx)
            n = meshopt.simplify(dest, idx, v.astype(np.float32), target_index_count=3 * target, target_error=1.0)
            tri = dest[:n].reshape(-1, 3)
            used, inverse = np.unique(tri, return_inverse=True)
            return v[used], inverse.reshape(-1, 3)
        out["meshoptimizer"] = meshoptimizer
    fast = optional("fast_simplification")
    if fast is not None:
        def fast_simplification(v, f, target):
            return fast.simplify(v.astype(np.float32), f.astype(np.int64), target_count=target)
        out["fast-simplification"] = fast_simplification
    return out


def hausdorff(pymeshlab, np, v, f, dv, df):
    """Symmetric Hausdorff distance by MeshLab, 50,000 samples each way, over the diagonal."""
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(v, f))
    ms.add_mesh(pymeshlab.Mesh(np.asarray(dv, float), np.asarray(df, np.int32)))
    a = ms.get_hausdorff_distance(sampledmesh=0, targetmesh=1, samplenum=50000)
    b = ms.get_hausdorff_distance(sampledmesh=1, targetmesh=0, samplenum=50000)
    return max(a["max"], b["max"]) / a["diag_mesh_0"]


def svg(path, rows, names):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(10, 5.5))
    markers = "os^vD<>ph*Xd"
    colours = plt.get_cmap("tab20").colors
    for i, name in enumerate(names):
        pts = [(r["time"][name], r["error"][name]) for r in rows if name in r["time"]]
        if pts:
            ax.scatter(*zip(*pts), marker=markers[i % len(markers)], color=colours[i % len(colours)],
                       label=name, alpha=0.85)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.axvline(1, color="grey", lw=0.5)
    ax.axhline(1, color="grey", lw=0.5)
    ax.set_xlabel("time / MeshLab's (median over the grains)")
    ax.set_ylabel("mean error / MeshLab's (symmetric Hausdorff)")
    ax.set_title("Decimation: every input size and target, lower left is better")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    fig.savefig(path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--grains", type=int, default=16)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--resolutions", default="32,90")
    ap.add_argument("--targets", default="18,100,200,1000")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--table", type=pathlib.Path)
    ap.add_argument("--svg", type=pathlib.Path)
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        return worker(json.loads(a.worker))
    os.environ["OMP_NUM_THREADS"] = "1"
    import numpy as np
    import pymeshlab
    import grainkit
    methods = peers(np)
    threads = [int(t) for t in a.threads.split(",")]
    targets = [int(t) for t in a.targets.split(",")]
    anm = sorted((ROOT / "tests" / "data" / "nist-anm").glob("IN-coarse-anm-*.dat"))[: a.grains]
    names = list(methods)
    if OPENMESH.exists():
        names.append("OpenMesh")
    else:
        print(f"SKIPPED: OpenMesh ({OPENMESH} missing: run the CMake build of tests/cpp)")
    names += [f"{g} ({t} thr.)" for g in GRAINKIT for t in threads]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for k in map(int, a.resolutions.split(",")):
            paths = []
            for p in anm:
                out = tmp / f"{p.stem[len('IN-coarse-anm-'):]}_{k}.ply"
                subprocess.run([str(BIN), "sh", "mesh", str(p), "--resolution", str(k), "--out", str(out)],
                               check=True, capture_output=True)
                paths.append(str(out))
            # Every method's outputs: (mesh, target) → name → (seconds, vertices, faces).
            results = {(p, t): {} for p in paths for t in targets}
            arrays = {}
            for p in paths:
                m = grainkit.Mesh.read(p)
                v, f = arrays[p] = m.vertices, m.faces.astype(np.int32)
                for t in targets:
                    for name, fn in methods.items():
                        s, (dv, df) = best(lambda: fn(v, f, t), a.repeats)
                        results[p, t][name] = (s, dv, df)
            if OPENMESH.exists():
                out = subprocess.run([str(OPENMESH), str(tmp), str(a.repeats), ",".join(map(str, targets)), *paths],
                                     check=True, capture_output=True, text=True).stdout
                for line in out.splitlines():
                    r = json.loads(line)
                    o = grainkit.Mesh.read(r["out"])
                    results[r["mesh"], r["target"]]["OpenMesh"] = (r["seconds"], o.vertices, o.faces)
            for th in threads:
                job = {"meshes": paths, "targets": targets, "repeats": a.repeats, "out": str(tmp), "threads": th}
                env = dict(os.environ, RAYON_NUM_THREADS=str(th))
                out = subprocess.run([sys.executable, __file__, "--worker", json.dumps(job)], env=env,
                                     check=True, capture_output=True, text=True).stdout
                for line in out.splitlines():
                    r = json.loads(line)
                    o = grainkit.Mesh.read(r["out"])
                    results[r["mesh"], r["target"]][f"{r['method']} ({th} thr.)"] = (r["seconds"], o.vertices, o.faces)
            for t in targets:
                ratio_t = {n: [] for n in names}
                ratio_e = {n: [] for n in names}
                reached = {n: [] for n in names}
                ml_t, ml_e = [], []
                for p in paths:
                    v, f = arrays[p]
                    r = results[p, t]
                    errors = {}
                    for n in names:
                        if n not in r:
                            continue
                        # grainkit gives the same bits on every thread count: measure once.
                        g = next((g for g in GRAINKIT if n.startswith(g + " (")), None)
                        first = f"{g} ({threads[0]} thr.)" if g else None
                        if g and n != first:
                            assert np.array_equal(r[n][1], r[first][1]) and np.array_equal(r[n][2], r[first][2]), n
                            errors[n] = errors[first]
                        else:
                            errors[n] = hausdorff(pymeshlab, np, v, f, r[n][1], r[n][2])
                    t0, e0 = r["MeshLab"][0], errors["MeshLab"]
                    ml_t.append(t0)
                    ml_e.append(e0)
                    for n in errors:
                        ratio_t[n].append(r[n][0] / t0)
                        ratio_e[n].append(errors[n] / e0)
                        reached[n].append(len(r[n][2]))
                row = {"faces_in": len(f), "target": t, "meshlab_s": [min(ml_t), max(ml_t)],
                       "meshlab_error": statistics.mean(ml_e),
                       "time": {n: statistics.median(x) for n, x in ratio_t.items() if x},
                       "error": {n: statistics.mean(x) for n, x in ratio_e.items() if x},
                       "max_error": {n: max(x) for n, x in ratio_e.items() if x},
                       "faces": {n: [min(x), max(x)] for n, x in reached.items() if x}}
                rows.append(row)
                print(f"\n{row['faces_in']} faces -> {t}: MeshLab {min(ml_t) * 1e3:.0f}-{max(ml_t) * 1e3:.0f} ms, "
                      f"error {row['meshlab_error']:.2e} of the diagonal (mean over {len(paths)} grains)")
                print(f"  {'method':<30} {'time / MeshLab':>15} {'error / MeshLab':>16} {'max':>6} {'faces':>12}")
                for n in row["time"]:
                    lo, hi = row["faces"][n]
                    print(f"  {n:<30} {row['time'][n]:>15.3f} {row['error'][n]:>16.2f} {row['max_error'][n]:>6.2f} "
                          f"{lo:>5}-{hi:<6}", flush=True)
    present = [n for n in names if any(n in r["time"] for r in rows)]
    if a.table:
        # One row per method, one column per input size and target.
        head = [f"{r['faces_in']:,} → {r['target']}" for r in rows]
        lines = ["| method | " + " | ".join(head) + " |", "|---" * (len(rows) + 1) + "|",
                 "| MeshLab (time, error) | " + " | ".join(
                     f"{r['meshlab_s'][0] * 1e3:.0f}–{r['meshlab_s'][1] * 1e3:.0f} ms, {r['meshlab_error']:.2e}"
                     for r in rows) + " |"]
        for n in present:
            if n != "MeshLab":
                lines.append(f"| {n} | " + " | ".join(
                    f"{r['time'][n]:.3f}×, {r['error'][n]:.2f} ({r['max_error'][n]:.2f})" if n in r["time"] else "–"
                    for r in rows) + " |")
        a.table.write_text("\n".join(lines) + "\n")
    if a.svg:
        svg(a.svg, rows, [n for n in present if n != "MeshLab"])


if __name__ == "__main__":
    main()

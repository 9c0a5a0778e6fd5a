"""Decimation benchmark, side by side in one run: grainkit (in process, C ABI: default with
its fit, and fit 0 = MeshLab's algorithm alone), OpenMesh's DecimaterT + ModQuadricT (both
timed by tests/cpp/build/bench_decimate) and MeshLab (pymeshlab, in-process filter time), on
a 20,480-face and a 162,000-face dense SH mesh of NIST particle 00137 decimated to 100 and
1000 faces, best of three. Errors: symmetric Hausdorff / diagonal, grainkit's sampler on all.
Run after ./tests/run-all.sh (or cargo build --release and the CMake build):
  python3 benches/decimate.py"""
import json
import pathlib
import subprocess
import tempfile
import time

import pymeshlab

ROOT = pathlib.Path(__file__).resolve().parents[1]
BIN = ROOT / "target" / "release" / "grainkit"
BENCH = ROOT / "tests" / "cpp" / "build" / "bench_decimate"
TARGETS = [100, 1000]


def run(*args):
    return subprocess.run([str(a) for a in args], check=True, capture_output=True, text=True).stdout


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    anm = ROOT / "tests" / "data" / "nist-anm" / "IN-coarse-anm-00137.dat"
    meshes = []
    for k in [32, 90]:
        p = tmp / f"nist00137_{20 * k * k}.ply"
        run(BIN, "sh", "mesh", anm, "--resolution", k, "--out", p)
        meshes.append(p)
    rows = [json.loads(l) for l in run(BENCH, ",".join(map(str, TARGETS)), *meshes).splitlines()]
    print(f"{'faces':>7} {'target':>6} | {'MeshLab s':>9} {'err %':>6} | {'grainkit s':>10} {'err %':>6} "
          f"{'speed':>6} | {'gk nofit s':>10} {'err %':>6} {'speed':>6} | {'OpenMesh s':>10} {'err %':>6}")
    for r in rows:
        best, err = 1e30, 0.0
        for _ in range(3):
            ms = pymeshlab.MeshSet()
            ms.load_new_mesh(r["mesh"])
            t0 = time.perf_counter()
            ms.meshing_decimation_quadric_edge_collapse(targetfacenum=r["target"], preservetopology=True)
            best = min(best, time.perf_counter() - t0)
        out = tmp / "meshlab.ply"
        ms.save_current_mesh(str(out))
        h = json.loads(run(BIN, "hausdorff", out, r["mesh"], "--face-samples", 20000, "--seed", 1, "--json"))
        err = h["symmetric_relative"]
        print(f"{r['faces_in']:7d} {r['target']:6d} | {best:9.4f} {100 * err:6.3f} | {r['grainkit_s']:10.4f} "
              f"{100 * r['grainkit_err']:6.3f} {best / r['grainkit_s']:5.2f}x | {r['grainkit_nofit_s']:10.4f} "
              f"{100 * r['grainkit_nofit_err']:6.3f} {best / r['grainkit_nofit_s']:5.2f}x | "
              f"{r['openmesh_s']:10.4f} {100 * r['openmesh_err']:6.3f}")

"""grainkit's quadric edge collapse (the default and the fast preset) against MeshLab's
(pymeshlab, live) on all 16 NIST particles (dense SH meshes, 20,480 faces) and synthetic
grains at 18, 98, 200 and 1000 faces, both measured by `grainkit hausdorff` with the same sampling; and the simplification comparison's
simplification study with MeshLab in it.

Run by tests/run-all.sh after `cargo build --release`; GRAINKIT_BIN overrides the binary.
"""
import json
import os
import pathlib
import statistics
import subprocess

import pymeshlab
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("GRAINKIT_BIN", str(ROOT / "target" / "release" / "grainkit"))
DATA = ROOT / "tests" / "data"
FACES = [18, 98, 200, 1000]


def grainkit(*args):
    out = subprocess.run([BIN, *map(str, args)], check=True, capture_output=True, text=True)
    return out.stdout


def error(simplified, dense):
    h = json.loads(grainkit("hausdorff", simplified, dense, "--face-samples", 20000, "--json"))
    return h["symmetric_relative"]


@pytest.fixture(scope="module")
def grains(tmp_path_factory):
    d = tmp_path_factory.mktemp("grains")
    out = []
    nist = sorted((DATA / "nist-anm").glob("IN-coarse-anm-*.dat"))
    assert len(nist) == 16
    for anm in nist:
        p = d / (anm.stem + ".ply")
        grainkit("sh", "mesh", anm, "--resolution", 32, "--out", p)
        out.append(p)
    grainkit("synth", "--grains", 4, "--points", 100, "--resolution", 32, "--seed", 5,
             "--out", d / "synth")
    out += sorted((d / "synth").glob("*.ply"))
    return out


@pytest.fixture(scope="module")
def meshlab(grains, tmp_path_factory):
    """MeshLab's decimation of every grain to every face count (topology preserved) and its
    error."""
    d = tmp_path_factory.mktemp("meshlab")
    out = {}
    for dense in grains:
        for f in FACES:
            ms = pymeshlab.MeshSet()
            ms.load_new_mesh(str(dense))
            ms.meshing_decimation_quadric_edge_collapse(targetfacenum=f, preservetopology=True)
            ml = d / f"{dense.stem}_{f}_meshlab.ply"
            ms.save_current_mesh(str(ml))
            out[dense, f] = error(ml, dense)
    return out


def ratios_to_meshlab(grains, meshlab, tmp_path, *options):
    """grainkit's error over MeshLab's per face count, every grain, after checking the
    output is exact, closed, oriented and of genus 0."""
    ratios = {f: [] for f in FACES}
    for dense in grains:
        for f in FACES:
            gk = tmp_path / f"{dense.stem}_{f}.ply"
            r = json.loads(grainkit("decimate", dense, "--faces", f, *options,
                                    "--out", gk, "--json"))
            assert r["faces"] == f and r["reached"]
            info = json.loads(grainkit("info", gk, "--json"))
            assert info["faces"] == f
            assert info["closed"] and info["manifold"] and info["oriented"] and info["genus"] == 0
            e_gk, e_ml = error(gk, dense), meshlab[dense, f]
            ratios[f].append(e_gk / e_ml)
            print(f"{dense.stem} {f:5d}: grainkit {e_gk:.5f} MeshLab {e_ml:.5f} ratio {e_gk / e_ml:.3f}")
    return ratios


def test_decimation_is_exact_closed_and_no_worse_than_meshlab(grains, meshlab, tmp_path):
    ratios = ratios_to_meshlab(grains, meshlab, tmp_path, "--preserve-topology")
    every = [x for f in FACES for x in ratios[f]]
    for f in FACES:
        nist = ratios[f][:16]
        print(f"{f:5d} faces: mean ratio {statistics.mean(ratios[f]):.3f} max {max(ratios[f]):.3f}; "
              f"NIST {statistics.mean(nist):.3f} max {max(nist):.3f}")
        # The bound on the 16 NIST particles: at most 0.75 of MeshLab's error on
        # average at each face count, and never above it.
        assert statistics.mean(nist) <= 0.75
        assert max(nist) <= 1.0
    assert statistics.mean(every) <= 1.0
    # The synthetic crushed grains (flat faces, sharp corners): never worse than MeshLab
    # either (at most 0.90 of its error since the collapses are placed as vcglib places them;
    # a regularised placement cut one corner MeshLab keeps, 2.3x its error).
    assert max(x for f in FACES for x in ratios[f][16:]) <= 1.0


def test_the_fast_preset_is_exact_closed_and_as_accurate_as_meshlab(grains, meshlab, tmp_path):
    ratios = ratios_to_meshlab(grains, meshlab, tmp_path, "--preset", "fast")
    for f in FACES:
        nist = ratios[f][:16]
        print(f"fast {f:5d} faces: mean ratio {statistics.mean(ratios[f]):.3f} "
              f"max {max(ratios[f]):.3f}; NIST {statistics.mean(nist):.3f} max {max(nist):.3f}")
    every = [x for f in FACES for x in ratios[f]]
    print(f"fast: mean over every grain and face count {statistics.mean(every):.3f}")
    # Measured (20k-face meshes): means 0.82-1.09 of MeshLab's error per face count, 0.95
    # over all, worst grain 1.55. The passes hold MeshLab's error on average; the default's
    # fit is what goes below it.
    assert statistics.mean(every) <= 1.0
    assert all(statistics.mean(ratios[f]) <= 1.15 for f in FACES)
    assert max(every) <= 1.7


def test_seed_001_study_with_meshlab():
    s = json.loads(grainkit("study", "simplification", "--meshlab", "--json"))
    assert s["grains"] == 16 and s["meshlab"].startswith("pymeshlab")
    methods = {row["method"] for row in s["summary"]}
    assert {"meshlab-qec", "grainkit-qec", "sh-method2-grid", "sh-method3-equal-arc"} <= methods
    by = {(r["method"], r["faces"]): r for r in s["summary"]}
    for f in [18, 98, 200]:
        # The simplification comparison's conclusion: quadric edge collapse beats the SH parametric methods.
        qec = min(by[("meshlab-qec", f)]["descriptor_error"], by[("grainkit-qec", f)]["descriptor_error"])
        sh = min(by[("sh-method2-grid", f)]["descriptor_error"],
                 by[("sh-method3-equal-arc", f)]["descriptor_error"])
        assert qec < sh
        assert by[("grainkit-qec", f)]["mean_hausdorff"] < by[("meshlab-qec", f)]["mean_hausdorff"]
    assert all(b["method"].startswith("grainkit-qec") for b in s["best"])

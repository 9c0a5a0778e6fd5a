"""Files written by grainkit open in MeshLab (pymeshlab) and trimesh with the same geometry.

Run by tests/run-all.sh after `cargo build --release`; GRAINKIT_BIN overrides the binary.
"""
import json
import os
import pathlib
import subprocess

import pymeshlab
import pytest
import trimesh

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("GRAINKIT_BIN", str(ROOT / "target" / "release" / "grainkit"))
DATA = ROOT / "tests" / "data"


def grainkit(*args):
    out = subprocess.run([BIN, *map(str, args)], check=True, capture_output=True, text=True)
    return out.stdout


def info(path):
    return json.loads(grainkit("info", path, "--json"))


@pytest.mark.parametrize("ext,ascii", [("ply", False), ("ply", True), ("stl", False), ("stl", True),
                                       ("obj", False), ("off", False)])
def test_written_files_open_in_meshlab_and_trimesh(tmp_path, ext, ascii):
    out = tmp_path / f"capsule.{ext}"
    grainkit("convert", DATA / "trimesh_capsule.stl", out, *(["--ascii"] if ascii else []))
    gk = info(out)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(out))
    m = ms.current_mesh()
    if ext != "stl":  # MeshLab does not merge STL corners on load
        assert m.vertex_number() == gk["vertices"]
    assert m.face_number() == gk["faces"]
    g = ms.get_geometric_measures()
    assert g["mesh_volume"] == pytest.approx(gk["volume"], rel=1e-6)
    assert g["surface_area"] == pytest.approx(gk["area"], rel=1e-6)  # MeshLab sums in float
    t = trimesh.load(str(out), force="mesh")
    assert t.is_watertight
    assert t.volume == pytest.approx(gk["volume"], rel=1e-12)
    assert t.area == pytest.approx(gk["area"], rel=1e-12)
    assert t.center_mass == pytest.approx(gk["centroid"], abs=1e-12)


def test_hull_and_repair_outputs_are_valid_for_trimesh(tmp_path):
    grainkit("demo", "--out", tmp_path)
    for name in ["ellipsoid.ply", "lattice_hull.off", "ellipsoid.stl"]:
        t = trimesh.load(str(tmp_path / name), force="mesh")
        assert t.is_watertight and t.is_winding_consistent and t.volume > 0
    hull = trimesh.load(str(tmp_path / "lattice_hull.off"), force="mesh")
    assert len(hull.vertices) == 8 and hull.volume == pytest.approx(1000.0, rel=1e-15)
    # trimesh's own hull of the same points agrees with grainkit's.
    cap = trimesh.load(str(DATA / "trimesh_capsule.stl"), force="mesh")
    out = tmp_path / "cap_hull.ply"
    grainkit("hull", DATA / "trimesh_capsule.stl", "--out", out)
    ours = trimesh.load(str(out), force="mesh")
    assert ours.volume == pytest.approx(cap.convex_hull.volume, rel=1e-12)
    assert len(ours.vertices) == len(cap.convex_hull.vertices)

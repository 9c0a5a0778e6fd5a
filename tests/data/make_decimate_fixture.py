"""Writes tests/data/decimate_meshlab/<particle>_<faces>.obj: MeshLab's quadric edge collapse
(pymeshlab meshing_decimation_quadric_edge_collapse, MeshLab's defaults with
preservetopology=True) of the dense SH meshes of four NIST particles (grainkit's
`sh mesh --resolution 32`, 20,480 faces, the same meshes tests/decimate.rs builds) at 18, 98,
200 and 1000 faces. tests/decimate.rs measures them and grainkit's with the same Hausdorff
sampler.
Run from the repository root after `cargo build --release`:
  python3 tests/data/make_decimate_fixture.py (needs pymeshlab)."""
import os
import subprocess
import tempfile

import pymeshlab

here = os.path.dirname(os.path.abspath(__file__))
grainkit = os.path.join(here, "..", "..", "target", "release", "grainkit")
out_dir = os.path.join(here, "decimate_meshlab")
os.makedirs(out_dir, exist_ok=True)
PARTICLES = ["00005", "00049", "00094", "00137"]
FACES = [18, 98, 200, 1000]
with tempfile.TemporaryDirectory() as tmp:
    for p in PARTICLES:
        dense = os.path.join(tmp, p + ".ply")
        anm = os.path.join(here, "nist-anm", f"IN-coarse-anm-{p}.dat")
        subprocess.run([grainkit, "sh", "mesh", anm, "--resolution", "32", "--out", dense],
                       check=True, capture_output=True)
        for f in FACES:
            ms = pymeshlab.MeshSet()
            ms.load_new_mesh(dense)
            ms.meshing_decimation_quadric_edge_collapse(targetfacenum=f, preservetopology=True)
            assert ms.current_mesh().face_number() == f
            ms.save_current_mesh(os.path.join(out_dir, f"{p}_{f}.obj"), save_vertex_normal=False)

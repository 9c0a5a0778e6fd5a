"""The MeshLab bridge: pymeshlab and grainkit on the same inputs, and .mlx scripts that
MeshLab runs to the same result as its filter called directly."""
import pathlib

import numpy as np
import pymeshlab
import pytest

import grainkit as gk
from grainkit import meshlab

DATA = pathlib.Path(__file__).resolve().parents[3] / "tests" / "data"


@pytest.fixture(scope="module")
def fine():
    return gk.Mesh.read(DATA / "loop_input.obj").subdivide_loop(2)


def test_loop_subdivision_is_meshlabs_vertex_for_vertex():
    m = gk.Mesh.read(DATA / "loop_input.obj")
    for threshold in [0.0, 0.5]:
        r = meshlab.compare_subdivision(m, iterations=2, threshold=threshold)
        assert r["meshlab"]["faces"] == r["grainkit"]["faces"] > len(m)
        assert r["max_vertex_distance"] is not None and r["max_vertex_distance"] < 1e-9
        assert r["grainkit"]["descriptors"]["volume"] == pytest.approx(
            r["meshlab"]["descriptors"]["volume"], rel=1e-9)


@pytest.mark.parametrize("faces", [100, 400])
def test_decimation_side_by_side(fine, faces):
    r = meshlab.compare_decimation(fine, faces, preserve_topology=True)
    assert r["meshlab"]["faces"] == r["grainkit"]["faces"] == faces
    assert r["grainkit"]["mesh"].report()["closed"]
    # grainkit's default fit lands closer to the input than MeshLab (docs/meshing.md: 0.58–0.97×).
    assert 0 < r["ratio"] < 1.0, r["ratio"]
    v_in = fine.mass_properties()["volume"]
    for side in ("meshlab", "grainkit"):
        assert r[side]["descriptors"]["volume"] == pytest.approx(v_in, rel=0.05)
        assert 0 < r[side]["hausdorff_relative"] < 0.05
    # MeshLab's algorithm alone (fit 0) is about as close as MeshLab.
    alone = meshlab.compare_decimation(fine, faces, fit_iterations=0, preserve_topology=True)
    assert 0.5 < alone["ratio"] < 1.6, alone["ratio"]


def test_decimation_script_reproduces_the_filter_in_meshlab(tmp_path, fine):
    path = meshlab.decimation_script(tmp_path / "decimate.mlx", 150, preserve_topology=True,
                                     quality_threshold=0.4)
    text = path.read_text()
    assert meshlab.DECIMATION_FILTER in text and 'name="TargetFaceNum"' in text
    direct = meshlab._meshset(fine)
    direct.meshing_decimation_quadric_edge_collapse(targetfacenum=150, preservetopology=True, qualitythr=0.4)
    scripted = meshlab._meshset(fine)
    scripted.load_filter_script(str(path))
    scripted.apply_filter_script()
    a, b = direct.current_mesh(), scripted.current_mesh()
    assert b.face_number() == 150
    assert np.array_equal(a.vertex_matrix(), b.vertex_matrix())
    assert np.array_equal(a.face_matrix(), b.face_matrix())
    # And grainkit's MeshLab-alone decimation with the same options reaches the same count.
    ours, _ = fine.decimate(150, preset="quality", fit_iterations=0, preserve_topology=True,
                            quality_threshold=0.4)
    assert len(ours) == 150


def test_subdivision_script_reproduces_grainkit_in_meshlab(tmp_path):
    m = gk.Mesh.read(DATA / "loop_input.obj")
    path = meshlab.subdivision_script(tmp_path / "loop.mlx", iterations=2, threshold=0.5, mesh=m)
    ms = meshlab._meshset(m)
    ms.load_filter_script(str(path))
    ms.apply_filter_script()
    ours = m.subdivide_loop(2, 0.5)
    assert ms.current_mesh().face_number() == len(ours)
    assert meshlab._vertex_distance(ms.current_mesh().vertex_matrix(), ours.vertices) < 1e-9


def test_unknown_options_are_refused(tmp_path):
    with pytest.raises(ValueError):
        meshlab.decimation_script(tmp_path / "x.mlx", 100, preserve_everything=True)
    assert not (tmp_path / "x.mlx").exists()

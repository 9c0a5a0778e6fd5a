"""`grainkit dem compress`'s ParaView files read back by VTK's own XML reader (the `vtk`
package, what ParaView is built on): the .pvd collection lists every snapshot's three parts
in time order, and the last snapshot's contact network, grains and walls match the run's
own contact list (contacts.csv) and result.json.

Run by tests/run-all.sh after `cargo build --release`; GRAINKIT_BIN overrides the binary."""
import csv
import json
import os
import pathlib
import subprocess
import xml.etree.ElementTree as ET

import pytest

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("GRAINKIT_BIN", str(ROOT / "target" / "release" / "grainkit"))


def grainkit(*args):
    return subprocess.run([BIN, *map(str, args)], check=True, capture_output=True, text=True).stdout


def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetErrorCode() == 0, path
    return r.GetOutput()


def cells(poly, name):
    return vtk_to_numpy(poly.GetCellData().GetArray(name))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("paraview")
    grainkit("synth", "--grains", 8, "--points", 2000, "--resolution", 8, "--out", d / "pop")
    r = json.loads(grainkit("dem", "compress", d / "pop", "--count", 40, "--faces", 40,
                            "--friction", 0.3, "--force", 20, "--section", 0.085,
                            "--max-time", 0.5, "--compression-time", 0.6, "--vtk-every", 1000,
                            "--out", d / "run", "--json"))
    return d / "run", r


def test_the_collection_lists_every_snapshot_in_time_order(run):
    out, r = run
    sets = ET.parse(out / "grains.pvd").getroot().find("Collection").findall("DataSet")
    times = sorted({float(s.get("timestep")) for s in sets})
    # Steps 0, 1000, 2000 and the last (2501).
    assert len(times) == 4 and times[0] == 0.0 and times[-1] == pytest.approx(r["time"])
    assert len(sets) == 3 * len(times)
    for s in sets:
        poly = read(out / s.get("file"))
        assert poly.GetNumberOfCells() > 0 or s.get("name") == "contacts"


def test_the_contact_network_is_the_runs_contact_list(run):
    out, r = run
    last = max(out.glob("contacts_*.vtp"))
    net = read(last)
    rows = list(csv.DictReader(open(out / "contacts.csv")))
    assert net.GetNumberOfLines() == len(rows) > 0
    for name, kind in [("normal_force", float), ("tangential_force", float), ("class", int),
                       ("loaded", int), ("wall", int)]:
        got = cells(net, name)
        want = [kind(row[name]) for row in rows]
        assert got.tolist() == pytest.approx(want, rel=1e-12, abs=0), name
    loaded = cells(net, "loaded")
    assert (loaded == 1).sum() > 10 and (cells(net, "wall") == 0).sum() > 10
    # The force chains carry force: every loaded line has a positive normal force.
    assert (cells(net, "normal_force")[loaded == 1] > 0).all()
    # A wall contact's line ends on the wall's plane (its points within the alert distance).
    ends = vtk_to_numpy(net.GetPoints().GetData())
    heights = sorted(set(vtk_to_numpy(read(max(out.glob("walls_*.vtp"))).GetPoints().GetData())[:, 2]))
    for i, row in enumerate(rows):
        if row["wall"] == "1":
            z = ends[2 * i + 1][2]
            assert min(abs(z - h) for h in heights) < 1e-3, (z, heights)
    grains = read(max(out.glob("grains_*.vtp")))
    owner = cells(grains, "grain")
    # Coordination and rattlers per grain follow from the loaded contacts.
    z = [0] * 40
    for row in rows:
        if row["loaded"] == "1":
            z[int(row["b"])] += 1
            if row["wall"] == "0":
                z[int(row["a"])] += 1
    coord, rattler = cells(grains, "coordination"), cells(grains, "rattler")
    for g in range(40):
        faces = owner == g
        assert faces.sum() >= 4
        assert set(coord[faces].tolist()) == {z[g]}
        assert set(rattler[faces].tolist()) == {int(z[g] == 0)}
    assert sum(v == 0 for v in z) / 40 == pytest.approx(r["rattler_fraction"])


def test_the_walls_are_the_cell_section_at_their_heights(run):
    out, r = run
    walls = read(max(out.glob("walls_*.vtp")))
    assert walls.GetNumberOfCells() == 2
    pts = vtk_to_numpy(walls.GetPoints().GetData())
    assert pts[:, 0].max() == pytest.approx(0.085) and pts[:, 1].max() == pytest.approx(0.085)
    bottom, top = pts[:4, 2], pts[4:, 2]
    assert (bottom == 0).all() and (top == top[0]).all() and top[0] > 0.01
    # The top wall's height against the solid fraction: V / (S H) = rho.
    grains = read(max(out.glob("grains_*.vtp")))
    mass = vtk.vtkMassProperties()
    volume = 0.0
    owner = cells(grains, "grain")
    for g in range(40):
        t = vtk.vtkThreshold()
        t.SetInputData(grains)
        t.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_CELLS, "grain")
        t.SetLowerThreshold(g)
        t.SetUpperThreshold(g)
        surf = vtk.vtkDataSetSurfaceFilter()
        surf.SetInputConnection(t.GetOutputPort())
        mass.SetInputConnection(surf.GetOutputPort())
        mass.Update()
        volume += mass.GetVolume()
    assert (owner >= 0).all()
    assert volume / (0.085 ** 2 * top[0]) == pytest.approx(r["solid_fraction"], rel=1e-3)

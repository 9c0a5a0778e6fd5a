"""The Python binding against independent truths: analytic volumes, numpy's SVD, scipy's
Delaunay, hull and KS test; errors from gk_last_error. Run: pytest bindings/python/tests
(after `pip install ./bindings/python`)."""
import math
import pathlib

import numpy as np
import pytest
import scipy.spatial
import scipy.stats

import grainkit as gk

DATA = pathlib.Path(__file__).resolve().parents[3] / "tests" / "data"


def cube(side=2.0):
    v = np.array([[x, y, z] for x in (0, side) for y in (0, side) for z in (0, side)], float)
    return gk.convex_hull(v)


def sphere_points(n, r=1.0, seed=0):
    p = np.random.default_rng(seed).normal(size=(n, 3))
    return r * p / np.linalg.norm(p, axis=1)[:, None]


def ellipsoid_radii(d, a, b, c):
    return 1.0 / np.sqrt((d[:, 0] / a) ** 2 + (d[:, 1] / b) ** 2 + (d[:, 2] / c) ** 2)


def ellipsoid_model(directions, grains, seed, spread):
    """A POD model of `grains` ellipsoids, semi-axes (15, 10, 6) mm each scaled by 1 ± spread."""
    dirs, w = gk.sphere_directions(directions)
    rng = np.random.default_rng(seed)
    radii = np.array([ellipsoid_radii(dirs, *(np.array([15, 10, 6]) * rng.uniform(1 - spread, 1 + spread, 3)))
                      for _ in range(grains)])
    return gk.PodModel.fit(radii, dirs, w), radii


def test_version_and_constants():
    assert gk.version().count(".") == 2
    assert gk.CONSTANTS["GK_ABI_VERSION"] >= 1


def test_mesh_arrays_round_trip_files_and_mass_properties(tmp_path):
    m = cube(2.0)
    assert m.vertices.shape == (8, 3) and m.faces.shape == (12, 3) and m.faces.dtype == np.uint32
    mp = m.mass_properties()
    assert mp["volume"] == pytest.approx(8.0, rel=1e-14) and mp["area"] == pytest.approx(24.0, rel=1e-14)
    assert mp["centroid"] == pytest.approx([1, 1, 1], abs=1e-14)
    # Inertia of a solid cube about its centre: m s² / 6 on the diagonal (unit density).
    assert np.diag(mp["inertia"]) == pytest.approx([8 * 4 / 6] * 3, rel=1e-12)
    for ext in ["ply", "obj", "off", "stl"]:
        p = tmp_path / f"cube.{ext}"
        m.write(p, ascii=ext == "stl")
        back = gk.Mesh.read(p)
        back.repair()  # STL corners are not shared
        assert back.mass_properties()["volume"] == pytest.approx(8.0, rel=1e-12)
    r = m.report()
    assert r["closed"] and r["manifold"] and r["oriented"] and r["genus"] == 0


def test_hull_matches_scipy_and_errors_carry_the_library_message(tmp_path):
    p = np.random.default_rng(3).uniform(-1, 1, size=(2000, 3))
    h = gk.convex_hull(p)
    assert h.mass_properties()["volume"] == pytest.approx(scipy.spatial.ConvexHull(p).volume, rel=1e-12)
    with pytest.raises(gk.Error) as e:
        gk.convex_hull(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float))
    assert e.value.status == "GK_ERR_DEGENERATE" and "coplanar" in str(e.value).lower()
    with pytest.raises(gk.Error) as e:
        gk.Mesh.from_arrays([[0, 0, 0], [1, 0, math.nan], [0, 1, 0]], [[0, 1, 2]])
    assert e.value.status == "GK_ERR_INVALID_ARGUMENT"
    with pytest.raises(gk.Error) as e:
        gk.Mesh.read(tmp_path / "missing.ply")
    assert e.value.status == "GK_ERR_IO" and "missing.ply" in str(e.value)
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(gk.Error) as e:
        gk.Mesh.read(bad)
    assert e.value.status == "GK_ERR_PARSE"


def test_descriptors_of_a_sphere_and_an_ellipsoid():
    s = gk.convex_hull(10.0 * gk.sphere_directions(4000)[0])
    d = s.descriptors()
    assert d["volume"] == pytest.approx(4 / 3 * math.pi * 1000, rel=2e-3)
    assert d["sphericity"] == pytest.approx(1.0, abs=2e-3) and d["convexity"] == pytest.approx(1.0, abs=1e-9)
    dirs, _ = gk.sphere_directions(2000)
    e = gk.convex_hull(dirs * ellipsoid_radii(dirs, 15, 10, 5)[:, None])
    d = e.descriptors()
    assert d["dims_caliper"] == pytest.approx([30, 20, 10], rel=5e-3)
    assert d["flatness"] == pytest.approx(0.5, rel=1e-2) and d["elongation"] == pytest.approx(2 / 3, rel=1e-2)
    assert e.descriptors(skip_faces=True)["large_faces"] is None


def test_local_features_find_the_six_faces_of_a_cube():
    g = np.linspace(-1, 1, 12)
    pts = {tuple(np.round(p, 12)) for a in g for b in g for s in (-1, 1)
           for p in ([s, a, b], [a, s, b], [a, b, s])}
    f = gk.local_features(np.array(sorted(pts)))
    assert f["large_faces"] == 6
    assert f["normals"].shape == (len(pts), 3) and np.allclose(np.linalg.norm(f["normals"], axis=1), 1)


def test_ks_2samp_matches_scipy():
    rng = np.random.default_rng(5)
    a, b = rng.normal(size=300), rng.normal(0.2, 1.1, size=250)
    d, p = gk.ks_2samp(a, b)
    ref = scipy.stats.ks_2samp(a, b)
    assert d == pytest.approx(ref.statistic, abs=1e-15) and p == pytest.approx(ref.pvalue, rel=1e-9)


def test_delaunay_has_scipys_tetrahedra_and_alpha_shapes_are_closed():
    p = np.random.default_rng(2).uniform(size=(300, 3))
    ours = {tuple(sorted(t)) for t in gk.delaunay(p).tolist()}
    theirs = {tuple(sorted(t)) for t in scipy.spatial.Delaunay(p).simplices.tolist()}
    assert ours == theirs
    m, alpha = gk.alpha_shape(sphere_points(3000, 5.0), grain=True)
    r = m.report()
    assert r["closed"] and r["genus"] == 0 and alpha > 0
    assert m.mass_properties()["volume"] == pytest.approx(4 / 3 * math.pi * 125, rel=0.02)


def test_scan_reconstruction_recovers_an_ellipsoid():
    rng = np.random.default_rng(9)
    u = sphere_points(20000, 1.0, seed=4)
    scan = u * ellipsoid_radii(u, 15, 10, 7)[:, None] + rng.normal(0, 0.01, size=u.shape)
    m, rep = gk.reconstruct_scan(scan)
    assert rep["points_in"] == 20000
    assert m.mass_properties()["volume"] == pytest.approx(4 / 3 * math.pi * 15 * 10 * 7, rel=0.01)
    # The first principal axis (least moment) is x, the longest.
    assert abs(rep["principal_axes"][0][0]) > 0.999


def test_pod_matches_numpys_svd_and_reconstructs_exactly(tmp_path):
    dirs, w = gk.sphere_directions(200)
    rng = np.random.default_rng(1)
    radii = np.array([ellipsoid_radii(dirs, *(np.array([15, 10, 6]) * rng.uniform(0.8, 1.2, 3)))
                      for _ in range(30)])
    model = gk.PodModel.fit(radii, dirs, w)
    assert model.info() == {"grains": 30, "directions": 200, "modes": 30, "delta1": pytest.approx(model.info()["delta1"])}
    ref = np.linalg.svd(radii - radii.mean(0), compute_uv=False)
    assert model.singular_values == pytest.approx(ref, abs=1e-9 * ref[0])
    assert model.epsilon(0) == pytest.approx(1.0) and model.epsilon(30) == pytest.approx(0.0, abs=1e-12)
    assert model.reconstruct(7, 30) == pytest.approx(radii[7], abs=1e-9)
    c = model.project(radii[7])
    assert np.sum(c ** 2) == pytest.approx(np.sum((radii[7] - radii.mean(0)) ** 2), rel=1e-9)
    path = tmp_path / "m.gkpod"
    model.save(path)
    assert gk.PodModel.load(path).singular_values == pytest.approx(model.singular_values, abs=0)
    mesh = model.mesh(radii[0])
    assert mesh.report()["closed"]
    # From meshes: the radii of an ellipsoid mesh about its centre in its principal frame.
    e = gk.convex_hull(dirs * ellipsoid_radii(dirs, 12, 9, 6)[:, None] + [3.0, -1.0, 2.0])
    m2 = gk.PodModel.fit_meshes([e, cube(), e.convex_hull()], directions=100)
    assert m2.info()["grains"] == 3


def test_sampler_is_deterministic_and_centred_on_the_data():
    model, radii = ellipsoid_model(150, 40, seed=4, spread=0.15)
    s = gk.Sampler(model, seed=11, modes=10)
    many = s.draw(400)
    assert many.shape == (400, 150) and (many > 0).all()
    assert np.array_equal(s.draw(5, first=3), many[3:8])
    assert not np.array_equal(gk.Sampler(model, seed=12, modes=10).draw(5), many[:5])
    assert many.mean(0) == pytest.approx(radii.mean(0), rel=0.03)
    gauss = gk.Sampler(model, seed=11, modes=10, kernel="gaussian").draw(3)
    assert gauss.shape == (3, 150)
    # PLoM: a chain draws the 40 grains' worth at once; grain i is the same in any range.
    plom = gk.Sampler(model, seed=11, modes=10, kernel="plom")
    p = plom.draw(50)
    assert p.shape == (50, 150) and (p > 0).all()
    assert np.array_equal(plom.draw(6, first=37), p[37:43])
    assert p.mean(0) == pytest.approx(radii.mean(0), rel=0.05)
    # The face-preserving kernel (the default, named): the same grains in any range.
    faces = gk.Sampler(model, seed=11, modes=10, kernel="kde-faces")
    f = faces.draw(30)
    assert f.shape == (30, 150) and (f > 0).all()
    assert np.array_equal(faces.draw(4, first=20), f[20:24])
    assert f.mean(0) == pytest.approx(radii.mean(0), rel=0.05)
    with pytest.raises(ValueError):
        gk.Sampler(model, seed=11, modes=10, kernel="nope")


def test_polyhedron_contacts_classify_face_edge_and_vertex_touches():
    a = gk.Polyhedron(cube(1.0), density=1000.0)
    info = a.info()
    assert info["mass"] == pytest.approx(1000.0) and info["volume"] == pytest.approx(1.0)
    # Face on face 0.01 apart: four points (LMGC90's triple), normal +z.
    c = gk.contact(a, a, pose_a=((0, 0, 0),), pose_b=((0.2, 0.1, 1.01),), alert=0.05)
    assert c["class"] == "triple" and c["points"].shape == (4, 3)
    assert c["gap"] == pytest.approx(0.01, abs=1e-12) and c["normal"] == pytest.approx([0, 0, 1], abs=1e-12)
    assert c["gaps"] == pytest.approx([0.01] * 4, abs=1e-12)
    far = gk.contact(a, a, pose_b=((0, 0, 3.0),), alert=0.05)
    assert far["class"] == "none"
    # A cube resting on the plane z = 0, 0.02 above: the bottom face is the feature.
    p = gk.contact_plane((0, 0, 0), (0, 0, 1), a, pose_b=((0, 0, 0.52),), alert=0.05)
    assert p["class"] == "triple" and p["gap"] == pytest.approx(0.02, abs=1e-12)
    # Rotated 45° about x: an edge down (two points, double).
    q = (math.cos(math.pi / 8), math.sin(math.pi / 8), 0, 0)
    e = gk.contact_plane((0, 0, 0), (0, 0, 1), a, pose_b=((0, 0, math.sqrt(0.5) + 0.01), q), alert=0.05)
    assert e["class"] == "double" and e["gap"] == pytest.approx(0.01, abs=1e-12)


def test_decimation_and_subdivision_keep_closed_manifolds():
    m = gk.Mesh.read(DATA / "loop_input.obj")
    fine = m.subdivide_loop(2)
    assert len(fine) == 16 * len(m)
    d, r = fine.decimate(100, preserve_topology=True)
    assert len(d) == 100 and r["reached"] and d.report()["closed"]
    h = d.hausdorff(fine)
    assert 0 < h["symmetric"] < 0.05 * h["diagonal"]
    with pytest.raises(AttributeError):
        fine.decimate(100, no_such_option=True)


def test_distinct_handles_from_many_threads_give_the_sequential_results():
    from concurrent.futures import ThreadPoolExecutor

    dirs, _ = gk.sphere_directions(600)
    meshes = [gk.convex_hull(dirs * ellipsoid_radii(dirs, 10 + i, 8, 5)[:, None]) for i in range(8)]
    seq = [m.descriptors()["volume"] for m in meshes]
    with ThreadPoolExecutor(4) as ex:  # cffi releases the GIL during each call
        par = list(ex.map(lambda m: m.descriptors()["volume"], meshes))
    assert par == seq


def test_handles_print_what_they_hold():
    import grainkit as gk
    d, w = gk.sphere_directions(200)
    m = gk.convex_hull(d)
    assert repr(m).startswith("<grainkit.Mesh: 200 vertices, 396 faces, volume ")
    radii = np.array([np.full(200, 1.0 + 0.1 * i) + 0.01 * np.sin(i * d[:, 0]) for i in range(6)])
    model = gk.PodModel.fit(radii, d, w)
    assert repr(model).startswith("<grainkit.PodModel: 6 grains, 200 directions, ")
    s = gk.Sampler(model, seed=4, modes=3)
    assert repr(s) == "<grainkit.Sampler: kernel 'kde-faces', 3 modes, seed 4, 200 directions>"
    p = gk.Polyhedron(m)
    assert repr(p).startswith("<grainkit.Polyhedron: volume ") and "mass" in repr(p)
    # An open mesh says so rather than a volume it does not have.
    tri = gk.Mesh.from_arrays([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert repr(tri) == "<grainkit.Mesh: 3 vertices, 1 faces, open>"


def test_the_version_is_the_crate_version():
    import importlib.metadata
    import pathlib
    import re
    import grainkit as gk
    cargo = pathlib.Path(__file__).resolve().parents[3] / "Cargo.toml"
    v = re.search(r'^version = "([^"]+)"', cargo.read_text(), re.M).group(1)
    assert gk.version() == v == importlib.metadata.version("grainkit")


def frozen_grains(n):
    return [gk.Mesh.read(DATA / "frozen_grains" / f"compression_30_{i:03d}.ply") for i in range(n)]


def test_prepare_grain_is_the_compression_tests_body():
    # A 10 x 12 x 14 mm box: its hull has 12 faces (< 100, kept), 1.68e-6 m³, 2700 kg/m³.
    v = np.array([[x, y, z] for x in (0, 10) for y in (0, 12) for z in (0, 14)], float)
    g = gk.prepare_grain(gk.convex_hull(v))
    i = g.info()
    assert i["volume"] == pytest.approx(1.68e-6, rel=1e-12) and i["mass"] == pytest.approx(1.68e-6 * 2700, rel=1e-12)
    # A grain of 100 faces decimated to 20: fewer than 20 vertices' worth of volume lost.
    m = frozen_grains(1)[0]
    coarse = gk.prepare_grain(m, faces=20, unit=1.0, density=1.0).info()
    assert 0.8 * m.mass_properties()["volume"] < coarse["volume"] < m.mass_properties()["volume"] * 1.0001
    with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
        gk.prepare_grain(m, faces=3)


def test_compress_reaches_equilibrium_and_a_callback_cancels(tmp_path):
    grains = [gk.prepare_grain(m) for m in frozen_grains(12)]
    seen = []
    r = gk.compress(grains, progress=lambda s: seen.append(s["step"]), progress_every=500)
    assert r["equilibrium"] and r["grains"] == 12
    assert seen and all(s % 500 == 0 for s in seen) and seen[-1] <= r["steps"]
    # Both plates carry F0 (2 %), the kinetic energy never exceeded the plate's work.
    assert np.all(np.abs(r["wall_forces"] - r["force"]) < 0.02 * r["force"])
    assert r["energy_excess"] <= 1e-9 * r["energy_budget"]
    assert 0.3 < r["last"]["solid_fraction"] < 0.75 and 0 <= r["window"]["rattler_fraction"] <= 1
    # Deterministic: the same options give the same packing.
    again = gk.compress(grains)
    assert again["steps"] == r["steps"] and again["last"] == r["last"]
    with pytest.raises(gk.Error, match="GK_ERR_CANCELLED"):
        gk.compress(grains, progress=lambda s: s["step"] >= 30, progress_every=10)
    with pytest.raises(ZeroDivisionError):
        gk.compress(grains, progress=lambda s: 1 / 0)
    with pytest.raises(TypeError, match="unknown compression option"):
        gk.compress(grains, frcition=0.3)
    with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
        gk.compress(grains, dt=-1.0)
    assert gk.compression_options()["compression_time"] == 1.2


def test_export_lmgc90_writes_the_deck(tmp_path):
    grains = [gk.prepare_grain(m) for m in frozen_grains(6)]
    gk.export_lmgc90(grains, tmp_path / "deck" / "DATBOX", friction=0.5)
    assert (tmp_path / "deck" / "DATBOX" / "BODIES.DAT").read_text().count("$bdyty") == 8
    assert "fric= 5.0000000e-01" in (tmp_path / "deck" / "DATBOX" / "TACT_BEHAV.DAT").read_text()
    assert "import" in (tmp_path / "deck" / "command.py").read_text()


# LMGC90's run of the reference deck its own pre-processor wrote (run_golden.out: dt 1e-4,
# θ 0.5, 2000 steps): the upper plate's centre from step 500 on, 11 grain-plate points; the
# plate's contact face is its half-thickness (5e-3 m) below the centre.
LMGC90_TOP_CENTRE = 0.024999940684864146
GOLDEN = DATA / "lmgc90-datbox" / "DATBOX"


def test_run_lmgc90_reaches_the_state_lmgc90_reached():
    seen = []
    r, scene = gk.run_lmgc90(GOLDEN, 2000, progress=lambda s: seen.append((s["step"], s["grain_wall_points"])))
    assert (r["bodies"], r["grains"], r["walls"], r["steps"]) == (4, 2, 2, 2000)
    assert [s for s, _ in seen] == list(range(1, 2001))
    assert all(points == 11 for s, points in seen if s >= 500)
    assert r["energy_excess"] <= 1e-12 and r["external_work"] > 0
    # 1.7e-7 m below LMGC90's after a 15 mm fall (the residual overlaps at rest differ);
    # The run is deterministic: the measured gap with a margin, 3e-7 m.
    top = scene.walls()[1]["origin"][2] + 5e-3
    assert abs(top - LMGC90_TOP_CENTRE) < 3e-7
    # Read and stepped by hand: the same state.
    again = gk.read_lmgc90(GOLDEN)
    assert again.step(2000)["steps"] == 2000
    assert again.walls()[1]["origin"][2] == scene.walls()[1]["origin"][2]
    assert np.array_equal(again.grains()["position"], scene.grains()["position"])
    with pytest.raises(gk.Error, match="GK_ERR_CANCELLED"):
        gk.run_lmgc90(GOLDEN, 100, progress=lambda s: s["step"] >= 5)
    with pytest.raises(TypeError, match="unknown deck setting"):
        gk.read_lmgc90(GOLDEN, time_step=1e-4)
    with pytest.raises(ValueError, match="contact_points"):
        gk.read_lmgc90(GOLDEN, contact_points="cgal")
    with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
        gk.read_lmgc90(GOLDEN, period=(0.1, 0.0))
    assert gk.lmgc90_options()["gravity"] is None


def test_read_lmgc90_continues_the_state_an_lmgc90_run_reached():
    # tests/data/lmgc90-restart: LMGC90's final state of a 40-grain compression deck (its
    # OUTBOX/DOF.LAST), whose solid fraction LMGC90 gave as 0.5424343.
    d = DATA / "lmgc90-restart"
    side = 0.11700158136861565
    s = gk.read_lmgc90(d / "DATBOX", dof=d / "OUTBOX" / "DOF.LAST", gravity=(0, 0, 0), period=(side, side),
                       contact_points="lmgc90", dt=2e-4, max_iterations=400)
    assert s.packing()["solid_fraction"] == pytest.approx(0.5424343, abs=1e-6)
    st = s.step(1)
    assert st["contacts"] > 40 and st["converged"]
    p = s.packing()
    assert p["solid_fraction"] == pytest.approx(0.5424343, abs=1e-4) and 0 <= p["rattler_fraction"] <= 1


def test_a_scene_built_in_python_holds_a_resting_cube():
    # A unit cube of 2000 kg/m³ on a fixed floor under gravity: the floor carries m g.
    v = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)], float)
    cube = gk.Polyhedron(gk.convex_hull(v), density=2000.0)
    s = gk.Scene(dt=1e-3, gravity=(0, 0, -9.81))
    assert s.add_wall((0, 0, 0), (0, 0, 1)) == 0
    assert s.add_grain(cube, (0.0, 0.0, 0.5 + 1e-4)) == 0
    s.step(300)
    assert s.walls()[0]["force"] == pytest.approx(2000 * 9.81, rel=1e-6)
    g = s.grains()
    assert g["position"][0][2] == pytest.approx(0.5, abs=1e-6) and np.abs(g["velocity"]).max() < 1e-9
    assert s.kinetic_energy < 1e-12 and s.time == pytest.approx(0.3)
    c = s.contacts()
    assert len(c) == 1 and c[0]["class"] == "triple" and (c[0]["a"], c[0]["b"]) == (1, 0)
    assert c[0]["impulses"].sum() / 1e-3 == pytest.approx(2000 * 9.81, rel=1e-6)
    with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
        s.packing()  # one wall: not a compression scene
    with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
        gk.Scene(period=(0.1, -1.0))


def test_deposit_is_the_state_compress_starts_from(tmp_path):
    grains = [gk.prepare_grain(m) for m in frozen_grains(12)]
    scene, d = gk.deposit(grains)
    assert d["grains"] == 12 and d["settled"] and d["steps"] > 0
    # The paper's stress (500 N on 0.3 m × 0.3 m) on the cell; M = F T²/2H0.
    assert d["force"] == pytest.approx(500 * d["section"] ** 2 / 0.09, rel=1e-12)
    assert d["plate_mass"] == pytest.approx(d["force"] * 1.2 ** 2 / (2 * d["height"]), rel=1e-12)
    volume = sum(g.info()["volume"] for g in grains)
    assert scene.packing()["solid_fraction"] == pytest.approx(volume / (d["section"] ** 2 * d["height"]), rel=1e-9)
    floor, plate = (w["origin"][2] for w in scene.walls())
    z = scene.grains()["position"][:, 2]
    assert floor < z.min() and z.max() < plate
    # compress() runs from this state: its final scene's packing is its result's.
    r, final = gk.compress(grains, return_scene=True)
    assert r["equilibrium"] and final.packing() == r["last"]
    scene.write_paraview(tmp_path)
    assert (tmp_path / "grains.pvd").exists()


def test_populations_are_described_and_compared_as_scipy_compares_them():
    rng = np.random.default_rng(4)
    def ellipsoids(scale, n):
        out = []
        for a in rng.uniform(1.0, 1.6, size=(n, 3)) * scale:
            d, _ = gk.sphere_directions(200)
            out.append(gk.convex_hull(d * a))
        return out
    small, large = ellipsoids(1.0, 8), ellipsoids(1.3, 9)
    each = gk.describe_population(small, skip_faces=True)
    assert [e["volume"] for e in each] == [m.descriptors(skip_faces=True)["volume"] for m in small]
    table = gk.ks_table(small, large, skip_faces=True)
    assert "large_faces" not in table and len(table) <= gk.CONSTANTS["GK_KS_ROWS_MAX"]
    for name in ("volume", "sphericity", "flatness"):
        x = [e[name] for e in each]
        y = [e[name] for e in gk.describe_population(large, skip_faces=True)]
        ref = scipy.stats.ks_2samp(x, y)
        assert table[name]["D"] == pytest.approx(ref.statistic, abs=1e-12)
        assert table[name]["p"] == pytest.approx(ref.pvalue, rel=1e-9)
        assert (table[name]["n_a"], table[name]["n_b"]) == (8, 9)
    with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
        gk.ks_table(small, large, k=2)


def test_the_meshing_chain_makes_each_stage_of_a_grain():
    # 600 points of an ellipsoid (semi-axes 3, 2, 1.5): the grain α-shape passes through every
    # point (a sphere's triangulation: 2n − 4 faces), within 0.1 % of their hull's volume
    # (0.035 %: it leaves out flat slivers the hull has).
    d, _ = gk.sphere_directions(600)
    pts = d * [3.0, 2.0, 1.5]
    c = gk.meshing_chain(pts, targets=(200, 100))
    assert c["reached"] == 2 and sorted(c["decimated"]) == [100, 200]
    assert len(c["decimated"][100]) == 100 and len(c["decimated"][200]) == 200
    hull = scipy.spatial.ConvexHull(pts)
    assert len(c["alpha"]) == len(hull.simplices)
    assert 0.999 * hull.volume < c["alpha"].mass_properties()["volume"] <= hull.volume * (1 + 1e-12)
    assert 0 < c["hausdorff"] < 0.02 and c["hull"].mass_properties()["volume"] < hull.volume
    with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
        gk.meshing_chain(pts, targets=(3,))


def test_the_generation_study_is_scipys_ks_on_the_sampler_s_grains():
    model, _ = ellipsoid_model(150, 24, seed=9, spread=0.2)
    study = gk.GenerationStudy(model)
    k, n = 4, 20
    cell = study.cell(k, kernel="kde", generated=n, seed=3)
    assert (cell.grains, cell.modes, cell.generated, cell.kernel, cell.seed) == (24, k, n, "kde", 3)
    assert len(cell.descriptors) == gk.CONSTANTS["GK_KS_ROWS_MAX"]
    # The same grains the sampler draws, described and compared here with scipy.
    drawn = gk.Sampler(model, seed=3, modes=k, kernel="kde").draw(n)
    gen = gk.describe_population([model.mesh(r) for r in drawn])
    at_k = gk.describe_population([model.mesh(model.reconstruct(i, k)) for i in range(24)])
    full = gk.describe_population([model.mesh(model.reconstruct(i, 24)) for i in range(24)])
    col = lambda rows, name: [r[name] or 0.0 for r in rows]  # noqa: E731 (no faces: 0, as the study)
    for name, row in cell.descriptors.items():
        ref_k = scipy.stats.ks_2samp(col(gen, name), col(at_k, name))
        ref_all = scipy.stats.ks_2samp(col(gen, name), col(full, name))
        assert row["D_k"] == pytest.approx(ref_k.statistic, abs=1e-12), name
        assert row["p_k"] == pytest.approx(ref_k.pvalue, rel=1e-9, abs=1e-15), name
        assert row["p_all"] == pytest.approx(ref_all.pvalue, rel=1e-9, abs=1e-15), name
        with np.errstate(invalid="ignore"):  # smooth ellipsoids: no large faces on either side
            ratio = np.mean(col(gen, name)) / np.mean(col(at_k, name))
        assert row["mean_ratio"] == pytest.approx(ratio, rel=1e-9, nan_ok=True), name
    # Copies: nearest-neighbour distances of the k coefficients, as numpy measures them.
    own = np.array([model.project(model.reconstruct(i, 24))[:k] for i in range(24)])
    new = np.array([model.project(r)[:k] for r in drawn])
    dd = np.linalg.norm(own[:, None] - own[None], axis=2) + np.diag(np.full(24, np.inf))
    nearest = np.linalg.norm(new[:, None] - own[None], axis=2).min(1)
    assert cell.distinctness["scanned_median"] == pytest.approx(np.median(dd.min(1)), rel=1e-6)
    assert cell.distinctness["generated_median"] == pytest.approx(np.median(nearest), rel=1e-6)
    assert cell.distinctness["copies"] == pytest.approx(np.mean(nearest < 0.5 * np.median(dd.min(1))))
    # The verdict over seeds: medians, and the bar's count of passing descriptors.
    cells = [cell] + [study.cell(k, kernel="kde", generated=n, seed=s) for s in (4, 5)]
    np.testing.assert_equal(study.cell(k, kernel="kde", generated=n, seed=4).descriptors, cells[1].descriptors)
    s = gk.GenerationStudy.summary(cells)
    assert s["seeds"] == 3 and s["kernel"] == "kde" and isinstance(s["holds"], bool)
    med = {d: np.median([c.descriptors[d]["p_k"] for c in cells]) for d in cell.descriptors}
    assert {d: r["p_k"] for d, r in s["descriptors"].items()} == pytest.approx(med)
    assert s["passing"] == sum(p > 0.05 for p in med.values())
    assert s["distinctness"]["copies"] == max(c.distinctness["copies"] for c in cells)
    for bad in (lambda: study.cell(0), lambda: study.cell(25), lambda: study.cell(k, generated=1),
                lambda: study.cell(23, kernel="plom"), lambda: gk.GenerationStudy.summary([]),
                lambda: gk.GenerationStudy.summary([cell, study.cell(3, kernel="kde", generated=n)])):
        with pytest.raises(gk.Error, match="GK_ERR_INVALID_ARGUMENT"):
            bad()
    with pytest.raises(ValueError):
        study.cell(k, kernel="nope")


def test_the_pipeline_is_its_parts_and_scipys_ks(tmp_path):
    # 12 closed grain meshes and one "scan" of five points, which cannot give a surface.
    grains = frozen_grains(12)
    events = []
    run = gk.pipeline(scans=[sphere_points(5)], surfaces=grains, progress=events.append, directions=400,
                      generated=16, dem_grains=16, compare_generators=False,
                      compression={"progress_every": 200})
    r = run.result
    assert (r["inputs"], r["skipped"], r["grains"], r["generated"]) == (13, 1, 12, 16)
    # Stages seen in order, the DEM's steps after its start.
    stages = [e["stage"] for e in events if e["step"] == 0]
    assert stages == ["surfaces", "pod", "generation", "descriptors", "meshing", "dem"]
    assert any(e["stage"] == "dem" and e["step"] > 0 for e in events)
    # k: the fewest modes with ε(k) ≤ 5 % of the model handed out.
    model, k = run.model(), r["modes"]
    assert model.epsilon(k) == r["epsilon_k"] <= 0.05 and (k == 1 or model.epsilon(k - 1) > 0.05)
    # The KS table is scipy's on the descriptors of the meshes it hands out.
    at_k = gk.describe_population(run.meshes("scanned_k"))
    gen = gk.describe_population(run.meshes("generated"))
    table = run.ks_table()
    for name in ("volume", "sphericity", "convexity", "flatness"):
        ref = scipy.stats.ks_2samp([e[name] for e in at_k], [e[name] for e in gen])
        assert table[name]["D"] == pytest.approx(ref.statistic, abs=1e-12), name
        assert table[name]["p"] == pytest.approx(ref.pvalue, rel=1e-9), name
    assert set(run.ks_table(all_modes=True)) == set(table)
    # The compression: equilibrium with both plates carrying the force, no energy from nowhere.
    c = r["compression"]
    assert c["equilibrium"] and c["grains"] == r["dem_grains"] == len(run.meshes("dem_grains"))
    assert c["wall_forces"] == pytest.approx([c["force"], c["force"]], rel=0.02)
    assert c["energy_excess"] <= 1e-9 * c["energy_budget"]
    assert any("left out" in w for w in run.warnings)
    # The deck of the initial state: every grain and both plates.
    run.export_lmgc90(tmp_path / "DATBOX")
    assert (tmp_path / "DATBOX" / "BODIES.DAT").read_text().count("$bdyty") == r["dem_grains"] + 2
    assert len(run.scene(initial=True).grains()["position"]) == r["dem_grains"]
    # An exception in the callback stops the run and is raised here; bad options are named.
    def stop(e):
        if e["stage"] == "meshing":
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        gk.pipeline(surfaces=grains, progress=stop, directions=400, generated=16, dem_grains=16,
                    compare_generators=False)
    with pytest.raises(gk.Error, match="error_level"):
        gk.pipeline(surfaces=grains, error_level=2.0)
    with pytest.raises(TypeError, match="pipeline option"):
        gk.pipeline(surfaces=grains, grains=3)


def test_the_fast_preset_reaches_the_target_as_a_closed_genus_0_surface():
    m = gk.convex_hull(sphere_points(3000, r=10.0, seed=2))
    d, r = m.decimate(200, preset="fast")
    assert len(d) == 200 and r["reached"] and r["topology_checked"] and math.isnan(r["hausdorff"])
    rep = d.report()
    assert rep["closed"] and rep["genus"] == 0
    # Every vertex is an input vertex, on the sphere: the polyhedron lies in its vertices'
    # hull, inside the ball; spread over the sphere, its 102 vertices keep 90 % of it.
    hull_volume = scipy.spatial.ConvexHull(d.vertices).volume
    ball = 4 / 3 * math.pi * 1000
    assert 0.9 * ball < d.mass_properties()["volume"] <= hull_volume * (1 + 1e-12) < ball
    # The default takes the passes on this closed mesh and fits; the quality preset is the
    # greedy order with the same fit.
    dd, rd = m.decimate(200)
    dq, rq = m.decimate(200, preset="quality")
    assert len(dd) == len(dq) == 200 and rd["reached"] and rq["reached"]
    assert rd["hausdorff"] <= rd["hausdorff_before_fit"] and rq["hausdorff"] <= rq["hausdorff_before_fit"]
    assert not np.array_equal(dd.vertices, dq.vertices)
    with pytest.raises(ValueError, match="preset"):
        m.decimate(200, preset="sloppy")

"""The chain in Python, typed (mypy --strict checks it against the package's stub): radii
of 40 random ellipsoidal grains (mm) along 800 isotropic directions → POD → 10 new grains
from the kernel density estimate of 8 modes (and 40 more, compared with the 40 on twelve
descriptors) → each decimated to 100 faces → DEM polyhedra
(density 2700 kg/m³ in mesh units) resting on a plane; then the same grains as the
compression test prepares them (metres), Ouhbi et al.'s sample of them written as an LMGC90 deck
(DATBOX, command.py) in OUT_DIR (default: a temporary folder), deposited in memory and the
deck read back into grainkit's solver. Prints what it made; exit code 0."""
import pathlib
import sys
import tempfile

import numpy as np
import numpy.typing as npt

import grainkit


def ellipsoid_radii(directions: npt.NDArray[np.float64], axes: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Radii of the ellipsoid with semi-axes `axes` (mm) along unit `directions`."""
    q = (directions / axes) ** 2
    r: npt.NDArray[np.float64] = 1.0 / np.sqrt(q.sum(axis=1))
    return r


def main() -> int:
    rng = np.random.default_rng(7)
    d, w = grainkit.sphere_directions(800)
    axes = rng.uniform([12.0, 9.0, 6.0], [16.0, 12.0, 9.0], size=(40, 3))
    radii = np.array([ellipsoid_radii(d, a) for a in axes])
    model = grainkit.PodModel.fit(radii, d, w)
    print(model)
    sampler = grainkit.Sampler(model, seed=3, modes=8)
    print(sampler)
    drawn = sampler.draw(10)
    # Are the sampler's grains equivalent to the 40? Twelve KS tests at k = 8 and a copy test.
    cell = grainkit.GenerationStudy(model).cell(8, kernel="kde", generated=40, seed=3)
    passing = [name for name, row in cell.descriptors.items() if row["p_k"] > 0.05]
    print(cell, f"(passing: {', '.join(passing)})")
    bodies = []
    for r in drawn:
        mesh = model.mesh(r)
        coarse, result = mesh.decimate(faces=100)
        assert len(coarse) == 100 and result["reached"], result
        bodies.append(grainkit.Polyhedron(coarse.convex_hull()))
    print(mesh, "→", coarse)
    print(bodies[-1])
    c = grainkit.contact_plane((0.0, 0.0, -20.0), (0.0, 0.0, 1.0), bodies[0], alert=50.0)
    print("plane contact:", c["class"], f"gap {c['gap']:.3f} mm")

    grains = [grainkit.prepare_grain(model.mesh(r)) for r in drawn]
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(tempfile.mkdtemp())
    grainkit.export_lmgc90(grains, out / "DATBOX", friction=0.3)
    bodies_dat = (out / "DATBOX" / "BODIES.DAT").read_text()
    count = bodies_dat.count("$bdyty")
    assert count == len(grains) + 2 and (out / "command.py").exists(), count
    print(f"LMGC90 deck: {count} bodies in {out / 'DATBOX'} (run python3 command.py in {out})")

    # The same initial state in memory, and the deck read back into grainkit's solver as
    # `grainkit dem run` reads it (the compression runs without gravity in the periodic cell).
    scene, report = grainkit.deposit(grains, friction=0.3)
    side = report["section"]
    deck = grainkit.read_lmgc90(out / "DATBOX", gravity=(0.0, 0.0, 0.0), period=(side, side), dt=2e-4)
    rho, rho_deck = scene.packing()["solid_fraction"], deck.packing()["solid_fraction"]
    assert abs(rho - rho_deck) < 1e-6 * rho, (rho, rho_deck)
    # Before it meets a grain the upper plate falls freely under F0 with its mass M = F0 T²/2H0:
    # v(t) = 2 H0 t / T² (T = 1.2 s, the library's default compression time).
    t = deck.step(50)["time"]
    v = deck.walls()[1]["velocity"]
    assert abs(v - 2 * report["height"] * t / 1.2**2) < 1e-6 * v, v
    print(f"deposited: ρ {rho:.4f} in a {side * 1e3:.1f} mm cell; in the deck read back the upper plate "
          f"moves at {v * 1e3:.4f} mm/s after {t} s")

    # Or the whole chain as one call, as `grainkit pipeline` runs it: the generated grains'
    # surfaces in, a run with every stage's output back (a short compression here).
    run = grainkit.pipeline(surfaces=[model.mesh(r) for r in drawn], directions=200, dem_grains=8,
                            compare_generators=False, compression={"max_time": 0.05})
    result = run.result
    print(f"pipeline: {result['grains']} grains, k = {result['modes']}, {result['generated']} generated, "
          f"{result['dem_grains']} DEM grains; KS p of the volume vs the grains at k modes "
          f"{run.ks_table()['volume']['p']:.3f}")
    run.export_lmgc90(out / "pipeline" / "DATBOX")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

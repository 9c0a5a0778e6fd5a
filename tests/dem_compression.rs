//! Ouhbi et al. (2017)'s compression test at reduced size: 30 grains of 100 faces at half scale in a
//! cell whose section keeps the paper's grains-per-area (300 in 30 × 30 cm at full scale),
//! σ = F0/S as the paper's, for μ = 0, 0.3, 0.8. Release builds only (about six minutes on
//! two cores, most of it the loading-rate test's 32 compressions); `tests/run-all.sh` runs it
//! with `cargo test --release`.

use grainkit::dem::body::Polyhedron;
use grainkit::dem::compression::{deposit, packing, prepare_grain, run, CompressionOptions};
use grainkit::mesh::TriMesh;
use grainkit::synth::{grain, SynthOptions};

/// The built-in ellipsoidal grains of the reduced-size tests, prepared as `dem compress`
/// prepares them (hull → 100-face decimation → hull), in mesh units.
fn prepared(n: usize) -> Vec<TriMesh> {
    let so = SynthOptions {
        resolution: 8,
        points: 100,
        ..SynthOptions::ellipsoid()
    };
    (0..n)
        .map(|i| prepare_grain(&grain(5, i as u64, &so).unwrap().mesh, 100).unwrap())
        .collect()
}

include!("common/frozen.rs");

/// The 30 grains of [`prepared`] at `scale` metres per mesh unit, frozen (see
/// [`frozen_grains`]: these tests move with the DEM, not with the decimation).
fn grains(n: usize, scale: f64) -> Vec<Polyhedron> {
    frozen_grains("compression_30", || prepared(30))
        .into_iter()
        .take(n)
        .map(|m| {
            let (v, f) = m.into_parts();
            let v = v.iter().map(|p| p.map(|x| x * scale)).collect();
            Polyhedron::new(&TriMesh::new(v, f).unwrap(), 2700.0).unwrap()
        })
        .collect()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn the_reduced_compression_grid_reaches_equilibrium_with_the_papers_trends() {
    let bodies = grains(30, 0.5e-3);
    assert!(bodies.iter().all(|b| b.faces.len() <= 100));
    // 300 grains per 0.09 m² at full scale → 30 per 0.0475² m² at half scale.
    let side = 0.0475;
    let force = 500.0 * side * side / 0.09;
    let mut rho = Vec::new();
    for mu in [0.0, 0.3, 0.8] {
        let o = CompressionOptions {
            section: [side, side],
            force,
            friction: mu,
            dt: 2.5e-4,
            max_time: 3.0,
            // The grid's loading since it was calibrated (faster than the rate-independent
            // default; the loading-rate test below covers the default's regime).
            compression_time: 0.6,
            ..Default::default()
        };
        let mut scene = deposit(bodies.clone(), &o).unwrap();
        let rho0 = packing(&scene).solid_fraction;
        let r = run(&mut scene, &o, 100, |_, _| Ok(())).unwrap();
        let p = &r.packing;
        eprintln!(
            "μ = {mu}: equilibrium {} at t = {:.3} s ({} steps), ρ {:.3} (from {rho0:.3}), \
             z {:.2} {:.2} {:.2} (by loaded points {:.2} {:.2} {:.2}; as LMGC90's PRPRx \
             classes them {:.2} {:.2} {:.2}), x0 {:.1} % (< 2 contacts: {:.1} %)",
            r.equilibrium,
            r.time,
            r.steps,
            p.solid_fraction,
            p.z[0],
            p.z[1],
            p.z[2],
            p.z_loaded[0],
            p.z_loaded[1],
            p.z_loaded[2],
            p.z_lmgc90[0],
            p.z_lmgc90[1],
            p.z_lmgc90[2],
            100.0 * p.rattler_fraction,
            100.0 * p.rattler_fraction_below_two
        );
        assert!(
            r.equilibrium,
            "μ = {mu}: no equilibrium in {} s",
            o.max_time
        );
        // Compacted from the deposited spheres (each grain fills a third to a half of its
        // circumscribed sphere) to a random packing of angular grains.
        assert!(rho0 > 0.12 && rho0 < 0.35, "ρ0 = {rho0}");
        assert!(p.solid_fraction > 0.45 && p.solid_fraction < 0.75);
        // Both walls carry F0 (averaged over the stopping test's window).
        for f in r.wall_forces {
            assert!(
                (f - force).abs() < 0.021 * force,
                "{:?} vs {force}",
                r.wall_forces
            );
        }
        // z counts grain–grain contacts only, over the grains that carry any force (walls
        // hold a large share of 30 grains at this size).
        assert!(
            p.z.iter().sum::<f64>() > 1.2 && p.rattler_fraction < 0.7,
            "{p:?}"
        );
        // LMGC90's rule classes the same force-carrying contacts; its wider band (ν·ℓ, about
        // 1e-3 m here against grainkit's 1e-3 of the radius) can only add vertices, and a
        // larger feature is of the same or higher dimension: fewer simple, more triple.
        let sum = |z: [f64; 3]| z.iter().sum::<f64>();
        assert!((sum(p.z_lmgc90) - sum(p.z)).abs() < 1e-9, "{p:?}");
        assert!(
            p.z_lmgc90[0] <= p.z[0] + 1e-9 && p.z_lmgc90[2] >= p.z[2] - 1e-9,
            "{p:?}"
        );
        assert!(p.rattler_fraction <= p.rattler_fraction_below_two);
        let total: f64 = p.connectivity.iter().sum();
        assert!((total - 1.0).abs() < 1e-9);
        // No grain left deep inside another or a wall.
        let d = r.mean_diameter;
        let deepest = scene
            .contacts()
            .iter()
            .flat_map(|c| c.gaps.iter().copied())
            .fold(0.0, f64::min);
        assert!(deepest > -0.01 * d, "overlap {deepest} against D = {d}");
        rho.push((p.solid_fraction, p.rattler_fraction));
    }
    // Ouhbi et al. (2017) (Table 3): frictionless grains pack densest, ρ falls and x0 rises with μ.
    assert!(
        rho[0].0 > rho[2].0 && rho[0].1 < rho[2].1,
        "(ρ, x0)(μ) = {rho:?}"
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn the_circumscribed_spheres_settle_under_gravity_without_overlap() {
    use grainkit::dem::deposition::{deposit_spheres, DepositionOptions};
    let bodies = grains(30, 0.5e-3);
    let side = 0.0475;
    let d = deposit_spheres(&bodies, [side, side], 2700.0, &DepositionOptions::default()).unwrap();
    eprintln!(
        "deposition: settled {} at t = {:.3} s, sphere solid fraction {:.3}, {} steps, {:.1} \
         points and {:.1} NLGS iterations a step",
        d.settled,
        d.time,
        d.solid_fraction,
        d.steps,
        d.contact_points as f64 / d.steps as f64,
        d.nlgs_iterations as f64 / d.steps as f64
    );
    assert!(d.settled, "the spheres still move at t = {} s", d.time);
    // The spheres' own fraction up to the highest sphere's top: a loose random packing of
    // two to three layers over a floor (random close packing, 0.64, is the bound).
    assert!(
        d.solid_fraction > 0.35 && d.solid_fraction < 0.64,
        "{}",
        d.solid_fraction
    );
    let n = d.centres.len();
    for i in 0..n {
        let (c, r) = (d.centres[i], d.radii[i]);
        assert!(
            (0.0..side).contains(&c[0]) && (0.0..side).contains(&c[1]),
            "{c:?}"
        );
        assert!(
            c[2] > 0.99 * r,
            "sphere {i} below the floor: {c:?}, r = {r}"
        );
        for j in i + 1..n {
            // Minimum image: the spheres (which hold the grains) are apart, to the recovery's
            // tolerance.
            let mut e = [0.0; 3];
            for k in 0..3 {
                e[k] = d.centres[j][k] - c[k];
                if k < 2 {
                    e[k] -= side * (e[k] / side).round();
                }
            }
            let dist = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
            assert!(
                dist > 0.99 * (r + d.radii[j]),
                "spheres {i} and {j} overlap: {dist} < {} + {}",
                r,
                d.radii[j]
            );
        }
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn the_packing_converges_as_the_loading_slows() {
    use grainkit::dem::scene::WallMotion;
    use rayon::prelude::*;
    // Ouhbi et al. (2017)'s protocol at reduced size, μ = 0.3; the loading rate set by the compression
    // time T of the upper wall (M = F0 T²/2H0): two rates, one half the other, from the same
    // deposit (paired). With 30 grains one trajectory's ρ moves by ±0.015 with the initial
    // state alone, and the two rates' trajectories part after the first rearrangement, so a
    // deposit's difference ρ(2.4) − ρ(1.2) scatters with σ ≈ 0.015–0.018: the test is a
    // paired t-test over DEPOSITS deposits, not a bound on one mean.
    const DEPOSITS: u64 = 16;
    // One deposit's (ρ, z1–z3) at the two rates.
    type Paired = [(f64, [f64; 3]); 2];
    let bodies = grains(30, 0.5e-3);
    let side = 0.0475;
    let force = 500.0 * side * side / 0.09;
    let rates = [1.2, 2.4];
    let runs: Vec<Paired> = (1..=DEPOSITS)
        .into_par_iter()
        .map(|seed| {
            let base = CompressionOptions {
                section: [side, side],
                force,
                friction: 0.3,
                dt: 2.5e-4,
                seed,
                ..Default::default()
            };
            let start = deposit(bodies.clone(), &base).unwrap();
            let h0 = start.walls[1].origin[2];
            rates.map(|t| {
                let o = CompressionOptions {
                    compression_time: t,
                    max_time: 2.0 * t + 2.0,
                    ..base
                };
                let mut scene = start.clone();
                let mass = force * t * t / (2.0 * h0);
                scene.walls[1].motion = WallMotion::Pushed { mass, force };
                let r = run(&mut scene, &o, 100, |_, _| Ok(())).unwrap();
                let p = &r.packing;
                eprintln!(
                    "seed {seed}, T = {t} s (M = {mass:.1} kg): equilibrium {} at t = {:.3} s, \
                     ρ {:.3}, z {:.2} {:.2} {:.2}, as LMGC90 classes them {:.2} {:.2} {:.2}, \
                     x0 {:.1} %",
                    r.equilibrium,
                    r.time,
                    p.solid_fraction,
                    p.z[0],
                    p.z[1],
                    p.z[2],
                    p.z_lmgc90[0],
                    p.z_lmgc90[1],
                    p.z_lmgc90[2],
                    100.0 * p.rattler_fraction
                );
                assert!(
                    r.equilibrium,
                    "seed {seed}, T = {t}: no equilibrium by {} s",
                    o.max_time
                );
                (p.solid_fraction, p.z)
            })
        })
        .collect();
    let n = runs.len() as f64;
    let mean = |f: &dyn Fn(&Paired) -> f64| runs.iter().map(f).sum::<f64>() / n;
    for (k, t) in rates.iter().enumerate() {
        eprintln!(
            "T = {t} s: mean ρ {:.4}, z {:.2} {:.2} {:.2}",
            mean(&|r| r[k].0),
            mean(&|r| r[k].1[0]),
            mean(&|r| r[k].1[1]),
            mean(&|r| r[k].1[2])
        );
    }
    let d: Vec<f64> = runs.iter().map(|r| r[1].0 - r[0].0).collect();
    let dm = d.iter().sum::<f64>() / n;
    let sd = (d.iter().map(|x| (x - dm).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let se = sd / n.sqrt();
    // Student's t quantiles for 15 degrees of freedom (DEPOSITS − 1).
    const T975: f64 = 2.131;
    const T995: f64 = 2.947;
    eprintln!(
        "ρ(2.4) − ρ(1.2) over {n} deposits: mean {dm:+.4}, σ {sd:.4}, 95 % interval \
         {:+.4} … {:+.4}, t = {:.2}",
        dm - T975 * se,
        dm + T975 * se,
        dm / se
    );
    // Converged: no rate effect at the 1 % level. A real one fails it: T = 0.3 against 1.2 s
    // from the same 16 deposits gave +0.024 ± 0.009, t = 5.7.
    assert!(
        dm.abs() <= T995 * se,
        "ρ depends on the loading rate: ρ(2.4) − ρ(1.2) = {dm:+.4} ± {:.4} (t = {:.2})",
        T975 * se,
        dm / se
    );
    // And able to see one: the 95 % interval no wider than ±0.012 (σ ≤ 0.0225). A rate
    // effect of 0.02 in ρ then fails the test nine times in ten at the σ measured (0.014–0.018),
    // and seven in ten at that bound.
    assert!(
        T975 * se <= 0.012,
        "too scattered to tell: σ {sd:.4} over {n} deposits"
    );
}

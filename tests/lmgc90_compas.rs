//! grainkit's NSCD against LMGC90 itself: the same non-periodic scenes run
//! in grainkit and in LMGC90's Fortran core (the `compas_lmgc90` wheel, driven by
//! tests/python/compas_lmgc90_scene.py), both with θ = 0.5, IQS_CLB, the same dt, friction,
//! alert and gravity (LMGC90's −9.81 m/s² along z).
//!
//! Scenes: a grain on a block, a column of four blocks, blocks pressed by a force-driven
//! plate, and 30 grainkit grains poured into a box of fixed blocks (LMGC90's detection
//! limits and the alert they need are at `GRAIN_ALERT`).
//!
//! Tolerances: rest positions agree to 2e-5 m (both codes leave a contact at rest within
//! about h·|u| of its gap; the grains here are 1–4 cm), summed normal forces through each
//! interface to 1 % (both must equal the weight above it; NLGS stops at 1.666e-5 in grainkit,
//! and at the wheel's own 1.666e-4 with relaxation 0.1 and its `QM/16` norm in LMGC90, read
//! from the wheel's data by tests/python/compas_lmgc90_scene.py), contact-point counts
//! exactly where a face rests on a face (4 corners of a box face, the polygon of a grain's
//! face).
//!
//! LMGC90's own readers also read the DATBOX files grainkit writes
//! (tests/python/lmgc90_read_datbox.py calls them through ctypes in chipy's ReadDatbox order).
//!
//! The test needs python3 with compas_lmgc90 (tests/run-all.sh installs it); without it the
//! test says so and passes, unless GRAINKIT_REQUIRE_LMGC90 is set (run-all.sh sets it).

#[path = "common/lmgc90_scenes.rs"]
mod scenes;

use grainkit::dem::body::{axis_angle, rotate, Polyhedron};
use grainkit::dem::scene::{Entity, Scene, WallMotion};
use grainkit::kernel::vector::{cross, dot, norm, normalize, sub};
use grainkit::mesh::{Point3, TriMesh};
use nalgebra::Vector3;
use scenes::*;
use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// Summed normal force between bodies i and j (0-based; LMGC90 numbers them from 1).
fn lmgc_force(r: &Value, i: usize, j: usize) -> (f64, usize) {
    let mut f = 0.0;
    let mut n = 0;
    for c in r["contacts"].as_array().unwrap() {
        let b: Vec<usize> = c["bodies"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap() as usize - 1)
            .collect();
        if (b[0] == i && b[1] == j) || (b[0] == j && b[1] == i) {
            f += c["rn"].as_f64().unwrap();
            n += 1;
        }
    }
    (f, n)
}

/// Summed normal force between grains i and j in grainkit (impulse / dt), and its points.
fn our_force(s: &Scene, i: usize, j: usize) -> (f64, usize) {
    let mut f = 0.0;
    let mut n = 0;
    for c in s.contacts() {
        if let (Entity::Grain(a), Entity::Grain(b)) = (c.a, c.b) {
            if (a, b) == (i, j) || (a, b) == (j, i) {
                f += c.normal_impulses().sum::<f64>() / DT;
                n += c.points.len();
            }
        }
    }
    (f, n)
}

fn centre(r: &Value, i: usize) -> Point3 {
    let c = r["centres"][i].as_array().unwrap();
    [0, 1, 2].map(|k| c[k].as_f64().unwrap())
}

fn slab() -> Block {
    Block {
        support: true,
        ..cuboid([0.0, 0.0, -0.02], [0.15, 0.15, 0.02])
    }
}

/// Points of the pair (i, j) carrying a normal force above `floor` (N), in LMGC90.
fn lmgc_loaded(r: &Value, i: usize, j: usize, floor: f64) -> usize {
    r["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| {
            let b: Vec<usize> = c["bodies"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap() as usize - 1)
                .collect();
            ((b[0] == i && b[1] == j) || (b[0] == j && b[1] == i))
                && c["rn"].as_f64().unwrap() > floor
        })
        .count()
}

/// Points of the pair (i, j) carrying a normal force above `floor` (N), in grainkit.
fn our_loaded(s: &Scene, i: usize, j: usize, floor: f64) -> usize {
    s.contacts()
        .iter()
        .filter(|c| match (c.a, c.b) {
            (Entity::Grain(a), Entity::Grain(b)) => (a, b) == (i, j) || (a, b) == (j, i),
            _ => false,
        })
        .map(|c| c.normal_impulses().filter(|p| p / DT > floor).count())
        .sum()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn a_grain_resting_on_a_fixed_block_matches_lmgc90() {
    if !available() {
        return;
    }
    // A grainkit grain laid on its largest face, 0.1 mm above the block.
    let (v, faces) = grainkit_grain(4, 0, 40);
    let (area, n) = faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| v[i as usize]);
            let x = cross(sub(b, a), sub(c, a));
            (norm(x), normalize(x))
        })
        .fold((0.0, [0.0; 3]), |acc, x| if x.0 > acc.0 { x } else { acc });
    assert!(area > 0.0);
    let down = [0.0, 0.0, -1.0];
    let axis = cross(n, down);
    let q = if norm(axis) > 1e-12 {
        axis_angle(Vector3::from(axis), dot(n, down).clamp(-1.0, 1.0).acos())
    } else {
        axis_angle(Vector3::new(1.0, 0.0, 0.0), 0.0)
    };
    let rotated: Vec<Point3> = v
        .iter()
        .map(|&p| rotate(&q, &Vector3::from(p)).into())
        .collect();
    let zmin = rotated.iter().map(|p| p[2]).fold(f64::MAX, f64::min);
    let grain = Block {
        vertices: rotated
            .iter()
            .map(|p| [p[0], p[1], p[2] - zmin + 1e-4])
            .collect(),
        faces,
        support: false,
    };
    let base = Block {
        support: true,
        ..cuboid([0.0, 0.0, -0.01], [0.02, 0.02, 0.01])
    };
    let blocks = vec![base, grain];
    let steps = 600;
    let r = lmgc90(&blocks, None, steps, 0.3, GRAIN_ALERT, "sto");
    let s = run(grainkit_scene(&blocks, None, 0.3, GRAIN_ALERT), steps);
    let weight = s.grains[1].body.mass * G;
    let (fl, nl) = lmgc_force(&r, 0, 1);
    let (fo, no) = our_force(&s, 0, 1);
    let (ll, lo) = (
        lmgc_loaded(&r, 0, 1, 1e-3 * weight),
        our_loaded(&s, 0, 1, 1e-3 * weight),
    );
    let (zl, zo) = (centre(&r, 1)[2], s.grains[1].pose.position[2]);
    eprintln!(
        "rest: z {zo:.7} vs LMGC90 {zl:.7}; force {fo:.6} vs {fl:.6} (m g {weight:.6}); \
         points {no} vs {nl}, loaded {lo} vs {ll}"
    );
    assert!((zo - zl).abs() < 2e-5);
    assert!((fo - weight).abs() < 0.01 * weight && (fl - weight).abs() < 0.01 * weight);
    // The face's corners carry the weight in both codes (the largest face is a triangle).
    assert_eq!(lo, ll, "force-carrying points");
    assert_eq!(lo, 3);
    // Every vertex within the alert is a point in both (LMGC90 may hold fewer: it keeps the
    // vertices its common plane sees).
    assert!(nl >= ll && no >= nl, "points {no} vs LMGC90 {nl}");
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn a_pile_of_grains_poured_into_a_box_settles_as_in_lmgc90() {
    if !available() {
        return;
    }
    let blocks = pile();
    let steps = 1500;
    let r = lmgc90(&blocks, None, steps, 0.3, GRAIN_ALERT, "wti");
    let clock = std::time::Instant::now();
    let s = run(grainkit_scene(&blocks, None, 0.3, GRAIN_ALERT), steps);
    eprintln!(
        "pile benchmark (one thread each when run with RAYON_NUM_THREADS=1): {:.2e} s per step \
         in grainkit (with the energy audit), {:.2e} in LMGC90 (wti), {} vs {} contact points at \
         the end",
        clock.elapsed().as_secs_f64() / steps as f64,
        r["seconds"].as_f64().unwrap() / steps as f64,
        s.contacts().iter().map(|c| c.points.len()).sum::<usize>(),
        r["contacts"].as_array().unwrap().len()
    );
    let grains = 5..blocks.len();
    let weight: f64 = grains.clone().map(|i| s.grains[i].body.mass * G).sum();
    let volume: f64 = grains.clone().map(|i| s.grains[i].body.volume).sum();
    // What carries the pile: the floor (the walls hold the rest through friction).
    let held = |f: &dyn Fn(usize, usize) -> f64| -> f64 { grains.clone().map(|g| f(0, g)).sum() };
    let (hl, ho) = (
        held(&|w, g| lmgc_force(&r, w, g).0),
        held(&|w, g| our_force(&s, w, g).0),
    );
    let deepest = r["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| -c["gap"].as_f64().unwrap())
        .fold(0.0, f64::max);
    // Where it lies: the grains' mean height.
    let our_deepest = s
        .contacts()
        .iter()
        .flat_map(|c| c.gaps.iter().map(|g| -g))
        .fold(0.0, f64::max);
    let mean_z = |z: &dyn Fn(usize) -> f64| grains.clone().map(z).sum::<f64>() / 30.0;
    let (zl, zo) = (
        mean_z(&|i| centre(&r, i)[2]),
        mean_z(&|i| s.grains[i].pose.position[2]),
    );
    // The packing fraction of the layer whose height is twice the grains' mean height (a
    // robust height: the highest grain alone moves it by a grain); it follows from the mean
    // height, so the mean-height tolerance below bounds it (reported, not asserted twice).
    let rho = |z: f64| volume / (0.1 * 0.1 * 2.0 * z);
    // Contacts between grains (pairs with a force-carrying point).
    let pairs = |f: &dyn Fn(usize, usize) -> f64| {
        grains
            .clone()
            .flat_map(|i| grains.clone().filter(move |&j| j > i).map(move |j| (i, j)))
            .filter(|&(i, j)| f(i, j) > 1e-4 * weight)
            .count()
    };
    let (pl, po) = (
        pairs(&|i, j| lmgc_force(&r, i, j).0),
        pairs(&|i, j| our_force(&s, i, j).0),
    );
    let ke: f64 = s.kinetic_energy();
    eprintln!(
        "pile: held {ho:.4} vs LMGC90 {hl:.4} N (weight {weight:.4}); mean z {zo:.5} vs {zl:.5}; \
         rho {:.3} vs {:.3}; grain pairs in contact {po} vs {pl}; \
         K {ke:.2e} J; deepest overlap {our_deepest:.2e} vs LMGC90 {deepest:.2e} m",
        rho(zo),
        rho(zl)
    );
    // At rest, the floor carries the weight less what friction on the walls holds, the
    // same in both codes.
    assert!(
        (ho - weight).abs() < 0.05 * weight,
        "grainkit's floor holds {ho} of {weight}"
    );
    assert!(
        (hl - weight).abs() < 0.05 * weight,
        "LMGC90's floor holds {hl} of {weight}"
    );
    assert!((ho - hl).abs() < 0.02 * weight, "floor {ho} vs LMGC90 {hl}");
    assert!(
        ke < 1e-9 * weight * 0.02,
        "grainkit's pile still moves: K {ke}"
    );
    // A pile is chaotic: the grains' paths part after the first impacts, so the two piles
    // agree in what they are, not grain by grain: the mean height within a tenth of a
    // grain (2.5 mm; the packing fraction within about 0.04 with it), the contacting pairs
    // within 25 %.
    assert!((zo - zl).abs() < 2.5e-3, "mean z {zo} vs {zl}");
    assert!(
        (po as f64 - pl as f64).abs() <= 0.25 * pl as f64,
        "pairs {po} vs {pl}"
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn a_column_of_four_blocks_carries_the_same_forces_as_in_lmgc90() {
    if !available() {
        return;
    }
    let sizes = [0.02, 0.016, 0.012, 0.01];
    let mut z = 0.0;
    let mut blocks = vec![slab()];
    for (k, h) in sizes.iter().enumerate() {
        z += h + 2e-4;
        let off = 0.002 * k as f64;
        blocks.push(cuboid([off, -off, z], [*h, *h * 1.2, *h]));
        z += h;
    }
    let steps = 800;
    let r = lmgc90(&blocks, None, steps, 0.3, 1e-3, "sto");
    let s = run(grainkit_scene(&blocks, None, 0.3, 1e-3), steps);
    for i in 0..4 {
        let above: f64 = s.grains[i + 1..].iter().map(|g| g.body.mass * G).sum();
        let (fl, nl) = lmgc_force(&r, i, i + 1);
        let (fo, no) = our_force(&s, i, i + 1);
        let (zl, zo) = (centre(&r, i + 1)[2], s.grains[i + 1].pose.position[2]);
        eprintln!("column {i}-{}: force {fo:.6} vs LMGC90 {fl:.6} (weight above {above:.6}), points {no} vs {nl}, z {zo:.6} vs {zl:.6}", i + 1);
        assert!((fo - above).abs() < 0.01 * above && (fl - above).abs() < 0.01 * above);
        assert!((fo - fl).abs() < 0.01 * above);
        assert_eq!(no, nl);
        assert!((zo - zl).abs() < 2e-5);
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn blocks_pressed_by_a_force_driven_plate_match_lmgc90() {
    if !available() {
        return;
    }
    // Three blocks on the slab, a plate on top pushed down by 200 N (held in x, y, rotations).
    let mut blocks = vec![slab()];
    for (k, h) in [0.015, 0.014, 0.0145].iter().enumerate() {
        blocks.push(cuboid(
            [-0.05 + 0.05 * k as f64, 0.0, h + 1e-4],
            [0.012, 0.012, *h],
        ));
    }
    let top = 2.0 * 0.015 + 1e-3;
    let plate = cuboid([0.0, 0.0, top + 0.005], [0.1, 0.05, 0.005]);
    let plate_mass = DENSITY * 0.2 * 0.1 * 0.01;
    blocks.push(plate);
    let steps = 800;
    let r = lmgc90(&blocks, Some(200.0), steps, 0.3, 1e-3, "sto");
    // grainkit: the plate as a wall on rails (its lower face), the same mass, force and weight.
    let mut gk: Vec<Block> = blocks.into_iter().collect();
    gk.pop();
    let s = run(
        grainkit_scene(
            &gk,
            Some((top, plate_mass, 200.0 + plate_mass * G)),
            0.3,
            1e-3,
        ),
        steps,
    );
    let plate_l = centre(&r, 4)[2] - 0.005;
    let plate_o = s.walls[0].origin[2];
    eprintln!("pressed: plate face {plate_o:.6} vs LMGC90 {plate_l:.6}");
    assert!((plate_o - plate_l).abs() < 2e-5);
    let load = 200.0 + plate_mass * G;
    let floor_o: f64 = (1..4).map(|i| our_force(&s, 0, i).0).sum();
    let floor_l: f64 = (1..4).map(|i| lmgc_force(&r, 0, i).0).sum();
    let weights: f64 = s.grains[1..].iter().map(|g| g.body.mass * G).sum();
    eprintln!(
        "pressed: floor force {floor_o:.4} vs LMGC90 {floor_l:.4} (load {:.4})",
        load + weights
    );
    assert!((floor_o - (load + weights)).abs() < 0.01 * load);
    assert!((floor_l - (load + weights)).abs() < 0.01 * load);
}

/// What LMGC90's own readers make of the DATBOX in `dir` (tests/python/lmgc90_read_datbox.py),
/// or the message with which LMGC90 stopped.
fn lmgc90_reads(dir: &Path) -> Result<Value, String> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/lmgc90_read_datbox.py");
    let out = Command::new("python3")
        .arg(script)
        .arg(dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    if !out.status.success() {
        return Err(format!("{text}{}", String::from_utf8_lossy(&out.stderr)));
    }
    serde_json::from_str(text.lines().last().unwrap_or("")).map_err(|e| format!("{e}: {text}"))
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn lmgc90s_own_readers_read_the_decks_grainkit_writes() {
    if !available() {
        return;
    }
    use grainkit::dem::compression::{
        command_settings, deposit, prepare_grain, CompressionOptions,
    };
    // The reference DATBOX (LMGC90's pre-processor): LMGC90 reads it, the cube weighs ρ·(2 cm)³
    // (to the 8 digits of avrd).
    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lmgc90-datbox");
    let r = lmgc90_reads(&reference).unwrap();
    assert_eq!(
        (r["bodies"].as_u64(), r["polyr"].as_u64()),
        (Some(4), Some(2))
    );
    assert!((r["mass"][0].as_f64().unwrap() - 2700.0 * 8e-6).abs() < 1e-6 * 2700.0 * 8e-6);
    // A compression deck as `grainkit export lmgc90` writes it.
    let so = grainkit::synth::SynthOptions {
        resolution: 6,
        points: 50,
        ..grainkit::synth::SynthOptions::ellipsoid()
    };
    let bodies: Vec<Polyhedron> = (0..6)
        .map(|i| {
            let g = grainkit::synth::grain(3, i, &so).unwrap();
            let (v, f) = prepare_grain(&g.mesh, 60).unwrap().into_parts();
            let v = v.iter().map(|p| p.map(|x| x * 1e-3)).collect();
            Polyhedron::new(&TriMesh::new(v, f).unwrap(), DENSITY).unwrap()
        })
        .collect();
    let o = CompressionOptions {
        section: [0.2, 0.2],
        ..Default::default()
    };
    let scene = deposit(bodies, &o).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let datbox = dir.path().join("DATBOX");
    grainkit::dem::lmgc90::export_compression(&scene, &command_settings(&scene, &o), &datbox)
        .unwrap();
    let r = lmgc90_reads(dir.path()).unwrap();
    let n = scene.grains.len();
    assert_eq!(r["bodies"].as_u64(), Some(n as u64 + 2));
    assert_eq!(r["polyr"].as_u64(), Some(n as u64));
    // LMGC90's masses (Umas · 4π avrd³/3) are grainkit's, the upper plate's the wall's M.
    for (g, m) in scene.grains.iter().zip(r["mass"].as_array().unwrap()) {
        let m = m.as_f64().unwrap();
        assert!(
            (m - g.body.mass).abs() < 1e-6 * g.body.mass,
            "{m} vs {}",
            g.body.mass
        );
    }
    let WallMotion::Pushed { mass, .. } = scene.walls[1].motion else {
        panic!("the upper wall is pushed")
    };
    let plate = r["mass"][n + 1].as_f64().unwrap();
    assert!(
        (plate - mass).abs() < 1e-6 * mass,
        "plate {plate} vs {mass}"
    );
    // The scripts beside it are valid Python (pylmgc90 itself is not installable here).
    let compiled = Command::new("python3")
        .args(["-m", "py_compile", "command.py", "gen_sample.py"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        compiled.status.success(),
        "{}",
        String::from_utf8_lossy(&compiled.stderr)
    );
    // The consumer does refuse a bad file: the law name and fric= one field off (the layout
    // grainkit once wrote), and a node value one column off.
    let tact = std::fs::read_to_string(datbox.join("TACT_BEHAV.DAT")).unwrap();
    std::fs::write(
        datbox.join("TACT_BEHAV.DAT"),
        tact.replace(
            "IQS_CLB                         fric=",
            "IQS_CLB                fric=         ",
        ),
    )
    .unwrap();
    let e = lmgc90_reads(dir.path()).unwrap_err();
    assert!(e.contains("unknown"), "{e}");
    std::fs::write(datbox.join("TACT_BEHAV.DAT"), tact).unwrap();
    let b = std::fs::read_to_string(datbox.join("BODIES.DAT")).unwrap();
    std::fs::write(
        datbox.join("BODIES.DAT"),
        b.replacen(" NO6xx      1 ", " NO6xx       1 ", 1),
    )
    .unwrap();
    assert!(lmgc90_reads(dir.path()).is_err());
}

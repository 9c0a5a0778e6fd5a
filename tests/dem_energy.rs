//! Energy audit: in every scene the kinetic energy of grains and moving walls
//! stays below its initial value plus the work of gravity and of the forces pushing walls
//! (tolerance 1e-6 of that budget, see grainkit::dem::energy). Run in release (run-all.sh).

use grainkit::dem::body::{axis_angle, Polyhedron, Pose};
use grainkit::dem::compression::{deposit, prepare_grain, CompressionOptions};
use grainkit::dem::energy::Audit;
use grainkit::dem::scene::{Grain, Scene, SceneOptions, Wall, WallMotion};
use grainkit::dem::solver::NlgsOptions;
use grainkit::mesh::TriMesh;
use nalgebra::Vector3;

include!("common/frozen.rs");

/// `grainkit synth --seed S` grains, decimated to `faces` as `dem compress` prepares them,
/// frozen (see [`frozen_grains`]: whether the squeezed grain stays between the plates
/// depends on its shape).
fn synth_bodies(seed: u64, count: u64, points: usize, faces: usize) -> Vec<Polyhedron> {
    let o = grainkit::synth::SynthOptions {
        points,
        ..grainkit::synth::SynthOptions::ellipsoid()
    };
    let make = || {
        (0..count)
            .map(|i| {
                prepare_grain(&grainkit::synth::grain(seed, i, &o).unwrap().mesh, faces).unwrap()
            })
            .collect()
    };
    frozen_grains(&format!("synth_{seed}_{count}_{points}_{faces}"), make)
        .into_iter()
        .map(|m| {
            let (v, f) = m.into_parts();
            let v = v.iter().map(|p| p.map(|x| x * 1e-3)).collect();
            Polyhedron::new(&TriMesh::new(v, f).unwrap(), 2700.0).unwrap()
        })
        .collect()
}

/// Run `steps` steps under the audit; the largest excess and the final scene.
fn audited(mut scene: Scene, steps: usize) -> (Audit, Scene) {
    let mut audit = Audit::new(&scene);
    for _ in 0..steps {
        scene.step().unwrap();
        if let Err(e) = audit.record(&scene) {
            panic!("{e}");
        }
    }
    (audit, scene)
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn a_sparse_monolayer_under_a_pushed_wall_gains_no_energy_and_settles() {
    // The case: `grainkit synth --grains 30 --points 5000 --seed 5`,
    // `dem compress --count 30 --faces 50 --friction 0.3 --force 500` in the 30 × 30 cm cell:
    // the upper wall was thrown back up to z = 0.28 m and every grain ended a rattler.
    let bodies = synth_bodies(5, 30, 5000, 50);
    let o = CompressionOptions {
        friction: 0.3,
        force: 500.0,
        max_time: 4.0,
        // `dem compress`'s defaults: positions-only recovery, no velocity push-out.
        ..Default::default()
    };
    let scene = deposit(bodies, &o).unwrap();
    let h0 = scene.walls[1].origin[2];
    let mut audit = Audit::new(&scene);
    let mut s = scene;
    let r = grainkit::dem::compression::run(&mut s, &o, 50, |sc, _| audit.record(sc).map(|_| ()))
        .unwrap();
    let heights: Vec<f64> = r.samples.iter().map(|x| x.height).collect();
    let hmax = heights.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "monolayer: excess max {:.3e} J of budget {:.3e} J; height {h0:.4} -> {:.4} (max {hmax:.4}); \
         rho {:.4}, rattlers {:.2}, t {:.2} s, equilibrium {}",
        audit.max_excess,
        audit.initial + audit.max_work,
        heights.last().unwrap(),
        r.packing.solid_fraction,
        r.packing.rattler_fraction,
        r.time,
        r.equilibrium
    );
    // Pushed down by 500 N, the wall never rises above where it started, and comes to rest
    // on the tallest grains carrying F0 (a sparse monolayer: most grains stay rattlers).
    assert!(hmax <= h0 + 1e-9, "the wall rose to {hmax} from {h0}");
    assert!(r.equilibrium, "no equilibrium within {} s", o.max_time);
    assert!(
        (r.wall_forces[1] - 500.0).abs() < 10.0,
        "{:?}",
        r.wall_forces
    );
}

fn params(dt: f64, gravity: f64) -> SceneOptions {
    SceneOptions {
        solver: NlgsOptions {
            dt,
            ..Default::default()
        },
        alert: 1e-3,
        points: grainkit::dem::contact::PointRule::Tolerance(1e-3),
        friction: 0.3,
        gravity: Vector3::new(0.0, 0.0, -gravity),
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn a_grain_squeezed_by_a_2000_kg_wall_gains_no_energy() {
    let body = synth_bodies(2, 1, 400, 60).remove(0);
    let r = body.radius;
    let grain = Grain::at_rest(
        body,
        Pose {
            position: Vector3::new(0.0, 0.0, r),
            orientation: axis_angle(Vector3::new(1.0, 2.0, 3.0), 0.7),
        },
    );
    let floor = Wall {
        origin: Vector3::zeros(),
        normal: Vector3::new(0.0, 0.0, 1.0),
        motion: WallMotion::Fixed,
        velocity: 0.0,
        friction: 0.3,
    };
    let lid = Wall {
        origin: Vector3::new(0.0, 0.0, 2.0 * r + 1e-3),
        normal: Vector3::new(0.0, 0.0, -1.0),
        motion: WallMotion::Pushed {
            mass: 2000.0,
            force: 2e5,
        },
        velocity: 0.5,
        friction: 0.3,
    };
    let scene = Scene::new(vec![grain], vec![floor, lid], None, params(1e-4, 9.81)).unwrap();
    let (audit, s) = audited(scene, 3000);
    eprintln!(
        "squeeze: excess max {:.3e} J of {:.3e} J, lid at {:.5} m, grain speed {:.2e} m/s",
        audit.max_excess,
        audit.initial + audit.max_work,
        s.walls[1].origin[2],
        s.grains[0].velocity.norm()
    );
    // The grain is held between the plates, not shot out.
    let p = s.grains[0].pose.position;
    assert!(
        p[0].hypot(p[1]) < 2.0 * r && s.walls[1].origin[2] > 0.0,
        "{p:?}"
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn a_sparse_gas_of_grains_in_a_box_gains_no_energy() {
    // Grains thrown at 1 m/s in random directions in a closed box without gravity: they
    // collide with each other and the six walls; the energy can only fall.
    let bodies = synth_bodies(9, 20, 400, 40);
    let mut rng = grainkit::random::stream(4, 0);
    use rand::Rng;
    let l = 0.25;
    let grains: Vec<Grain> = bodies
        .into_iter()
        .enumerate()
        .map(|(i, b)| {
            let p = [
                0.05 + 0.05 * (i % 4) as f64,
                0.05 + 0.05 * ((i / 4) % 4) as f64,
                0.06 + 0.08 * (i / 16) as f64,
            ];
            let mut g = Grain::at_rest(
                b,
                Pose {
                    position: p.into(),
                    orientation: axis_angle(Vector3::new(1.0, 0.0, 1.0), i as f64),
                },
            );
            let d: [f64; 3] = [
                rng.gen::<f64>() - 0.5,
                rng.gen::<f64>() - 0.5,
                rng.gen::<f64>() - 0.5,
            ];
            let n = grainkit::kernel::vector::norm(d);
            g.velocity = d.map(|x| x / n).into();
            g.spin = Vector3::new(rng.gen::<f64>() * 10.0, 0.0, rng.gen::<f64>() * 10.0);
            g
        })
        .collect();
    let wall = |origin: [f64; 3], normal: [f64; 3]| Wall {
        origin: origin.into(),
        normal: normal.into(),
        motion: WallMotion::Fixed,
        velocity: 0.0,
        friction: 0.3,
    };
    let walls = vec![
        wall([0.0; 3], [1.0, 0.0, 0.0]),
        wall([0.0; 3], [0.0, 1.0, 0.0]),
        wall([0.0; 3], [0.0, 0.0, 1.0]),
        wall([l; 3], [-1.0, 0.0, 0.0]),
        wall([l; 3], [0.0, -1.0, 0.0]),
        wall([l; 3], [0.0, 0.0, -1.0]),
    ];
    let scene = Scene::new(grains, walls, None, params(2e-4, 0.0)).unwrap();
    let e0 = scene.kinetic_energy();
    let (audit, s) = audited(scene, 5000);
    eprintln!(
        "gas: E {:.4e} -> {:.4e} J, excess max {:.3e} J",
        e0,
        s.kinetic_energy(),
        audit.max_excess
    );
    assert!(s.kinetic_energy() < e0);
    for g in &s.grains {
        assert!(
            g.pose.position.iter().all(|&x| (0.0..=l).contains(&x)),
            "a grain left the box"
        );
    }
}

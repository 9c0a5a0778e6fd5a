//! The NSCD solver against mechanics known in closed form: a block resting on a plane, a block
//! on an incline below and above the friction angle, a free two-body impact, a loaded column.

use grainkit::dem::body::{axis_angle, rotate, Polyhedron, Pose};
use grainkit::dem::scene::{Entity, Grain, Scene, SceneOptions, Wall};
use grainkit::dem::solver::NlgsOptions;
use grainkit::mesh::primitives::cuboid;
use nalgebra::{UnitQuaternion, Vector3};

const SIDE: f64 = 0.1;
const RHO: f64 = 2700.0;
const G: f64 = 9.81;

fn block() -> Polyhedron {
    Polyhedron::new(&cuboid(SIDE, SIDE, SIDE), RHO).unwrap()
}

fn params(gravity: [f64; 3], friction: f64) -> SceneOptions {
    SceneOptions {
        solver: NlgsOptions {
            dt: 1e-3,
            theta: 0.5,
            tolerance: 1e-12,
            max_iterations: 2000,
            max_correction: 1e-6,
            velocity_recovery: false,
        },
        alert: 1e-3,
        points: grainkit::dem::contact::PointRule::Tolerance(1e-6),
        friction,
        gravity: gravity.into(),
    }
}

fn floor(friction: f64) -> Wall {
    Wall::floor(friction)
}

fn at(z: f64) -> Pose {
    Pose {
        position: Vector3::new(0.0, 0.0, z),
        orientation: UnitQuaternion::identity(),
    }
}

#[test]
fn a_block_rests_on_a_plane_without_drift_and_with_the_exact_reaction() {
    let b = block();
    let m = b.mass;
    let grains = vec![Grain::at_rest(b, at(SIDE / 2.0))];
    let mut s = Scene::new(grains, vec![floor(0.0)], None, params([0.0, 0.0, -G], 0.0)).unwrap();
    for _ in 0..1000 {
        let r = s.step().unwrap();
        assert!(r.nlgs.converged);
    }
    let z = s.grains[0].pose.position[2];
    assert!((z - SIDE / 2.0).abs() < 1e-12, "drift {}", z - SIDE / 2.0);
    // At rest to the solver's tolerance.
    assert!(
        s.grains[0].velocity.iter().all(|v| v.abs() < 1e-9),
        "{:?}",
        s.grains[0].velocity
    );
    let f = s.wall_forces()[0];
    assert!(
        (f - m * G).abs() < 1e-9 * m * G,
        "reaction {f} vs {}",
        m * G
    );
    // Four corners carry it (how they share it is hyperstatic: any split is a solution).
    let c = &s.contacts()[0];
    assert_eq!(c.points.len(), 4);
    assert!(c.normal_impulses().all(|rn| rn >= 0.0));
}

/// Speed along the slope after `steps` steps of a block on a plane tilted by `alpha`
/// (gravity tilted instead), friction `mu`.
fn incline(alpha: f64, mu: f64, steps: usize) -> ([f64; 3], f64) {
    let grains = vec![Grain::at_rest(block(), at(SIDE / 2.0))];
    let g = [G * alpha.sin(), 0.0, -G * alpha.cos()];
    let mut s = Scene::new(grains, vec![floor(mu)], None, params(g, 0.0)).unwrap();
    for _ in 0..steps {
        s.step().unwrap();
    }
    (s.grains[0].velocity.into(), s.grains[0].pose.position[2])
}

#[test]
fn a_block_on_an_incline_sticks_below_the_friction_angle_and_slides_above() {
    let mu: f64 = 0.5;
    let angle = mu.atan();
    // 20° < 26.57°: sticks.
    let (v, z) = incline(angle - 6.5_f64.to_radians(), mu, 500);
    assert!(
        v.iter().all(|x| x.abs() < 1e-10),
        "stuck block moves: {v:?}"
    );
    assert!((z - SIDE / 2.0).abs() < 1e-12);
    // Just below the angle, still stuck.
    let (v, _) = incline(angle - 0.5_f64.to_radians(), mu, 500);
    assert!(v[0].abs() < 1e-10, "{v:?}");
    // 35°: slides with a = g (sin α − μ cos α), stays on the plane, does not tip.
    let alpha = 35_f64.to_radians();
    let steps = 500;
    let (v, z) = incline(alpha, mu, steps);
    let a = G * (alpha.sin() - mu * alpha.cos());
    let t = steps as f64 * 1e-3;
    assert!(
        (v[0] - a * t).abs() < 1e-9 * a * t,
        "v {} vs {}",
        v[0],
        a * t
    );
    assert!(v[1].abs() < 1e-9 && v[2].abs() < 1e-9, "{v:?}");
    assert!((z - SIDE / 2.0).abs() < 1e-12);
    // Frictionless: a = g sin α.
    let (v, _) = incline(alpha, 0.0, steps);
    assert!((v[0] - G * alpha.sin() * t).abs() < 1e-9);
}

fn momenta(s: &Scene) -> ([f64; 3], [f64; 3], f64) {
    let mut p = [0.0; 3];
    let mut l = [0.0; 3];
    for g in &s.grains {
        let m = g.body.mass;
        let x = g.pose.position;
        let v = g.velocity;
        // Spin momentum R I Rᵀ ω.
        let q = g.pose.orientation;
        let wb = rotate(&q.conjugate(), &g.spin);
        let lb = Vector3::new(
            g.body.inertia[0] * wb[0],
            g.body.inertia[1] * wb[1],
            g.body.inertia[2] * wb[2],
        );
        let lw = rotate(&q, &lb);
        for k in 0..3 {
            p[k] += m * v[k];
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            l[k] += m * (x[i] * v[j] - x[j] * v[i]) + lw[k];
        }
    }
    (p, l, s.kinetic_energy())
}

/// Two blocks meeting off-centre with spin; returns the relative changes of linear and angular
/// momentum and the kinetic energy before and after.
fn impact(dt: f64) -> (f64, f64, f64, f64) {
    let b = block();
    let g1 = Grain::at_rest(b.clone(), at(0.0));
    let mut g2 = Grain::at_rest(
        b,
        Pose {
            position: Vector3::new(0.03, 0.02, 0.2),
            orientation: axis_angle(Vector3::new(1.0, 0.3, 0.0), 0.4),
        },
    );
    g2.velocity = Vector3::new(0.1, 0.0, -2.0);
    g2.spin = Vector3::new(0.5, -1.0, 2.0);
    let mut p = params([0.0; 3], 0.3);
    p.solver.dt = dt;
    let mut s = Scene::new(vec![g1, g2], vec![], None, p).unwrap();
    let (p0, l0, e0) = momenta(&s);
    let mut touched = false;
    for _ in 0..(0.2 / dt).round() as usize {
        s.step().unwrap();
        touched |= s
            .contacts()
            .iter()
            .any(|c| c.normal_impulses().any(|r| r > 0.0));
        // Never interpenetrating beyond the θ-scheme's step.
        // Never interpenetrating beyond one step's travel.
        assert!(s
            .contacts()
            .iter()
            .all(|c| c.gaps.iter().all(|g| *g > -2.0 * dt)));
    }
    assert!(touched, "the bodies never met");
    let (p1, l1, e1) = momenta(&s);
    let rel = |a: [f64; 3], b: [f64; 3]| {
        let d: f64 = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
        d / a.iter().map(|x| x * x).sum::<f64>().sqrt()
    };
    (rel(p0, p1), rel(l0, l1), e0, e1)
}

#[test]
fn a_free_two_body_impact_conserves_momentum_and_dissipates_energy() {
    let (dp, dl, e0, e1) = impact(1e-3);
    // Equal and opposite impulses: linear momentum is exact.
    assert!(dp < 1e-12, "linear momentum changes by {dp}");
    assert!(e1 < e0, "energy {e0} → {e1}");
    // Angular momentum about the origin is exact in the impulses; the θ-scheme's end-of-step
    // positions and the explicit gyroscopic term change it to first order in h.
    let (dp4, dl4, _, _) = impact(2.5e-4);
    assert!(dp4 < 1e-12);
    assert!(
        dl < 0.05 && dl4 < dl / 3.0,
        "angular momentum error {dl} at h, {dl4} at h/4"
    );
}

#[test]
fn a_column_of_stacked_blocks_carries_the_load() {
    let n = 4;
    let grains: Vec<Grain> = (0..n)
        .map(|k| Grain::at_rest(block(), at(SIDE / 2.0 + k as f64 * SIDE)))
        .collect();
    let m = grains[0].body.mass;
    let mut s = Scene::new(grains, vec![floor(0.0)], None, params([0.0, 0.0, -G], 0.3)).unwrap();
    for _ in 0..300 {
        assert!(s.step().unwrap().nlgs.converged);
    }
    let f = s.wall_forces()[0];
    assert!((f - n as f64 * m * G).abs() < 1e-8 * f, "{f}");
    for (k, g) in s.grains.iter().enumerate() {
        let z = SIDE / 2.0 + k as f64 * SIDE;
        assert!((g.pose.position[2] - z).abs() < 1e-10, "block {k} drifts");
    }
    // Interface k–(k+1) carries the weight of the n − k − 1 blocks above.
    for c in s.contacts() {
        if let (Entity::Grain(a), Entity::Grain(b)) = (c.a, c.b) {
            assert_eq!(b, a + 1);
            let load: f64 = c.normal_impulses().sum::<f64>() / 1e-3;
            let above = (n - b) as f64 * m * G;
            assert!(
                (load - above).abs() < 1e-8 * above,
                "{a}-{b}: {load} vs {above}"
            );
        }
    }
}

#[test]
fn a_row_of_columns_swept_in_slabs_carries_the_load_the_same_on_any_thread_count() {
    // Twelve columns of three blocks side by side, 0.5 mm apart (within the alert distance:
    // open contacts across them, no load; touching, the corners' edge contacts would take
    // a diagonal normal) in a periodic cell 1.206 m long: wide enough for the solver's
    // slabs, so the sweeps run side by side, the points across slab boundaries in their own
    // phase. Each interface carries
    // the weight above it as in the single column, and one and two threads give the same
    // bits.
    let (columns, high) = (12, 3);
    const PITCH: f64 = SIDE + 5e-4;
    let run = |threads: usize| {
        let grains: Vec<Grain> = (0..columns * high)
            .map(|k| {
                let mut pose = at(SIDE / 2.0 + (k % high) as f64 * SIDE);
                pose.position[0] = PITCH * ((k / high) as f64 + 0.5);
                Grain::at_rest(block(), pose)
            })
            .collect();
        let cell = grainkit::dem::broad::PeriodicCell {
            lx: columns as f64 * PITCH,
            ly: 0.4,
        };
        let p = params([0.0, 0.0, -G], 0.3);
        let mut s = Scene::new(grains, vec![floor(0.0)], Some(cell), p).unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            for _ in 0..200 {
                let r = s.step().unwrap();
                assert!(r.nlgs.converged, "{r:?}");
                assert_eq!(r.slabs, 4);
            }
        });
        s
    };
    let s = run(2);
    let m = s.grains[0].body.mass;
    let f = s.wall_forces()[0];
    let weight = (columns * high) as f64 * m * G;
    assert!((f - weight).abs() < 1e-8 * weight, "{f} vs {weight}");
    let mut across = 0;
    for c in s.contacts() {
        if let (Entity::Grain(a), Entity::Grain(b)) = (c.a, c.b) {
            let load: f64 = c.normal_impulses().sum::<f64>() / 1e-3;
            if a / high != b / high {
                across += 1;
                assert!(load.abs() < 1e-9 * m * G, "{a}-{b} across columns: {load}");
                continue;
            }
            assert_eq!(b, a + 1);
            let above = (high - b % high) as f64 * m * G;
            assert!(
                (load - above).abs() < 1e-8 * above,
                "{a}-{b}: {load} vs {above}"
            );
        }
    }
    assert!(across >= columns * high, "{across} contacts across columns");
    let one = run(1);
    for (x, y) in s.grains.iter().zip(&one.grains) {
        assert_eq!(x.pose, y.pose);
        assert_eq!(x.velocity.map(f64::to_bits), y.velocity.map(f64::to_bits));
    }
}

#[test]
fn a_compression_deck_reads_back_to_the_same_scene() {
    use grainkit::dem::compression::{
        command_settings, deposit, prepare_grain, CompressionOptions,
    };
    use grainkit::dem::lmgc90::convert::{scene_from_deck, RunOptions};
    use grainkit::dem::lmgc90::{export_compression, read::read_datbox, Contactor};
    use grainkit::dem::scene::WallMotion;
    use grainkit::mesh::TriMesh;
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
            Polyhedron::new(&TriMesh::new(v, f).unwrap(), 2700.0).unwrap()
        })
        .collect();
    let o = CompressionOptions {
        section: [0.2, 0.2],
        friction: 0.3,
        ..Default::default()
    };
    let scene = deposit(bodies, &o).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let datbox = dir.path().join("DATBOX");
    export_compression(&scene, &command_settings(&scene, &o), &datbox).unwrap();
    let deck = read_datbox(&datbox).unwrap();
    assert_eq!(deck.bodies.len(), scene.grains.len() + 2);
    // Every grain's world vertices (node + frame · POLYR vertex) where the scene has them, to
    // the 8 significant digits written (the deposited grains sit anywhere, not on a lattice).
    for (g, b) in scene.grains.iter().zip(&deck.bodies) {
        let Contactor::Polyr {
            vertices, faces, ..
        } = &b.contactor
        else {
            panic!("grain written as a plate")
        };
        for (v, w) in g.body.world_vertices(&g.pose).iter().zip(vertices) {
            let x = b.to_world(*w);
            for k in 0..3 {
                // Each term to its 8 significant digits (half a unit in the 8th: 5e-8).
                let tol = 5e-8 * (b.node[k].abs() + x[k].abs()) + 1e-15;
                let e = v[k] - (b.node[k] + x[k]);
                assert!(e.abs() <= tol, "{v:?} vs {:?} + {x:?}: {e:e}", b.node);
            }
        }
        let faces: Vec<[u32; 3]> = faces.iter().map(|f| f.map(|i| i as u32 - 1)).collect();
        assert_eq!(faces, g.body.faces);
        // LMGC90's mass: Umas · 4π avrd³/3.
        let m = 2700.0 * 4.0 / 3.0 * std::f64::consts::PI * b.avrd.powi(3);
        assert!((m - g.body.mass).abs() < 1e-6 * g.body.mass);
    }
    // The plates: their contact faces on the wall planes, the upper one as heavy as the wall.
    let back = scene_from_deck(
        &deck,
        &RunOptions {
            solver: scene.params.solver,
            points: scene.params.points,
            gravity: None,
            cell: scene.cell,
        },
    )
    .unwrap();
    for (a, b) in scene.walls.iter().zip(&back.scene.walls) {
        // The same plane: normal and offset along it.
        let offset =
            |w: &grainkit::dem::scene::Wall| (0..3).map(|k| w.origin[k] * w.normal[k]).sum::<f64>();
        assert!((0..3).all(|k| (a.normal[k] - b.normal[k]).abs() < 1e-12));
        assert!((offset(a) - offset(b)).abs() < 1e-9, "{a:?} vs {b:?}");
        match (a.motion, b.motion) {
            (WallMotion::Fixed, WallMotion::Fixed) => {}
            (
                WallMotion::Pushed {
                    mass: m1,
                    force: f1,
                },
                WallMotion::Pushed {
                    mass: m2,
                    force: f2,
                },
            ) => {
                assert!((m1 - m2).abs() < 1e-6 * m1, "plate mass {m2} vs {m1}");
                assert!((f1 - f2).abs() < 1e-9 * f1);
            }
            m => panic!("{m:?}"),
        }
    }
    for (a, b) in scene.grains.iter().zip(&back.scene.grains) {
        for (v, w) in a
            .body
            .world_vertices(&a.pose)
            .iter()
            .zip(b.body.world_vertices(&b.pose))
        {
            // To the deck's 8 significant digits (positions up to the cell's 0.2 m).
            assert!(
                (0..3).all(|k| (v[k] - w[k]).abs() < 5e-8 * 0.25),
                "{v:?} vs {w:?}"
            );
        }
    }
    assert_eq!(back.scene.params.friction, 0.3);
    let command = std::fs::read_to_string(dir.path().join("command.py")).unwrap();
    assert!(command.contains("SetPeriodicCondition(xperiod=LX, yperiod=LY)"));
    assert!(command.contains("DT, THETA = 2e-4, 5e-1"), "{command}");
    let py = std::fs::read_to_string(dir.path().join("gen_sample.py")).unwrap();
    assert_eq!(py.matches("bodies += b").count(), deck.bodies.len());
    assert_eq!(py.matches("pre.rigidPlan(").count(), 2);
}

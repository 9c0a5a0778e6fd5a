//! The NSCD solver against mechanics known in closed form: a block resting on a plane, a block
//! on an incline below and above the friction angle, a free two-body impact, a loaded column.

use grainkit::dem::body::{Polyhedron, Pose, Quaternion};
use grainkit::dem::scene::{Entity, Grain, Scene, SceneParams, Wall, WallMotion};
use grainkit::dem::solver::NlgsParams;
use grainkit::mesh::primitives::cuboid;

const SIDE: f64 = 0.1;
const RHO: f64 = 2700.0;
const G: f64 = 9.81;

fn block() -> Polyhedron {
    Polyhedron::new(&cuboid(SIDE, SIDE, SIDE), RHO).unwrap()
}

fn params(gravity: [f64; 3], friction: f64) -> SceneParams {
    SceneParams {
        solver: NlgsParams {
            dt: 1e-3,
            theta: 0.5,
            tolerance: 1e-12,
            max_iterations: 2000,
            max_correction: 1e-6,
        },
        alert: 1e-3,
        feature_tolerance: 1e-6,
        friction,
        gravity,
    }
}

fn floor(friction: f64) -> Wall {
    Wall {
        origin: [0.0; 3],
        normal: [0.0, 0.0, 1.0],
        motion: WallMotion::Fixed,
        velocity: 0.0,
        friction,
    }
}

fn at(z: f64) -> Pose {
    Pose {
        position: [0.0, 0.0, z],
        orientation: Quaternion::IDENTITY,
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
    (s.grains[0].velocity, s.grains[0].pose.position[2])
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
        let wb = q.conjugate().rotate(g.spin);
        let lb = [
            g.body.inertia[0] * wb[0],
            g.body.inertia[1] * wb[1],
            g.body.inertia[2] * wb[2],
        ];
        let lw = q.rotate(lb);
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
            position: [0.03, 0.02, 0.2],
            orientation: Quaternion::from_axis_angle([1.0, 0.3, 0.0], 0.4),
        },
    );
    g2.velocity = [0.1, 0.0, -2.0];
    g2.spin = [0.5, -1.0, 2.0];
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
fn an_lmgc90_datbox_parses_back_to_the_bodies() {
    use grainkit::dem::compression::{deposit, prepare_grain, CompressionOptions};
    use grainkit::dem::lmgc90::{read_bodies, write_datbox};
    use grainkit::mesh::TriMesh;
    let so = grainkit::synth::SynthOptions {
        resolution: 6,
        points: 50,
        ..Default::default()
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
    write_datbox(&scene, 2700.0, &datbox).unwrap();
    let text = std::fs::read_to_string(datbox.join("BODIES.DAT")).unwrap();
    let back = read_bodies(&text).unwrap();
    assert_eq!(back.len(), scene.grains.len() + 2);
    for (g, b) in scene.grains.iter().zip(&back) {
        assert_eq!(b.color, "BLEUx");
        assert_eq!(b.vertices.len(), g.body.vertices.len());
        // World vertices: node + POLYR vertex, to the 8 significant digits written.
        for (v, w) in g.body.world_vertices(&g.pose).iter().zip(&b.vertices) {
            for k in 0..3 {
                assert!((v[k] - (b.node[k] + w[k])).abs() < 1e-9, "{v:?} vs {w:?}");
            }
        }
        let faces: Vec<[u32; 3]> = b.faces.iter().map(|f| f.map(|i| i as u32 - 1)).collect();
        assert_eq!(faces, g.body.faces);
        // What LMGC90 recomputes from the POLYR: our volume, centroid at the node.
        let m = grainkit::geometry::mass::mass_properties(
            &TriMesh::new(b.vertices.clone(), faces).unwrap(),
        )
        .unwrap();
        assert!((m.volume - g.body.volume).abs() < 1e-6 * g.body.volume);
        assert!(m.centroid.iter().all(|c| c.abs() < 1e-9));
    }
    let walls = &back[scene.grains.len()..];
    assert!(walls
        .iter()
        .all(|w| w.color == "WALLx" && w.faces.len() == 12));
    // The bottom box's top face is the bottom wall plane; the top box's bottom face the top.
    let zmax = |b: &grainkit::dem::lmgc90::DatBody| {
        b.vertices
            .iter()
            .map(|v| b.node[2] + v[2])
            .fold(f64::MIN, f64::max)
    };
    let zmin = |b: &grainkit::dem::lmgc90::DatBody| {
        b.vertices
            .iter()
            .map(|v| b.node[2] + v[2])
            .fold(f64::MAX, f64::min)
    };
    assert!(zmax(&walls[0]).abs() < 1e-9);
    assert!((zmin(&walls[1]) - scene.walls[1].origin[2]).abs() < 1e-9);
    let drv = std::fs::read_to_string(datbox.join("DRV_DOF.DAT")).unwrap();
    let force = drv
        .lines()
        .find(|l| l.trim_start().starts_with("force"))
        .unwrap();
    assert!(
        force.contains("-5.0000000E2") && force.split_whitespace().nth(1) == Some("3"),
        "{drv}"
    );
    let tact = std::fs::read_to_string(datbox.join("TACT_BEHAV.DAT")).unwrap();
    assert!(
        tact.contains("IQS_CLB") && tact.contains("fric=  3.0000000E-1"),
        "{tact}"
    );
    for f in ["DOF.INI", "BULK_BEHAV.DAT", "MODELS.DAT"] {
        assert!(datbox.join(f).is_file());
    }
    let py = std::fs::read_to_string(dir.path().join("gen_sample.py")).unwrap();
    assert_eq!(py.matches("bodies.addAvatar(b)").count(), back.len());
    // Malformed input is an error with its line, not a panic.
    assert!(read_bodies("$bdyty\n RBDY3 1\n$tacty\n POLYR 1 color BLEUx nb_vertex= 1 nb_faces= 1\n ver1= 9 ver2= 1 ver3= 1\n").is_err());
    assert!(read_bodies("$bdyty\n RBDY3 1\n").is_err());
}

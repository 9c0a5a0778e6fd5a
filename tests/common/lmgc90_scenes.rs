//! The scenes that run in both grainkit and LMGC90 (the `compas_lmgc90` wheel, driven by
//! tests/python/compas_lmgc90_scene.py): blocks and grains as LMGC90 POLYR bodies and as
//! grainkit grains, with the same dt, θ, friction, alert and gravity. Shared by the
//! cross-checks (tests/lmgc90_compas.rs) and the per-step benchmark
//! (benches/dem_vs_lmgc90.rs), each of which includes it by path.
#![allow(dead_code)] // each includer uses a part

use grainkit::dem::body::{axis_angle, rotate, Polyhedron, Pose};
use grainkit::dem::scene::{Grain, Scene, SceneOptions, Wall, WallMotion};
use grainkit::dem::solver::NlgsOptions;
use grainkit::kernel::vector::{normalize, sub};
use grainkit::mesh::{Point3, TriMesh};
use nalgebra::Vector3;
use serde_json::{json, Value};
use std::path::Path;
use std::process::Command;

pub const DT: f64 = 1e-3;
pub const G: f64 = 9.81;
pub const DENSITY: f64 = 2700.0;

/// A block: world vertices, triangles, held or free (or pushed along z by a force).
pub struct Block {
    pub vertices: Vec<Point3>,
    pub faces: Vec<[u32; 3]>,
    pub support: bool,
}

pub fn cuboid(c: Point3, h: Point3) -> Block {
    let vertices = (0..8)
        .map(|i| {
            let s = |b: usize| if i >> b & 1 == 1 { 1.0 } else { -1.0 };
            [c[0] + s(0) * h[0], c[1] + s(1) * h[1], c[2] + s(2) * h[2]]
        })
        .collect();
    let faces = vec![
        [0, 2, 3],
        [0, 3, 1],
        [4, 5, 7],
        [4, 7, 6],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    Block {
        vertices,
        faces,
        support: false,
    }
}

pub fn available() -> bool {
    let ok = Command::new("python3")
        .args(["-c", "import compas_lmgc90.solver"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !ok && std::env::var_os("GRAINKIT_REQUIRE_LMGC90").is_some() {
        panic!("compas_lmgc90 is required (GRAINKIT_REQUIRE_LMGC90) but python3 cannot import it");
    }
    if !ok {
        eprintln!("compas_lmgc90 not importable: LMGC90 cross-checks skipped");
    }
    ok
}

/// The scene in LMGC90: final centres and contact points (bodies, rn as a force, gap).
pub fn lmgc90(
    blocks: &[Block],
    plate_force: Option<f64>,
    steps: usize,
    friction: f64,
    alert: f64,
    detection: &str,
) -> Value {
    lmgc90_with(
        blocks,
        plate_force,
        steps,
        friction,
        alert,
        detection,
        json!({}),
        &[],
    )
}

/// [`lmgc90`] with more scene keys (`extra`, merged into the scene: "nlgs", "profile"; see
/// tests/python/compas_lmgc90_scene.py) and environment variables for python.
#[allow(clippy::too_many_arguments)]
pub fn lmgc90_with(
    blocks: &[Block],
    plate_force: Option<f64>,
    steps: usize,
    friction: f64,
    alert: f64,
    detection: &str,
    extra: Value,
    env: &[(&str, &str)],
) -> Value {
    let mut bj: Vec<Value> = blocks
        .iter()
        .map(|b| json!({"vertices": b.vertices, "faces": b.faces, "support": b.support}))
        .collect();
    if let (Some(f), Some(last)) = (plate_force, bj.last_mut()) {
        last["force"] = json!([0.0, 0.0, -f]);
    }
    let mut scene = json!({"dt": DT, "theta": 0.5, "steps": steps, "friction": friction,
                       "alert": alert, "density": DENSITY, "blocks": bj,
                       "detection": detection});
    if let (Some(s), Some(e)) = (scene.as_object_mut(), extra.as_object()) {
        s.extend(e.clone());
    }
    let dir = tempfile::tempdir().unwrap();
    let (input, output) = (
        dir.path().join("scene.json"),
        dir.path().join("result.json"),
    );
    std::fs::write(&input, scene.to_string()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/compas_lmgc90_scene.py");
    let out = Command::new("python3")
        .arg(script)
        .arg(&input)
        .arg(&output)
        .envs(env.iter().copied())
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(output).unwrap()).unwrap()
}

pub fn body(b: &Block) -> (Polyhedron, Pose) {
    let p = Polyhedron::new(
        &TriMesh::new(b.vertices.clone(), b.faces.clone()).unwrap(),
        DENSITY,
    )
    .unwrap();
    let pose = p.initial_pose;
    (p, pose)
}

/// The scene in grainkit: blocks as grains (supports fixed); a pushed plate as a wall.
pub fn grainkit_scene(
    blocks: &[Block],
    plate: Option<(f64, f64, f64)>,
    friction: f64,
    alert: f64,
) -> Scene {
    let grains = blocks
        .iter()
        .map(|b| {
            let (p, pose) = body(b);
            if b.support {
                Grain::fixed(p, pose)
            } else {
                Grain::at_rest(p, pose)
            }
        })
        .collect();
    let walls = plate
        .map(|(z, mass, force)| {
            vec![Wall {
                origin: Vector3::new(0.0, 0.0, z),
                normal: Vector3::new(0.0, 0.0, -1.0),
                motion: WallMotion::Pushed { mass, force },
                velocity: 0.0,
                friction,
            }]
        })
        .unwrap_or_default();
    let params = SceneOptions {
        solver: NlgsOptions {
            dt: DT,
            theta: 0.5,
            tolerance: 1.666e-5,
            max_iterations: 1000,
            max_correction: 0.0,
            velocity_recovery: false,
        },
        alert,
        points: grainkit::dem::contact::PointRule::Tolerance(1e-3),
        friction,
        gravity: Vector3::new(0.0, 0.0, -G),
    };
    Scene::new(grains, walls, None, params).unwrap()
}

pub fn run(mut s: Scene, steps: usize) -> Scene {
    let mut audit = grainkit::dem::energy::Audit::new(&s);
    for _ in 0..steps {
        s.step().unwrap();
        audit.record(&s).unwrap();
    }
    s
}

include!("frozen.rs");

/// A grainkit grain (synth seed, index; `faces` after `prepare_grain`) in metres, centred on
/// its vertex mean.
pub fn grainkit_grain(seed: u64, index: u64, faces: usize) -> (Vec<Point3>, Vec<[u32; 3]>) {
    let so = grainkit::synth::SynthOptions {
        resolution: 6,
        points: 200,
        ..grainkit::synth::SynthOptions::ellipsoid()
    };
    // Frozen (see `frozen_grains`: the pile's floor load moves with the grains' shapes).
    let m = frozen_grains(&format!("lmgc90_{seed}_{index}_{faces}"), || {
        let g = grainkit::synth::grain(seed, index, &so).unwrap();
        vec![grainkit::dem::compression::prepare_grain(&g.mesh, faces).unwrap()]
    })
    .remove(0);
    let v: Vec<Point3> = m.vertices().iter().map(|p| p.map(|x| x * 1e-3)).collect();
    let n = v.len() as f64;
    let c = [0, 1, 2].map(|k| v.iter().map(|p| p[k]).sum::<f64>() / n);
    (v.iter().map(|p| sub(*p, c)).collect(), m.faces().to_vec())
}

/// The alert distance of the grain scenes. compas_lmgc90 detects with PRPRx's "STO" method,
/// which finds a face resting on a face and nothing else: a block turned by 0.3 rad, or any
/// grain falling vertex first, falls through the floor (measured). The grain laid on its
/// face below is detected from an alert of 3 mm (at 1 and 2 mm it falls through too); the
/// pile runs LMGC90's triangle-intersection detection instead (tests/python/
/// compas_lmgc90_scene.py, "wti"), which does find vertices and edges but lets grains
/// overlap by up to 2.8 mm before it pushes back. Both codes use the same alert; each holds
/// every vertex within it.
pub const GRAIN_ALERT: f64 = 5e-3;

/// 30 grainkit grains poured into a box of fixed blocks: a floor and four walls.
pub fn pile() -> Vec<Block> {
    pile_of(30, 3, 30)
}

/// `n` grainkit grains (`distinct` shapes, cycled) on an m × m lattice of layers 3.5 cm apart
/// (the grains are 2–3 cm), each turned at random about a random axis, over a floor inside
/// four walls 3.3 cm per lattice column apart and tall enough for the lattice.
pub fn pile_of(n: u64, m: u64, distinct: u64) -> Vec<Block> {
    let (half, wall) = (0.05 + 0.0165 * (m as f64 - 3.0), 0.01);
    let hz = f64::max(0.1, 0.5 * (0.05 + 0.035 * n.div_ceil(m * m) as f64));
    let mut blocks = vec![
        Block {
            support: true,
            ..cuboid(
                [0.0, 0.0, -wall],
                [half + 2.0 * wall, half + 2.0 * wall, wall],
            )
        },
        Block {
            support: true,
            ..cuboid([half + wall, 0.0, hz], [wall, half, hz])
        },
        Block {
            support: true,
            ..cuboid([-half - wall, 0.0, hz], [wall, half, hz])
        },
        Block {
            support: true,
            ..cuboid([0.0, half + wall, hz], [half + 2.0 * wall, wall, hz])
        },
        Block {
            support: true,
            ..cuboid([0.0, -half - wall, hz], [half + 2.0 * wall, wall, hz])
        },
    ];
    use rand::{Rng, SeedableRng};
    let shapes: Vec<_> = (0..distinct.min(n))
        .map(|k| grainkit_grain(6, k, 30))
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(30);
    let corner = -0.0165 * (m - 1) as f64;
    for k in 0..n {
        let (v, faces) = shapes[(k % distinct) as usize].clone();
        let axis = normalize([
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        ]);
        let q = axis_angle(
            Vector3::from(axis),
            rng.gen_range(0.0..std::f64::consts::TAU),
        );
        let c = [
            corner + 0.033 * (k % m) as f64,
            corner + 0.033 * (k / m % m) as f64,
            0.02 + 0.035 * (k / (m * m)) as f64,
        ];
        blocks.push(Block {
            vertices: v
                .iter()
                .map(|&p| add(rotate(&q, &Vector3::from(p)).into(), c))
                .collect(),
            faces,
            support: false,
        });
    }
    blocks
}

pub fn add(a: Point3, b: Point3) -> Point3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

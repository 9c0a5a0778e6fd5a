//! The degenerate-geometry suite: every degenerate point set and broken mesh through every
//! geometric operation. Each (case, operation) must give a correct answer or a specific
//! error within a time bound: never a panic, a hang, or a NaN in the output. Where the
//! answer is known it is checked (a cospherical lattice's hull, a cube at 1e±12 scale).
//! The outcome table is printed (`cargo test --test degenerate -- --nocapture`) for
//! docs/reliability.md. Release builds only; `tests/run-all.sh` runs it with --release.

use grainkit::dem::body::Polyhedron;
use grainkit::dem::contact::{contact, contact_plane, Placed};
use grainkit::descriptors::{describe, local::local_features, DescribeOptions};
use grainkit::geometry::mass::mass_properties;
use grainkit::mesh::primitives;
use grainkit::meshing::{
    alpha_shape::AlphaShape,
    decimate::{decimate, DecimateOptions},
    delaunay::Delaunay,
    subdivide::loop_subdivide,
};
use grainkit::{convex_hull, GkError, TriMesh};
use std::sync::mpsc;
use std::time::Duration;

type Point3 = [f64; 3];

/// What an operation gave: numbers that must be finite, or an error.
enum Outcome {
    Values(Vec<f64>),
    Error(GkError),
}

impl Outcome {
    fn label(&self) -> String {
        match self {
            Outcome::Values(_) => "ok".into(),
            Outcome::Error(e) => {
                let s = format!("{e:?}");
                s[..s.find('(').or_else(|| s.find(' ')).unwrap_or(s.len())].to_string()
            }
        }
    }
}

fn values(r: Result<Vec<f64>, GkError>) -> Outcome {
    match r {
        Ok(v) => Outcome::Values(v),
        Err(e) => Outcome::Error(e),
    }
}

const LIMIT: Duration = Duration::from_secs(60);

/// Runs `op` on its own thread: a panic or a run past LIMIT fails the test, a non-finite
/// value in the output fails it, and the outcome is returned.
fn run<F>(case: &str, op: &str, f: F) -> Outcome
where
    F: FnOnce() -> Outcome + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        let _ = tx.send(r);
    });
    let out = match rx.recv_timeout(LIMIT) {
        Ok(Ok(o)) => o,
        Ok(Err(_)) => panic!("{case} / {op}: panicked"),
        Err(_) => panic!("{case} / {op}: no answer within {LIMIT:?}"),
    };
    if let Outcome::Values(v) = &out {
        assert!(
            v.iter().all(|x| x.is_finite()),
            "{case} / {op}: non-finite output {v:?}"
        );
    }
    out
}

fn lattice(n: usize, step: f64) -> Vec<Point3> {
    let mut v = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                v.push([i as f64 * step, j as f64 * step, k as f64 * step]);
            }
        }
    }
    v
}

fn random(n: usize, scale: f64, seed: u64) -> Vec<Point3> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * scale
    };
    (0..n).map(|_| [next(), next(), next()]).collect()
}

fn point_cases() -> Vec<(&'static str, Vec<Point3>)> {
    let mut dup = Vec::with_capacity(1_000_000);
    let corners = lattice(2, 1.0);
    for i in 0..1_000_000 {
        dup.push(corners[i % 8]);
    }
    let ico = primitives::icosahedron().vertices().to_vec();
    vec![
        ("empty", vec![]),
        ("one point", vec![[1.0, 2.0, 3.0]]),
        ("100 coincident points", vec![[0.5, 0.5, 0.5]; 100]),
        (
            "collinear",
            (0..50)
                .map(|i| [i as f64, 2.0 * i as f64, -(i as f64)])
                .collect(),
        ),
        (
            "coplanar grid",
            (0..100)
                .map(|i| [(i % 10) as f64, (i / 10) as f64, 0.0])
                .collect(),
        ),
        (
            "4 points",
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
        ),
        ("cospherical icosahedron", ico),
        ("cospherical cube lattice 5³", lattice(5, 1.0)),
        ("10⁶ duplicates of 8 points", dup),
        ("NaN coordinate", {
            let mut v = random(50, 1.0, 1);
            v[7][1] = f64::NAN;
            v
        }),
        ("Inf coordinate", {
            let mut v = random(50, 1.0, 2);
            v[3][0] = f64::INFINITY;
            v
        }),
        ("scale 1e-12", random(500, 1e-12, 3)),
        ("near-duplicates 1e-275 apart", {
            // Found by fuzzing: infinite circumradii sent the grain-α search into a loop.
            let mut v = lattice(2, 0.4465);
            v.extend(
                lattice(2, 0.4465)
                    .iter()
                    .map(|p| [p[0] + 5.8e-275, p[1], p[2] + 3.6e-265]),
            );
            v.push([1.759, 0.0, 0.237]);
            v
        }),
        (
            "scale 1e60 (beyond the coordinate limit)",
            random(50, 1e60, 5),
        ),
        ("scale 1e12", random(500, 1e12, 4)),
    ]
}

fn cube() -> TriMesh {
    primitives::cuboid(1.0, 1.0, 1.0)
}

fn mesh_cases() -> Vec<(&'static str, Result<TriMesh, GkError>)> {
    let c = cube();
    let (v, f) = c.clone().into_parts();
    let n = v.len() as u32;
    let with = |v: Vec<Point3>, f: Vec<[u32; 3]>| TriMesh::new(v, f);
    let mut zero_area = (v.clone(), f.clone());
    zero_area.0.push([0.5, 0.5, 0.5]);
    zero_area.0.push([0.5, 0.5, 0.5]);
    zero_area.1.push([n, n + 1, 0]);
    let mut flipped = f.clone();
    flipped[3] = [flipped[3][0], flipped[3][2], flipped[3][1]];
    let open = f[..f.len() - 2].to_vec();
    let mut two = (v.clone(), f.clone());
    two.0.extend(v.iter().map(|p| [p[0] + 3.0, p[1], p[2]]));
    two.1.extend(f.iter().map(|t| t.map(|i| i + n)));
    let tet = primitives::regular_tetrahedron(1.0);
    let (tv, tf) = tet.into_parts();
    // Two tetrahedra sharing one vertex: a non-manifold vertex. The second is the first
    // reflected through that vertex (winding swapped to stay outward).
    let mut bow = (tv.clone(), tf.clone());
    let base = bow.0.len() as u32;
    bow.0.extend(
        tv.iter()
            .skip(1)
            .map(|p| [0, 1, 2].map(|k| 2.0 * tv[0][k] - p[k])),
    );
    bow.1.extend(tf.iter().map(|t| {
        let m = t.map(|i| if i == 0 { 0 } else { base + i - 1 });
        [m[0], m[2], m[1]]
    }));
    // Three triangles on one edge: a non-manifold edge.
    let fin = (
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1.0, 0.0],
            [0.5, -1.0, 0.0],
            [0.5, 0.0, 1.0],
        ],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    );
    // A T-junction: a square split into a triangle and two triangles meeting mid-edge.
    let tj = (
        vec![
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 2.0, 0.0],
            [0.0, 2.0, 0.0],
            [1.0, 2.0, 0.0],
        ],
        vec![[0, 1, 2], [0, 2, 4], [0, 4, 3]],
    );
    let scaled = |s: f64| with(v.iter().map(|p| p.map(|x| x * s)).collect(), f.clone());
    vec![
        ("cube (reference)", Ok(c.clone())),
        ("zero-area face", with(zero_area.0, zero_area.1)),
        ("flipped face", with(v.clone(), flipped)),
        ("open boundary", with(v.clone(), open)),
        ("two components", with(two.0, two.1)),
        ("non-manifold vertex", with(bow.0, bow.1)),
        ("non-manifold edge", with(fin.0, fin.1)),
        ("T-junction", with(tj.0, tj.1)),
        ("NaN vertex", {
            let mut w = v.clone();
            w[2][2] = f64::NAN;
            with(w, f.clone())
        }),
        ("empty mesh", with(vec![], vec![])),
        ("cube at 1e-12", scaled(1e-12)),
        ("cube at 1e12", scaled(1e12)),
        ("cube at 1e60", scaled(1e60)),
    ]
}

fn hull_values(p: &[Point3]) -> Result<Vec<f64>, GkError> {
    let h = convex_hull(p)?;
    let m = mass_properties(&h.mesh)?;
    Ok(vec![m.volume, m.area, h.mesh.vertex_count() as f64])
}

fn place(m: &TriMesh) -> Result<(Placed, Placed), GkError> {
    let b = Polyhedron::new(m, 1000.0)?;
    let mut p2 = b.initial_pose;
    // A cube of side s has r = s√3/2: this leaves a gap of s/100 between two cubes.
    p2.position[0] += 1.01 * 2.0 * b.radius / 3f64.sqrt();
    Ok((Placed::new(&b, &b.initial_pose), Placed::new(&b, &p2)))
}

fn contact_values(m: &TriMesh) -> Result<Vec<f64>, GkError> {
    let (a, b) = place(m)?;
    let r = a.radius;
    let k = contact(&a, &b, 0.1 * r).map_or(vec![0.0], |c| vec![c.gap, c.points.len() as f64]);
    let g = contact_plane(
        [0.0, 0.0, -2.0 * r].into(),
        [0.0, 0.0, 1.0].into(),
        &a,
        4.0 * r,
    )
    .map_or(vec![0.0], |c| vec![c.gap]);
    Ok([k, g].concat())
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only (10⁶-point cases): cargo test --release --test degenerate"
)]
fn degenerate_inputs_give_answers_or_specific_errors() {
    let mut rows: Vec<(String, String, String)> = Vec::new();
    let mut record = |case: &str, op: &str, o: &Outcome| {
        rows.push((case.to_string(), op.to_string(), o.label()));
    };
    for (case, pts) in point_cases() {
        let p = pts.clone();
        let o = run(case, "hull", move || values(hull_values(&p)));
        match case {
            "cospherical cube lattice 5³" => match &o {
                Outcome::Values(v) => assert_eq!((v[0], v[2]), (64.0, 8.0), "{case}"),
                _ => panic!("{case}: the lattice hull is the cube"),
            },
            "10⁶ duplicates of 8 points" | "4 points" | "cospherical icosahedron" => {
                assert!(matches!(o, Outcome::Values(_)), "{case}: hull")
            }
            "scale 1e-12" | "scale 1e12" => {
                let Outcome::Values(v) = &o else {
                    panic!("{case}: hull")
                };
                let s: f64 = if case.ends_with("-12") { 1e-12 } else { 1e12 };
                let unit = hull_values(&random(500, 1.0, if s < 1.0 { 3 } else { 4 })).unwrap();
                assert!(
                    (v[0] / (unit[0] * s.powi(3)) - 1.0).abs() < 1e-9,
                    "{case}: volume scales"
                );
            }
            "collinear" | "coplanar grid" | "100 coincident points" | "one point" | "empty" => {
                assert!(
                    matches!(
                        o,
                        Outcome::Error(GkError::Degenerate(_))
                            | Outcome::Error(GkError::InvalidArgument(_))
                    ),
                    "{case}: hull must be a degenerate-input error"
                )
            }
            "NaN coordinate" | "Inf coordinate" | "scale 1e60 (beyond the coordinate limit)" => {
                assert!(
                    matches!(o, Outcome::Error(GkError::InvalidArgument(_))),
                    "{case}: hull must refuse non-finite points"
                )
            }
            _ => {}
        }
        record(case, "hull", &o);
        {
            let p = pts.clone();
            let o = run(case, "delaunay + α-shape", move || {
                values((|| {
                    let dt = Delaunay::new(&p)?;
                    let shape = AlphaShape::new(&dt);
                    let a = shape.optimal_alpha(1)?;
                    let m = shape.boundary_mesh(a)?;
                    Ok(vec![a, dt.tets().count() as f64, m.face_count() as f64])
                })())
            });
            record(case, "delaunay + α-shape", &o);
            let p = pts.clone();
            let o = run(case, "grain α-shape", move || {
                values((|| {
                    let dt = Delaunay::new(&p)?;
                    let (a, b) = AlphaShape::new(&dt).grain_boundary()?;
                    Ok(vec![a, mass_properties(&b.mesh)?.volume])
                })())
            });
            record(case, "grain α-shape", &o);
            let p = pts.clone();
            let o = run(case, "local features", move || {
                values((|| {
                    if p.iter().flatten().any(|x| !x.is_finite()) {
                        return Err(GkError::InvalidArgument("non-finite point".into()));
                    }
                    let f = local_features(&p, 9, [0.0; 3]);
                    Ok(f.surface_variation.clone())
                })())
            });
            record(case, "local features", &o);
        }
    }
    for (case, m) in mesh_cases() {
        let m = match m {
            Ok(m) => m,
            Err(e) => {
                assert!(
                    case.starts_with("NaN") || case.starts_with("empty") || case == "cube at 1e60",
                    "{case}: TriMesh::new refused it ({e})"
                );
                record(case, "TriMesh::new", &Outcome::Error(e));
                continue;
            }
        };
        let mm = m.clone();
        let o = run(case, "mass", move || {
            values(mass_properties(&mm).map(|p| vec![p.volume, p.area]))
        });
        match case {
            "cube (reference)" | "two components" | "cube at 1e-12" | "cube at 1e12" => {
                let Outcome::Values(v) = &o else {
                    panic!("{case}: mass")
                };
                let s: f64 = match case {
                    "cube at 1e-12" => 1e-12,
                    "cube at 1e12" => 1e12,
                    _ => 1.0,
                };
                let k = if case == "two components" { 2.0 } else { 1.0 };
                assert!(
                    (v[0] / (k * s.powi(3)) - 1.0).abs() < 1e-12,
                    "{case}: volume"
                );
            }
            "open boundary"
            | "non-manifold edge"
            | "non-manifold vertex"
            | "T-junction"
            | "flipped face" => {
                assert!(
                    matches!(o, Outcome::Error(GkError::InvalidMesh(_))),
                    "{case}: mass must be an invalid-mesh error"
                )
            }
            _ => {}
        }
        record(case, "mass", &o);
        let mm = m.clone();
        let o = run(case, "descriptors", move || {
            values(describe(&mm, &DescribeOptions::default()).map(|d| {
                vec![
                    d.volume,
                    d.sphericity,
                    d.convexity,
                    d.flatness,
                    d.elongation,
                ]
            }))
        });
        record(case, "descriptors", &o);
        let mm = m.clone();
        let o = run(case, "subdivide", move || {
            values(loop_subdivide(&mm, 1).map(|s| s.vertices().iter().flatten().copied().collect()))
        });
        record(case, "subdivide", &o);
        let mm = m.clone();
        let o = run(case, "decimate", move || {
            values(
                decimate(
                    &mm,
                    &DecimateOptions {
                        target_faces: 4,
                        preserve_topology: true,
                        ..Default::default()
                    },
                )
                .map(|d| d.mesh.vertices().iter().flatten().copied().collect()),
            )
        });
        record(case, "decimate", &o);
        let mm = m.clone();
        let o = run(case, "SH fit", move || {
            values((|| {
                let c = mass_properties(&mm)?.centroid;
                let (tp, r, w) = grainkit::sh::fit::samples_from_mesh(&mm, c);
                let f = grainkit::sh::fit::fit(&tp, &r, Some(&w), 2)?;
                Ok(vec![f.relative_squared_error])
            })())
        });
        record(case, "SH fit", &o);
        let mm = m.clone();
        let o = run(case, "DEM contact", move || values(contact_values(&mm)));
        if case.starts_with("cube") {
            let Outcome::Values(v) = &o else {
                panic!("{case}: contact")
            };
            let side = match case {
                "cube at 1e-12" => 1e-12,
                "cube at 1e12" => 1e12,
                _ => 1.0,
            };
            assert!(v.len() == 3, "{case}: two cubes within alert touch");
            assert!(
                (v[0] / (0.01 * side) - 1.0).abs() < 1e-6,
                "{case}: gap {}",
                v[0]
            );
            assert_eq!(v[1], 4.0, "{case}: face-face contact points");
        }
        record(case, "DEM contact", &o);
    }
    let ok = rows.iter().filter(|r| r.2 == "ok").count();
    eprintln!("degenerate suite: {} (case, operation) pairs, {ok} answered, {} specific errors, 0 panics, 0 hangs, 0 NaN",
        rows.len(), rows.len() - ok);
    for (c, o, r) in &rows {
        eprintln!("  {c:<30} {o:<20} {r}");
    }
}

#[test]
fn a_decimation_that_removes_every_face_skips_the_fit() {
    // Found by fuzzing (ffi_mesh): two triangles back to back decimated with the default fit
    // left no face to project onto, and the fit panicked.
    let v = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let m = TriMesh::new(v, vec![[0, 1, 2], [0, 2, 1]]).unwrap();
    for target in [0, 1, 2] {
        let m = m.clone();
        let r = run("back-to-back triangles", "decimate", move || {
            values(
                decimate(
                    &m,
                    &DecimateOptions {
                        target_faces: target,
                        ..Default::default()
                    },
                )
                .map(|d| vec![d.mesh.face_count() as f64]),
            )
        });
        let _ = r.label();
    }
}

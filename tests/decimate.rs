//! Quadric edge-collapse decimation on real NIST particles (dense SH meshes of 20,480 faces,
//! as the simplification comparison uses) and synthetic grains: exact face counts, closed genus-0 manifolds, and
//! the symmetric Hausdorff error against MeshLab's own decimation of the same meshes
//! (tests/data/decimate_meshlab, made by tests/data/make_decimate_fixture.py), measured with
//! one sampler for both.

mod common;
use common::data;
use grainkit::mesh::io::read_mesh;
use grainkit::mesh::validate::report;
use grainkit::mesh::TriMesh;
use grainkit::meshing::decimate::{decimate, decimate_weighted, DecimateOptions};
use grainkit::meshing::hausdorff::{hausdorff, Sampling};
use grainkit::sh::{anm, eval::ShSurface, mesh::dense_mesh};
use rayon::prelude::*;

fn nist_dense(id: &str) -> TriMesh {
    let c = anm::read(data(&format!("nist-anm/IN-coarse-anm-{id}.dat"))).unwrap();
    dense_mesh(&ShSurface::new(c), 32).unwrap()
}

/// Symmetric Hausdorff distance relative to the dense mesh's diagonal: every vertex and
/// 20,000 seeded face samples of each mesh.
fn error(simplified: &TriMesh, dense: &TriMesh) -> f64 {
    let s = Sampling {
        vertices: true,
        face_samples: 20_000,
        seed: 1,
    };
    let h = hausdorff(simplified, dense, &s).unwrap();
    h.symmetric / h.diagonal
}

fn assert_closed_sphere(m: &TriMesh, what: &str) {
    let r = report(m);
    assert!(r.is_closed_oriented_manifold(), "{what}: {r:?}");
    assert_eq!(r.genus, Some(0), "{what}");
    assert_eq!(r.zero_area_faces, 0, "{what}");
    assert!(r.signed_volume > 0.0, "{what}");
}

const PARTICLES: [&str; 4] = ["00005", "00049", "00094", "00137"];
const FACES: [usize; 4] = [18, 98, 200, 1000];

#[test]
fn nist_particles_decimate_exactly_and_no_worse_than_meshlab() {
    let dense: Vec<TriMesh> = PARTICLES.par_iter().map(|p| nist_dense(p)).collect();
    let cases: Vec<(usize, usize)> = (0..PARTICLES.len())
        .flat_map(|p| FACES.iter().map(move |&f| (p, f)))
        .collect();
    let rows: Vec<(usize, usize, f64, f64)> = cases
        .par_iter()
        .map(|&(p, f)| {
            let o = DecimateOptions {
                preserve_topology: true,
                ..DecimateOptions::to_faces(f)
            };
            let d = decimate(&dense[p], &o).unwrap();
            let what = format!("{} at {f}", PARTICLES[p]);
            assert_eq!(d.mesh.face_count(), f, "{what}");
            assert!(d.reached && d.topology_checked, "{what}");
            assert_closed_sphere(&d.mesh, &what);
            assert!(d.hausdorff.unwrap() <= d.hausdorff_before_fit.unwrap());
            let ml =
                read_mesh(data(&format!("decimate_meshlab/{}_{f}.obj", PARTICLES[p]))).unwrap();
            assert_eq!(ml.face_count(), f);
            (p, f, error(&d.mesh, &dense[p]), error(&ml, &dense[p]))
        })
        .collect();
    let mut ratios = Vec::new();
    for &(p, f, ours, ml) in &rows {
        eprintln!(
            "{} {f:5} faces: grainkit {:.5}  MeshLab {:.5}  ratio {:.3}",
            PARTICLES[p],
            ours,
            ml,
            ours / ml
        );
        ratios.push(ours / ml);
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let max = ratios.iter().copied().fold(0.0, f64::max);
    eprintln!("Hausdorff ratio grainkit/MeshLab: mean {mean:.3}, max {max:.3}");
    assert!(mean <= 1.0, "mean ratio {mean}");
    assert!(max <= 1.1, "max ratio {max}");
}

#[test]
fn meshlab_alone_and_every_option_give_valid_meshes() {
    let dense = nist_dense("00005");
    let variants = [
        DecimateOptions {
            fit_iterations: 0,
            ..Default::default()
        },
        DecimateOptions {
            planar_quadric: true,
            ..Default::default()
        },
        DecimateOptions {
            preserve_normal: true,
            ..Default::default()
        },
        DecimateOptions {
            optimal_placement: false,
            ..Default::default()
        },
        DecimateOptions {
            quality_threshold: 0.0,
            ..Default::default()
        },
        DecimateOptions {
            target_fraction: 98.0 / 20480.0 + 1e-9,
            ..Default::default()
        },
    ];
    let meshes: Vec<TriMesh> = variants
        .par_iter()
        .map(|v| {
            let o = DecimateOptions {
                target_faces: 98,
                ..*v
            };
            let d = decimate(&dense, &o).unwrap();
            assert_eq!(d.mesh.face_count(), 98, "{o:?}");
            assert_closed_sphere(&d.mesh, &format!("{o:?}"));
            if o.fit_iterations == 0 {
                assert!(d.hausdorff.is_none());
            }
            d.mesh
        })
        .collect();
    // The options change the result.
    for i in 1..5 {
        assert_ne!(meshes[0].vertices(), meshes[i].vertices(), "variant {i}");
    }
    // Without optimal placement (and without the fit) every vertex is an input vertex.
    let o = DecimateOptions {
        optimal_placement: false,
        fit_iterations: 0,
        ..DecimateOptions::to_faces(200)
    };
    let d = decimate(&dense, &o).unwrap();
    assert!(d
        .mesh
        .vertices()
        .iter()
        .all(|p| dense.vertices().contains(p)));
}

#[test]
fn quality_weight_keeps_vertices_where_quality_is_high() {
    let dense = nist_dense("00013");
    let c = grainkit::geometry::mass::mass_properties(&dense)
        .unwrap()
        .centroid;
    let q: Vec<f64> = dense.vertices().iter().map(|p| p[2] - c[2]).collect();
    let o = DecimateOptions {
        quality_weight: true,
        fit_iterations: 0,
        ..DecimateOptions::to_faces(200)
    };
    let d = decimate_weighted(&dense, &o, Some(&q)).unwrap();
    let above = d.mesh.vertices().iter().filter(|p| p[2] > c[2]).count();
    let below = d.mesh.vertex_count() - above;
    assert!(above > 2 * below, "{above} above, {below} below");
}

#[test]
fn synthetic_grains_stay_closed_spheres_down_to_18_faces() {
    let o = grainkit::synth::SynthOptions {
        points: 100,
        resolution: 32,
        ..grainkit::synth::SynthOptions::ellipsoid()
    };
    let cases: Vec<(u64, usize)> = (0..3u64)
        .flat_map(|i| FACES.iter().map(move |&f| (i, f)))
        .collect();
    cases.par_iter().for_each(|&(i, f)| {
        let g = grainkit::synth::grain(7, i, &o).unwrap();
        let d = decimate(&g.mesh, &DecimateOptions::to_faces(f)).unwrap();
        let what = format!("synthetic grain {i} at {f}");
        assert_eq!(d.mesh.face_count(), f, "{what}");
        assert_closed_sphere(&d.mesh, &what);
        assert!(d.hausdorff.unwrap() <= d.hausdorff_before_fit.unwrap());
    });
}

/// Inputs that are not closed manifolds decimate without panicking, to a mesh that keeps
/// every face valid, or fail with an error.
#[test]
fn awkward_inputs_never_panic() {
    use grainkit::mesh::primitives::{cuboid, icosphere, regular_tetrahedron};
    let sphere = icosphere(3, 1.0);
    let (v, f) = sphere.clone().into_parts();
    let mut cases: Vec<(&str, TriMesh)> = Vec::new();
    // An open cap.
    let cap: Vec<[u32; 3]> = f
        .iter()
        .copied()
        .filter(|t| t.iter().map(|&i| v[i as usize][2]).sum::<f64>() > 0.5)
        .collect();
    cases.push(("open cap", TriMesh::new(v.clone(), cap).unwrap()));
    // Two spheres (two components).
    let mut v2 = v.clone();
    v2.extend(v.iter().map(|p| [p[0] + 3.0, p[1], p[2]]));
    let mut f2 = f.clone();
    f2.extend(f.iter().map(|t| t.map(|i| i + v.len() as u32)));
    cases.push(("two spheres", TriMesh::new(v2, f2).unwrap()));
    // A non-manifold fin: an extra face on an edge of the sphere.
    let mut v3 = v.clone();
    v3.push([0.0, 0.0, 3.0]);
    let mut f3 = f.clone();
    f3.push([f[0][0], f[0][1], (v3.len() - 1) as u32]);
    cases.push(("fin", TriMesh::new(v3, f3).unwrap()));
    // Zero-area faces: a vertex welded onto its neighbour's position.
    let mut v4 = v.clone();
    v4[f[0][1] as usize] = v4[f[0][0] as usize];
    cases.push(("zero-area faces", TriMesh::new(v4, f.clone()).unwrap()));
    cases.push(("tetrahedron", regular_tetrahedron(1.0)));
    cases.push(("box", cuboid(1.0, 2.0, 3.0)));
    for (name, m) in &cases {
        for target in [2, 10, 100] {
            for preserve_topology in [false, true] {
                let o = DecimateOptions {
                    preserve_topology,
                    ..DecimateOptions::to_faces(target)
                };
                if let Ok(d) = decimate(m, &o) {
                    let r = report(&d.mesh);
                    assert_eq!(r.repeated_index_faces, 0, "{name} → {target}");
                    assert!(d.mesh.face_count() <= m.face_count(), "{name}");
                    if d.reached {
                        assert_eq!(d.mesh.face_count(), target, "{name}");
                    }
                }
            }
        }
    }
    // A closed mesh cannot go below a tetrahedron.
    let d = decimate(&sphere, &DecimateOptions::to_faces(2)).unwrap();
    assert_eq!(d.mesh.face_count(), 4);
    assert!(!d.reached);
    assert_closed_sphere(&d.mesh, "sphere to 2");
}

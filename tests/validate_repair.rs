//! Validation (MeshCheck) and repair on meshes with known defects.

use grainkit::mesh::primitives::{cuboid, icosphere, unit_cube};
use grainkit::mesh::repair::{repair, RepairOptions};
use grainkit::mesh::validate::{report, report_with_tolerance, require_closed_oriented};
use grainkit::{mass_properties, TriMesh};

fn mesh(v: Vec<[f64; 3]>, f: Vec<[u32; 3]>) -> TriMesh {
    TriMesh::new(v, f).unwrap()
}

/// Disjoint union of two meshes.
fn union(a: &TriMesh, b: &TriMesh) -> TriMesh {
    let (mut v, mut f) = a.clone().into_parts();
    let n = v.len() as u32;
    v.extend_from_slice(b.vertices());
    f.extend(b.faces().iter().map(|t| t.map(|i| i + n)));
    mesh(v, f)
}

fn shifted(m: &TriMesh, d: [f64; 3]) -> TriMesh {
    let (v, f) = m.clone().into_parts();
    mesh(
        v.into_iter()
            .map(|p| [p[0] + d[0], p[1] + d[1], p[2] + d[2]])
            .collect(),
        f,
    )
}

/// A torus as an n × m quad grid, outward.
fn torus(n: u32, m: u32, big: f64, small: f64) -> TriMesh {
    let mut v = Vec::new();
    for i in 0..n {
        for j in 0..m {
            let (u, w) = (
                2.0 * std::f64::consts::PI * i as f64 / n as f64,
                2.0 * std::f64::consts::PI * j as f64 / m as f64,
            );
            v.push([
                (big + small * w.cos()) * u.cos(),
                (big + small * w.cos()) * u.sin(),
                small * w.sin(),
            ]);
        }
    }
    let id = |i: u32, j: u32| (i % n) * m + (j % m);
    let mut f = Vec::new();
    for i in 0..n {
        for j in 0..m {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    mesh(v, f)
}

#[test]
fn closed_meshes_euler_and_genus() {
    let r = report(&unit_cube());
    assert!(r.closed && r.manifold && r.oriented && r.orientable);
    assert_eq!(
        (r.components, r.euler_characteristic, r.genus),
        (1, 2, Some(0))
    );
    assert_eq!(
        (r.edges, r.boundary_edges, r.inverted_components),
        (18, 0, 0)
    );
    assert!(r.is_closed_oriented_manifold());

    let t = torus(24, 12, 3.0, 1.0);
    let r = report(&t);
    assert!(r.is_closed_oriented_manifold());
    assert_eq!((r.euler_characteristic, r.genus), (0, Some(1)));
    assert!(
        mass_properties(&t).unwrap().volume > 0.0,
        "torus is outward"
    );

    let two = union(&unit_cube(), &shifted(&icosphere(2, 1.0), [5.0, 0.0, 0.0]));
    let r = report(&two);
    assert_eq!(
        (r.components, r.euler_characteristic, r.genus),
        (2, 4, Some(0))
    );
    let tt = union(&t, &shifted(&t, [20.0, 0.0, 0.0]));
    assert_eq!(report(&tt).genus, Some(2));
}

#[test]
fn open_and_non_manifold() {
    let (v, mut f) = unit_cube().into_parts();
    f.pop();
    let r = report(&mesh(v.clone(), f.clone()));
    assert!(!r.closed && r.manifold);
    assert_eq!((r.boundary_edges, r.genus), (3, None));

    // A fin: a third face on a cube edge.
    let (mut v, mut f) = unit_cube().into_parts();
    v.push([0.5, -1.0, -1.0]);
    f.push([0, 1, 8]);
    let r = report(&mesh(v, f));
    assert_eq!(r.non_manifold_edges, 1);
    assert!(!r.closed && !r.manifold);
    assert!(r.non_manifold_vertices >= 2);

    // Two tetrahedra sharing one vertex: a pinch.
    let tet = |o: [f64; 3]| {
        mesh(
            vec![
                o,
                [o[0] + 1.0, o[1], o[2]],
                [o[0], o[1] + 1.0, o[2]],
                [o[0], o[1], o[2] + 1.0],
            ],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
    };
    let a = tet([0.0; 3]);
    let (mut v, mut f) = a.clone().into_parts();
    v.extend([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]);
    // Mirror tetrahedron at the origin, sharing vertex 0.
    f.extend([[0, 4, 5], [0, 6, 4], [0, 5, 6], [4, 6, 5]]);
    let pinched = mesh(v, f);
    let r = report(&pinched);
    assert!(r.closed && !r.manifold);
    assert_eq!((r.non_manifold_vertices, r.non_manifold_edges), (1, 0));
    let e = require_closed_oriented(&pinched).unwrap_err().to_string();
    assert!(e.contains("1 non-manifold vertices"), "{e}");
}

#[test]
fn orientation_defects_and_repair() {
    // One face flipped.
    let (v, mut f) = unit_cube().into_parts();
    f[5].swap(1, 2);
    let bad = mesh(v, f);
    let r = report(&bad);
    assert_eq!(r.inconsistent_edges, 3);
    assert!(r.closed && !r.oriented && r.orientable);
    assert!(require_closed_oriented(&bad)
        .unwrap_err()
        .to_string()
        .contains("inconsistent orientation (3 edges)"));
    let (fixed, s) = repair(&bad, &RepairOptions::default());
    assert_eq!((s.reoriented_faces, s.flipped_components), (1, 0));
    assert_eq!(fixed, unit_cube());

    // Whole mesh inverted, plus a correct second component.
    let inv = union(
        &icosphere(2, 1.0).flipped(),
        &shifted(&unit_cube(), [3.0, 0.0, 0.0]),
    );
    let r = report(&inv);
    assert!(r.oriented && r.closed);
    assert_eq!(r.inverted_components, 1);
    assert!(mass_properties(&inv).is_err());
    let (fixed, s) = repair(&inv, &RepairOptions::default());
    assert_eq!(s.flipped_components, 1);
    assert!(report(&fixed).is_closed_oriented_manifold());
    let vol = mass_properties(&fixed).unwrap().volume;
    let want = mass_properties(&icosphere(2, 1.0)).unwrap().volume + 1.0;
    assert!((vol - want).abs() < 1e-12);
}

#[test]
fn mobius_band_is_not_orientable() {
    let n = 12u32;
    let mut v = Vec::new();
    for i in 0..n {
        let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        for s in [-0.3, 0.3] {
            let w = s * (t / 2.0).cos();
            v.push([
                (2.0 + w) * t.cos(),
                (2.0 + w) * t.sin(),
                s * (t / 2.0).sin(),
            ]);
        }
    }
    let mut f = Vec::new();
    for i in 0..n {
        let (a, b) = (2 * i, 2 * i + 1);
        let (c, d) = if i + 1 < n {
            (2 * i + 2, 2 * i + 3)
        } else {
            (1, 0)
        }; // the half twist
        f.push([a, c, b]);
        f.push([b, c, d]);
    }
    let m = mesh(v, f);
    let r = report(&m);
    assert!(!r.orientable && !r.closed);
    let (_, s) = repair(&m, &RepairOptions::default());
    assert!(s.non_orientable);
}

#[test]
fn soup_is_welded_and_cleaned() {
    // The cube as an STL-like soup: 36 separate corners, some moved by 1e-12.
    let c = unit_cube();
    let mut v = Vec::new();
    let mut f = Vec::new();
    for (i, t) in c.faces().iter().enumerate() {
        for &k in t {
            let mut p = c.vertices()[k as usize];
            if i % 3 == 0 {
                p[0] += 1e-12;
            }
            v.push(p);
        }
        let b = 3 * i as u32;
        f.push([b, b + 1, b + 2]);
    }
    // Degenerate and duplicate faces on top.
    f.push([0, 0, 1]);
    f.push(f[3]);
    f.push([f[4][0], f[4][2], f[4][1]]);
    let soup = mesh(v, f);
    let r = report(&soup);
    assert_eq!(r.duplicate_vertices, 36 - 8);
    assert_eq!(r.repeated_index_faces, 1);
    assert_eq!(
        r.duplicate_faces, 2,
        "same vertex set in either orientation"
    );
    assert!(!r.closed);
    let distinct: std::collections::HashSet<[u64; 3]> = soup
        .vertices()
        .iter()
        .map(|p| p.map(f64::to_bits))
        .collect();
    assert_eq!(
        report_with_tolerance(&soup, 0.0).duplicate_vertices,
        36 - distinct.len()
    );
    assert!(
        distinct.len() > 9,
        "the perturbation makes extra exact positions"
    );

    let (fixed, s) = repair(&soup, &RepairOptions::default());
    assert_eq!(s.welded_vertices, 28);
    assert_eq!(s.dropped_repeated_index_faces, 1);
    assert_eq!(s.dropped_duplicate_faces, 2);
    assert_eq!(fixed.face_count(), 12);
    assert_eq!(s.removed_unreferenced_vertices, 28);
    let r = report(&fixed);
    assert!(r.is_closed_oriented_manifold(), "{r:?}");
    assert!((mass_properties(&fixed).unwrap().volume - 1.0).abs() < 1e-11);
}

#[test]
fn zero_area_faces_are_counted_and_dropped() {
    let mut v = unit_cube().vertices().to_vec();
    v.push([0.5, 0.0, 0.0]); // on the edge 0-1
    let mut f = unit_cube().faces().to_vec();
    f.push([0, 8, 1]);
    let m = mesh(v, f);
    let r = report(&m);
    assert_eq!(r.zero_area_faces, 1);
    let (fixed, s) = repair(&m, &RepairOptions::default());
    assert_eq!(
        (s.dropped_zero_area_faces, s.removed_unreferenced_vertices),
        (1, 1)
    );
    assert_eq!(fixed, unit_cube());
}

#[test]
fn repair_is_a_noop_on_a_good_mesh() {
    let m = cuboid(3.0, 2.0, 1.0);
    let (fixed, s) = repair(&m, &RepairOptions::default());
    assert!(s.is_noop());
    assert_eq!(fixed, m);
    assert!(require_closed_oriented(&TriMesh::default())
        .unwrap_err()
        .to_string()
        .contains("no faces"));
}

#[test]
fn construction_rejects_bad_data() {
    assert!(TriMesh::new(vec![[0.0, f64::NAN, 0.0]], vec![]).is_err());
    assert!(TriMesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 3]])
        .unwrap_err()
        .to_string()
        .contains("out of range"));
    assert!(TriMesh::from_flat(&[0.0; 4], &[]).is_err());
    assert!(grainkit::PointCloud::new(vec![[f64::INFINITY, 0.0, 0.0]]).is_err());
}

/// The fast gate (half-edge stars) and the full report (sorted edge table) must agree.
fn cross_check(m: &TriMesh) {
    use grainkit::mesh::halfedge::{closed_manifold_check, VertexStar};
    let r = report(m);
    let d = closed_manifold_check(m, &VertexStar::new(m));
    assert_eq!(d.repeated_index_faces, r.repeated_index_faces);
    assert_eq!(d.boundary_edges, r.boundary_edges);
    assert_eq!(d.non_manifold_edges, r.non_manifold_edges);
    assert_eq!(d.inconsistent_edges, r.inconsistent_edges);
    if r.boundary_edges + r.non_manifold_edges + r.inconsistent_edges + r.repeated_index_faces == 0
    {
        assert_eq!(d.non_manifold_vertices, r.non_manifold_vertices);
    }
    assert_eq!(
        require_closed_oriented(m).is_ok(),
        r.is_closed_oriented_manifold() && r.faces > 0
    );
}

#[test]
fn fast_gate_agrees_with_the_full_report() {
    let mut cases = vec![
        unit_cube(),
        unit_cube().flipped(),
        torus(10, 7, 3.0, 1.0),
        icosphere(3, 2.0),
    ];
    let (v, mut f) = unit_cube().into_parts();
    f.pop();
    cases.push(mesh(v.clone(), f.clone()));
    f.push([0, 0, 1]);
    cases.push(mesh(v.clone(), f));
    let (v2, mut f2) = unit_cube().into_parts();
    f2[3].swap(0, 1);
    cases.push(mesh(v2.clone(), f2.clone()));
    f2.push(f2[0]);
    cases.push(mesh(v2, f2));
    let (mut v3, mut f3) = unit_cube().into_parts();
    v3.push([0.5, -1.0, -1.0]);
    f3.push([0, 1, 8]);
    cases.push(mesh(v3, f3));
    // Pinch: two cubes sharing a corner (vertex 7 of the first = vertex 0 of the second).
    let a = unit_cube();
    let (mut v4, mut f4) = a.clone().into_parts();
    let b = shifted(&a, [1.0, 1.0, 1.0]);
    let map: Vec<u32> = (0..8).map(|i| if i == 0 { 7 } else { 8 + i - 1 }).collect();
    v4.extend(b.vertices()[1..].iter().copied());
    f4.extend(b.faces().iter().map(|t| t.map(|i| map[i as usize])));
    let pinch = mesh(v4, f4);
    assert_eq!(report(&pinch).non_manifold_vertices, 1);
    cases.push(pinch);
    for m in &cases {
        cross_check(m);
    }
}

//! Round trips through every file format, files written by MeshLab and trimesh, and malformed
//! input that must fail with a clear error.

mod common;
use common::data;
use grainkit::mesh::io::{
    read_cloud, read_mesh, write_atomic, write_cloud, write_mesh, WriteOptions,
};
use grainkit::mesh::primitives::{ellipsoid, icosphere};
use grainkit::{mass_properties, GkError, PointCloud, TriMesh};

/// A mesh with awkward coordinates: non-dyadic, negative, tiny and large magnitudes.
fn awkward_mesh() -> TriMesh {
    let (v, f) = ellipsoid(2, 1.0 / 3.0, 2e-7, 12345.678901234).into_parts();
    let v = v
        .into_iter()
        .map(|p| [p[0] - 0.1, p[1] * 1e-30, p[2] + 1e8 / 7.0])
        .collect();
    TriMesh::new(v, f).unwrap()
}

/// Corner positions of every triangle in order (independent of vertex numbering).
fn corners(m: &TriMesh) -> Vec<[[f64; 3]; 3]> {
    (0..m.face_count()).map(|f| m.triangle(f)).collect()
}

fn ascii() -> WriteOptions {
    WriteOptions { ascii: true }
}

#[test]
fn exact_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let m = awkward_mesh();
    for (name, opts) in [
        ("a.ply", WriteOptions::default()),
        ("b.ply", ascii()),
        ("c.off", WriteOptions::default()),
        ("d.stl", ascii()),
    ] {
        let p = dir.path().join(name);
        write_mesh(&p, &m, &opts).unwrap();
        let back = read_mesh(&p).unwrap();
        assert_eq!(back.vertex_count(), m.vertex_count(), "{name}");
        assert_eq!(corners(&back), corners(&m), "{name}");
    }
    // PLY and OFF keep the vertex numbering too.
    for name in ["a.ply", "b.ply", "c.off"] {
        assert_eq!(read_mesh(dir.path().join(name)).unwrap(), m, "{name}");
    }
    // OBJ via tobj: geometry exact, vertices renumbered in order of first use.
    let p = dir.path().join("e.obj");
    write_mesh(&p, &m, &WriteOptions::default()).unwrap();
    let back = read_mesh(&p).unwrap();
    assert_eq!(corners(&back), corners(&m));
    assert_eq!(back.vertex_count(), m.vertex_count());
}

#[test]
fn binary_stl_rounds_to_f32() {
    let dir = tempfile::tempdir().unwrap();
    let m = icosphere(3, 1.7);
    let p = dir.path().join("s.stl");
    write_mesh(&p, &m, &WriteOptions::default()).unwrap();
    assert_eq!(
        std::fs::metadata(&p).unwrap().len(),
        84 + 50 * m.face_count() as u64
    );
    let back = read_mesh(&p).unwrap();
    assert_eq!(
        back.vertex_count(),
        m.vertex_count(),
        "corners are re-joined"
    );
    for (a, b) in corners(&back).iter().zip(corners(&m)) {
        for k in 0..3 {
            for c in 0..3 {
                assert_eq!(a[k][c], b[k][c] as f32 as f64);
            }
        }
    }
    assert!(grainkit::report(&back).is_closed_oriented_manifold());
}

#[test]
fn clouds_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let pts: Vec<[f64; 3]> = (0..100)
        .map(|i| [i as f64 * 0.1, (i as f64).sin(), -1e-20 * i as f64])
        .collect();
    let cloud = PointCloud::new(pts).unwrap();
    for name in ["c.xyz", "c.ply", "c.obj", "c.off"] {
        let p = dir.path().join(name);
        write_cloud(&p, &cloud, &WriteOptions::default()).unwrap();
        assert_eq!(read_cloud(&p).unwrap(), cloud, "{name}");
    }
    assert!(write_cloud(dir.path().join("c.stl"), &cloud, &WriteOptions::default()).is_err());
}

#[test]
fn xyz_with_extra_columns_comments_and_commas() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("scan.xyz");
    std::fs::write(
        &p,
        "# scanner export\n1 2 3 0 0 1 255\n\n4,5,6\n  7\t8\t9  # note\n",
    )
    .unwrap();
    let c = read_cloud(&p).unwrap();
    assert_eq!(
        c.points(),
        &[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]
    );
}

fn reference() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(data("reference.json")).unwrap()).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn meshlab_ply_files() {
    let r = reference();
    for name in ["meshlab_sphere_bin.ply", "meshlab_sphere_ascii.ply"] {
        let want = &r[name];
        let m = read_mesh(data(name)).unwrap();
        assert_eq!(m.vertex_count() as u64, want["vertices"].as_u64().unwrap());
        assert_eq!(m.face_count() as u64, want["faces"].as_u64().unwrap());
        let first: Vec<f64> = want["first_vertex"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(m.vertices()[0].to_vec(), first);
        let mp = mass_properties(&m).unwrap();
        assert!(
            rel(mp.volume, want["volume"].as_f64().unwrap()) < 1e-12,
            "{name} volume"
        );
        // MeshLab accumulates the area in single precision; trimesh in double.
        assert!(
            rel(mp.area, want["area"].as_f64().unwrap()) < 1e-7,
            "{name} area"
        );
        assert!(
            rel(mp.volume, want["trimesh_volume"].as_f64().unwrap()) < 1e-12,
            "{name}"
        );
        assert!(
            rel(mp.area, want["trimesh_area"].as_f64().unwrap()) < 1e-12,
            "{name}"
        );
    }
    // Binary and ASCII hold the same mesh (MeshLab's ASCII output keeps fewer digits).
    let b = read_mesh(data("meshlab_sphere_bin.ply")).unwrap();
    let a = read_mesh(data("meshlab_sphere_ascii.ply")).unwrap();
    assert!(a.faces() == b.faces());
    let max_diff = a
        .vertices()
        .iter()
        .zip(b.vertices())
        .flat_map(|(p, q)| (0..3).map(move |k| (p[k] - q[k]).abs()))
        .fold(0.0, f64::max);
    assert!(max_diff < 1e-6, "{max_diff}");
}

#[test]
fn trimesh_stl_files() {
    let r = reference();
    for name in ["trimesh_capsule.stl", "trimesh_box.stl"] {
        let want = &r[name];
        let m = read_mesh(data(name)).unwrap();
        assert_eq!(
            m.vertex_count() as u64,
            want["vertices"].as_u64().unwrap(),
            "{name}"
        );
        assert_eq!(
            m.face_count() as u64,
            want["faces"].as_u64().unwrap(),
            "{name}"
        );
        let mp = mass_properties(&m).unwrap();
        assert!(
            rel(mp.volume, want["volume"].as_f64().unwrap()) < 1e-12,
            "{name} volume"
        );
        assert!(
            rel(mp.area, want["area"].as_f64().unwrap()) < 1e-12,
            "{name} area"
        );
        let scale = mp.principal_moments[2];
        for i in 0..3 {
            assert!((mp.centroid[i] - want["center_mass"][i].as_f64().unwrap()).abs() < 1e-12);
            for j in 0..3 {
                let w = want["inertia"][i][j].as_f64().unwrap();
                assert!(
                    (mp.inertia[i][j] - w).abs() < 1e-10 * scale,
                    "{name} inertia {i}{j}"
                );
            }
        }
    }
}

#[test]
fn ply_variants() {
    let dir = tempfile::tempdir().unwrap();
    // Big-endian binary with float coordinates, an extra element and a quad face.
    let mut bytes = b"ply\nformat binary_big_endian 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar flags\nelement face 1\nproperty uint8 tag\nproperty list uchar uint vertex_indices\nelement edge 1\nproperty int a\nproperty int b\nend_header\n".to_vec();
    for p in [
        [0f32, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ] {
        for c in p {
            bytes.extend(c.to_be_bytes());
        }
        bytes.push(7);
    }
    bytes.push(9);
    bytes.push(4);
    for i in [0u32, 1, 2, 3] {
        bytes.extend(i.to_be_bytes());
    }
    bytes.extend(1i32.to_be_bytes());
    bytes.extend(2i32.to_be_bytes());
    let p = dir.path().join("be.ply");
    std::fs::write(&p, &bytes).unwrap();
    let m = read_mesh(&p).unwrap();
    assert_eq!(m.faces(), &[[0, 1, 2], [0, 2, 3]]);
    assert_eq!(m.vertices()[2], [1.0, 1.0, 0.0]);
    // ASCII with CRLF line ends and vertex_index spelling.
    let p = dir.path().join("crlf.ply");
    std::fs::write(&p, "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\nelement face 1\r\nproperty list uchar int vertex_index\r\nend_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n").unwrap();
    assert_eq!(read_mesh(&p).unwrap().faces(), &[[0, 1, 2]]);
}

fn expect_parse_error(name: &str, content: &[u8], needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(name);
    std::fs::write(&p, content).unwrap();
    match read_mesh(&p) {
        Err(e @ GkError::Parse { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains(needle), "{name}: '{msg}' lacks '{needle}'");
        }
        other => panic!("{name}: expected a parse error, got {other:?}"),
    }
}

#[test]
fn malformed_files_are_rejected_with_a_reason() {
    let head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    expect_parse_error(
        "a.ply",
        format!("{head}0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n").as_bytes(),
        "out of range",
    );
    expect_parse_error(
        "b.ply",
        format!("{head}0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n").as_bytes(),
        "non-finite",
    );
    expect_parse_error(
        "c.ply",
        format!("{head}0 0 0\n1 0 0\n").as_bytes(),
        "claims 3 records but the file has 2 lines",
    );
    expect_parse_error(
        "d.ply",
        format!("{head}0 0 0\n1 0 0\n0 1 0\n3 0 1\n").as_bytes(),
        ":13: missing",
    );
    expect_parse_error("e.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000000\nproperty double x\nproperty double y\nproperty double z\nend_header\n", "claims 1000000000000000 records");
    expect_parse_error(
        "f.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1\n",
        "no 'end_header'",
    );
    expect_parse_error("g.ply", b"solid x\n", "missing 'ply' magic");
    // Binary PLY truncated in the middle of the face list.
    let mut bin = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    bin.extend(std::iter::repeat_n(0u8, 72));
    bin.extend([3u8, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0]);
    expect_parse_error("h.ply", &bin, "file truncated at byte");
    expect_parse_error(
        "a.off",
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
        "out of range",
    );
    expect_parse_error(
        "b.off",
        b"OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n",
        "non-finite",
    );
    expect_parse_error("c.off", b"OFF\n300000000000 1 0\n0 0 0\n", "header claims");
    expect_parse_error("d.off", b"OFX\n", "not an OFF file");
    expect_parse_error("e.off", b"", "empty file");
    expect_parse_error("a.stl", b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n", "facet has 2 vertices");
    expect_parse_error(
        "b.stl",
        b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
        "truncated",
    );
    let mut stl = vec![0u8; 80];
    stl.extend(10u32.to_le_bytes());
    stl.extend(vec![0u8; 50 * 3]);
    expect_parse_error("c.stl", &stl, "declares 10 triangles");
    expect_parse_error("a.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 9\n", "malformed OBJ");
}

#[test]
fn missing_files_and_unknown_extensions() {
    assert!(matches!(
        read_mesh("/nonexistent/x.ply"),
        Err(GkError::Io { .. })
    ));
    assert!(matches!(
        read_mesh("/nonexistent/x.obj"),
        Err(GkError::Io { .. })
    ));
    assert!(matches!(
        read_mesh("mesh.vtk"),
        Err(GkError::Unsupported(_))
    ));
    assert!(matches!(
        read_mesh("points.xyz"),
        Err(GkError::Unsupported(_))
    ));
}

#[test]
fn writes_are_atomic() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("keep.off");
    write_mesh(&p, &icosphere(1, 1.0), &WriteOptions::default()).unwrap();
    let before = std::fs::read(&p).unwrap();
    // A writer that fails half-way leaves the old file and no temporary behind.
    let r = write_atomic(&p, |w| {
        w.write_all(b"OFF\n9 9 0\n")?;
        Err(std::io::Error::other("disk full"))
    });
    assert!(matches!(r, Err(GkError::Io { .. })));
    assert_eq!(std::fs::read(&p).unwrap(), before);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    // A missing directory is an I/O error.
    let r = write_mesh(
        dir.path().join("no/such/dir/x.ply"),
        &icosphere(0, 1.0),
        &WriteOptions::default(),
    );
    assert!(matches!(r, Err(GkError::Io { .. })));
}

#[test]
fn headers_claiming_2_to_the_40_records_are_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[u8]); 4] = [
        (
            "huge_binary.ply",
            b"ply\nformat binary_little_endian 1.0\nelement vertex 1099511627776\nproperty float x\n\
              property float y\nproperty float z\nend_header\n\0\0\0\0",
        ),
        (
            "huge_ascii.ply",
            b"ply\nformat ascii 1.0\nelement vertex 1099511627776\nproperty float x\n\
              property float y\nproperty float z\nend_header\n0 0 0\n",
        ),
        ("huge.off", b"OFF\n1099511627776 1 0\n0 0 0\n"),
        ("huge_faces.off", b"OFF\n3 1099511627776 0\n0 0 0\n1 0 0\n0 1 0\n"),
    ];
    for (name, data) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, data).unwrap();
        let t = std::time::Instant::now();
        let e = grainkit::mesh::io::read_mesh(&p).unwrap_err();
        assert!(matches!(e, grainkit::GkError::Parse { .. }), "{name}: {e}");
        assert!(e.to_string().contains("1099511627776"), "{name}: {e}");
        assert!(e.to_string().contains("limit"), "{name}: {e}");
        assert!(t.elapsed().as_secs_f64() < 1.0, "{name}: slow refusal");
    }
}

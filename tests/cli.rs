//! The `grainkit` binary: JSON keys, file outputs, exit codes and one-line errors.

mod common;
use common::data_arg;
use std::path::{Path, PathBuf};
use std::process::Command;

fn grainkit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grainkit"))
        .args(args)
        .output()
        .expect("run grainkit")
}

/// Runs grainkit, requires success, and parses its JSON output.
fn grainkit_json(args: &[&str]) -> serde_json::Value {
    let out = grainkit(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON output")
}

/// `grainkit synth` (the default crushed-rock model) into `dir/pop`: its path.
fn synth(dir: &Path, grains: usize, seed: u64, points: usize, resolution: usize) -> PathBuf {
    synth_model(dir, "crushed", grains, seed, points, resolution)
}

/// `grainkit synth --model MODEL` into `dir/pop`: its path.
fn synth_model(
    dir: &Path,
    model: &str,
    grains: usize,
    seed: u64,
    points: usize,
    resolution: usize,
) -> PathBuf {
    let pop = dir.join("pop");
    let (g, s, p, r) = (
        grains.to_string(),
        seed.to_string(),
        points.to_string(),
        resolution.to_string(),
    );
    let out = grainkit(&[
        "synth",
        "--model",
        model,
        "--grains",
        &g,
        "--seed",
        &s,
        "--points",
        &p,
        "--resolution",
        &r,
        "--out",
        pop.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    pop
}

/// The SH surface of NIST particle IN-coarse-anm-`name`.
fn nist_surface(name: &str) -> grainkit::sh::eval::ShSurface {
    let anm = data_arg(&format!("nist-anm/IN-coarse-anm-{name}.dat"));
    grainkit::sh::eval::ShSurface::new(grainkit::sh::anm::read(anm).unwrap())
}

#[test]
fn info_json_has_every_key() {
    let v = grainkit_json(&["info", &data_arg("trimesh_box.stl"), "--json"]);
    for k in [
        "vertices",
        "faces",
        "closed",
        "manifold",
        "oriented",
        "components",
        "genus",
        "volume",
        "area",
        "centroid",
        "inertia",
        "principal_moments",
        "principal_axes",
    ] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    assert_eq!(v["vertices"], 8);
    assert_eq!(v["faces"], 12);
    assert_eq!(v["genus"], 0);
    assert_eq!(v["closed"], true);
    assert!((v["volume"].as_f64().unwrap() - 3.0).abs() < 1e-12);
    assert!((v["area"].as_f64().unwrap() - 17.0).abs() < 1e-12);
    assert_eq!(v["inertia"].as_array().unwrap().len(), 3);
}

#[test]
fn info_on_an_open_mesh_reports_why_there_is_no_volume() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("open.off");
    std::fs::write(
        &p,
        "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    let out = grainkit(&["info", p.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["closed"], false);
    assert!(v["volume"].is_null());
    assert!(v["mass_error"]
        .as_str()
        .unwrap()
        .contains("4 boundary edges"));
}

#[test]
fn hull_convert_repair() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n).to_string_lossy().into_owned();
    assert!(
        grainkit(&["convert", &data_arg("trimesh_capsule.stl"), &d("cap.ply")])
            .status
            .success()
    );
    assert!(grainkit(&["hull", &d("cap.ply"), "--out", &d("hull.obj")])
        .status
        .success());
    let hull = grainkit::mesh::io::read_mesh(d("hull.obj")).unwrap();
    assert!(grainkit::report(&hull).is_closed_oriented_manifold());
    // Repair an inverted mesh.
    let inv = grainkit::mesh::primitives::icosphere(2, 1.0).flipped();
    grainkit::mesh::io::write_mesh(d("inv.off"), &inv, &Default::default()).unwrap();
    let out = grainkit(&["repair", &d("inv.off"), "--out", &d("fixed.off"), "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["flipped_components"], 1);
    assert_eq!(v["closed_oriented_manifold"], true);
    // Hull of a point cloud file.
    std::fs::write(d("pts.xyz"), "0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.1 0.1 0.1\n").unwrap();
    assert!(grainkit(&["hull", &d("pts.xyz"), "-o", &d("tet.stl")])
        .status
        .success());
    assert_eq!(
        grainkit::mesh::io::read_mesh(d("tet.stl"))
            .unwrap()
            .face_count(),
        4
    );
}

#[test]
fn errors_are_one_line_with_exit_code_1() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.ply");
    std::fs::write(
        &bad,
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n",
    )
    .unwrap();
    for args in [
        vec!["info", "/no/such/file.ply"],
        vec!["info", bad.to_str().unwrap()],
        vec!["convert", &data_arg("trimesh_box.stl"), "/tmp/x.vtk"],
    ] {
        let out = grainkit(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with("grainkit: error: "), "{err}");
    }
    assert_eq!(grainkit(&["frobnicate"]).status.code(), Some(2));
    assert!(grainkit(&["--help"]).status.success());
    assert!(grainkit(&["--version"]).status.success());
}

#[test]
fn demo_runs_on_built_in_shapes() {
    let dir = tempfile::tempdir().unwrap();
    let v = grainkit_json(&["demo", "--out", dir.path().to_str().unwrap(), "--json"]);
    // Every shape's row, so that the loop below cannot pass on an empty report.
    let rows = v.as_array().unwrap();
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["quantity"].as_str().unwrap())
        .collect();
    for q in [
        "ellipsoid volume",
        "lattice hull volume",
        "sphere volume",
        "NIST 00005 volume",
        "grid N=10",
    ] {
        assert!(names.iter().any(|n| n.contains(q)), "{q} not in {names:?}");
    }
    for row in rows {
        let q = row["quantity"].as_str().unwrap();
        // Parametric meshes with 200 faces lose volume by construction; the rest is exact.
        let tol = if q.contains("N=10") {
            0.15
        } else if q.contains("NIST") {
            0.015
        } else {
            1e-3
        };
        assert!(row["relative_error"].as_f64().unwrap() < tol, "{row}");
    }
    assert!(dir.path().join("lattice_hull.off").exists());
}

#[test]
fn sh_mesh_and_fit() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n).to_string_lossy().into_owned();
    let anm = data_arg("nist-anm/IN-coarse-anm-00049.dat");
    let run = |args: &[&str]| -> serde_json::Value {
        let out = grainkit(args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = run(&[
        "sh",
        "mesh",
        &anm,
        "--out",
        &d("dense.ply"),
        "--resolution",
        "30",
        "--json",
    ]);
    assert_eq!(v["faces"], 18000);
    assert!((v["volume"].as_f64().unwrap() / 1377.0 - 1.0).abs() < 0.015);
    for (method, n, faces, paper) in [
        ("grid", "3", 12, 18),
        ("equal-arc", "7", 84, 98),
        ("equal-arc", "10", 180, 200),
    ] {
        let v = run(&[
            "sh",
            "mesh",
            &anm,
            "--out",
            &d("p.off"),
            "--method",
            method,
            "--divisions",
            n,
            "--json",
        ]);
        assert_eq!(v["faces"], faces);
        assert_eq!(v["paper_face_count"], paper);
    }
    let v = run(&[
        "sh",
        "fit",
        &d("dense.ply"),
        "--degree",
        "15",
        "--out",
        &d("fit.anm"),
        "--json",
    ]);
    assert!(v["relative_squared_error"].as_f64().unwrap() < 1e-3);
    let refit = grainkit::sh::anm::read(d("fit.anm")).unwrap();
    assert_eq!(refit.degree(), 15);
    // The fitted a_00 matches the original's closely (same centroid up to mesh error).
    let orig = grainkit::sh::anm::read(&anm).unwrap();
    assert!((refit.get(0, 0).re / orig.get(0, 0).re - 1.0).abs() < 1e-3);
    // Usage errors: neither a resolution nor a method.
    assert_eq!(
        grainkit(&["sh", "mesh", &anm, "--out", &d("x.ply")])
            .status
            .code(),
        Some(1)
    );
    assert_eq!(
        grainkit(&[
            "sh",
            "mesh",
            &anm,
            "--out",
            &d("x.ply"),
            "--resolution",
            "3",
            "--method",
            "grid"
        ])
        .status
        .code(),
        Some(2)
    );
}

#[test]
fn describe_and_compare() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    for name in ["00005", "00013", "00025", "00032"] {
        let s = nist_surface(name);
        let dense = grainkit::sh::mesh::dense_mesh(&s, 12).unwrap();
        grainkit::mesh::io::write_mesh(a.join(format!("{name}.ply")), &dense, &Default::default())
            .unwrap();
        let coarse = grainkit::sh::parametric::parametric_mesh(
            &s,
            grainkit::sh::parametric::ParametricMethod::Grid,
            7,
        )
        .unwrap();
        grainkit::mesh::io::write_mesh(
            b.join(format!("{name}.off")),
            &coarse.mesh,
            &Default::default(),
        )
        .unwrap();
    }
    let files: Vec<String> = ["00005", "00013"]
        .iter()
        .map(|n| a.join(format!("{n}.ply")).to_string_lossy().into_owned())
        .collect();
    let out = grainkit(&["describe", &files[0], &files[1], "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 2);
    for row in v.as_array().unwrap() {
        for k in [
            "file",
            "volume",
            "area",
            "mean_radius",
            "sphericity",
            "convexity",
            "dims",
            "flatness",
            "elongation",
            "aspect_ratio",
            "obb_ac",
            "obb_bc",
            "large_faces",
            "zeta_lf",
        ] {
            assert!(row.get(k).is_some(), "missing {k}");
        }
        for m in ["pca", "obb", "caliper"] {
            let d = row["dims"][m].as_array().unwrap();
            assert!(d[0].as_f64() >= d[1].as_f64() && d[1].as_f64() >= d[2].as_f64());
        }
    }
    // The same numbers as the library.
    let d = grainkit::descriptors::describe(
        &grainkit::mesh::io::read_mesh(&files[0]).unwrap(),
        &Default::default(),
    )
    .unwrap();
    assert_eq!(v[0]["volume"].as_f64().unwrap(), d.volume);
    assert_eq!(v[0]["dims"]["obb"][2].as_f64().unwrap(), d.dims.obb[2]);
    // CSV: a header and one row per mesh.
    let out = grainkit(&["describe", &files[0], &files[1], "--csv"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 3);
    assert!(text.starts_with("file,volume,area,"));
    // A file name with a comma and a quote stays one RFC 4180 field.
    let odd = dir.path().join("a,\"b.ply");
    std::fs::copy(&files[0], &odd).unwrap();
    let out = grainkit(&["describe", odd.to_str().unwrap(), "--csv"]);
    let row = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .nth(1)
        .unwrap()
        .to_string();
    assert!(
        row.starts_with(&format!(
            "\"{}\",",
            odd.to_str().unwrap().replace('"', "\"\"")
        )),
        "{row}"
    );
    // An open mesh is reported and makes the exit code 1.
    let open = dir.path().join("open.off");
    std::fs::write(&open, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
    let out = grainkit(&["describe", &files[0], open.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v[1]["error"].as_str().unwrap().contains("boundary edges"));
    // KS between the two populations: identical volumes would give D = 0; coarse meshes lose volume.
    let v = grainkit_json(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
    ]);
    for k in [
        "volume",
        "area",
        "sphericity",
        "convexity",
        "flatness",
        "elongation",
        "aspect_ratio",
    ] {
        let d = v["ks"][k]["D"].as_f64().unwrap();
        let p = v["ks"][k]["p"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&d) && (0.0..=1.0).contains(&p), "{k}");
    }
    let out = grainkit(&[
        "compare",
        a.to_str().unwrap(),
        a.to_str().unwrap(),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["ks"]["volume"]["D"], 0.0);
    assert_eq!(v["ks"]["volume"]["p"], 1.0);
}

#[test]
fn pod_fit_info_reconstruct() {
    let dir = tempfile::tempdir().unwrap();
    let meshes = dir.path().join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    for name in ["00005", "00013", "00025", "00032", "00049", "00066"] {
        let m = grainkit::sh::mesh::dense_mesh(&nist_surface(name), 16).unwrap();
        grainkit::mesh::io::write_mesh(meshes.join(format!("{name}.ply")), &m, &Default::default())
            .unwrap();
    }
    let model = dir.path().join("nist.gkpod");
    let out = grainkit(&[
        "pod",
        "fit",
        meshes.to_str().unwrap(),
        "--directions",
        "200",
        "--out",
        model.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = grainkit(&["pod", "info", model.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["grains"], 6);
    assert_eq!(v["directions"], 200);
    assert_eq!(v["singular_values"].as_array().unwrap().len(), 6);
    let eps: Vec<f64> = v["epsilon"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(eps[0], 1.0);
    assert!(eps.windows(2).all(|w| w[1] <= w[0]) && eps[6] < 1e-20);
    assert!(v["delta1"].as_f64().unwrap() > 0.0);
    let rec = dir.path().join("rec");
    assert!(grainkit(&[
        "pod",
        "reconstruct",
        model.to_str().unwrap(),
        "--modes",
        "6",
        "--out",
        rec.to_str().unwrap()
    ])
    .status
    .success());
    let m = grainkit::mesh::io::read_mesh(rec.join("grain_00000.ply")).unwrap();
    assert!(grainkit::report(&m).is_closed_oriented_manifold());
    // A corrupted model is a one-line error.
    let mut bytes = std::fs::read(&model).unwrap();
    bytes.truncate(bytes.len() - 10);
    std::fs::write(&model, bytes).unwrap();
    let out = grainkit(&["pod", "info", model.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("truncated"));
}

#[test]
fn synth_then_pod_fit() {
    let dir = tempfile::tempdir().unwrap();
    let pop = dir.path().join("pop");
    let out = grainkit(&[
        "synth",
        "--grains",
        "8",
        "--seed",
        "3",
        "--points",
        "500",
        "--resolution",
        "10",
        "--out",
        pop.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let scan = grainkit::mesh::io::read_cloud(pop.join("grain_00007.xyz")).unwrap();
    assert_eq!(scan.len(), 501);
    let mesh = grainkit::mesh::io::read_mesh(pop.join("grain_00007.ply")).unwrap();
    assert_eq!(mesh.face_count(), 2000);
    // Deterministic: the files equal the library's grain.
    let g = grainkit::synth::grain(
        3,
        7,
        &grainkit::synth::SynthOptions {
            points: 500,
            resolution: 10,
            ..grainkit::synth::SynthOptions::default()
        },
    )
    .unwrap();
    assert_eq!(mesh, g.mesh);
    let model = dir.path().join("m.gkpod");
    let v = grainkit_json(&[
        "pod",
        "fit",
        pop.to_str().unwrap(),
        "--directions",
        "100",
        "--out",
        model.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["grains"], 8);
}

#[test]
fn scan_clean_and_pod_fit_from_scans() {
    let dir = tempfile::tempdir().unwrap();
    // Crushed rock (the default model): flat fracture faces and hollows. With a cell-only
    // void fill the grain α had to reach the faces' own size (28-60 mm²) and filled the
    // hollows: volume +2-6 %, convexity +0.04-0.08.
    let pop = synth_model(dir.path(), "crushed", 6, 4, 8000, 16);
    let p = pop.to_str().unwrap();
    let clean = dir.path().join("clean");
    let rows = grainkit_json(&[
        "scan",
        "clean",
        p,
        "--out",
        clean.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(rows.as_array().unwrap().len(), 6);
    for (i, r) in rows.as_array().unwrap().iter().enumerate() {
        assert_eq!(r["points"], 8016);
        assert_eq!(r["mesher"], "alpha");
        assert!(
            r["alpha"].as_f64().unwrap() > 0.0 && r["radial"].is_null(),
            "{r}"
        );
        assert!(r["outliers_removed"].as_u64().unwrap() >= 5, "{r}");
        // The written mesh is closed, centred on its centre of mass, in its principal frame,
        // and has the volume of the grain the scan was taken of (within 1 %).
        let m = grainkit::mesh::io::read_mesh(clean.join(format!("grain_{i:05}.ply"))).unwrap();
        let mp = grainkit::mass_properties(&m).unwrap();
        assert!(
            mp.centroid.iter().all(|x| x.abs() < 1e-9),
            "{:?}",
            mp.centroid
        );
        assert!(mp.inertia[0][1].abs() < 1e-6 * mp.inertia[0][0]);
        let truth = grainkit::mesh::io::read_mesh(pop.join(format!("grain_{i:05}.ply"))).unwrap();
        let tv = grainkit::mass_properties(&truth).unwrap().volume;
        assert!((mp.volume / tv - 1.0).abs() < 0.01, "{} vs {tv}", mp.volume);
        // The hollows stay hollow: convexity within 0.03 of the grain's (measured 0.009-0.023,
        // the scan's sampling rounds the hollows' edges).
        let o = grainkit::descriptors::DescribeOptions {
            skip_faces: true,
            ..Default::default()
        };
        let (c, ct) = (
            grainkit::descriptors::describe(&m, &o).unwrap().convexity,
            grainkit::descriptors::describe(&truth, &o)
                .unwrap()
                .convexity,
        );
        assert!((c - ct).abs() < 0.03, "convexity {c} vs {ct}");
    }
    // Radial binning on request: a fixed geodesic resolution.
    let radial = grainkit_json(&[
        "scan",
        "clean",
        pop.join("grain_00000.xyz").to_str().unwrap(),
        "--mesher",
        "radial",
        "--out",
        dir.path().join("radial").to_str().unwrap(),
        "--json",
    ]);
    let r = &radial[0];
    assert_eq!(r["mesher"], "radial");
    assert_eq!(r["radial"]["bins"], r["vertices"]);
    let fit = |extra: &[&str], name: &str| -> serde_json::Value {
        let model = dir.path().join(name);
        let mut args = vec!["pod", "fit", p, "--directions", "200", "--out"];
        args.push(model.to_str().unwrap());
        args.push("--json");
        args.extend_from_slice(extra);
        let out = grainkit(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let from_meshes = fit(&[], "meshes.gkpod");
    let from_scans = fit(&["--scans"], "scans.gkpod");
    assert_eq!(from_scans["grains"], 6);
    let (a, b) = (
        from_meshes["delta1"].as_f64().unwrap(),
        from_scans["delta1"].as_f64().unwrap(),
    );
    assert!(
        (a / b - 1.0).abs() < 0.1,
        "δ1 from meshes {a}, from scans {b}"
    );
    // A scan given as a file, and a scan that is not one grain's closed view.
    let one = pop.join("grain_00000.xyz");
    let out = grainkit(&[
        "pod",
        "fit",
        one.to_str().unwrap(),
        one.to_str().unwrap(),
        "--out",
        dir.path().join("two.gkpod").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let half = dir.path().join("half.xyz");
    let c = grainkit::mesh::io::read_cloud(&one).unwrap();
    let xmid = {
        let (lo, hi) = c.bounding_box().unwrap();
        0.5 * (lo[0] + hi[0])
    };
    let half_pts: Vec<_> = c
        .points()
        .iter()
        .filter(|q| q[0] > xmid + 3.0)
        .copied()
        .collect();
    grainkit::mesh::io::write_cloud(
        &half,
        &grainkit::PointCloud::new(half_pts).unwrap(),
        &Default::default(),
    )
    .unwrap();
    let out = grainkit(&[
        "scan",
        "clean",
        half.to_str().unwrap(),
        "--out",
        clean.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("half.xyz") && err.contains("partial"), "{err}");
    assert_eq!(err.trim().lines().count(), 1);
}

#[test]
fn synth_pod_fit_generate_compare_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n).to_string_lossy().into_owned();
    let run = |args: &[&str]| {
        let out = grainkit(args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    };
    run(&[
        "synth",
        "--grains",
        "40",
        "--points",
        "0",
        "--resolution",
        "12",
        "--out",
        &d("pop"),
    ]);
    run(&[
        "pod",
        "fit",
        &d("pop"),
        "--directions",
        "300",
        "--out",
        &d("m.gkpod"),
    ]);
    let out = run(&[
        "generate",
        &d("m.gkpod"),
        "--count",
        "60",
        "--modes",
        "10",
        "--seed",
        "5",
        "--out",
        &d("gen"),
        "--radii",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["grains"], 60);
    assert_eq!(v["modes"], 10);
    // The default generator draws again what would be a copy of one of the 40 grains (no
    // radius floor here), and keeps faces, its flattening calibrated in [0, 1].
    let rejected = v["rejection_rate"].as_f64().unwrap();
    assert!((0.0..0.5).contains(&rejected), "{rejected}");
    let keep = v["face_keep"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&keep), "{keep}");
    let csv = std::fs::read_to_string(dir.path().join("gen/radii.csv")).unwrap();
    assert_eq!(csv.lines().count(), 60);
    assert_eq!(csv.lines().next().unwrap().split(',').count(), 300);
    let g = grainkit::mesh::io::read_mesh(dir.path().join("gen/grain_00059.ply")).unwrap();
    assert_eq!(g.vertex_count(), 300);
    assert!(grainkit::mass_properties(&g).unwrap().volume > 1000.0);
    // Same seed, same grains; point clouds on request.
    run(&[
        "generate",
        &d("m.gkpod"),
        "--count",
        "3",
        "--modes",
        "10",
        "--seed",
        "5",
        "--out",
        &d("again"),
        "--format",
        "xyz",
    ]);
    let c = grainkit::mesh::io::read_cloud(dir.path().join("again/grain_00002.xyz")).unwrap();
    let m = grainkit::mesh::io::read_mesh(dir.path().join("gen/grain_00002.ply")).unwrap();
    assert_eq!(c.points(), m.vertices());
    // PLoM (and --kernel soize still accepted for the KDE).
    let out = run(&[
        "generate",
        &d("m.gkpod"),
        "--count",
        "50",
        "--modes",
        "10",
        "--method",
        "plom",
        "--out",
        &d("plom"),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["grains"], 50);
    let p = grainkit::mesh::io::read_mesh(dir.path().join("plom/grain_00049.ply")).unwrap();
    assert!(grainkit::mass_properties(&p).unwrap().volume > 1000.0);
    // A wider diffusion basis draws other grains.
    run(&[
        "generate",
        &d("m.gkpod"),
        "--count",
        "50",
        "--modes",
        "10",
        "--method",
        "plom",
        "--plom-basis",
        "30",
        "--out",
        &d("plom30"),
    ]);
    let q = grainkit::mesh::io::read_mesh(dir.path().join("plom30/grain_00049.ply")).unwrap();
    assert_ne!(p.vertices(), q.vertices());
    run(&[
        "generate",
        &d("m.gkpod"),
        "--count",
        "2",
        "--modes",
        "10",
        "--kernel",
        "soize",
        "--out",
        &d("soize"),
    ]);
    // Scanned (the training grains as star meshes) against generated.
    run(&[
        "pod",
        "reconstruct",
        &d("m.gkpod"),
        "--modes",
        "40",
        "--out",
        &d("rec"),
    ]);
    let out = run(&["compare", &d("rec"), &d("gen"), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "volume",
        "area",
        "mean_radius",
        "flatness",
        "elongation",
        "aspect_ratio",
    ] {
        let p = v["ks"][k]["p"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&p), "{k}: {p}");
    }
    assert!(v["ks"]["volume"]["p"].as_f64().unwrap() > 0.01, "{v}");
    // Bad options: one-line errors, exit 1.
    for args in [
        vec!["generate", &d("m.gkpod"), "--modes", "0", "--out", &d("x")],
        vec![
            "generate",
            &d("m.gkpod"),
            "--bandwidth",
            "wide",
            "--out",
            &d("x"),
        ],
        vec!["generate", &d("nope.gkpod"), "--out", &d("x")],
        vec![
            "generate",
            &d("m.gkpod"),
            "--modes",
            "10",
            "--method",
            "plom",
            "--plom-basis",
            "1",
            "--out",
            &d("x"),
        ],
    ] {
        let out = grainkit(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr).trim().lines().count(),
            1
        );
    }
}

#[test]
fn alpha_shape_of_a_ball() {
    let dir = tempfile::tempdir().unwrap();
    let pts = dir.path().join("ball.xyz");
    let mut s = 5u64;
    let mut r = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut p = Vec::new();
    while p.len() < 3000 {
        let q = [r(), r(), r()];
        if q[0] * q[0] + q[1] * q[1] + q[2] * q[2] < 1.0 {
            p.push(q);
        }
    }
    grainkit::mesh::io::write_cloud(
        &pts,
        &grainkit::PointCloud::new(p).unwrap(),
        &Default::default(),
    )
    .unwrap();
    let out_mesh = dir.path().join("a.ply");
    let v = grainkit_json(&[
        "alpha",
        pts.to_str().unwrap(),
        "--optimal",
        "--out",
        out_mesh.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["components"], 1);
    assert!(v["alpha"].as_f64().unwrap() >= v["alpha_solid"].as_f64().unwrap());
    // The optimal α's solid touches itself at vertices; the written surface is cut apart
    // there and stays a closed manifold.
    assert!(v["split_vertices"].as_u64().unwrap() > 0, "{v}");
    assert_eq!(v["closed"], true);
    assert_eq!(v["manifold"], true);
    let m = grainkit::mesh::io::read_mesh(&out_mesh).unwrap();
    assert_eq!(m.face_count() as u64, v["faces"].as_u64().unwrap());
    // An α above every cell's gives the convex hull (flat hull slivers have huge radii).
    grainkit_json(&[
        "alpha",
        pts.to_str().unwrap(),
        "--alpha",
        "1e300",
        "--out",
        out_mesh.to_str().unwrap(),
        "--json",
    ]);
    let m = grainkit::mesh::io::read_mesh(&out_mesh).unwrap();
    let hv = grainkit::mass_properties(&grainkit::convex_hull(m.vertices()).unwrap().mesh)
        .unwrap()
        .volume;
    let mv = grainkit::mass_properties(&m).unwrap().volume;
    assert!((mv / hv - 1.0).abs() < 1e-9, "{mv} vs {hv}");
    for bad in [
        vec!["alpha", pts.to_str().unwrap(), "--out", "x.ply"],
        vec![
            "alpha",
            pts.to_str().unwrap(),
            "--alpha",
            "-1",
            "--out",
            "x.ply",
        ],
    ] {
        let o = grainkit(&bad);
        assert_ne!(o.status.code(), Some(0), "{bad:?}");
    }
}

#[test]
fn alpha_grain_on_a_synthetic_scan() {
    let dir = tempfile::tempdir().unwrap();
    let pop = dir.path().join("pop");
    let o = grainkit(&[
        "synth",
        "--grains",
        "1",
        "--points",
        "20000",
        "--out",
        pop.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let out = dir.path().join("g.ply");
    let v = grainkit_json(&[
        "alpha",
        pop.join("grain_00000.xyz").to_str().unwrap(),
        "--grain",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["closed"], true);
    assert_eq!(v["manifold"], true);
    assert!(v["outliers_removed"].as_u64().unwrap() > 20);
}

#[test]
fn subdivide_writes_loops_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.ply");
    let v = grainkit_json(&[
        "subdivide",
        "tests/data/loop_input.obj",
        "--iterations",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        (v["faces_in"].as_u64(), v["faces"].as_u64()),
        (Some(80), Some(1280))
    );
    let m = grainkit::mesh::io::read_mesh(&out).unwrap();
    let want = grainkit::meshing::subdivide::loop_subdivide(
        &grainkit::mesh::io::read_mesh("tests/data/loop_input.obj").unwrap(),
        2,
    )
    .unwrap();
    assert_eq!(m.faces(), want.faces());
    let o = grainkit(&[
        "subdivide",
        "tests/data/loop_input.obj",
        "--iterations",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ne!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stderr).contains("exceed"));
}

#[test]
fn hausdorff_reports_both_sides() {
    let v = grainkit_json(&[
        "hausdorff",
        "tests/data/loop_input.obj",
        "tests/data/loop_meshlab.obj",
        "--json",
    ]);
    // MeshLab's values (tests/data/hausdorff_meshlab.json) to its single precision.
    assert!((v["a_to_b"]["max"].as_f64().unwrap() - 0.23809559643268585).abs() < 1e-6);
    assert!((v["b_to_a"]["max"].as_f64().unwrap() - 0.140173077583313).abs() < 1e-6);
    assert_eq!(v["symmetric"], v["a_to_b"]["max"]);
    assert_eq!(v["b_to_a"]["samples"], 642);
    let o = grainkit(&["hausdorff", "tests/data/loop_input.obj", "missing.obj"]);
    assert_ne!(o.status.code(), Some(0));
}

#[test]
fn decimate_reaches_the_target_and_reports_what_it_cannot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.ply");
    let out_s = out.to_str().unwrap();
    let v = grainkit_json(&[
        "decimate",
        "tests/data/loop_meshlab.obj",
        "--faces",
        "98",
        "--preserve-topology",
        "--out",
        out_s,
        "--json",
    ]);
    assert_eq!(
        (v["faces_in"].as_u64(), v["faces"].as_u64()),
        (Some(1280), Some(98))
    );
    assert_eq!(v["reached"], true);
    assert_eq!(v["topology_checked"], true);
    assert!(v["hausdorff"].as_f64().unwrap() <= v["hausdorff_before_fit"].as_f64().unwrap());
    let info = grainkit_json(&["info", out_s, "--json"]);
    assert_eq!(
        (info["closed"].clone(), info["genus"].clone()),
        (true.into(), 0.into())
    );
    // MeshLab's algorithm alone, by fraction, with every flag.
    let v = grainkit_json(&[
        "decimate",
        "tests/data/loop_meshlab.obj",
        "--fraction",
        "0.25",
        "--fit-iterations",
        "0",
        "--preserve-normal",
        "--planar-quadric",
        "--no-optimal-placement",
        "--quality-threshold",
        "0.1",
        "--out",
        out_s,
        "--json",
    ]);
    assert_eq!(v["faces"].as_u64(), Some(320));
    assert!(v["hausdorff"].is_null());
    // The fast preset: collapses in passes, no fit unless asked; closed meshes only.
    let v = grainkit_json(&[
        "decimate",
        "tests/data/loop_meshlab.obj",
        "--faces",
        "200",
        "--preset",
        "fast",
        "--out",
        out_s,
        "--json",
    ]);
    assert_eq!(
        (v["faces"].as_u64(), v["reached"].as_bool()),
        (Some(200), Some(true))
    );
    assert!(v["hausdorff"].is_null());
    let info = grainkit_json(&["info", out_s, "--json"]);
    assert_eq!(
        (info["closed"].clone(), info["genus"].clone()),
        (true.into(), 0.into())
    );
    let v = grainkit_json(&[
        "decimate",
        "tests/data/loop_meshlab.obj",
        "--faces",
        "200",
        "--preset",
        "fast",
        "--fit-iterations",
        "2",
        "--out",
        out_s,
        "--json",
    ]);
    assert!(v["hausdorff"].as_f64().unwrap() <= v["hausdorff_before_fit"].as_f64().unwrap());
    // An odd target on a closed mesh ends one below, with a warning.
    let o = grainkit(&[
        "decimate",
        "tests/data/loop_meshlab.obj",
        "--faces",
        "99",
        "--out",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stderr).contains("faces in pairs"));
    // No target: a usage error; a bad fraction: a failure with one line.
    let o = grainkit(&["decimate", "tests/data/loop_meshlab.obj", "--out", out_s]);
    assert_eq!(o.status.code(), Some(2));
    let o = grainkit(&[
        "decimate",
        "tests/data/loop_meshlab.obj",
        "--fraction",
        "3",
        "--out",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("(0, 1]"));
}

#[test]
fn study_simplification_prints_the_table() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        data_arg("nist-anm/IN-coarse-anm-00005.dat"),
        dir.path().join("IN-coarse-anm-00005.dat"),
    )
    .unwrap();
    let v = grainkit_json(&[
        "study",
        "simplification",
        "--anm-dir",
        dir.path().to_str().unwrap(),
        "--resolution",
        "12",
        "--faces",
        "18,98",
        "--json",
    ]);
    assert_eq!(v["grains"], 1);
    assert_eq!(v["dense_faces"], 2880);
    assert_eq!(v["summary"].as_array().unwrap().len(), 8);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 8);
    let qec = rows
        .iter()
        .find(|r| r["method"] == "grainkit-qec" && r["faces"] == 18)
        .unwrap();
    assert_eq!(qec["mesh_faces"], 18);
    let grid = rows
        .iter()
        .find(|r| r["method"] == "sh-method2-grid" && r["faces"] == 18)
        .unwrap();
    assert_eq!(grid["mesh_faces"], 12);
    assert!(qec["hausdorff"].as_f64().unwrap() < grid["hausdorff"].as_f64().unwrap());
    let o = grainkit(&["study", "simplification", "--anm-dir", "/nonexistent"]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn dem_compress_and_lmgc90_export_write_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let pop = synth(dir.path(), 4, 2, 100, 8);
    let p = pop.to_str().unwrap();
    let run = dir.path().join("run");
    let v = grainkit_json(&[
        "dem",
        "compress",
        p,
        "--count",
        "8",
        "--faces",
        "40",
        "--friction",
        "0.3",
        "--force",
        "5",
        "--section",
        "0.2",
        "--max-time",
        "0.004",
        "--dt",
        "2e-4",
        "--vtk-every",
        "10",
        "--out",
        run.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["grains"], 8);
    assert_eq!(v["steps"], 20);
    assert_eq!(v["equilibrium"], false);
    for k in ["solid_fraction", "z1", "z2", "z3", "rattler_fraction"] {
        assert!(v[k].as_f64().unwrap().is_finite(), "{k}");
    }
    assert!(v["benchmark"]["steps_per_second"].as_f64().unwrap() > 0.0);
    let csv = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    assert!(csv.starts_with("step,time,solid_fraction,z1,z2,z3"));
    assert_eq!(csv.lines().count(), 1 + 2);
    // ParaView's files: three parts per snapshot (steps 0, 10 and 20) in one collection.
    let pvd = std::fs::read_to_string(run.join("grains.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet ").count(), 9, "{pvd}");
    for part in ["grains", "walls", "contacts"] {
        for step in ["0000000", "0000010", "0000020"] {
            let f = run.join(format!("{part}_{step}.vtp"));
            assert!(std::fs::read_to_string(&f)
                .unwrap()
                .contains("<VTKFile type=\"PolyData\""));
        }
    }
    assert!(run.join("result.json").is_file() && run.join("contacts.csv").is_file());
    // The command is the library's protocol: the same grains and options through
    // `protocols::compression_test` give the same run, to the bit.
    let mut files: Vec<PathBuf> = std::fs::read_dir(&pop)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|f| f.extension().is_some_and(|x| x == "ply"))
        .collect();
    files.sort();
    let meshes: Vec<_> = files
        .iter()
        .map(|f| grainkit::mesh::io::read_mesh(f).unwrap())
        .collect();
    let preparation = grainkit::protocols::GrainPreparation {
        faces: 40,
        ..Default::default()
    };
    let bodies =
        grainkit::protocols::prepare_grains(&meshes, 8, &preparation, &|i| i.to_string(), &|| {})
            .unwrap();
    let setup = grainkit::protocols::CompressionSetup {
        options: grainkit::dem::compression::CompressionOptions {
            friction: 0.3,
            max_time: 0.004,
            dt: 2e-4,
            ..Default::default()
        },
        section: Some(0.2),
        force: Some(5.0),
        sample_every: 10,
    };
    let t = grainkit::protocols::compression_test(bodies, &setup, &mut ()).unwrap();
    assert_eq!(v["steps"], t.result.steps);
    assert_eq!(v["solid_fraction"], t.result.packing.solid_fraction);
    assert_eq!(v["wall_forces"][1], t.result.wall_forces[1]);
    let deck = dir.path().join("deck").join("DATBOX");
    let out = grainkit(&[
        "export",
        "lmgc90",
        p,
        "--count",
        "8",
        "--faces",
        "40",
        "--section",
        "0.2",
        "--out",
        deck.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = grainkit::dem::lmgc90::read::read_datbox(&deck).unwrap();
    assert_eq!(read.bodies.len(), 10);
    assert!(dir.path().join("deck/gen_sample.py").is_file());
    assert!(dir.path().join("deck/command.py").is_file());
    // Too small a section for the grains: exit code 1 and one line.
    let out = grainkit(&[
        "dem",
        "compress",
        p,
        "--section",
        "0.01",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
}

#[test]
fn pipeline_runs_the_chain_and_writes_a_report_with_every_plot() {
    let dir = tempfile::tempdir().unwrap();
    let pop = synth(dir.path(), 12, 4, 8000, 10);
    // A bad scan among them is reported and left out.
    std::fs::write(pop.join("grain_99999.xyz"), "0 0 0\n1 0 0\n0 1 0\n").unwrap();
    let out = dir.path().join("run");
    let v = grainkit_json(&[
        "pipeline",
        "--input",
        pop.to_str().unwrap(),
        "--grains",
        "13",
        "--directions",
        "120",
        "--dem-grains",
        "4",
        "--max-time",
        "0.4",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["grains"], 12);
    assert_eq!(v["skipped"].as_array().unwrap().len(), 1);
    // The bad scan and the DEM's time limit are warnings, in the summary and the report.
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        warnings[0].starts_with("1 of 13 input grains were left out"),
        "{warnings:?}"
    );
    assert_eq!(
        warnings
            .iter()
            .any(|w| w.starts_with("DEM: no equilibrium")),
        v["dem"]["equilibrium"] == false
    );
    assert!(v["skipped"][0]["file"]
        .as_str()
        .unwrap()
        .ends_with("grain_99999.xyz"));
    let k = v["modes"].as_u64().unwrap();
    assert!((1..12).contains(&k));
    assert!(v["epsilon_k"].as_f64().unwrap() <= 0.05);
    assert_eq!(v["dem"]["grains"], 4);
    for key in ["volume", "convexity", "large_faces", "zeta_lf"] {
        let p = v["ks"][key]["p"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&p), "{key}");
    }
    // The four generators compared on the run's model (PLoM needs k + 2 <= 12 grains).
    let gens = v["generators"].as_array().unwrap();
    assert!(gens.len() >= 2 && gens[0]["method"] == "kde", "{gens:?}");
    for g in gens {
        assert_eq!(g["p_k"].as_object().unwrap().len(), 12);
        assert!(g["passing"].as_u64().unwrap() <= 12);
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("The four generators on this model"));
    assert!(html.contains("<li>1 of 13 input grains were left out"));
    let figures = v["figures"].as_u64().unwrap() as usize;
    assert_eq!(html.matches("<figure id=").count(), figures);
    assert!(html.contains(&format!("data-figures=\"{figures}\"")));
    for id in [
        "fig-epsilon",
        "fig-mode1",
        "fig-pdf-volume",
        "fig-pdf-aspect_ratio",
        "fig-large-faces",
        "fig-zeta",
        "fig-mesh-alpha",
        "fig-mesh-decimated_100",
        "fig-mesh-hull",
        "fig-dem-rho",
        "fig-dem-z",
        "fig-dem-k",
        "fig-dem-forces",
        "fig-dem-forces-settled",
        "fig-dem-connectivity",
    ] {
        let at = html.find(&format!("<figure id=\"{id}\"")).expect(id);
        let svg = &html[at..at + html[at..].find("</figure>").unwrap()];
        assert!(
            svg.contains("<path") || svg.contains("<polygon"),
            "{id} is empty"
        );
    }
    // The outputs exist and parse back.
    let deck = grainkit::dem::lmgc90::read::read_datbox(&out.join("lmgc90/DATBOX")).unwrap();
    assert_eq!(deck.bodies.len(), 4 + 2);
    let csv = std::fs::read_to_string(out.join("dem/timeseries.csv")).unwrap();
    assert!(csv.lines().count() >= 2);
    grainkit::pod::file::load(out.join("model.gkpod")).unwrap();
    let hull = grainkit::mesh::io::read_mesh(out.join("dem_grains/grain_00003.ply")).unwrap();
    assert!(hull.face_count() <= 100);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["modes"], v["modes"]);
    // Bad sizes are refused before anything runs.
    let bad = grainkit(&["pipeline", "--grains", "2", "--out", out.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(1));
}

#[test]
fn pipeline_takes_closed_meshes_when_the_input_has_no_scans() {
    let dir = tempfile::tempdir().unwrap();
    let pop = synth(dir.path(), 6, 8, 0, 8);
    let meshes = dir.path().join("meshes");
    std::fs::create_dir(&meshes).unwrap();
    for e in std::fs::read_dir(&pop).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "ply") {
            std::fs::copy(&p, meshes.join(p.file_name().unwrap())).unwrap();
        }
    }
    let out = dir.path().join("run");
    let v = grainkit_json(&[
        "pipeline",
        "--input",
        meshes.to_str().unwrap(),
        "--directions",
        "100",
        "--dem-grains",
        "3",
        "--max-time",
        "0.02",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["grains"], 6);
    assert!(v["skipped"].as_array().unwrap().is_empty());
    assert!(out.join("report.html").is_file() && !out.join("scans").exists());
}

#[test]
fn study_generation_reports_every_descriptor_per_cell_and_median() {
    let v = grainkit_json(&[
        "study",
        "generation",
        "--sizes",
        "20",
        "--modes",
        "3,50",
        "--seeds",
        "1,2",
        "--generated",
        "20",
        "--directions",
        "200",
        "--no-nist",
        "--json",
    ]);
    // k = 50 exceeds 20 grains' modes: 2 seeds x 1 k x 4 methods (KDE, KDE with faces,
    // Gaussian, PLoM) cells, 4 medians.
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 8);
    let medians = v["medians"].as_array().unwrap();
    assert_eq!(medians.len(), 4);
    assert!(medians.iter().any(|m| m["method"] == "plom"));
    assert!(medians.iter().any(|m| m["method"] == "kde-faces"));
    for m in medians {
        assert_eq!(m["seeds"], 2);
        let passing = m["bar"]["passing"].as_u64().unwrap();
        assert!(passing <= 12);
        assert!(m["bar"]["holds"].is_boolean());
        let copies = m["distinctness"]["copies"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&copies), "{m}");
        assert!(m["distinctness"]["scanned_median"].as_f64().unwrap() > 0.0);
        let d = m["descriptors"].as_array().unwrap();
        assert_eq!(d.len(), 12);
        for x in d {
            let p = x["p_k"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&p), "{x}");
        }
    }
    // --methods picks the generators.
    let two = grainkit_json(&[
        "study",
        "generation",
        "--sizes",
        "20",
        "--modes",
        "3",
        "--seeds",
        "1",
        "--generated",
        "20",
        "--directions",
        "200",
        "--no-nist",
        "--methods",
        "kde-faces,gaussian",
        "--json",
    ]);
    let methods: Vec<&str> = two["medians"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["kde-faces", "gaussian"]);
    let bad = grainkit(&["study", "generation", "--sizes", "2", "--json"]);
    assert!(!bad.status.success());
}

/// `dem compress` prepares each input mesh once (a population cycled to reach --count) on
/// every thread: one thread and two give the same time series.
#[test]
fn dem_compress_is_the_same_on_one_thread_and_two() {
    let dir = tempfile::tempdir().unwrap();
    let pop = synth(dir.path(), 3, 5, 100, 8);
    let run = |threads: &str| {
        let out = dir.path().join(format!("run{threads}"));
        let o = Command::new(env!("CARGO_BIN_EXE_grainkit"))
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "dem",
                "compress",
                pop.to_str().unwrap(),
                "--count",
                "7",
                "--faces",
                "40",
                "--max-time",
                "0.004",
                "--out",
                out.to_str().unwrap(),
                "--json",
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("timeseries.csv")).unwrap()
    };
    assert_eq!(run("1"), run("2"));
}

/// `pipeline --input` takes a folder of spherical-harmonic grains (NIST's
/// `*-anm-*.dat`), meshes them densely and runs the chain; NIST's geometry table beside them
/// is not a grain and is not read.
#[test]
fn pipeline_takes_nist_anm_files_as_input() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("nist");
    std::fs::create_dir(&input).unwrap();
    for f in [
        "IN-coarse-anm-00005.dat",
        "IN-coarse-anm-00013.dat",
        "IN-coarse-anm-00025.dat",
        "IN-coarse-anm-00032.dat",
        "IN-coarse-geom.dat",
    ] {
        std::fs::copy(common::data(&format!("nist-anm/{f}")), input.join(f)).unwrap();
    }
    let out = dir.path().join("run");
    let v = grainkit_json(&[
        "pipeline",
        "--input",
        input.to_str().unwrap(),
        "--directions",
        "120",
        "--dem-grains",
        "4",
        "--max-time",
        "0.05",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["grains"], 4);
    assert_eq!(
        v["skipped"].as_array().unwrap().len(),
        0,
        "{}",
        v["skipped"]
    );
    // The surfaces are the dense SH meshes (20·40² triangles), centred in their frames, of
    // the particles' own size (about 12-13 mm across).
    let m = grainkit::mesh::io::read_mesh(out.join("clean/grain_00000.ply")).unwrap();
    assert_eq!(m.face_count(), 32_000);
    let d = v["dem"]["cell"]["diameter"].as_f64().unwrap();
    assert!((0.008..0.016).contains(&d), "{d}");
    // Four grains cannot fill Ouhbi et al.'s layers: the cell is the periodic minimum, said so.
    assert_eq!(v["dem"]["cell"]["periodic_minimum"], true);
    assert!(v["warnings"].as_array().unwrap().iter().any(|w| w
        .as_str()
        .unwrap()
        .starts_with("the cell is the smallest periodic one")));
}

/// The `[default: …]` that `--help` prints for `--flag`, as a number.
fn help_default(help: &str, flag: &str) -> f64 {
    let at = help
        .find(&format!("--{flag} <"))
        .unwrap_or_else(|| panic!("--{flag} in {help}"));
    let rest = &help[at..];
    let d = rest.find("[default: ").unwrap() + "[default: ".len();
    let end = rest[d..].find(']').unwrap();
    rest[d..d + end].parse().unwrap()
}

/// The command line's defaults are the library's: each `[default: …]` that `dem compress
/// --help` prints parses to the value of `CompressionOptions::default()` or
/// `GrainPreparation::default()`.
#[test]
fn dem_compress_help_defaults_are_the_librarys() {
    let help = String::from_utf8(grainkit(&["dem", "compress", "--help"]).stdout).unwrap();
    let default_of = |flag: &str| help_default(&help, flag);
    let o = grainkit::dem::compression::CompressionOptions::default();
    let g = grainkit::protocols::GrainPreparation::default();
    for (flag, library) in [
        ("dt", o.dt),
        ("max-time", o.max_time),
        ("kinetic-threshold", o.kinetic_threshold),
        ("compression-time", o.compression_time),
        ("tolerance", o.tolerance),
        ("iterations", o.max_iterations as f64),
        ("friction", o.friction),
        ("seed", o.seed as f64),
        ("faces", g.faces as f64),
        ("unit", g.unit),
        ("density", g.density),
    ] {
        assert_eq!(default_of(flag), library, "--{flag}");
    }
}

/// `dem run`'s defaults are the library's `RunOptions::default()`.
#[test]
fn dem_run_help_defaults_are_the_librarys() {
    let help = String::from_utf8(grainkit(&["dem", "run", "--help"]).stdout).unwrap();
    let default_of = |flag: &str| help_default(&help, flag);
    let s = grainkit::dem::lmgc90::convert::RunOptions::default().solver;
    for (flag, library) in [
        ("dt", s.dt),
        ("theta", s.theta),
        ("tolerance", s.tolerance),
        ("iterations", s.max_iterations as f64),
    ] {
        assert_eq!(default_of(flag), library, "--{flag}");
    }
}

/// `dem run --dof` starts a deck from the state an LMGC90 run reached (its OUTBOX/DOF.LAST):
/// the solid fraction of that state is LMGC90's own (0.5424343, from its result), and the
/// packing statistics come with it.
#[test]
fn dem_run_continues_lmgc90s_final_state() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lmgc90-restart");
    let v = grainkit_json(&[
        "dem",
        "run",
        dir.join("DATBOX").to_str().unwrap(),
        "--dof",
        dir.join("OUTBOX/DOF.LAST").to_str().unwrap(),
        "--steps",
        "1",
        "--dt",
        "2e-4",
        "--iterations",
        "400",
        "--gravity",
        "0,0,0",
        "--periodic",
        "0.11700158136861565,0.11700158136861565",
        "--contact-points",
        "lmgc90",
        "--json",
    ]);
    let rho = v["packing"]["solid_fraction"].as_f64().unwrap();
    assert!((rho - 0.5424343).abs() < 1e-6, "{rho}");
    assert!(v["window"]["rattler_fraction"].as_f64().is_some());
}

/// The other commands' numeric defaults are the library's too: `scan clean` (outliers,
/// α-shape and radial meshers), `decimate`, `describe`, `generate`, `pipeline` and `dem
/// compress --cundall-neighbor`, each `[default: …]` of `--help` against the `Default` of the
/// options it fills.
#[test]
fn every_commands_help_defaults_are_the_librarys() {
    use grainkit::scan::{
        alpha_mesh::AlphaOptions, outliers::OutlierOptions, radial::RadialOptions,
    };
    let help = |args: &[&str]| String::from_utf8(grainkit(args).stdout).unwrap();
    let (out, alpha, radial) = (
        OutlierOptions::default(),
        AlphaOptions::default(),
        RadialOptions::default(),
    );
    let dec = grainkit::meshing::decimate::DecimateOptions::default();
    let desc = grainkit::descriptors::DescribeOptions::default();
    let gen = grainkit::generate::GenerateOptions::default();
    let nu = grainkit::dem::contact::PointRule::LMGC90.parameter();
    let pipe = grainkit::PipelineOptions::default();
    // (the command's --help, its flags and the library's value of each)
    type Case<'a> = (&'a [&'a str], &'a [(&'a str, f64)]);
    let cases: [Case; 6] = [
        (
            &["scan", "clean", "--help"],
            &[
                ("outlier-neighbours", out.neighbours as f64),
                ("outlier-std-ratio", out.std_ratio),
                ("smoothing-neighbours", alpha.smoothing_neighbours as f64),
                ("points-per-bin", radial.points_per_bin),
                ("max-hole-fraction", alpha.max_hole_fraction),
            ],
        ),
        (
            &["decimate", "--help"],
            &[
                ("boundary-weight", dec.boundary_weight),
                ("quality-threshold", dec.quality_threshold),
                ("planar-weight", dec.planar_weight),
            ],
        ),
        (
            &["describe", "--help"],
            &[("k", desc.k as f64), ("epsilon", desc.faces.epsilon)],
        ),
        (
            &["generate", "--help"],
            &[
                ("modes", gen.modes as f64),
                ("min-radius-fraction", gen.min_radius_fraction),
            ],
        ),
        (
            &["pipeline", "--help"],
            &[
                ("friction", pipe.compression.friction),
                ("max-time", pipe.compression.max_time),
                ("directions", pipe.directions as f64),
                ("error-level", pipe.error_level),
                ("seed", pipe.seed as f64),
            ],
        ),
        (&["dem", "compress", "--help"], &[("cundall-neighbor", nu)]),
    ];
    for (args, flags) in cases {
        let h = help(args);
        for &(flag, library) in flags {
            assert_eq!(help_default(&h, flag), library, "{} --{flag}", args[0]);
        }
    }
    // The radial mesher's hole limit is the α-shape mesher's: one flag serves both.
    assert_eq!(alpha.max_hole_fraction, radial.max_hole_fraction);
}

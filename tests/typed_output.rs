//! The JSON documents are written from the library's types: what each
//! type serializes to is what the CLI prints, so the keys are pinned here against the names
//! the documents have always used.

use grainkit::descriptors::population::{describe_files, ks_table, Outcome, SCALARS};
use grainkit::descriptors::DescribeOptions;
use serde_json::Value;
use std::path::PathBuf;

mod common;

fn keys(v: &Value) -> Vec<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

#[test]
fn described_files_serialize_as_the_describe_document() {
    let files = vec![
        common::data("loop_input.obj"),
        PathBuf::from("no/such/file.obj"),
    ];
    let rows = describe_files(&files, &DescribeOptions::default(), &|| {});
    assert!(matches!(rows[0].outcome, Outcome::Described(_)));
    let v = serde_json::to_value(&rows).unwrap();
    let mut want: Vec<String> = SCALARS.iter().map(|s| s.to_string()).collect();
    want.extend(["dims", "equivalent_diameter", "file"].map(String::from));
    want.sort();
    assert_eq!(keys(&v[0]), want);
    // The box is not in the document, its dimensions are.
    assert_eq!(keys(&v[0]["dims"]), ["caliper", "obb", "pca"]);
    assert_eq!(
        v[0]["large_faces"].as_u64(),
        rows[0].descriptors().unwrap().large_faces.map(|n| n as u64)
    );
    // A file that cannot be read is its name and its error, nothing else.
    assert_eq!(keys(&v[1]), ["error", "file"]);
    assert!(v[1]["error"].as_str().unwrap().contains("no/such/file.obj"));
    assert!(rows[1].descriptors().is_none());
}

#[test]
fn ks_rows_use_the_papers_letters_and_skip_failed_files() {
    let files = vec![
        common::data("loop_input.obj"),
        common::data("loop_meshlab.obj"),
    ];
    let a = describe_files(&files, &DescribeOptions::default(), &|| {});
    let b = describe_files(&files[..1], &DescribeOptions::default(), &|| {});
    let t = ks_table(&a, &b).unwrap();
    assert_eq!(t.len(), 12);
    assert_eq!(t.iter().map(|r| r.descriptor).collect::<Vec<_>>(), SCALARS);
    assert!(t.iter().all(|r| r.n_a == 2 && r.n_b == 1));
    let v = serde_json::to_value(t[0]).unwrap();
    assert_eq!(keys(&v), ["D", "n_a", "n_b", "p"]);
    // Without faces the face descriptors are not compared.
    let o = DescribeOptions {
        skip_faces: true,
        ..Default::default()
    };
    let c = describe_files(&files, &o, &|| {});
    let t = ks_table(&c, &a).unwrap();
    assert_eq!(t.len(), 10);
    assert!(!t
        .iter()
        .any(|r| r.descriptor == "large_faces" || r.descriptor == "zeta_lf"));
}

#[test]
fn compression_results_carry_the_papers_names() {
    use grainkit::dem::compression::{CompressionResult, Packing};
    let r = CompressionResult {
        samples: Vec::new(),
        packing: Packing {
            solid_fraction: 0.6,
            z: [1.0, 2.0, 3.0],
            ..Default::default()
        },
        window_packing: Packing::default(),
        equilibrium: true,
        steps: 10,
        time: 0.1,
        mean_diameter: 0.03,
        grains: 4,
        wall_forces: [1.0, 2.0],
        energy_excess: -1.0,
        energy_budget: 5.0,
    };
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!((v["z1"].as_f64(), v["z3"].as_f64()), (Some(1.0), Some(3.0)));
    assert_eq!(v["energy_audit"]["budget"].as_f64(), Some(5.0));
    assert!(v.get("samples").is_none() && v.get("z").is_none());
}

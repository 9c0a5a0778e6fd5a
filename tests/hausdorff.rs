//! Hausdorff distance against MeshLab: tests/data/hausdorff_meshlab.json is pymeshlab's
//! `get_hausdorff_distance` with vertex samples only (tests/data/make_hausdorff_fixture.py)
//! between an 80-face mesh and its Loop subdivision, both ways. MeshLab reports in single
//! precision, so values agree to about 1e-6 relative.

use grainkit::mesh::io::read_mesh;
use grainkit::meshing::hausdorff::{hausdorff, Sampling};

#[test]
fn vertex_sampled_distances_equal_meshlabs() {
    let a = read_mesh("tests/data/loop_input.obj").unwrap();
    let b = read_mesh("tests/data/loop_meshlab.obj").unwrap();
    let want: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string("tests/data/hausdorff_meshlab.json").unwrap(),
    )
    .unwrap();
    let h = hausdorff(&a, &b, &Sampling::default()).unwrap();
    for (name, got) in [("a_to_b", h.a_to_b), ("b_to_a", h.b_to_a)] {
        let w = &want[name];
        assert_eq!(got.samples as f64, w["n_samples"].as_f64().unwrap());
        for (key, value) in [
            ("max", got.max),
            ("mean", got.mean),
            ("RMS", got.rms),
            ("min", got.min),
        ] {
            let m = w[key].as_f64().unwrap();
            assert!(
                (value - m).abs() <= 2e-6 * m.abs() + 1e-9,
                "{name} {key}: grainkit {value}, MeshLab {m}"
            );
        }
    }
    assert_eq!(h.symmetric, h.a_to_b.max.max(h.b_to_a.max));
}

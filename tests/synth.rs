//! Synthetic grains: deterministic, closed and star-shaped, near seed 000's mean dimensions,
//! with large faces detectable, and scans with noise and outliers.
#![allow(clippy::needless_range_loop)]

use grainkit::descriptors::{describe, DescribeOptions};
use grainkit::synth::{grain, population, SynthOptions};

fn small() -> SynthOptions {
    SynthOptions {
        resolution: 16,
        points: 3000,
        ..Default::default()
    }
}

#[test]
fn deterministic_and_thread_independent() {
    let o = small();
    let a = grain(7, 3, &o).unwrap();
    let b = grain(7, 3, &o).unwrap();
    assert_eq!(a.mesh, b.mesh);
    assert_eq!(a.scan, b.scan);
    assert_ne!(grain(7, 4, &o).unwrap().mesh, a.mesh);
    assert_ne!(grain(8, 3, &o).unwrap().mesh, a.mesh);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| population(6, 7, &o).unwrap());
    let two = population(6, 7, &o).unwrap();
    for (x, y) in one.iter().zip(&two) {
        assert_eq!(x.mesh, y.mesh);
        assert_eq!(x.scan, y.scan);
    }
    assert_eq!(
        one[3].mesh, a.mesh,
        "grain i of a population is grain(seed, i)"
    );
}

#[test]
fn population_statistics_and_faces() {
    let o = small();
    let pop = population(60, 2026, &o).unwrap();
    let mut sums = [0.0; 3];
    let mut faces = 0usize;
    for g in &pop {
        assert!(grainkit::report(&g.mesh).is_closed_oriented_manifold());
        assert!((10..=30).contains(&g.planes));
        assert_eq!(g.scan.len(), 3000 + 6);
        let d = describe(&g.mesh, &DescribeOptions::default()).unwrap();
        for k in 0..3 {
            sums[k] += d.dims.obb[k] / pop.len() as f64;
        }
        assert!(
            d.convexity > 0.9 && d.convexity <= 1.0,
            "mildly concave: {}",
            d.convexity
        );
        faces += d.large_faces.unwrap();
    }
    let want = [29.6, 25.7, 21.6];
    for k in 0..3 {
        assert!(
            (sums[k] / want[k] - 1.0).abs() < 0.12,
            "mean dims {sums:?} vs {want:?}"
        );
    }
    assert!(
        faces as f64 / pop.len() as f64 >= 3.0,
        "large faces per grain: {}",
        faces as f64 / pop.len() as f64
    );
}

#[test]
fn scans_lie_on_the_surface_up_to_noise() {
    let o = SynthOptions {
        resolution: 16,
        points: 2000,
        outliers: 0.0,
        ..Default::default()
    };
    let g = grain(1, 0, &o).unwrap();
    // Every scan point is within a few noise sd of the mesh (checked against its hull box).
    let (lo, hi) = g.mesh.bounding_box().unwrap();
    for p in g.scan.points() {
        for k in 0..3 {
            assert!(p[k] > lo[k] - 0.3 && p[k] < hi[k] + 0.3);
        }
    }
    let with = grain(
        1,
        0,
        &SynthOptions {
            outliers: 0.01,
            ..o
        },
    )
    .unwrap();
    assert_eq!(with.scan.len(), 2020);
}

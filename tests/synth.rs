//! Synthetic grains: deterministic, closed and star-shaped; the crushed-rock defaults in the
//! range of real crushed aggregate on every shape descriptor, the ellipsoid model near Ouhbi et al.
//! (2017)'s mean dimensions, both with large faces detectable; scans with noise and outliers.
#![allow(clippy::needless_range_loop)]

use grainkit::descriptors::{describe, DescribeOptions};
use grainkit::synth::{grain, population, SynthOptions};

fn small() -> SynthOptions {
    SynthOptions {
        resolution: 16,
        points: 3000,
        ..SynthOptions::ellipsoid()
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
fn ellipsoid_population_statistics_and_faces() {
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
        ..SynthOptions::ellipsoid()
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

/// Mean and standard deviation.
fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (
        m,
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt(),
    )
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn crushed_rock_defaults_look_like_crushed_aggregate() {
    // The defaults' descriptors in the range the issue sets for real crushed aggregate (the
    // 16 NIST gravel particles give convexity 0.87, sphericity 0.75, flatness 0.65 and
    // elongation 0.76 on average; docs/seeds.md's table sets them side by side).
    let o = SynthOptions {
        points: 10,
        ..SynthOptions::default()
    };
    assert!(matches!(o.model, grainkit::synth::GrainModel::Crushed(_)));
    let pop = population(80, 1, &o).unwrap();
    let d: Vec<_> = pop
        .iter()
        .map(|g| {
            assert!(grainkit::report(&g.mesh).is_closed_oriented_manifold());
            assert!((12..=3 * 20 + 24).contains(&g.planes));
            describe(&g.mesh, &DescribeOptions::default()).unwrap()
        })
        .collect();
    let of = |f: &dyn Fn(&grainkit::descriptors::Descriptors) -> f64| {
        mean_sd(&d.iter().map(f).collect::<Vec<_>>())
    };
    let (convexity, sc) = of(&|x| x.convexity);
    let (sphericity, _) = of(&|x| x.sphericity);
    let (flatness, _) = of(&|x| x.flatness);
    let (elongation, _) = of(&|x| x.elongation);
    let (faces, _) = of(&|x| x.large_faces.unwrap() as f64);
    eprintln!(
        "crushed defaults: convexity {convexity:.3} ± {sc:.3}, sphericity {sphericity:.3}, \
         flatness {flatness:.3}, elongation {elongation:.3}, large faces {faces:.1}"
    );
    assert!((0.85..=0.93).contains(&convexity));
    assert!((0.70..=0.82).contains(&sphericity));
    assert!((0.60..=0.75).contains(&flatness));
    assert!((0.65..=0.80).contains(&elongation));
    assert!(faces >= 4.0, "several large faces per grain: {faces}");
    // Grains differ from one another (a population, not one shape).
    assert!(sc > 0.01);
}

//! Scan preprocessing against the truth the synthetic generator knows: each synthetic scan
//! comes with the mesh it was sampled from, so the reconstructed surface, its centre of mass,
//! principal axes and POD radii can be compared with the exact ones.

use grainkit::kernel::kdtree::KdTree;
use grainkit::kernel::vector::{dot, norm, sub};
use grainkit::mass_properties;
use grainkit::pod::radii::principal_radii;
use grainkit::scan::outliers::statistical_outliers;
use grainkit::scan::{preprocess, ScanOptions};
use grainkit::sphere::directions::repulsion;
use grainkit::synth::{grain, SynthOptions};
use grainkit::PointCloud;

fn opts() -> SynthOptions {
    SynthOptions {
        points: 20_000,
        ..SynthOptions::ellipsoid()
    }
}

fn rel_rms(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

/// Both meshers: the α-shape (default) and radial binning.
fn meshers() -> [(&'static str, ScanOptions); 2] {
    [
        ("alpha", ScanOptions::standard()),
        ("radial", ScanOptions::radial(Default::default())),
    ]
}

#[test]
fn scans_give_the_meshes_radii_centre_and_axes() {
    let dirs = repulsion(800, 100);
    for i in 0..5 {
        let g = grain(11, i, &opts()).unwrap();
        for (name, o) in meshers() {
            check_scan(
                &g,
                &preprocess(&g.scan, &o).unwrap(),
                &dirs,
                &format!("{name} {i}"),
            );
        }
    }
}

fn check_scan(
    g: &grainkit::synth::SynthGrain,
    p: &grainkit::scan::Preprocessed,
    dirs: &[[f64; 3]],
    i: &str,
) {
    let truth = mass_properties(&g.mesh).unwrap();
    // The scanner's density is uneven (c = 0.6): the point average is millimetres off,
    // the reconstructed surface's centre of mass is not.
    let n = g.scan.len() as f64;
    let avg = g.scan.points().iter().fold([0.0; 3], |a, q| {
        [a[0] + q[0] / n, a[1] + q[1] / n, a[2] + q[2] / n]
    });
    assert!(norm(sub(avg, truth.centroid)) > 1.0, "grain {i}");
    let dc = norm(sub(p.mass.centroid, truth.centroid));
    assert!(dc < 0.05, "grain {i}: centre off by {dc} mm");
    assert!(
        (p.mass.volume / truth.volume - 1.0).abs() < 0.01,
        "grain {i}"
    );
    for k in 0..3 {
        let c = dot(p.mass.principal_axes[k], truth.principal_axes[k]);
        assert!(c > 0.99, "grain {i} axis {k}: cos {c}");
    }
    // Uneven density leaves scattered empty bins, never a large hole.
    let cov = p.reconstruction.coverage();
    assert!(
        cov.largest_hole * 100 < cov.bins,
        "grain {i}: hole {} of {}",
        cov.largest_hole,
        cov.bins
    );
    let r = grainkit::report(&p.mesh);
    assert!(
        r.is_closed_oriented_manifold() && r.genus == Some(0),
        "grain {i}"
    );
    let rs = principal_radii(&p.mesh, dirs).unwrap();
    let rm = principal_radii(&g.mesh, dirs).unwrap();
    let e = rel_rms(&rs.radii, &rm.radii);
    assert!(e < 0.01, "grain {i}: radii rel rms {e}");
}

#[test]
fn outliers_off_the_surface_are_removed_and_the_surface_kept() {
    let o = opts();
    let g = grain(5, 2, &o).unwrap();
    let pts = g.scan.points();
    // The generator appends its outliers after the surface points.
    let surface = &pts[..o.points];
    let tree = KdTree::new(surface);
    let split = statistical_outliers(pts, &Default::default()).unwrap();
    let (mut far1, mut kept1, mut far2) = (0, 0, 0);
    for (j, p) in pts[o.points..].iter().enumerate() {
        let nn = surface[tree.nearest(*p, 1)[0] as usize];
        let d = norm(sub(*p, nn));
        let kept = split.keep[o.points + j];
        if d > 1.0 {
            far1 += 1;
            kept1 += kept as usize;
        }
        if d > 2.0 {
            far2 += 1;
            assert!(!kept, "outlier {j}, {d} mm off the surface, kept");
        }
    }
    assert!(far2 > 20, "{far2}");
    assert!(
        kept1 * 20 <= far1,
        "{kept1} of {far1} outliers > 1 mm off kept"
    );
    let lost = split.keep[..o.points].iter().filter(|k| !**k).count();
    assert!(lost < o.points / 1000, "{lost} surface points removed");
}

#[test]
fn deterministic_and_thread_independent() {
    let g = grain(2, 9, &opts()).unwrap();
    for (_, o) in meshers() {
        let two = preprocess(&g.scan, &o).unwrap();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| preprocess(&g.scan, &o).unwrap());
        assert_eq!(one.mesh, two.mesh);
        assert_eq!(one.outliers_removed, two.outliers_removed);
    }
}

#[test]
fn bad_scans_get_clear_errors() {
    for (_, s) in meshers() {
        bad_scans_rejected(&s);
    }
}

fn bad_scans_rejected(s: &ScanOptions) {
    let e = preprocess(&PointCloud::default(), s).unwrap_err();
    assert!(e.to_string().contains("points"), "{e}");
    // A one-sided scan (the half facing the scanner) is rejected, not meshed into garbage.
    let g = grain(1, 0, &opts()).unwrap();
    let c = mass_properties(&g.mesh).unwrap().centroid;
    let half: Vec<_> = g
        .scan
        .points()
        .iter()
        .filter(|p| p[2] > c[2] + 3.0)
        .copied()
        .collect();
    let e = preprocess(&PointCloud::new(half).unwrap(), s).unwrap_err();
    assert!(e.to_string().contains("partial"), "{e}");
    assert!(PointCloud::new(vec![[0.0, f64::NAN, 1.0]]).is_err());
}

#[test]
fn the_default_scan_options_remove_outliers() {
    // A default that skipped outlier removal meshed the scanner's stray points as spikes: on
    // a scan with the generator's stray points (more than 20 of them over 2 mm off the
    // surface, above), the default removes them, and without the removal none go.
    let g = grain(5, 2, &opts()).unwrap();
    let d = preprocess(&g.scan, &ScanOptions::default()).unwrap();
    assert!(d.outliers_removed > 20, "{}", d.outliers_removed);
    let off = ScanOptions {
        outliers: None,
        ..ScanOptions::default()
    };
    let raw = preprocess(&g.scan, &off).map(|p| p.outliers_removed);
    assert!(matches!(raw, Ok(0) | Err(_)), "{raw:?}");
}

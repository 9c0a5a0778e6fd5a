//! Direction sets: Riesz repulsion, Voronoi quadrature weights, spherical triangulation.

use grainkit::sh::eval::ylm;
use grainkit::sh::{angles, Complex};
use grainkit::sphere::directions::{fibonacci, repulsion, riesz_energy};
use grainkit::sphere::quadrature::voronoi_quadrature;
use grainkit::TriMesh;
use std::f64::consts::PI;

#[test]
fn repulsion_lowers_the_energy_deterministically() {
    let f = fibonacci(800);
    let r = repulsion(800, 60);
    let (ef, er) = (riesz_energy(&f, 1.0), riesz_energy(&r, 1.0));
    assert!(er < ef, "{er} vs {ef}");
    // Within 0.1 % of the asymptotic minimum d²/2 − 0.5523 d^{3/2} (Thomson problem).
    let d = 800f64;
    let best = d * d / 2.0 - 0.5523 * d.powf(1.5);
    assert!(er / best - 1.0 < 1e-3, "{er} vs {best}");
    let again = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| repulsion(800, 60));
    assert_eq!(again, r, "independent of the thread count");
    assert!(r
        .iter()
        .all(|p| ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 1.0).abs() < 1e-14));
}

#[test]
fn voronoi_weights_tile_the_sphere_and_integrate_harmonics() {
    for dirs in [fibonacci(800), repulsion(800, 60)] {
        let q = voronoi_quadrature(&dirs).unwrap();
        let total: f64 = q.weights.iter().sum();
        assert!((total - 4.0 * PI).abs() < 1e-10, "Σw = {total}");
        let mean = 4.0 * PI / 800.0;
        assert!(q.weights.iter().all(|&w| w > 0.5 * mean && w < 1.5 * mean));
        // The triangulation is the closed, outward hull: 2d − 4 faces.
        let m = TriMesh::new(q.directions.clone(), q.triangles.clone()).unwrap();
        assert!(grainkit::report(&m).is_closed_oriented_manifold());
        assert_eq!(m.face_count(), 2 * 800 - 4);
        // ∫ Y_nm conj(Y_n'm') dΩ = δ for low degrees.
        let tp: Vec<(f64, f64)> = q.directions.iter().map(|&u| angles(u)).collect();
        let mut worst: f64 = 0.0;
        for n in 0..=4usize {
            for m in -(n as i64)..=(n as i64) {
                for (n2, m2) in [(0usize, 0i64), (n, m), (2, 1)] {
                    let s: Complex<f64> = tp
                        .iter()
                        .zip(&q.weights)
                        .map(|(&(t, p), &w)| ylm(n, m, t, p) * ylm(n2, m2, t, p).conj() * w)
                        .sum();
                    let want = if (n, m) == (n2, m2) { 1.0 } else { 0.0 };
                    worst = worst.max((s - Complex::new(want, 0.0)).norm());
                }
            }
        }
        assert!(worst < 2e-3, "quadrature error {worst}");
    }
}

#[test]
fn duplicate_directions_are_rejected() {
    let mut d = fibonacci(50);
    d.push(d[3]);
    assert!(voronoi_quadrature(&d).is_err());
}

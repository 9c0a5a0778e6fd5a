//! The POD model: exact reconstruction, ε(k), projection, recovery of known modes, radii by ray
//! casting, the model file, and the NIST particles.

use grainkit::pod::file::{from_bytes, load, save, to_bytes};
use grainkit::pod::radii::principal_radii;
use grainkit::pod::PodModel;
use grainkit::sh::{anm, eval::ShSurface, mesh::dense_mesh};
use grainkit::sphere::directions::repulsion;
use grainkit::sphere::quadrature::voronoi_quadrature;
use grainkit::GkError;
use std::path::Path;

struct Lcg(u64);
impl Lcg {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// A population from 3 known orthonormal modes (low-degree real harmonics on the directions,
/// orthonormalised) with standard deviations 3, 1, 0.3 around a sphere of radius 10.
fn synthetic(n: usize, d: usize) -> (PodModel, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let dirs = repulsion(d, 20);
    let q = voronoi_quadrature(&dirs).unwrap();
    let mut modes: Vec<Vec<f64>> = Vec::new();
    for f in [
        |u: [f64; 3]| u[2],
        |u: [f64; 3]| u[0] * u[1],
        |u: [f64; 3]| 3.0 * u[2] * u[2] - 1.0,
    ] {
        let mut v: Vec<f64> = q.directions.iter().map(|&u| f(u)).collect();
        for m in &modes {
            let p: f64 = v.iter().zip(m).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(m).for_each(|(a, b)| *a -= p * b);
        }
        let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        v.iter_mut().for_each(|x| *x /= nv);
        modes.push(v);
    }
    let mut rng = Lcg(42);
    let sd = [3.0, 1.0, 0.3];
    let radii: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            let c: Vec<f64> = sd.iter().map(|s| s * rng.normal()).collect();
            (0..d)
                .map(|j| 10.0 + (0..3).map(|l| c[l] * modes[l][j]).sum::<f64>())
                .collect()
        })
        .collect();
    let model = PodModel::fit(&radii, q.directions.clone(), q.weights.clone()).unwrap();
    (model, radii, modes)
}

#[test]
fn exact_reconstruction_epsilon_and_projection() {
    let (m, radii, _) = synthetic(60, 200);
    assert_eq!(m.singular_values.len(), 60);
    assert!(m.singular_values.windows(2).all(|w| w[0] >= w[1]));
    let k_full = m.singular_values.len();
    for (i, r) in radii.iter().enumerate() {
        let rec = m.reconstruct_grain(i, k_full);
        assert!(
            rec.iter().zip(r).all(|(a, b)| (a - b).abs() < 1e-10),
            "grain {i}"
        );
        // Projection of a training grain gives back its coefficients.
        let c = m.project(r).unwrap();
        assert!(c
            .iter()
            .zip(&m.coefficients[i])
            .all(|(a, b)| (a - b).abs() < 1e-9));
    }
    // ε(k) equals the direct relative squared error of the k-mode reconstruction.
    let a2: f64 = radii
        .iter()
        .flat_map(|r| r.iter().zip(&m.mean).map(|(x, y)| (x - y).powi(2)))
        .sum();
    for k in [0, 1, 2, 3, 10] {
        let e: f64 = (0..radii.len())
            .map(|i| {
                m.reconstruct_grain(i, k)
                    .iter()
                    .zip(&radii[i])
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
            })
            .sum::<f64>()
            / a2;
        assert!(
            (m.epsilon(k) - e).abs() < 1e-12,
            "k={k}: {} vs {e}",
            m.epsilon(k)
        );
    }
    assert_eq!(m.epsilon(0), 1.0);
    assert!(m.epsilon(k_full) < 1e-20);
    assert!((m.information(2) + m.epsilon(2) - 1.0).abs() < 1e-15);
}

#[test]
fn known_modes_are_recovered() {
    let (m, _, modes) = synthetic(400, 300);
    // Three modes carry everything; their directions are the known ones (up to sign).
    assert!(m.epsilon(3) < 1e-20, "{}", m.epsilon(3));
    for l in 0..3 {
        let c: f64 = m.modes[l].iter().zip(&modes[l]).map(|(a, b)| a * b).sum();
        assert!(c.abs() > 0.999, "mode {l}: |cos| = {}", c.abs());
        // σ_l² / n ≈ the variance of coefficient l.
        let var = m.singular_values[l].powi(2) / 400.0;
        let want = [9.0, 1.0, 0.09][l];
        assert!(
            (var / want - 1.0).abs() < 0.2,
            "mode {l}: variance {var} vs {want}"
        );
    }
    assert_eq!(
        m.modes_for_error(0.05),
        2,
        "ε(1) ≈ 1.09/10.09, ε(2) ≈ 0.009"
    );
    // δ1 = ‖A‖/(√n ‖r̄‖) ≈ √(Σ var)/(10 √d).
    let want = (9.0f64 + 1.0 + 0.09).sqrt() / (10.0 * 300f64.sqrt());
    assert!((m.delta1() / want - 1.0).abs() < 0.1);
}

#[test]
fn model_file_round_trip_and_corruption() {
    let (m, _, _) = synthetic(20, 100);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.gkpod");
    save(&p, &m).unwrap();
    assert_eq!(load(&p).unwrap(), m);
    let bytes = to_bytes(&m);
    let path = Path::new("x.gkpod");
    let parse_err = |b: &[u8], needle: &str| match from_bytes(b, path) {
        Err(e @ GkError::Parse { .. }) => assert!(e.to_string().contains(needle), "{e}"),
        other => panic!("expected a parse error, got {:?}", other.map(|_| ())),
    };
    parse_err(&bytes[..bytes.len() - 100], "truncated");
    let mut bad = bytes.clone();
    bad[200] ^= 0x10;
    parse_err(&bad, "checksum");
    let mut bad = bytes.clone();
    bad[0] = b'X';
    parse_err(&bad, "bad magic");
    let mut bad = bytes.clone();
    bad[8] = 9;
    parse_err(&bad, "version 9");
    parse_err(&[], "bad magic");
}

#[test]
fn radii_by_ray_casting_match_the_sh_surface() {
    // A NIST particle: radii from its dense mesh (rays from the mesh centroid, principal
    // frame) against the SH series evaluated along the same world directions.
    let sh = ShSurface::new(
        anm::read(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/data/nist-anm/IN-coarse-anm-00025.dat"),
        )
        .unwrap(),
    );
    let mesh = dense_mesh(&sh, 60).unwrap();
    let dirs = repulsion(400, 20);
    let s = principal_radii(&mesh, &dirs).unwrap();
    assert_eq!(s.radii.len(), 400);
    let c = s.centroid;
    let mut worst: f64 = 0.0;
    for (u, &r) in dirs.iter().zip(&s.radii) {
        let w =
            [0, 1, 2].map(|k| s.frame[0][k] * u[0] + s.frame[1][k] * u[1] + s.frame[2][k] * u[2]);
        let p = [c[0] + r * w[0], c[1] + r * w[1], c[2] + r * w[2]];
        // The hit point lies on the SH surface (up to the mesh's chordal error).
        let rs = sh.radius_at(p);
        let rp = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        worst = worst.max((rp - rs).abs() / rs);
    }
    assert!(worst < 2e-3, "{worst}");
    assert!(s.multi_hit_rays < 20, "{}", s.multi_hit_rays);
}

#[test]
fn nist_population_model() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/nist-anm");
    let dirs = repulsion(800, 30);
    let q = voronoi_quadrature(&dirs).unwrap();
    let mut radii = Vec::new();
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().contains("-anm-"))
        .collect();
    names.sort();
    for p in &names {
        let mesh = dense_mesh(&ShSurface::new(anm::read(p).unwrap()), 40).unwrap();
        radii.push(principal_radii(&mesh, &q.directions).unwrap().radii);
    }
    let m = PodModel::fit(&radii, q.directions.clone(), q.weights.clone()).unwrap();
    assert_eq!(m.grains(), 16);
    let eps: Vec<f64> = (0..=16).map(|k| m.epsilon(k)).collect();
    assert!(eps.windows(2).all(|w| w[1] <= w[0]));
    assert!(
        eps[16] < 1e-20 && eps[15] < 1e-20,
        "rank n − 1 after removing the mean"
    );
    assert!(m.delta1() > 0.05 && m.delta1() < 0.6, "δ1 = {}", m.delta1());
    // Reconstructed grains are valid star-shaped meshes.
    let mesh = m.mesh(&m.reconstruct_grain(3, 5), &q.triangles).unwrap();
    assert!(grainkit::report(&mesh).is_closed_oriented_manifold());
}

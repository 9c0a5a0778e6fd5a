//! Weighted least-squares fit of SH coefficients up to degree N to radii sampled on arbitrary
//! directions: minimise Σ_k w_k (r_k − r̂(θ_k, φ_k))² over the (N+1)² real coefficients, by
//! the normal equations (Cholesky; SVD when they are singular). With quadrature weights the
//! normal matrix is close to the identity, so the fit is well conditioned.
//!
//! The error measure is Ouhbi et al.'s relative squared error (its eq. 10, for one grain):
//! ε = Σ w (r − r̂)² / Σ w (r − r_ref)², with r_ref the population's mean grain where there is
//! one, or 0 (ε relative to Σ w r²).

use super::legendre::{tri_index, tri_len, LegendreTable};
use super::{Complex, ShCoefficients};
use crate::error::{GkError, Result};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// A fit and its residual.
#[derive(Clone, Debug)]
pub struct ShFit {
    pub coefficients: ShCoefficients,
    /// ε with r_ref = 0: Σ w (r − r̂)² / Σ w r².
    pub relative_squared_error: f64,
    /// √(Σ w (r − r̂)² / Σ w).
    pub rms_error: f64,
}

/// Number of real unknowns of a degree-N fit.
pub fn unknowns(degree: usize) -> usize {
    (degree + 1) * (degree + 1)
}

/// The real design row of (θ, φ): for each n, P̄_n^0, then P̄_n^m cos mφ, P̄_n^m sin mφ for
/// m = 1..n.
fn design_row(table: &LegendreTable, theta: f64, phi: f64, p: &mut [f64], row: &mut [f64]) {
    let n_max = table.degree();
    table.all(theta.cos(), theta.sin(), p);
    let mut k = 0;
    for n in 0..=n_max {
        row[k] = p[tri_index(n, 0)];
        k += 1;
        for m in 1..=n {
            let v = p[tri_index(n, m)];
            let (s, c) = (m as f64 * phi).sin_cos();
            row[k] = v * c;
            row[k + 1] = v * s;
            k += 2;
        }
    }
}

/// Fits coefficients up to `degree` to `radii` at `theta_phi`, optionally weighted (e.g. by
/// quadrature weights); needs at least (degree+1)² samples.
pub fn fit(
    theta_phi: &[[f64; 2]],
    radii: &[f64],
    weights: Option<&[f64]>,
    degree: usize,
) -> Result<ShFit> {
    let k = theta_phi.len();
    if radii.len() != k || weights.is_some_and(|w| w.len() != k) {
        return Err(GkError::InvalidArgument(format!(
            "{k} directions, {} radii and {} weights must have the same length",
            radii.len(),
            weights.map_or(k, |w| w.len())
        )));
    }
    let u = unknowns(degree);
    if k < u {
        return Err(GkError::InvalidArgument(format!(
            "a degree-{degree} fit has {u} unknowns but only {k} samples were given"
        )));
    }
    if degree > 200 {
        return Err(GkError::InvalidArgument(format!(
            "fit degree {degree} is too large (max 200)"
        )));
    }
    let finite = |x: &f64| x.is_finite();
    if !radii.iter().all(finite) || !theta_phi.iter().flatten().all(finite) {
        return Err(GkError::InvalidArgument(
            "non-finite direction or radius".into(),
        ));
    }
    if let Some(w) = weights {
        if w.iter().any(|&x| !(x.is_finite() && x >= 0.0)) {
            return Err(GkError::InvalidArgument(
                "weights must be finite and ≥ 0".into(),
            ));
        }
    }
    let table = LegendreTable::new(degree);
    let w = |i: usize| weights.map_or(1.0, |w| w[i]);
    // Rows scaled by √w, built in parallel.
    let rows: Vec<Vec<f64>> = theta_phi
        .par_iter()
        .enumerate()
        .map(|(i, &[t, p])| {
            let mut pl = vec![0.0; tri_len(degree)];
            let mut row = vec![0.0; u];
            design_row(&table, t, p, &mut pl, &mut row);
            let s = w(i).sqrt();
            row.iter_mut().for_each(|x| *x *= s);
            row
        })
        .collect();
    let a = DMatrix::from_fn(k, u, |i, j| rows[i][j]);
    let b = DVector::from_fn(k, |i, _| radii[i] * w(i).sqrt());
    let ata = a.tr_mul(&a);
    let atb = a.tr_mul(&b);
    let x = match ata.clone().cholesky() {
        Some(ch) => ch.solve(&atb),
        None => a
            .clone()
            .svd(true, true)
            .solve(&b, 1e-12)
            .map_err(|e| GkError::Numerical(format!("SH fit: {e}")))?,
    };
    // Back to complex coefficients: c_n0 = a_n0, c^cos = 2 Re a_nm, c^sin = −2 Im a_nm.
    let mut coeffs = vec![Complex::new(0.0, 0.0); tri_len(degree)];
    let mut j = 0;
    for n in 0..=degree {
        coeffs[tri_index(n, 0)] = Complex::new(x[j], 0.0);
        j += 1;
        for m in 1..=n {
            coeffs[tri_index(n, m)] = Complex::new(x[j] / 2.0, -x[j + 1] / 2.0);
            j += 2;
        }
    }
    let fitted = &a * &x;
    let (mut num, mut den, mut wsum) = (0.0, 0.0, 0.0);
    for i in 0..k {
        let wi = w(i);
        let e = b[i] - fitted[i]; // already scaled by √w
        num += e * e;
        den += wi * radii[i] * radii[i];
        wsum += wi;
    }
    Ok(ShFit {
        coefficients: ShCoefficients::new(degree, coeffs)?,
        relative_squared_error: if den > 0.0 { num / den } else { 0.0 },
        rms_error: if wsum > 0.0 { (num / wsum).sqrt() } else { 0.0 },
    })
}

/// Fit samples from a mesh seen from `center`: per vertex its (θ, φ), its radius and, as
/// quadrature weight, a third of the solid angle of each incident triangle (Van Oosterom &
/// Strackee), so that a dense but uneven mesh does not bias the fit. Weights sum to 4π for a
/// star-shaped closed mesh around `center`.
pub fn samples_from_mesh(
    mesh: &crate::mesh::TriMesh,
    center: crate::mesh::Point3,
) -> (Vec<[f64; 2]>, Vec<f64>, Vec<f64>) {
    use crate::kernel::vector::{norm, solid_angle, sub};
    let rel: Vec<_> = mesh.vertices().iter().map(|&p| sub(p, center)).collect();
    let mut w = vec![0.0; rel.len()];
    for t in mesh.faces() {
        let [a, b, c] = t.map(|i| rel[i as usize]);
        let omega = solid_angle(a, b, c);
        for &i in t {
            w[i as usize] += omega / 3.0;
        }
    }
    let tp = rel
        .iter()
        .map(|&u| {
            let (t, p) = super::angles(u);
            [t, p]
        })
        .collect();
    let r = rel.iter().map(|&u| norm(u)).collect();
    (tp, r, w.into_iter().map(|x: f64| x.max(0.0)).collect())
}

/// Ouhbi et al. (2017)'s relative squared error Σ w (r − r̂)² / Σ w (r − r_ref)² (r_ref = 0 when None).
pub fn relative_squared_error(
    r: &[f64],
    fitted: &[f64],
    weights: Option<&[f64]>,
    reference: Option<&[f64]>,
) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..r.len() {
        let w = weights.map_or(1.0, |w| w[i]);
        let rf = reference.map_or(0.0, |x| x[i]);
        num += w * (r[i] - fitted[i]).powi(2);
        den += w * (r[i] - rf).powi(2);
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

//! Spherical harmonics for star-shaped grains: r(θ, φ) = Σ_{n ≤ N} Σ_{|m| ≤ n} a_nm Y_n^m(θ, φ)
//! about the centroid, with complex orthonormal Y_n^m = P̄_n^m(cos θ) e^{imφ} and the
//! Condon–Shortley phase (the convention of NIST's `anm` files, Garboczi 2002). θ ∈ [0, π] is
//! the polar angle from +z and φ ∈ [0, 2π) the azimuth. A real surface has
//! a(n, −m) = (−1)^m conj(a(n, m)), so only m ≥ 0 is stored.
//!
//! - [`legendre`]: P̄_n^m and dP̄_n^m/dθ by stable recurrences; Gauss–Legendre quadrature.
//! - [`eval`]: r and its derivatives over many directions (rayon), real and complex Y_n^m.
//! - [`anm`]: NIST `anm` files.
//! - [`fit`]: weighted least-squares fit of coefficients to sampled radii.
//! - [`mesh`]: dense star-shaped meshes; [`parametric`]: the θ–φ grid meshes of the simplification comparison.

pub mod anm;
pub mod eval;
pub mod fit;
pub mod legendre;
pub mod mesh;
pub mod parametric;

use crate::error::{GkError, Result};
use crate::mesh::Point3;
use legendre::{tri_index, tri_len};
pub use nalgebra::Complex;

/// Complex SH coefficients a_nm, 0 ≤ m ≤ n ≤ degree (negative m by symmetry).
#[derive(Clone, Debug, PartialEq)]
pub struct ShCoefficients {
    degree: usize,
    a: Vec<Complex<f64>>,
}

impl ShCoefficients {
    /// `a` holds a_nm at index n(n+1)/2 + m. The a_n0 must be real (their imaginary parts are
    /// ignored up to rounding, rejected beyond); every value must be finite.
    pub fn new(degree: usize, a: Vec<Complex<f64>>) -> Result<Self> {
        if a.len() != tri_len(degree) {
            return Err(GkError::InvalidArgument(format!(
                "degree {degree} needs {} coefficients with m ≥ 0, got {}",
                tri_len(degree),
                a.len()
            )));
        }
        if degree > 1000 {
            return Err(GkError::InvalidArgument(format!(
                "degree {degree} is absurd (max 1000)"
            )));
        }
        if let Some(i) = a
            .iter()
            .position(|c| !c.re.is_finite() || !c.im.is_finite())
        {
            return Err(GkError::InvalidArgument(format!(
                "coefficient {i} is not finite"
            )));
        }
        let scale = a
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        for n in 0..=degree {
            let c = a[tri_index(n, 0)];
            if c.im.abs() > 1e-9 * scale {
                return Err(GkError::InvalidArgument(format!(
                    "a({n},0) = {} + {}i must be real for a real surface",
                    c.re, c.im
                )));
            }
        }
        Ok(ShCoefficients { degree, a })
    }

    /// All zero except a_00 = r √(4π): the sphere of radius r.
    pub fn sphere(radius: f64) -> Self {
        let mut a = vec![Complex::new(0.0, 0.0)];
        a[0].re = radius * (4.0 * std::f64::consts::PI).sqrt();
        ShCoefficients { degree: 0, a }
    }

    pub fn degree(&self) -> usize {
        self.degree
    }

    /// a_nm for 0 ≤ m ≤ n, at index n(n+1)/2 + m.
    pub fn coefficients(&self) -> &[Complex<f64>] {
        &self.a
    }

    /// a_nm for any |m| ≤ n ≤ degree (a(n, −m) = (−1)^m conj(a(n, m))); zero beyond the degree.
    pub fn get(&self, n: usize, m: i64) -> Complex<f64> {
        if n > self.degree || m.unsigned_abs() as usize > n {
            return Complex::new(0.0, 0.0);
        }
        let c = self.a[tri_index(n, m.unsigned_abs() as usize)];
        if m >= 0 {
            c
        } else if m % 2 == 0 {
            c.conj()
        } else {
            -c.conj()
        }
    }

    /// The expansion truncated (or zero-padded) to `degree`.
    pub fn truncated(&self, degree: usize) -> ShCoefficients {
        let mut a = vec![Complex::new(0.0, 0.0); tri_len(degree)];
        let k = tri_len(degree.min(self.degree));
        a[..k].copy_from_slice(&self.a[..k]);
        ShCoefficients { degree, a }
    }
}

/// (θ, φ) of a direction (need not be unit): θ ∈ [0, π] from +z, φ ∈ [0, 2π).
#[inline]
pub fn angles(u: Point3) -> (f64, f64) {
    let theta = (u[0].hypot(u[1])).atan2(u[2]);
    let mut phi = u[1].atan2(u[0]);
    if phi < 0.0 {
        phi += 2.0 * std::f64::consts::PI;
    }
    (theta, phi)
}

/// The unit vector of (θ, φ).
#[inline]
pub fn direction(theta: f64, phi: f64) -> Point3 {
    let s = theta.sin();
    [s * phi.cos(), s * phi.sin(), theta.cos()]
}

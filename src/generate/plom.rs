//! Probabilistic learning on manifolds (PLoM; Soize & Ghanem, J. Comput. Phys. 321 (2016)
//! 242–258): new whitened coefficients drawn from Soize's kernel density estimate restricted
//! to the manifold the N training samples lie on.
//!
//! - Diffusion maps: K_ij = exp(−|η_i − η_j|²/(4ε)), b_i = Σ_j K_ij; the eigenvectors ψ_α of
//!   the transition matrix B⁻¹K (from the symmetric B^-½ K B^-½) with the m largest
//!   eigenvalues span the reduced basis \[g\] (N × m), and \[a\] = \[g\](\[g\]ᵀ\[g\])⁻¹ projects on it.
//!   m = ν + 1 by default (Soize & Ghanem's m_opt; [`PlomOptions::basis`] sets another), and
//!   ε the smallest of a log-spaced grid whose spectrum jumps after λ_m (λ_{m+1}/λ_2 ≤ 0.1).
//! - The reduced-order Itô equation on \[Z\] (ν × m): dZ = Y dr,
//!   dY = L(Z gᵀ) a dr − ½ f0 Y dr + √f0 dW a, with L(u) = ∇ log ρ(u) for the KDE
//!   ρ(u) ∝ Σ_j exp(−|(ŝ/s)η_j − u|²/(2ŝ²)) applied to each of the N columns of Z gᵀ, started
//!   from Z = H a (H the training samples, ν × N) and Y = N a (N a standard Gaussian matrix).
//! - Störmer–Verlet with Δr = 2πŝ/Fac (Fac = 20), b = f0Δr/4:
//!   Z' = Z + ½Δr Y; Y ← ((1 − b)Y + Δr L(Z' gᵀ)a + √f0 ΔW a)/(1 + b); Z ← Z' + ½Δr Y.
//!   After the burn-in, Z gᵀ holds N new samples; each chain draws its own.
//!
//! Measured: the N samples of a chain are tied to one another (U's rows lie in the
//! m-dimensional span of \[g\]), so their spread is smaller than the data's: 0.68 of the unit
//! variance for 200 isotropic Gaussian samples in 50 dimensions (m = 51), whatever the
//! burn-in from 50 to 1,500 steps; on a curve the samples stay near the data (the test). On
//! 200 crushed-rock grains at k = 50 the concentration shows as smoothed grains (convexity
//! and ζ_LF high) near the training grains; a wider basis moves PLoM towards the plain
//! kernel (m = N samples Soize's kernel column by column): docs/generation.md.

use super::kde::widths;
use crate::error::{GkError, Result};
use nalgebra::{DMatrix, SymmetricEigen};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// PLoM's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlomOptions {
    /// The dissipation f0 of the Itô equation.
    pub f0: f64,
    /// Fac: Δr = 2πŝ / Fac.
    pub step_factor: f64,
    /// Störmer–Verlet steps before a chain's state is taken.
    pub burn_in: usize,
    /// m, the diffusion-maps vectors kept (None: Soize & Ghanem's ν + 1). m = N lifts the
    /// restriction: each column then samples Soize's kernel on its own.
    pub basis: Option<usize>,
}

impl Default for PlomOptions {
    fn default() -> Self {
        PlomOptions {
            f0: 1.5,
            step_factor: 20.0,
            burn_in: 300,
            basis: None,
        }
    }
}

/// A PLoM sampler of whitened coefficients.
#[derive(Clone, Debug)]
pub struct Plom {
    /// Training samples H, ν × N, and the KDE's centres (ŝ/s)H.
    centres: DMatrix<f64>,
    centre_norms: Vec<f64>,
    h: DMatrix<f64>,
    /// The reduced basis [g] (N × m) and its projector [a] (N × m).
    g: DMatrix<f64>,
    a: DMatrix<f64>,
    s_hat: f64,
    dr: f64,
    o: PlomOptions,
    /// The diffusion-maps ε and the eigenvalues kept (largest first), for reports.
    pub epsilon: f64,
    pub eigenvalues: Vec<f64>,
}

/// Eigen-pairs of the diffusion-maps transition matrix for `eps` (largest first): values and
/// the ψ vectors as columns.
fn diffusion(eta: &[Vec<f64>], sq: &DMatrix<f64>, eps: f64) -> (Vec<f64>, DMatrix<f64>) {
    let n = eta.len();
    let k = sq.map(|d| (-d / (4.0 * eps)).exp());
    let b: Vec<f64> = (0..n).map(|i| k.row(i).sum()).collect();
    let ps = DMatrix::from_fn(n, n, |i, j| k[(i, j)] / (b[i] * b[j]).sqrt());
    let e = SymmetricEigen::new(ps);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&x, &y| e.eigenvalues[y].total_cmp(&e.eigenvalues[x]));
    let values = order.iter().map(|&i| e.eigenvalues[i]).collect();
    let psi = DMatrix::from_fn(n, n, |r, c| e.eigenvectors[(r, order[c])] / b[r].sqrt());
    (values, psi)
}

impl Plom {
    /// Learns the manifold of `eta` (N whitened samples of dimension ν, N ≥ ν + 2).
    pub fn new(eta: &[Vec<f64>], o: &PlomOptions) -> Result<Plom> {
        let n = eta.len();
        let nu = eta.first().map_or(0, Vec::len);
        if nu == 0 || n < nu + 2 {
            return Err(GkError::InvalidArgument(format!(
                "PLoM needs more samples than dimensions + 1 (got {n} samples of {nu})"
            )));
        }
        if !(o.f0.is_finite() && o.f0 > 0.0 && o.step_factor.is_finite() && o.step_factor > 0.0)
            || o.burn_in == 0
        {
            return Err(GkError::InvalidArgument(
                "PLoM: f0 and Fac must be positive, the burn-in at least one step".into(),
            ));
        }
        let sq = DMatrix::from_fn(n, n, |i, j| {
            eta[i]
                .iter()
                .zip(&eta[j])
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
        });
        let mut d2: Vec<f64> = sq.iter().copied().filter(|&d| d > 0.0).collect();
        d2.sort_by(|a, b| a.total_cmp(b));
        let median = d2.get(d2.len() / 2).copied().unwrap_or(1.0);
        let m = o.basis.unwrap_or(nu + 1);
        if m < 2 || m > n {
            return Err(GkError::InvalidArgument(format!(
                "PLoM: the diffusion basis needs 2 to N = {n} vectors (got {m})"
            )));
        }
        // ε: the smallest of a log grid about the median squared distance whose spectrum
        // jumps after λ_m, λ_{m+1}/λ_2 ≤ 0.1 (Soize & Ghanem's criterion); failing that, the
        // smallest ratio.
        let (mut best, mut best_jump) = (median, f64::INFINITY);
        for k in -16..=8 {
            let eps = median * 2f64.powf(k as f64 * 0.5);
            let (v, _) = diffusion(eta, &sq, eps);
            let jump = if m < n { v[m] / v[1] } else { 0.0 };
            if jump < best_jump {
                (best, best_jump) = (eps, jump);
            }
            if jump <= 0.1 {
                break;
            }
        }
        let (values, psi) = diffusion(eta, &sq, best);
        let g = psi.columns(0, m).into_owned();
        let gtg = g.transpose() * &g;
        let inv = gtg
            .try_inverse()
            .ok_or_else(|| GkError::Numerical("PLoM: the diffusion basis is singular".into()))?;
        let a = &g * inv;
        let h = DMatrix::from_fn(nu, n, |r, c| eta[c][r]);
        let w = widths(n, nu, 1.0);
        let centres = &h * w.centre_scale;
        Ok(Plom {
            centre_norms: centres.column_iter().map(|c| c.norm_squared()).collect(),
            centres,
            h,
            g,
            a,
            s_hat: w.s_hat,
            dr: 2.0 * std::f64::consts::PI * w.s_hat / o.step_factor,
            o: *o,
            epsilon: best,
            eigenvalues: values[..(m + 1).min(n)].to_vec(),
        })
    }

    /// N, the samples a chain draws.
    pub fn samples_per_chain(&self) -> usize {
        self.h.ncols()
    }

    /// L(U) = ∇ log ρ at each column of `u` (ν × N): with kernel weights w_jl of centre j
    /// at column l, L_l = (Σ_j w_jl c_j / Σ_j w_jl − u_l) / ŝ², the squared distances from
    /// one product Cᵀ U (the hot path of a chain).
    fn drift(&self, u: &DMatrix<f64>) -> DMatrix<f64> {
        let h2 = self.s_hat * self.s_hat;
        let cu = self.centres.transpose() * u;
        let un: Vec<f64> = u.column_iter().map(|c| c.norm_squared()).collect();
        let mut w = DMatrix::from_fn(cu.nrows(), cu.ncols(), |j, l| {
            -(self.centre_norms[j] - 2.0 * cu[(j, l)] + un[l]) / (2.0 * h2)
        });
        for mut col in w.column_iter_mut() {
            let top = col.max();
            col.apply(|e| *e = (*e - top).exp());
            let total = col.sum();
            col /= total;
        }
        (&self.centres * w - u) / h2
    }

    /// One chain: N new samples (each ν long) from the stream `rng`.
    pub fn chain(&self, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        let (nu, n) = (self.h.nrows(), self.h.ncols());
        let gaussian = |rng: &mut ChaCha8Rng| {
            DMatrix::from_fn(nu, n, |_, _| rng.sample::<f64, _>(StandardNormal))
        };
        let gt = self.g.transpose();
        let mut z = &self.h * &self.a;
        let mut y = gaussian(rng) * &self.a;
        let (dr, f0) = (self.dr, self.o.f0);
        let b = f0 * dr / 4.0;
        for _ in 0..self.o.burn_in {
            let half = &z + &y * (0.5 * dr);
            let l = self.drift(&(&half * &gt)) * &self.a;
            let dw = gaussian(rng) * (dr.sqrt() * f0.sqrt());
            y = (&y * (1.0 - b) + l * dr + dw * &self.a) / (1.0 + b);
            z = half + &y * (0.5 * dr);
        }
        let u = z * gt;
        (0..n)
            .map(|c| u.column(c).iter().copied().collect())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::kde::Kernel;
    use crate::random::stream;

    /// Points on a circle in 3D (a one-dimensional manifold), whitened.
    fn circle(n: usize) -> Vec<Vec<f64>> {
        let raw: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                vec![t.cos(), t.sin(), 0.05 * (3.0 * t).sin()]
            })
            .collect();
        let w = crate::generate::whiten::Whitening::fit(&raw).unwrap();
        raw.iter().map(|r| w.apply(r)).collect()
    }

    #[test]
    fn samples_stay_near_the_training_manifold() {
        let eta = circle(60);
        let p = Plom::new(&eta, &PlomOptions::default()).unwrap();
        assert_eq!(p.samples_per_chain(), 60);
        let new = p.chain(&mut stream(1, 0));
        assert_eq!(new.len(), 60);
        // Distance of each new sample to the nearest training sample, against the spacing of
        // the training samples (the circle's radius is √2 once whitened).
        let near = |x: &Vec<f64>| {
            eta.iter()
                .map(|e| {
                    e.iter()
                        .zip(x)
                        .map(|(a, b)| (a - b).powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(f64::MAX, f64::min)
        };
        let mut d: Vec<f64> = new.iter().map(near).collect();
        d.sort_by(|a, b| a.total_cmp(b));
        let median = d[d.len() / 2];
        // Soize's kernel alone, drawn as many times, scatters its samples away from the
        // circle (median 0.54 here against PLoM's 0.28): PLoM must stay clearly closer.
        let w = widths(60, 3, 1.0);
        let mut rng = stream(2, 0);
        let mut k: Vec<f64> = (0..60)
            .map(|_| {
                near(&crate::generate::kde::sample(
                    &eta,
                    Kernel::Soize,
                    &w,
                    &mut rng,
                ))
            })
            .collect();
        k.sort_by(|a, b| a.total_cmp(b));
        eprintln!(
            "PLoM: median distance to the data {median:.3}, the KDE's {:.3}",
            k[30]
        );
        assert!(median < 0.7 * k[30], "{median} vs {}", k[30]);
        // Deterministic per stream.
        assert_eq!(p.chain(&mut stream(1, 0)), new);
    }

    /// The spread of a chain's samples: PLoM's default basis concentrates them, the full
    /// basis (m = N) lets each column sample Soize's kernel, whose variance is the data's.
    #[test]
    fn the_basis_sets_the_concentration() {
        let mut rng = stream(9, 0);
        let raw: Vec<Vec<f64>> = (0..80)
            .map(|_| (0..8).map(|_| rng.sample(StandardNormal)).collect())
            .collect();
        let w = crate::generate::whiten::Whitening::fit(&raw).unwrap();
        let eta: Vec<Vec<f64>> = raw.iter().map(|r| w.apply(r)).collect();
        let variance = |basis: Option<usize>| {
            let o = PlomOptions {
                basis,
                ..Default::default()
            };
            let p = Plom::new(&eta, &o).unwrap();
            let mut all = Vec::new();
            for c in 0..10 {
                all.extend(p.chain(&mut stream(4, c)));
            }
            let n = all.len() as f64;
            all.iter().flatten().map(|x| x * x).sum::<f64>() / (n * 8.0)
        };
        let (reduced, full) = (variance(None), variance(Some(80)));
        eprintln!("variance of the samples: m = ν + 1 {reduced:.3}, m = N {full:.3}");
        assert!(reduced < 0.85, "{reduced}");
        assert!((0.85..1.15).contains(&full), "{full}");
        for bad in [1, 81] {
            let o = PlomOptions {
                basis: Some(bad),
                ..Default::default()
            };
            assert!(Plom::new(&eta, &o).is_err());
        }
    }

    #[test]
    fn too_few_samples_are_refused() {
        let eta = vec![vec![0.0, 1.0, 2.0]; 4];
        assert!(Plom::new(&eta, &PlomOptions::default()).is_err());
    }
}

//! Kernel density sampling of whitened coefficients (Soize's modified Gaussian kernel; Perrin,
//! Soize & Ouhbi 2018; Ouhbi et al. 2017, §3). With N whitened samples η_j in ν dimensions, Silverman's
//! width s = (4 / (N(2 + ν)))^{1/(ν+4)} (times a user multiplier), ŝ = s / √(s² + (N−1)/N),
//! and a draw is η = (ŝ/s)·η_j + ŝ·ξ with j uniform and ξ ~ N(0, I). Shrinking the centres by
//! ŝ/s while widening nothing keeps the mixture's mean 0 and covariance I exactly (the
//! sample covariance of the η_j is I with divisor N − 1):
//! (ŝ/s)²·(N−1)/N + ŝ² = ŝ²·(s² + (N−1)/N)/s² = 1.
//! The baseline draws η = ξ, a multivariate Gaussian with the data's mean and covariance.
//!
//! The multiplier can be chosen by leave-one-out likelihood: the mean over i of
//! log((1/(N−1)) Σ_{j≠i} N(η_i; (ŝ/s)η_j, ŝ² I)), maximised over a grid. In many dimensions
//! (ν ≈ 100) whitened points are nearly equidistant and this criterion keeps choosing the
//! widest kernel, so it is useful for small k only; a fixed multiplier below 1 is the way to
//! follow multi-modal populations there (see the tests).

use crate::error::{GkError, Result};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

/// Which density new coefficients come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Soize's covariance-preserving kernel mixture.
    Soize,
    /// The multivariate Gaussian with the data's mean and covariance.
    Gaussian,
    /// Soize's kernel restricted to the data's manifold by PLoM ([`super::plom`]): drawn by
    /// the generator's chains; [`sample`] draws the unrestricted kernel for it.
    Plom,
    /// Soize's kernel with the parent's planar regions made as planar as the scanned grains'
    /// faces are at k modes ([`super::faces`]); [`sample`] draws the kernel for it.
    SoizeFaces,
}

impl Kernel {
    /// The bandwidth multiplier used when none is given: 1, the paper's, for every kernel.
    /// ([`Kernel::SoizeFaces`] drew at 1.7 while a wider kernel was its only guard against
    /// copies; it now draws a copy again, and the narrower kernel bends the surface less:
    /// with 1000 crushed grains at k = 50, held-out seeds, convexity's median KS p rose
    /// from 0.007 at 1.7 to 0.052 at 1, docs/generation.md.)
    pub fn default_multiplier(self) -> f64 {
        let _ = self;
        1.0
    }
}

/// Widths of Soize's kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelWidths {
    /// s (Silverman's width times the multiplier) and ŝ.
    pub s: f64,
    pub s_hat: f64,
    /// ŝ/s, the factor on the kernel centres.
    pub centre_scale: f64,
}

/// Silverman's width for N samples in ν dimensions.
pub fn silverman(n: usize, nu: usize) -> f64 {
    (4.0 / (n as f64 * (2.0 + nu as f64))).powf(1.0 / (nu as f64 + 4.0))
}

/// Soize's widths for N samples in ν dimensions and a bandwidth multiplier.
pub fn widths(n: usize, nu: usize, multiplier: f64) -> KernelWidths {
    let s = multiplier * silverman(n, nu);
    let s_hat = s / (s * s + (n as f64 - 1.0) / n as f64).sqrt();
    KernelWidths {
        s,
        s_hat,
        centre_scale: s_hat / s,
    }
}

/// One draw η.
pub fn sample(
    eta: &[Vec<f64>],
    kernel: Kernel,
    w: &KernelWidths,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    sample_with_parent(eta, kernel, w, rng).1
}

/// One draw η and the sample j whose kernel it came from (None for the Gaussian).
pub fn sample_with_parent(
    eta: &[Vec<f64>],
    kernel: Kernel,
    w: &KernelWidths,
    rng: &mut ChaCha8Rng,
) -> (Option<usize>, Vec<f64>) {
    let nu = eta[0].len();
    match kernel {
        Kernel::Gaussian => (None, (0..nu).map(|_| rng.sample(StandardNormal)).collect()),
        Kernel::Soize | Kernel::Plom | Kernel::SoizeFaces => {
            let j = rng.gen_range(0..eta.len());
            (Some(j), sample_from(&eta[j], w, rng))
        }
    }
}

/// One draw (ŝ/s)·η_j + ŝ·ξ from the kernel of sample `eta_j`.
pub fn sample_from(eta_j: &[f64], w: &KernelWidths, rng: &mut ChaCha8Rng) -> Vec<f64> {
    eta_j
        .iter()
        .map(|&x| w.centre_scale * x + w.s_hat * rng.sample::<f64, _>(StandardNormal))
        .collect()
}

/// Mean leave-one-out log-likelihood of the Soize mixture with this multiplier.
pub fn loo_log_likelihood(eta: &[Vec<f64>], multiplier: f64) -> f64 {
    let n = eta.len();
    let nu = eta[0].len();
    let w = widths(n, nu, multiplier);
    let (a, h2) = (w.centre_scale, w.s_hat * w.s_hat);
    let norm = -0.5 * nu as f64 * (2.0 * std::f64::consts::PI * h2).ln() - ((n - 1) as f64).ln();
    let sq: Vec<f64> = eta.iter().map(|e| e.iter().map(|x| x * x).sum()).collect();
    let per: Vec<f64> = (0..n)
        .into_par_iter()
        .with_min_len(16)
        .map(|i| {
            // log-sum-exp over j ≠ i of −|η_i − aη_j|² / (2ŝ²).
            let expo: Vec<f64> = (0..n)
                .filter(|&j| j != i)
                .map(|j| {
                    let dot: f64 = eta[i].iter().zip(&eta[j]).map(|(x, y)| x * y).sum();
                    -(sq[i] + a * a * sq[j] - 2.0 * a * dot) / (2.0 * h2)
                })
                .collect();
            let top = expo.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            top + expo.iter().map(|e| (e - top).exp()).sum::<f64>().ln() + norm
        })
        .collect();
    per.iter().sum::<f64>() / n as f64
}

/// The multiplier of `grid` with the largest leave-one-out likelihood, and every score.
pub fn choose_multiplier(eta: &[Vec<f64>], grid: &[f64]) -> Result<(f64, Vec<(f64, f64)>)> {
    if eta.len() < 3 || grid.is_empty() || grid.iter().any(|g| !(g.is_finite() && *g > 0.0)) {
        return Err(GkError::InvalidArgument(
            "bandwidth choice needs 3 samples and positive multipliers".into(),
        ));
    }
    let scores: Vec<(f64, f64)> = grid
        .iter()
        .map(|&g| (g, loo_log_likelihood(eta, g)))
        .collect();
    let best = scores
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("non-empty")
        .0;
    Ok((best, scores))
}

/// The default grid of multipliers for [`choose_multiplier`].
pub const MULTIPLIER_GRID: [f64; 9] = [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::stream;

    #[test]
    fn widths_preserve_unit_covariance() {
        for (n, nu) in [(10, 1), (1000, 100), (50, 7)] {
            for m in [0.3, 1.0, 2.0] {
                let w = widths(n, nu, m);
                let var = w.centre_scale.powi(2) * (n as f64 - 1.0) / n as f64 + w.s_hat.powi(2);
                assert!((var - 1.0).abs() < 1e-14, "{n} {nu} {m}: {var}");
            }
        }
        // Ouhbi et al. (2017)'s setting: N = 1000, ν = 100.
        let w = widths(1000, 100, 1.0);
        assert!((w.s - 0.9069).abs() < 1e-3, "{}", w.s);
    }

    #[test]
    fn narrow_kernels_win_on_clustered_data() {
        // Two tight clusters in 2D, whitened-ish: the likelihood prefers a small multiplier.
        let mut rng = stream(3, 0);
        let eta: Vec<Vec<f64>> = (0..300)
            .map(|i| {
                let c = if i % 2 == 0 { 1.0 } else { -1.0 };
                vec![
                    c + 0.05 * rng.sample::<f64, _>(StandardNormal),
                    rng.sample::<f64, _>(StandardNormal),
                ]
            })
            .collect();
        let (best, scores) = choose_multiplier(&eta, &MULTIPLIER_GRID).unwrap();
        assert!(best <= 0.4, "{scores:?}");
        // Gaussian data: the widest kernel of the grid is best or near it.
        let g: Vec<Vec<f64>> = (0..300)
            .map(|_| vec![rng.sample(StandardNormal), rng.sample(StandardNormal)])
            .collect();
        let (best, scores) = choose_multiplier(&g, &MULTIPLIER_GRID).unwrap();
        assert!(best >= 0.7, "{scores:?}");
    }
}

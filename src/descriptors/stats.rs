//! Population statistics: the two-sample Kolmogorov–Smirnov test with the semantics of
//! scipy's `ks_2samp` (two-sided, method 'auto'), and normalised histograms for PDF plots.
//!
//! D = max_x |F1(x) − F2(x)| over the pooled data (right-continuous empirical CDFs). For
//! max(n1, n2) ≤ 10,000 the p-value is exact: D is rounded to h / lcm(n1, n2) and
//! P(D ≥ d) comes from the alternating binomial series when n1 = n2, otherwise from counting
//! the lattice paths from (0, 0) to (n1, n2) that stay inside |i/n1 − j/n2| < d (with
//! probabilities normalised on the way, so nothing overflows). Beyond that the asymptotic
//! Kolmogorov distribution at n_e = n1·n2/(n1 + n2) is used with Stephens' correction
//! λ = (√n_e + 0.12 + 0.11/√n_e)·D; scipy uses the exact one-sample distribution at round(n_e)
//! there, so p-values differ slightly in that regime only.

use crate::error::{GkError, Result};

/// Which computation gave the p-value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KsMethod {
    Exact,
    Asymptotic,
}

/// A two-sample KS result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KsResult {
    pub statistic: f64,
    pub pvalue: f64,
    pub method: KsMethod,
}

/// Above this sample size the asymptotic p-value is used (scipy's MAX_AUTO_N).
pub const MAX_EXACT_N: usize = 10_000;

/// Two-sided two-sample Kolmogorov–Smirnov test.
pub fn ks_2samp(a: &[f64], b: &[f64]) -> Result<KsResult> {
    if a.is_empty() || b.is_empty() {
        return Err(GkError::InvalidArgument(
            "ks_2samp needs two non-empty samples".into(),
        ));
    }
    if a.iter().chain(b).any(|x| x.is_nan()) {
        return Err(GkError::InvalidArgument(
            "ks_2samp: samples contain NaN".into(),
        ));
    }
    let mut x = a.to_vec();
    let mut y = b.to_vec();
    x.sort_by(f64::total_cmp);
    y.sort_by(f64::total_cmp);
    let (n1, n2) = (x.len(), y.len());
    // Walk the pooled values: after all copies of a value, compare the two CDFs.
    let (mut i, mut j, mut d) = (0usize, 0usize, 0.0f64);
    while i < n1 || j < n2 {
        let v = match (x.get(i), y.get(j)) {
            (Some(&p), Some(&q)) => p.min(q),
            (Some(&p), None) => p,
            (None, Some(&q)) => q,
            (None, None) => break,
        };
        while i < n1 && x[i] <= v {
            i += 1;
        }
        while j < n2 && y[j] <= v {
            j += 1;
        }
        d = d.max((i as f64 / n1 as f64 - j as f64 / n2 as f64).abs());
    }
    let d = d.min(1.0);
    if n1.max(n2) <= MAX_EXACT_N {
        let g = gcd(n1, n2);
        let lcm = (n1 / g) as f64 * n2 as f64;
        let h = (d * lcm).round() as u64;
        let dr = h as f64 / lcm;
        let p = if h == 0 {
            1.0
        } else if n1 == n2 {
            prob_outside_square(n1 as u64, h)
        } else {
            1.0 - prob_inside(n1 as u64, n2 as u64, g as u64, h)
        };
        if (0.0..=1.0).contains(&p) {
            return Ok(KsResult {
                statistic: dr,
                pvalue: p,
                method: KsMethod::Exact,
            });
        }
    }
    let en = n1 as f64 * n2 as f64 / (n1 + n2) as f64;
    let s = en.sqrt();
    let p = kolmogorov_sf((s + 0.12 + 0.11 / s) * d);
    Ok(KsResult {
        statistic: d,
        pvalue: p.clamp(0.0, 1.0),
        method: KsMethod::Asymptotic,
    })
}

fn gcd(mut a: usize, mut b: usize) -> usize {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// P(D_{n,n} ≥ h/n) = 2 Σ_{k ≥ 1} (−1)^{k−1} C(2n, n − kh) / C(2n, n), evaluated in nested
/// form from the largest k down, with the binomial ratios as products of h factors.
fn prob_outside_square(n: u64, h: u64) -> f64 {
    let mut p = 0.0;
    let mut k = (n / h) as i64;
    while k >= 0 {
        let kh = k as u64 * h;
        let mut r = 1.0;
        for j in 0..h {
            r = (n as f64 - kh as f64 - j as f64) * r / (n as f64 + kh as f64 + j as f64 + 1.0);
        }
        p = r * (1.0 - p);
        k -= 1;
    }
    2.0 * p
}

/// P(D < h g / (m n)): the probability that a uniformly random monotone lattice path from
/// (0, 0) to (m, n) stays inside |i n − j m| < h g. u(i, j) = (i u(i−1, j) + j u(i, j−1)) / (i + j)
/// is the fraction of paths to (i, j) that stayed inside.
fn prob_inside(m: u64, n: u64, g: u64, h: u64) -> f64 {
    let (m, n) = if m >= n { (m, n) } else { (n, m) };
    let bound = (h * g) as i128;
    let inside =
        |i: u64, j: u64| ((i as i128) * (n as i128) - (j as i128) * (m as i128)).abs() < bound;
    let mut col = vec![0.0f64; n as usize + 1]; // u(i, ·)
    col[0] = 1.0;
    for j in 1..=n {
        col[j as usize] = if inside(0, j) {
            col[j as usize - 1]
        } else {
            0.0
        };
    }
    for i in 1..=m {
        let mut prev = 0.0; // u(i, j−1)
        for j in 0..=n {
            let ju = j as usize;
            let v = if inside(i, j) {
                (i as f64 * col[ju] + j as f64 * prev) / (i + j) as f64
            } else {
                0.0
            };
            col[ju] = v;
            prev = v;
        }
    }
    col[n as usize]
}

/// The Kolmogorov distribution's survival function Q(λ) = 2 Σ (−1)^{k−1} e^{−2k²λ²}.
pub fn kolmogorov_sf(lambda: f64) -> f64 {
    if lambda <= 0.0 {
        return 1.0;
    }
    if lambda < 1.18 {
        // Complementary (Jacobi) form, fast for small λ: 1 − √(2π)/λ Σ e^{−(2k−1)²π²/(8λ²)}.
        let pi2 = std::f64::consts::PI.powi(2);
        let s: f64 = (1..=10)
            .map(|k| (-((2 * k - 1) as f64).powi(2) * pi2 / (8.0 * lambda * lambda)).exp())
            .sum();
        1.0 - (2.0 * std::f64::consts::PI).sqrt() / lambda * s
    } else {
        let s: f64 = (1..=100)
            .map(|k| {
                let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                sign * (-2.0 * (k * k) as f64 * lambda * lambda).exp()
            })
            .sum();
        2.0 * s
    }
}

/// A normalised histogram (a PDF estimate): `bins` equal bins over `range` (or the data's
/// range), returning the bin edges (bins + 1) and densities that integrate to 1.
pub fn density_histogram(
    values: &[f64],
    bins: usize,
    range: Option<(f64, f64)>,
) -> (Vec<f64>, Vec<f64>) {
    let bins = bins.max(1);
    let (lo, hi) = range.unwrap_or_else(|| {
        values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            })
    });
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let w = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    let mut total = 0usize;
    for &v in values {
        if v >= lo && v <= hi {
            let k = (((v - lo) / w) as usize).min(bins - 1);
            counts[k] += 1;
            total += 1;
        }
    }
    let edges = (0..=bins).map(|k| lo + k as f64 * w).collect();
    let dens = counts
        .iter()
        .map(|&c| {
            if total > 0 {
                c as f64 / (total as f64 * w)
            } else {
                0.0
            }
        })
        .collect();
    (edges, dens)
}

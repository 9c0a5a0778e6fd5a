//! Whitening of coefficient vectors: η = Λ^{-1/2} Φᵀ (c − m), with m the sample mean and
//! Φ Λ Φᵀ the sample covariance (divisor n − 1), so the η have zero mean and identity
//! covariance. Directions with eigenvalue below 1e-12 of the largest are dropped (ν ≤ k), as
//! when k exceeds n − 1.

use crate::error::{GkError, Result};

/// A fitted whitening transform.
#[derive(Clone, Debug, PartialEq)]
pub struct Whitening {
    /// Sample mean m (k values).
    pub mean: Vec<f64>,
    /// Eigenvalues λ_1 ≥ … ≥ λ_ν of the covariance that were kept.
    pub eigenvalues: Vec<f64>,
    /// Unit eigenvectors φ_q (ν rows of k values), signed so their largest component is
    /// positive.
    pub vectors: Vec<Vec<f64>>,
}

impl Whitening {
    /// Fits the transform to `data` (n rows of k values, n ≥ 2).
    pub fn fit(data: &[Vec<f64>]) -> Result<Whitening> {
        let n = data.len();
        if n < 2 {
            return Err(GkError::InvalidArgument(format!(
                "whitening needs at least 2 samples, got {n}"
            )));
        }
        let k = data[0].len();
        if k == 0 || data.iter().any(|r| r.len() != k) {
            return Err(GkError::InvalidArgument(
                "whitening needs rows of one non-zero length".into(),
            ));
        }
        if data.iter().flatten().any(|x| !x.is_finite()) {
            return Err(GkError::InvalidArgument(
                "coefficients must be finite".into(),
            ));
        }
        let mean: Vec<f64> = (0..k)
            .map(|l| data.iter().map(|r| r[l]).sum::<f64>() / n as f64)
            .collect();
        let mut cov = nalgebra::DMatrix::<f64>::zeros(k, k);
        for r in data {
            for a in 0..k {
                let da = r[a] - mean[a];
                for b in a..k {
                    cov[(a, b)] += da * (r[b] - mean[b]);
                }
            }
        }
        for a in 0..k {
            for b in a..k {
                let v = cov[(a, b)] / (n - 1) as f64;
                cov[(a, b)] = v;
                cov[(b, a)] = v;
            }
        }
        let eig = nalgebra::SymmetricEigen::new(cov);
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&a, &b| {
            eig.eigenvalues[b]
                .total_cmp(&eig.eigenvalues[a])
                .then(a.cmp(&b))
        });
        let top = eig.eigenvalues[order[0]];
        if top.is_nan() || top <= 0.0 {
            return Err(GkError::Degenerate(
                "the coefficients do not vary: nothing to whiten".into(),
            ));
        }
        let mut eigenvalues = Vec::new();
        let mut vectors = Vec::new();
        for &q in &order {
            let lam = eig.eigenvalues[q];
            if lam <= 1e-12 * top {
                break;
            }
            let mut v: Vec<f64> = eig.eigenvectors.column(q).iter().copied().collect();
            let big = (0..k)
                .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()).then(b.cmp(&a)))
                .expect("k > 0");
            if v[big] < 0.0 {
                v.iter_mut().for_each(|x| *x = -*x);
            }
            eigenvalues.push(lam);
            vectors.push(v);
        }
        Ok(Whitening {
            mean,
            eigenvalues,
            vectors,
        })
    }

    /// ν, the whitened dimension.
    pub fn dim(&self) -> usize {
        self.eigenvalues.len()
    }

    /// η = Λ^{-1/2} Φᵀ (c − m).
    pub fn apply(&self, c: &[f64]) -> Vec<f64> {
        self.vectors
            .iter()
            .zip(&self.eigenvalues)
            .map(|(v, lam)| {
                v.iter()
                    .zip(c)
                    .zip(&self.mean)
                    .map(|((a, x), m)| a * (x - m))
                    .sum::<f64>()
                    / lam.sqrt()
            })
            .collect()
    }

    /// c = m + Φ Λ^{1/2} η.
    pub fn restore(&self, eta: &[f64]) -> Vec<f64> {
        let mut c = self.mean.clone();
        for ((v, lam), e) in self.vectors.iter().zip(&self.eigenvalues).zip(eta) {
            let f = e * lam.sqrt();
            for (x, a) in c.iter_mut().zip(v) {
                *x += f * a;
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whitened_data_has_identity_covariance_and_round_trips() {
        // Correlated 3D data, plus a fourth coordinate that is a copy (rank 3).
        let data: Vec<Vec<f64>> = (0..200)
            .map(|i| {
                let t = i as f64;
                let (a, b, c) = ((t * 0.37).sin(), (t * 1.91).cos(), (t * 0.73).sin());
                vec![3.0 * a + b, a - 2.0 * b + 0.5 * c, 10.0 + c, 3.0 * a + b]
            })
            .collect();
        let w = Whitening::fit(&data).unwrap();
        assert_eq!(w.dim(), 3);
        let eta: Vec<Vec<f64>> = data.iter().map(|r| w.apply(r)).collect();
        for a in 0..3 {
            let m: f64 = eta.iter().map(|e| e[a]).sum::<f64>() / 200.0;
            assert!(m.abs() < 1e-12);
            for b in 0..3 {
                let c: f64 = eta.iter().map(|e| e[a] * e[b]).sum::<f64>() / 199.0;
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((c - want).abs() < 1e-10, "{a} {b} {c}");
            }
        }
        for (r, e) in data.iter().zip(&eta) {
            let back = w.restore(e);
            for (x, y) in r.iter().zip(&back) {
                assert!((x - y).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn constant_or_ragged_data_rejected() {
        assert!(Whitening::fit(&[vec![1.0, 2.0], vec![1.0, 2.0]]).is_err());
        assert!(Whitening::fit(&[vec![1.0, 2.0], vec![1.0]]).is_err());
        assert!(Whitening::fit(&[vec![1.0]]).is_err());
        assert!(Whitening::fit(&[vec![1.0], vec![f64::NAN]]).is_err());
    }
}

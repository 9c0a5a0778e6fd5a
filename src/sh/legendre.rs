//! Fully normalised associated Legendre functions with the Condon–Shortley phase,
//! P̄_n^m(cos θ) = (−1)^m √((2n+1)/(4π) · (n−m)!/(n+m)!) P_n^m(cos θ), so that
//! Y_n^m(θ, φ) = P̄_n^m(cos θ) e^{imφ} is orthonormal on the sphere.
//!
//! Computed by the standard stable recurrences (e.g. Holmes & Featherstone 2002): the sectoral
//! seed P̄_m^m = −√((2m+1)/(2m)) sin θ · P̄_{m−1}^{m−1}, then upward in n at fixed m,
//! P̄_n^m = a_nm (cos θ · P̄_{n−1}^m − b_nm P̄_{n−2}^m). Relative accuracy ~1e-13 to degree 100
//! and beyond (values below ~1e-300 near the poles underflow to zero, harmlessly).

use std::f64::consts::PI;

/// Index of (n, m), 0 ≤ m ≤ n, in a triangular table: n(n+1)/2 + m.
#[inline(always)]
pub fn tri_index(n: usize, m: usize) -> usize {
    n * (n + 1) / 2 + m
}

/// Number of (n, m) pairs with 0 ≤ m ≤ n ≤ degree.
#[inline]
pub fn tri_len(degree: usize) -> usize {
    (degree + 1) * (degree + 2) / 2
}

/// The recurrence coefficients for a maximum degree, computed once and shared by every
/// evaluation.
#[derive(Clone, Debug)]
pub struct LegendreTable {
    degree: usize,
    /// a_nm and b_nm at tri_index(n, m) (used for n ≥ m + 2; a for n = m + 1 too).
    a: Vec<f64>,
    b: Vec<f64>,
    /// √((2m+1)/(2m)) for the sectoral seeds.
    sect: Vec<f64>,
}

impl LegendreTable {
    pub fn new(degree: usize) -> Self {
        let mut a = vec![0.0; tri_len(degree)];
        let mut b = vec![0.0; tri_len(degree)];
        for n in 1..=degree {
            for m in 0..n {
                let (nf, mf) = (n as f64, m as f64);
                a[tri_index(n, m)] = ((4.0 * nf * nf - 1.0) / (nf * nf - mf * mf)).sqrt();
                if n >= m + 2 {
                    let n1 = nf - 1.0;
                    b[tri_index(n, m)] = ((n1 * n1 - mf * mf) / (4.0 * n1 * n1 - 1.0)).sqrt();
                }
            }
        }
        let sect = (0..=degree)
            .map(|m| {
                if m == 0 {
                    0.0
                } else {
                    ((2 * m + 1) as f64 / (2 * m) as f64).sqrt()
                }
            })
            .collect();
        LegendreTable { degree, a, b, sect }
    }

    pub fn degree(&self) -> usize {
        self.degree
    }

    /// P̄_m^m(cos θ) for all m ≤ degree, given sin θ ≥ 0.
    #[inline]
    pub fn sectorals(&self, sin_t: f64, out: &mut [f64]) {
        let mut p = 1.0 / (4.0 * PI).sqrt();
        out[0] = p;
        for m in 1..=self.degree {
            p *= -self.sect[m] * sin_t;
            out[m] = p;
        }
    }

    /// Calls `f(n, P̄_n^m)` for n = m..=degree at fixed m, starting from the sectoral value.
    #[inline]
    pub fn column(&self, m: usize, pmm: f64, cos_t: f64, mut f: impl FnMut(usize, f64)) {
        f(m, pmm);
        if m == self.degree {
            return;
        }
        let mut p2 = pmm;
        let mut p1 = self.a[tri_index(m + 1, m)] * cos_t * pmm;
        f(m + 1, p1);
        for n in m + 2..=self.degree {
            let k = tri_index(n, m);
            let p = self.a[k] * (cos_t * p1 - self.b[k] * p2);
            f(n, p);
            p2 = p1;
            p1 = p;
        }
    }

    /// The whole table P̄_n^m(cos θ), 0 ≤ m ≤ n ≤ degree, at tri_index(n, m).
    pub fn all(&self, cos_t: f64, sin_t: f64, out: &mut [f64]) {
        let mut sect = vec![0.0; self.degree + 1];
        self.sectorals(sin_t, &mut sect);
        for (m, &pmm) in sect.iter().enumerate() {
            self.column(m, pmm, cos_t, |n, p| out[tri_index(n, m)] = p);
        }
    }

    /// dP̄_n^m(cos θ)/dθ for the whole table, from the values `p` of [`Self::all`], by the
    /// ladder relation dP̄_n^m/dθ = ½[√((n−m)(n+m+1)) P̄_n^{m+1} − √((n+m)(n−m+1)) P̄_n^{m−1}]
    /// (with P̄_n^{−1} = −P̄_n^1), which is regular at the poles.
    pub fn derivatives(&self, p: &[f64], out: &mut [f64]) {
        for n in 0..=self.degree {
            for m in 0..=n {
                let (nf, mf) = (n as f64, m as f64);
                let up = if m < n {
                    ((nf - mf) * (nf + mf + 1.0)).sqrt() * p[tri_index(n, m + 1)]
                } else {
                    0.0
                };
                let down = if m == 0 {
                    if n == 0 {
                        0.0
                    } else {
                        -(nf * (nf + 1.0)).sqrt() * p[tri_index(n, 1)]
                    }
                } else {
                    ((nf + mf) * (nf - mf + 1.0)).sqrt() * p[tri_index(n, m - 1)]
                };
                out[tri_index(n, m)] = 0.5 * (up - down);
            }
        }
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton iteration on P_n), exact for
/// polynomials of degree 2n − 1.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                z
            } else {
                p1
            };
            let pn1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pn1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms() {
        let t = LegendreTable::new(3);
        let theta = 0.7f64;
        let (c, s) = (theta.cos(), theta.sin());
        let mut p = vec![0.0; tri_len(3)];
        t.all(c, s, &mut p);
        let k = 1.0 / (4.0 * PI).sqrt();
        assert!((p[tri_index(0, 0)] - k).abs() < 1e-15);
        assert!((p[tri_index(1, 0)] - 3f64.sqrt() * k * c).abs() < 1e-15);
        // With the Condon–Shortley phase: P̄_1^1 = −√(3/2) k sin θ.
        assert!((p[tri_index(1, 1)] + (1.5f64).sqrt() * k * s).abs() < 1e-15);
        assert!((p[tri_index(2, 0)] - 5f64.sqrt() * k * 0.5 * (3.0 * c * c - 1.0)).abs() < 1e-15);
        assert!((p[tri_index(2, 2)] - (15.0f64 / 8.0).sqrt() * k * s * s).abs() < 1e-15);
        assert!((p[tri_index(3, 3)] + (35.0f64 / 16.0).sqrt() * k * s * s * s).abs() < 1e-15);
    }

    #[test]
    fn orthonormal_to_degree_120() {
        // 2π ∫ P̄_n^m P̄_k^m dx = δ_nk, by Gauss–Legendre quadrature exact for the products.
        let deg = 120;
        let t = LegendreTable::new(deg);
        let (x, w) = gauss_legendre(deg + 2);
        let mut vals = vec![vec![0.0; tri_len(deg)]; x.len()];
        for (i, &xi) in x.iter().enumerate() {
            t.all(xi, (1.0 - xi * xi).sqrt(), &mut vals[i]);
        }
        let mut worst = 0.0f64;
        for m in [0usize, 1, 2, 7, 30, 60, 99, 120] {
            for n in m..=deg {
                for k in [n, (n + 1).min(deg), (n + 2).min(deg)] {
                    let g: f64 = (0..x.len())
                        .map(|i| w[i] * vals[i][tri_index(n, m)] * vals[i][tri_index(k, m)])
                        .sum::<f64>()
                        * 2.0
                        * PI;
                    let want = if n == k { 1.0 } else { 0.0 };
                    worst = worst.max((g - want).abs());
                }
            }
        }
        assert!(worst < 1e-12, "worst orthonormality error {worst}");
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let deg = 40;
        let t = LegendreTable::new(deg);
        let mut p = vec![0.0; tri_len(deg)];
        let mut d = vec![0.0; tri_len(deg)];
        let (mut pp, mut pm) = (p.clone(), p.clone());
        for theta in [1e-9, 0.3, 1.2, 2.9, PI - 1e-9] {
            t.all(theta.cos(), theta.sin(), &mut p);
            t.derivatives(&p, &mut d);
            let h = 1e-6;
            t.all((theta + h).cos(), (theta + h).sin(), &mut pp);
            t.all((theta - h).cos(), (theta - h).sin().abs(), &mut pm);
            for n in 0..=deg {
                for m in 0..=n {
                    let k = tri_index(n, m);
                    let fd = if theta - h > 0.0 {
                        (pp[k] - pm[k]) / (2.0 * h)
                    } else {
                        (pp[k] - p[k]) / h
                    };
                    assert!(
                        (d[k] - fd).abs() < 1e-4 * (1.0 + d[k].abs()) * (n as f64 + 1.0),
                        "n={n} m={m} θ={theta}"
                    );
                }
            }
        }
    }

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let (x, w) = gauss_legendre(10);
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
        let i18: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(18)).sum();
        assert!((i18 - 2.0 / 19.0).abs() < 1e-14);
    }
}

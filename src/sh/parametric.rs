//! The simplification comparison's parametric meshes of an SH grain: an N × N division of (θ, φ) ∈ [0, π] × [0, 2π)
//! with two triangles per cell, the vertices at r(θ, φ)·u(θ, φ).
//!
//! - [`ParametricMethod::Grid`] (method 2): θ_i = iπ/N on every meridian.
//! - [`ParametricMethod::EqualArc`] (method 3, Algorithm 1): on each meridian φ_j = 2πj/N the
//!   θ_1..θ_{N−1} minimise Σ_{i=1}^{N−1} (L_{i−1} − L_i)², L_i the chord from θ_i to θ_{i+1},
//!   with θ_0 = 0, θ_N = π and θ_{i+1} − θ_i ≥ 1/1000. The minimum is 0 (all chords equal)
//!   whenever equal chords exist: they are found by shooting — walk from the north pole in
//!   chords of length ℓ and bisect on ℓ until the last chord, to the south pole, has length ℓ
//!   too. If that fails on some meridian, the grid values are kept there (never worse).
//!
//! Poles: the θ = 0 and θ = π rows of the grid are single points, so each pole cell has one
//! real triangle and one of zero area. The paper counts both (2N² faces: 18, 98, 200 for
//! N = 3, 7, 10); the mesh returned here collapses each pole to one vertex and drops the 2N
//! zero-area triangles, giving a valid closed mesh with 2N(N−1) faces (12, 84, 180) and
//! N(N−1) + 2 vertices. [`ParametricMesh::paper_face_count`] reports the paper's number.
//! Cells are split along the diagonal (i, j)–(i+1, j+1), the same on both methods. The grid
//! is structured, so no parametric-domain triangulator (spade) is needed.

use super::direction;
use super::eval::ShSurface;
use crate::error::{GkError, Result};
use crate::kernel::vector::{norm, scale, sub};
use crate::mesh::{Point3, TriMesh};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Which θ values each meridian uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParametricMethod {
    /// Method 2: uniform θ.
    Grid,
    /// Method 3: θ chosen per meridian so that consecutive chords are equal.
    EqualArc,
}

/// Minimum θ step of Algorithm 1.
pub const MIN_THETA_STEP: f64 = 1e-3;

/// A parametric mesh and how it was made.
#[derive(Clone, Debug)]
pub struct ParametricMesh {
    pub mesh: TriMesh,
    pub divisions: usize,
    /// `thetas[j]` = θ_0..θ_N on meridian j.
    pub thetas: Vec<Vec<f64>>,
    /// Σ over meridians of Algorithm 1's objective Σ (L_{i−1} − L_i)² for these θ.
    pub objective: f64,
}

impl ParametricMesh {
    /// The face count as the simplification comparison counts it, zero-area pole triangles included: 2N².
    pub fn paper_face_count(&self) -> usize {
        2 * self.divisions * self.divisions
    }
}

/// Chord lengths along one meridian for the given θ values.
pub fn chords(surface: &ShSurface, phi: f64, thetas: &[f64]) -> Vec<f64> {
    let p: Vec<Point3> = thetas.iter().map(|&t| surface.point(t, phi)).collect();
    p.windows(2).map(|w| norm(sub(w[1], w[0]))).collect()
}

/// Algorithm 1's objective Σ_{i=1}^{N−1} (L_{i−1} − L_i)².
pub fn objective(chords: &[f64]) -> f64 {
    chords.windows(2).map(|w| (w[0] - w[1]).powi(2)).sum()
}

/// Builds the N × N parametric mesh (N ≥ 2).
pub fn parametric_mesh(
    surface: &ShSurface,
    method: ParametricMethod,
    n: usize,
) -> Result<ParametricMesh> {
    if !(2..=1000).contains(&n) {
        return Err(GkError::InvalidArgument(format!(
            "divisions N = {n} must be in 2..=1000"
        )));
    }
    let phis: Vec<f64> = (0..n).map(|j| 2.0 * PI * j as f64 / n as f64).collect();
    let uniform: Vec<f64> = (0..=n).map(|i| PI * i as f64 / n as f64).collect();
    let thetas: Vec<Vec<f64>> = match method {
        ParametricMethod::Grid => vec![uniform.clone(); n],
        ParametricMethod::EqualArc => phis
            .par_iter()
            .map(|&phi| {
                // Shooting gives exactly equal chords when the walk is continuous in ℓ; where
                // a concave meridian makes it jump, minimise the objective from the better
                // start by Levenberg–Marquardt.
                let f = |t: &[f64]| objective(&chords(surface, phi, t));
                let shot = equal_chords(surface, phi, n);
                if let Some(t) = shot.as_ref().filter(|t| f(t) <= 1e-20) {
                    return t.clone();
                }
                // Both starts, keep the better local minimum.
                let mut best = minimise_objective(surface, phi, uniform.clone());
                if let Some(t) = shot {
                    let other = minimise_objective(surface, phi, t);
                    if f(&other) < f(&best) {
                        best = other;
                    }
                }
                best
            })
            .collect(),
    };
    let obj = phis
        .iter()
        .zip(&thetas)
        .map(|(&phi, t)| objective(&chords(surface, phi, t)))
        .sum();
    // Vertices: 0 = north pole, 1 = south pole, then ring i (1..N−1) of meridian j.
    let ring = |i: usize, j: usize| -> u32 {
        match i {
            0 => 0,
            i if i == n => 1,
            i => (2 + (i - 1) * n + (j % n)) as u32,
        }
    };
    let mut v = Vec::with_capacity(n * (n - 1) + 2);
    v.push(scale(direction(0.0, 0.0), surface.radius(0.0, 0.0)));
    v.push(scale(direction(PI, 0.0), surface.radius(PI, 0.0)));
    for i in 1..n {
        for (j, &phi) in phis.iter().enumerate() {
            v.push(surface.point(thetas[j][i], phi));
        }
    }
    if let Some(i) = v.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(GkError::Numerical(format!("vertex {i} is not finite")));
    }
    let mut f = Vec::with_capacity(2 * n * (n - 1));
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (
                ring(i, j),
                ring(i + 1, j),
                ring(i + 1, j + 1),
                ring(i, j + 1),
            );
            // Split along (i, j)–(i+1, j+1); at the poles one of the two is degenerate.
            for t in [[a, b, c], [a, c, d]] {
                if t[0] != t[1] && t[1] != t[2] && t[2] != t[0] {
                    f.push(t);
                }
            }
        }
    }
    Ok(ParametricMesh {
        mesh: TriMesh::new(v, f)?,
        divisions: n,
        thetas,
        objective: obj,
    })
}

/// Levenberg–Marquardt on the residuals e_i = L_{i−1} − L_i (i = 1..N−1) over θ_1..θ_{N−1},
/// with analytic chord derivatives from dp/dθ and projection on the step constraint. Only
/// decreasing steps are taken, so the result is never worse than the start.
fn minimise_objective(surface: &ShSurface, phi: f64, mut th: Vec<f64>) -> Vec<f64> {
    use nalgebra::{DMatrix, DVector};
    let n = th.len() - 1;
    let f = |t: &[f64]| objective(&chords(surface, phi, t));
    let mut cur = f(&th);
    let mut lambda = 1e-3;
    for _ in 0..200 {
        let p: Vec<Point3> = th.iter().map(|&t| surface.point(t, phi)).collect();
        let h = 1e-7;
        let dp: Vec<Point3> = th
            .iter()
            .map(|&t| {
                let (a, b) = (
                    surface.point((t - h).max(0.0), phi),
                    surface.point((t + h).min(PI), phi),
                );
                scale(sub(b, a), 1.0 / ((t + h).min(PI) - (t - h).max(0.0)))
            })
            .collect();
        let l: Vec<f64> = (0..n).map(|i| norm(sub(p[i + 1], p[i]))).collect();
        // dL_i/dθ_i and dL_i/dθ_{i+1}.
        let dl = |i: usize| -> (f64, f64) {
            let d = sub(p[i + 1], p[i]);
            let li = l[i].max(1e-300);
            (
                -crate::kernel::vector::dot(d, dp[i]) / li,
                crate::kernel::vector::dot(d, dp[i + 1]) / li,
            )
        };
        let m = n - 1; // unknowns θ_1..θ_{N−1}, residuals e_1..e_{N−1}
        let mut j = DMatrix::<f64>::zeros(m, m);
        let mut e = DVector::<f64>::zeros(m);
        for r in 0..m {
            let i = r + 1;
            e[r] = l[i - 1] - l[i];
            let (a0, a1) = dl(i - 1); // L_{i−1} w.r.t. θ_{i−1}, θ_i
            let (b0, b1) = dl(i); // L_i w.r.t. θ_i, θ_{i+1}
            if i >= 2 {
                j[(r, i - 2)] += a0;
            }
            j[(r, i - 1)] += a1 - b0;
            if i < n - 1 {
                j[(r, i)] -= b1;
            }
        }
        let jtj = j.tr_mul(&j);
        let g = j.tr_mul(&e);
        let mut improved = false;
        for _ in 0..20 {
            let mut a = jtj.clone();
            for d in 0..m {
                a[(d, d)] += lambda * (1.0 + jtj[(d, d)]);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-&g))) else {
                lambda *= 10.0;
                continue;
            };
            let mut trial = th.clone();
            for r in 0..m {
                trial[r + 1] += step[r];
            }
            project(&mut trial);
            let ft = f(&trial);
            if ft < cur {
                th = trial;
                cur = ft;
                lambda = (lambda / 3.0).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved || cur < 1e-24 {
            break;
        }
    }
    th
}

/// Enforces θ_0 = 0, θ_N = π and θ_{i+1} − θ_i ≥ [`MIN_THETA_STEP`].
fn project(th: &mut [f64]) {
    let n = th.len() - 1;
    th[0] = 0.0;
    th[n] = PI;
    for i in 1..n {
        let lo = th[i - 1] + MIN_THETA_STEP;
        let hi = PI - (n - i) as f64 * MIN_THETA_STEP;
        th[i] = th[i].clamp(lo, hi);
    }
}

/// θ_0..θ_N on the meridian φ with all N chords equal, by shooting on the chord length.
fn equal_chords(surface: &ShSurface, phi: f64, n: usize) -> Option<Vec<f64>> {
    // Dense samples of the meridian to bracket each chord end, refined by bisection.
    let samples = (64 * n).max(2048);
    let ts: Vec<f64> = (0..=samples)
        .map(|k| PI * k as f64 / samples as f64)
        .collect();
    let pts: Vec<Point3> = ts.iter().map(|&t| surface.point(t, phi)).collect();
    let at = |t: f64| surface.point(t, phi);
    let south = pts[samples];
    // Walk N−1 chords of length ℓ; returns θ and the residual |c(π) − c(θ_{N−1})| − ℓ.
    let walk = |l: f64| -> Option<(Vec<f64>, f64)> {
        let mut th = vec![0.0];
        let mut start = pts[0];
        let mut k0 = 0usize;
        for i in 1..n {
            let t_min = th[i - 1] + MIN_THETA_STEP;
            let t_max = PI - (n - i) as f64 * MIN_THETA_STEP;
            // First sample beyond t_min whose distance from `start` reaches ℓ.
            let mut k = k0;
            while k <= samples && (ts[k] < t_min || norm(sub(pts[k], start)) < l) {
                k += 1;
            }
            if k > samples {
                return None;
            }
            // Bisect between the previous sample (or t_min) and ts[k].
            let (mut lo, mut hi) = (ts[k.saturating_sub(1)].max(t_min), ts[k]);
            if norm(sub(at(lo), start)) >= l {
                hi = lo;
            }
            for _ in 0..60 {
                if hi - lo < 1e-14 {
                    break;
                }
                let mid = 0.5 * (lo + hi);
                if norm(sub(at(mid), start)) < l {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let t = hi.max(t_min);
            if t > t_max {
                return None;
            }
            th.push(t);
            start = at(t);
            k0 = k.saturating_sub(1);
        }
        let residual = norm(sub(south, start)) - l;
        th.push(PI);
        Some((th, residual))
    };
    let total: f64 = pts.windows(2).map(|w| norm(sub(w[1], w[0]))).sum();
    let (mut lo, mut hi) = (0.0, total);
    let mut best: Option<(Vec<f64>, f64)> = None;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        match walk(mid) {
            Some((th, res)) if res >= 0.0 => {
                lo = mid;
                if best.as_ref().is_none_or(|b| res.abs() < b.1.abs()) {
                    best = Some((th, res));
                }
            }
            _ => hi = mid,
        }
        if hi - lo < 1e-13 * total {
            break;
        }
    }
    best.map(|(th, _)| th)
}

//! Global shape descriptors of a closed grain: mean radius R̄ = 3V/S, Wadell's sphericity
//! π^{1/3}(6V)^{2/3}/S, convexity V/V_hull, equivalent-sphere diameter (6V/π)^{1/3}; and the
//! radial-quadrature forms of Ouhbi et al.'s eq. 11 for grains known by radii on directions:
//! S_r = Σ w_j r_j², Ω = Σ w_j r_j³ / 3, R̄ = 3Ω/S_r. (S_r = ∫ r² dΩ is Ouhbi et al.'s "surface
//! area"; it equals the true area for a sphere and is smaller otherwise, since it ignores the
//! slope of the surface. Ω is the exact volume of the star-shaped grain.)

use std::f64::consts::PI;

/// Mean radius 3V/S.
pub fn mean_radius(volume: f64, area: f64) -> f64 {
    3.0 * volume / area
}

/// Wadell's true sphericity: the area of the equal-volume sphere over the actual area.
pub fn sphericity(volume: f64, area: f64) -> f64 {
    PI.cbrt() * (6.0 * volume).powf(2.0 / 3.0) / area
}

/// Diameter of the sphere of the same volume.
pub fn equivalent_diameter(volume: f64) -> f64 {
    (6.0 * volume / PI).cbrt()
}

/// Ouhbi et al. (2017)'s eq. 11 from radii `r` on directions with quadrature weights `w` (Σ w = 4π):
/// (S_r, Ω, R̄).
pub fn radial_descriptors(r: &[f64], w: &[f64]) -> (f64, f64, f64) {
    let (mut s, mut v) = (0.0, 0.0);
    for (ri, wi) in r.iter().zip(w) {
        s += wi * ri * ri;
        v += wi * ri * ri * ri / 3.0;
    }
    (s, v, if s > 0.0 { 3.0 * v / s } else { 0.0 })
}

/// Ouhbi et al. (2017)'s grid weights Δθ Δφ sin θ_j for an n_θ × n_φ midpoint grid, with the directions
/// (θ_j, φ_j): the quadrature eq. 11 is written for.
pub fn grid_quadrature(n_theta: usize, n_phi: usize) -> (Vec<[f64; 2]>, Vec<f64>) {
    let (dt, dp) = (PI / n_theta as f64, 2.0 * PI / n_phi as f64);
    let mut dirs = Vec::with_capacity(n_theta * n_phi);
    let mut w = Vec::with_capacity(n_theta * n_phi);
    for i in 0..n_theta {
        let t = (i as f64 + 0.5) * dt;
        for j in 0..n_phi {
            dirs.push([t, (j as f64 + 0.5) * dp]);
            w.push(dt * dp * t.sin());
        }
    }
    (dirs, w)
}

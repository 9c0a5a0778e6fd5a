//! The crushed-rock grain model: a fragment of rock as a cell of a random plane arrangement.
//!
//! Crushing splits rock along fracture planes, so a ballast or crushed-aggregate grain is, to
//! first order, a convex cell bounded by a handful of planes, elongated and flattened by the
//! size and shape of its parent block, with blunted edges, a few chipped hollows and a rough
//! surface. The cell is written as a radius function on the unit sphere (the grain stays
//! star-shaped about its centre, as Ouhbi et al.'s radial description needs):
//! - m fracture planes n·x = d with random normals, each at a random depth of the parent
//!   block's support, d = h(n)·U(depth), h the support function of the L × I × S ellipsoid;
//!   six of them cut across the principal axes so that the OBB follows L, I, S;
//! - lobes: smaller cells cut from offset blocks, joined to the main cell as a star-shaped
//!   union (along each ray the surface moves out to the lobe's where the ray, leaving the
//!   main cell, is inside the lobe), which gives the re-entrant angles of a real fragment;
//! - the cell's radius along u is the smallest d/(u·n) over the planes facing u; its edges
//!   are blunted by taking the p-norm of the inverse distances instead of their maximum
//!   (1/r = (Σ (u·n/d)^p)^(1/p): p → ∞ is a sharp cell, smaller p rounder edges);
//! - hollows are Gaussian dents of the radius (angular width w, relative depth δ), the
//!   roughness the same band-limited field as the ellipsoid model's.

use crate::kernel::vector::{dot, normalize, scale};
use crate::mesh::Point3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{unit, SynthOptions};

/// The crushed model's own parameters (the shared ones are in [`SynthOptions`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrushedOptions {
    /// Depth of each fracture plane as a fraction of the parent block's support, range.
    pub depth: (f64, f64),
    /// Edge sharpness p of the blunted cell (larger: sharper edges).
    pub sharpness: f64,
    /// Angular width of the hollows (rad), range.
    pub hollow_width: (f64, f64),
    /// Extra cells (lobes) joined to the main one, inclusive range: a fragment whose fracture
    /// surfaces meet at a re-entrant angle, the source of most of its non-convexity.
    pub lobes: (usize, usize),
    /// A lobe's block as a fraction of the main block, range; its centre lies at this
    /// fraction of the main block's support along a random direction, range.
    pub lobe_size: (f64, f64),
    pub lobe_offset: (f64, f64),
}

impl Default for CrushedOptions {
    fn default() -> Self {
        CrushedOptions {
            depth: (0.62, 0.92),
            sharpness: 40.0,
            hollow_width: (0.3, 0.7),
            lobes: (1, 3),
            lobe_size: (0.5, 0.8),
            lobe_offset: (0.35, 0.6),
        }
    }
}

impl CrushedOptions {
    /// Whether the parameters describe a grain (depths in (0, 1], p > 1, widths > 0).
    pub fn is_valid(&self) -> bool {
        0.0 < self.depth.0
            && self.depth.0 <= self.depth.1
            && self.depth.1 <= 1.0
            && self.sharpness > 1.0
            && self.sharpness.is_finite()
            && 0.0 < self.hollow_width.0
            && self.hollow_width.0 <= self.hollow_width.1
            && self.lobes.0 <= self.lobes.1
            && self.lobes.1 <= 8
            && 0.0 < self.lobe_size.0
            && self.lobe_size.0 <= self.lobe_size.1
            && self.lobe_size.1 <= 1.0
            && 0.0 <= self.lobe_offset.0
            && self.lobe_offset.0 <= self.lobe_offset.1
            && self.lobe_offset.1 < 1.0
    }
}

/// The radius function of one crushed grain cut from the block of semi-axes `axes`, drawn from
/// `rng`, and its number of fracture planes.
pub(super) fn radius_function(
    o: &SynthOptions,
    c: &CrushedOptions,
    axes: [f64; 3],
    rng: &mut ChaCha8Rng,
) -> (impl Fn(Point3) -> f64 + Sync, usize) {
    let main = cell(o, c, axes, [0.0; 3], rng);
    let nl = rng.gen_range(c.lobes.0..=c.lobes.1);
    let mut cells = vec![main];
    for _ in 0..nl {
        let f = rng.gen_range(c.lobe_size.0..c.lobe_size.1);
        let dir = unit(rng);
        let at = scale(
            dir,
            support(axes, dir) * rng.gen_range(c.lobe_offset.0..c.lobe_offset.1),
        );
        cells.push(cell(o, c, axes.map(|x| f * x), at, rng));
    }
    let count = cells.iter().map(Vec::len).sum();
    let k = rng.gen_range(o.concavities.0..=o.concavities.1);
    let hollows: Vec<(Point3, f64, f64)> = (0..k)
        .map(|_| {
            (
                unit(rng),
                o.concavity_depth * rng.gen_range(0.5..1.0),
                rng.gen_range(c.hollow_width.0..c.hollow_width.1),
            )
        })
        .collect();
    let waves = super::roughness_waves(rng);
    let p = c.sharpness;
    let roughness = o.roughness;
    let r = move |u: Point3| {
        // The union of the cells along the ray: a lobe extends the main cell where the ray,
        // leaving the main cell, is already inside the lobe (the union stays star-shaped).
        let mut r = blunted_radius(&cells[0], u, p);
        for lobe in &cells[1..] {
            let (enter, leave) = ray_interval(lobe, u);
            if enter <= r && leave > r {
                r = r.max(blunted_radius_from(lobe, u, p, enter));
            }
        }
        for &(n, depth, w) in &hollows {
            let ang = dot(u, n).clamp(-1.0, 1.0).acos();
            r *= 1.0 - depth * (-(ang * ang) / (2.0 * w * w)).exp();
        }
        r * (1.0 + roughness * super::roughness_at(&waves, u))
    };
    (r, count)
}

/// The support function of the ellipsoid of semi-axes `axes` along the unit vector `n`.
fn support(axes: [f64; 3], n: Point3) -> f64 {
    ((axes[0] * n[0]).powi(2) + (axes[1] * n[1]).powi(2) + (axes[2] * n[2]).powi(2)).sqrt()
}

/// The fracture planes (n, d: n·x = d about the grain's centre) of a cell cut from the block
/// of semi-axes `axes` centred at `at`: six across its axes (slightly tilted), then
/// `o.planes` at random depths.
fn cell(
    o: &SynthOptions,
    c: &CrushedOptions,
    axes: [f64; 3],
    at: Point3,
    rng: &mut ChaCha8Rng,
) -> Vec<(Point3, f64)> {
    let m = rng.gen_range(o.planes.0..=o.planes.1);
    let mut planes: Vec<(Point3, f64)> = Vec::with_capacity(m + 6);
    for k in 0..6 {
        let mut n = [0.0; 3];
        n[k / 2] = if k % 2 == 0 { 1.0 } else { -1.0 };
        let t = scale(unit(rng), 0.15);
        let n = normalize([n[0] + t[0], n[1] + t[1], n[2] + t[2]]);
        planes.push((n, support(axes, n) * rng.gen_range(0.88..0.98)));
    }
    for _ in 0..m {
        let n = unit(rng);
        planes.push((n, support(axes, n) * rng.gen_range(c.depth.0..c.depth.1)));
    }
    planes.iter().map(|&(n, d)| (n, d + dot(n, at))).collect()
}

/// The cell's radius along `u` (a cell holding the centre) with edges blunted by the p-norm:
/// 1/r = (Σ (u·n/d)^p)^(1/p) over the planes facing u.
fn blunted_radius(planes: &[(Point3, f64)], u: Point3, p: f64) -> f64 {
    blunted_radius_from(planes, u, p, 0.0)
}

/// Where the ray from the centre along `u` leaves the cell, blunted as [`blunted_radius`],
/// measured from `enter` (where the ray enters it) so that a cell away from the centre is
/// blunted alike: the p-norm of the inverse distances beyond the entry point.
fn blunted_radius_from(planes: &[(Point3, f64)], u: Point3, p: f64, enter: f64) -> f64 {
    let s: f64 = planes
        .iter()
        .filter_map(|&(n, d)| {
            let un = dot(u, n);
            let room = d - enter * un;
            (un > 0.0 && room > 0.0).then(|| (un / room).powf(p))
        })
        .sum();
    enter + s.powf(-1.0 / p)
}

/// The interval [enter, leave] of the ray t·u (t ≥ 0) inside the cell (empty: enter > leave).
fn ray_interval(planes: &[(Point3, f64)], u: Point3) -> (f64, f64) {
    let (mut enter, mut leave) = (0.0f64, f64::INFINITY);
    for &(n, d) in planes {
        let un = dot(u, n);
        if un > 0.0 {
            leave = leave.min(d / un);
        } else if un < 0.0 {
            enter = enter.max(d / un);
        } else if d < 0.0 {
            return (1.0, 0.0);
        }
    }
    (enter, leave)
}

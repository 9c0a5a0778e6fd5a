//! Non-Smooth Contact Dynamics (Moreau 1988, Jean 1999), as LMGC90 runs it: the θ-scheme
//! (Moreau–Jean) over one time step, and a non-linear Gauss–Seidel (NLGS) over the contact
//! points, each with its local frame (t, s, n), on Signorini's condition and Coulomb's law
//! written in impulses and velocities.
//!
//! For a step h the velocities are v⁺ = v_free + M⁻¹ Hr, with v_free = v⁻ + h M⁻¹ F (the
//! caller's). At a contact point the relative velocity u = vel_B − vel_A in the local frame is
//! u = u_free + Σ W_αβ r_β. The gap at the end of the step, g⁺ = g + h((1−θ) u_n⁻ + θ u_n⁺),
//! must not be negative: with the predicted gap g_p = g + h(1−θ) u_n⁻ and
//! ũ_n = u_n⁺ + max(g_p, 0)/h, Signorini reads ũ_n ≥ 0, r_n ≥ 0, ũ_n r_n = 0: LMGC90's
//! inelastic quasi-shock law IQS_CLB. Contacts open now but closing within the step are
//! caught and slowed (the end gap stays ≥ (1 − θ) g_p), a rest contact stays at its gap
//! without drift, and an overlap is kept from growing, never pushed apart by a velocity (that
//! would inject kinetic energy); what overlap remains (NLGS stopped at its cap, a mass ratio
//! of 10⁵) is recovered by at most δ per step by [`recover`], through positions only; and
//! Coulomb ‖r_t‖ ≤ μ r_n, sliding against u_t⁺. NLGS visits the points in order, solving each
//! one's 3 × 3 local problem with the others frozen (a sliding point by at most
//! [`SLIP_STEPS`] steps of its fixed point per visit: the sweeps carry its iteration on),
//! until the relative change of the impulses over a sweep falls below a tolerance or an
//! iteration cap is hit. An open point is passed over without reading its bodies while a
//! bound on how far the sweeps have moved them since its last evaluation (Σ|Δv| + Σ|Δω| |r|)
//! stays below its margin to closing: what evaluating it would decide, bit for bit. The sweep is
//! sequential and in a fixed order: results do not depend on the thread count.

use nalgebra::{Matrix3, Vector3};

/// The mechanical state one contact point needs of a body (a grain, or a wall that only
/// translates along its normal, or a fixed wall with zero inverse masses).
#[derive(Clone, Copy, Debug)]
pub struct Dof {
    /// Inverse translational mass (m⁻¹ I for a grain, n nᵀ / m for a wall on rails).
    pub inv_mass: Matrix3<f64>,
    /// Inverse inertia tensor in the world frame (R I⁻¹ Rᵀ; zero for walls).
    pub inv_inertia: Matrix3<f64>,
    /// Velocity of the reference point and angular velocity (world frame).
    pub v: Vector3<f64>,
    pub w: Vector3<f64>,
}

impl Dof {
    /// Velocity of the material point at lever arm `r` from the reference point.
    pub fn velocity_at(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(r)
    }

    /// Apply the impulse `p` at lever arm `r`.
    fn push(&mut self, p: &Vector3<f64>, r: &Vector3<f64>) {
        self.v += self.inv_mass * p;
        self.w += self.inv_inertia * r.cross(p);
    }

    /// The point compliance K(r): velocity change at r per unit impulse at r.
    fn compliance(&self, r: &Vector3<f64>) -> Matrix3<f64> {
        let rx = r.cross_matrix();
        self.inv_mass - rx * self.inv_inertia * rx
    }
}

/// One contact point between bodies `a` and `b` (indices into the `Dof` slice), its impulse
/// `r` on B (−r on A) in the local frame (t, s, n) as output and warm start.
#[derive(Clone, Copy, Debug)]
pub struct ContactPoint {
    pub a: usize,
    pub b: usize,
    /// Lever arms from each body's reference point to the contact point.
    pub ra: Vector3<f64>,
    pub rb: Vector3<f64>,
    /// Rows t, s, n: two tangents and the unit normal from A to B.
    pub frame: Matrix3<f64>,
    /// Gap at the beginning of the step and the normal relative velocity then (u_n⁻).
    pub gap: f64,
    pub un_begin: f64,
    pub friction: f64,
    /// The contact (body pair) the point belongs to: convergence is measured on each
    /// contact's resultant, which is unique where the split between its points is not.
    pub group: usize,
    /// Local impulse (r_t, r_s, r_n) over the step.
    pub r: Vector3<f64>,
}

/// NLGS settings: LMGC90's reference example uses θ = 0.5, a tolerance 1.666e-5 and 400
/// iterations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NlgsOptions {
    pub dt: f64,
    pub theta: f64,
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Largest overlap recovered per step (δ above, a length; 0: IQS).
    pub max_correction: f64,
    /// Recover overlaps by a velocity push-out (ũ_n = u_n⁺ + max(g_p, −δ)/(hθ) for every
    /// point, grainkit's earlier rule) instead of positions only: not energy-safe
    /// (it threw the lid of a sparse monolayer up); off everywhere by default, kept for
    /// comparison.
    pub velocity_recovery: bool,
}

impl Default for NlgsOptions {
    fn default() -> Self {
        NlgsOptions {
            dt: 1e-3,
            theta: 0.5,
            tolerance: 1.666e-5,
            max_iterations: 400,
            max_correction: 0.0,
            velocity_recovery: false,
        }
    }
}

/// How a solve went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NlgsResult {
    pub iterations: usize,
    /// Relative change of the contacts' resultant impulses over the last sweep,
    /// Σ‖ΔR‖ / Σ‖R‖.
    pub residual: f64,
    pub converged: bool,
}

/// A frame (rows t, s, n) for the unit normal `n`.
pub fn local_frame(n: Vector3<f64>) -> Matrix3<f64> {
    let (t, s) = super::body::plane_basis(&n);
    Matrix3::from_rows(&[t.transpose(), s.transpose(), n.transpose()])
}

/// Solve the contact impulses of one step. On entry `dofs` hold the free velocities and
/// `points` their warm-start impulses; on return the velocities are v⁺ and the impulses
/// satisfy the contact laws to the tolerance.
pub fn solve(dofs: &mut [Dof], points: &mut [ContactPoint], p: &NlgsOptions) -> NlgsResult {
    sweeps(dofs, points, p, true).0
}

/// [`solve`], skipping open points by their [`Open`] bound or not (the same answer, bit for
/// bit), and how many visits the bound skipped.
fn sweeps(
    dofs: &mut [Dof],
    points: &mut [ContactPoint],
    p: &NlgsOptions,
    bounded: bool,
) -> (NlgsResult, usize) {
    let h = p.dt;
    // Delassus blocks and the gap terms.
    let mut w_loc = Vec::with_capacity(points.len());
    // W⁻¹ for the stick trial, once per point (W does not change during the sweeps).
    let mut w_inv = Vec::with_capacity(points.len());
    let mut offset = Vec::with_capacity(points.len());
    for c in points.iter_mut() {
        let k = dofs[c.a].compliance(&c.ra) + dofs[c.b].compliance(&c.rb);
        let w = c.frame * k * c.frame.transpose();
        w_inv.push(w.try_inverse());
        w_loc.push(w);
        // An open contact may close by at most its predicted gap over h (LMGC90's IQS_CLB:
        // the end gap g_p + hθu⁺ ≥ (1 − θ) g_p, so an approach slows and lands without the
        // θ-scheme's overshoot); an overlap is only kept from growing (u⁺ ≥ 0): its recovery
        // is a separate, position-only step ([`recover`]) that adds no kinetic energy.
        let predicted = c.gap + h * (1.0 - p.theta) * c.un_begin;
        offset.push(if p.velocity_recovery {
            predicted.max(-p.max_correction) / (h * p.theta)
        } else {
            predicted.max(0.0) / h
        });
        if !(c.r.iter().all(|x| x.is_finite()) && c.r.z >= 0.0) {
            c.r = Vector3::zeros();
        }
        // Warm start: the previous step's impulses applied once.
        let imp = c.frame.transpose() * c.r;
        dofs[c.b].push(&imp, &c.rb);
        dofs[c.a].push(&-imp, &c.ra);
    }
    let mut report = NlgsResult::default();
    if points.is_empty() {
        report.converged = true;
        return (report, 0);
    }
    let groups = points.iter().map(|c| c.group + 1).max().unwrap_or(0);
    let mut delta = vec![Vector3::zeros(); groups];
    let mut resultant = vec![Vector3::zeros(); groups];
    // What each body's pushes and velocities reduce to in the sweeps: nothing for a body
    // that cannot move, a scalar for a grain's m⁻¹I (the same sums without the zero terms).
    let motion: Vec<Motion> = dofs.iter().map(Motion::of).collect();
    let mut drift = Drift::new(dofs, &motion);
    let levers: Vec<[f64; 2]> = points.iter().map(|c| [c.ra.norm(), c.rb.norm()]).collect();
    let mut open = vec![Open::NONE; points.len()];
    let mut skipped = 0;
    for it in 1..=p.max_iterations.max(1) {
        delta.iter_mut().for_each(|d| *d = Vector3::zeros());
        resultant.iter_mut().for_each(|d| *d = Vector3::zeros());
        for (i, c) in points.iter_mut().enumerate() {
            let closed = c.r != Vector3::zeros();
            let travel = if closed {
                0.0
            } else {
                drift.travel(c, levers[i])
            };
            if bounded && !closed && open[i].holds(travel) {
                skipped += 1;
                continue;
            }
            let rel =
                velocity(&dofs[c.b], motion[c.b], &c.rb) - velocity(&dofs[c.a], motion[c.a], &c.ra);
            if !closed {
                // An open point with no impulse stays so while its normal velocity and gap
                // term are not negative: its normal row alone decides (the row of the frame
                // product below, summed in the same order).
                let frame = &c.frame;
                let un = frame[(2, 0)] * rel.x + frame[(2, 1)] * rel.y + frame[(2, 2)] * rel.z;
                if un + offset[i] >= 0.0 {
                    let (da, db) = (&dofs[c.a], &dofs[c.b]);
                    let size =
                        l1(&db.v) + l1(&db.w) * levers[i][1] + l1(&da.v) + l1(&da.w) * levers[i][0];
                    open[i] = Open {
                        slack: un + offset[i],
                        seen: travel,
                        margin: 1e-9 * (size + offset[i].abs()),
                    };
                    continue;
                }
            }
            let u = c.frame * rel;
            let w = &w_loc[i];
            let mut q = u - w * c.r;
            q.z += offset[i];
            let r = local_solve(w, w_inv[i].as_ref(), &q, c.friction, &c.r, SLIP_STEPS);
            let dr = r - c.r;
            if dr != Vector3::zeros() {
                let imp = c.frame.transpose() * dr;
                push(&mut dofs[c.b], motion[c.b], &imp, &c.rb);
                push(&mut dofs[c.a], motion[c.a], &-imp, &c.ra);
                drift.pushed(c, levers[i], l1(&dr));
                c.r = r;
                delta[c.group] += imp;
            }
            resultant[c.group] += c.frame.transpose() * r;
        }
        let change: f64 = delta.iter().map(|d| d.norm()).sum();
        let total: f64 = resultant.iter().map(|d| d.norm()).sum();
        report.iterations = it;
        report.residual = if total > 0.0 { change / total } else { 0.0 };
        if report.residual <= p.tolerance {
            report.converged = true;
            break;
        }
    }
    (report, skipped)
}

/// |x| + |y| + |z|, a bound on the Euclidean norm without a square root.
#[inline]
fn l1(v: &Vector3<f64>) -> f64 {
    v.x.abs() + v.y.abs() + v.z.abs()
}

/// How far the sweeps may have moved each body's velocity and spin: Σ|Δv| and Σ|Δω| over its
/// pushes so far, bounded above (‖M⁻¹‖_F |p| and ‖I⁻¹‖_F |r| |p|, the Frobenius norms bounding
/// the spectral ones, |p| = |Δr| ≤ |Δr|₁). Both only grow.
struct Drift {
    /// Per body: the bounds per unit impulse on |Δv| and per unit moment on |Δω|.
    rate: Vec<[f64; 2]>,
    /// Per body: Σ|Δv| and Σ|Δω| so far.
    sum: Vec<[f64; 2]>,
}

impl Drift {
    fn new(dofs: &[Dof], motion: &[Motion]) -> Self {
        let rate = dofs
            .iter()
            .zip(motion)
            .map(|(d, m)| match m {
                Motion::Held { .. } => [0.0, 0.0],
                Motion::Isotropic(inv) => [inv.abs(), d.inv_inertia.norm()],
                Motion::General => [d.inv_mass.norm(), d.inv_inertia.norm()],
            })
            .collect();
        Drift {
            rate,
            sum: vec![[0.0; 2]; dofs.len()],
        }
    }

    /// A push of size `size` (|Δr|₁) at point `c`, lever arms `levers` (|r_a|, |r_b|).
    #[inline]
    fn pushed(&mut self, c: &ContactPoint, levers: [f64; 2], size: f64) {
        for (body, lever) in [(c.a, levers[0]), (c.b, levers[1])] {
            let (rate, sum) = (self.rate[body], &mut self.sum[body]);
            sum[0] += rate[0] * size;
            sum[1] += rate[1] * lever * size;
        }
    }

    /// A running total whose growth bounds how much point `c`'s relative velocity has changed.
    #[inline]
    fn travel(&self, c: &ContactPoint, levers: [f64; 2]) -> f64 {
        let (a, b) = (self.sum[c.a], self.sum[c.b]);
        a[0] + a[1] * levers[0] + b[0] + b[1] * levers[1]
    }
}

/// An open point's last evaluation: its normal velocity plus gap term then (`slack`, ≥ 0),
/// the [`Drift::travel`] then, and a margin far above the rounding of both. While the travel
/// since is below slack − margin the point's normal row is still ≥ 0 and the point stays
/// open: the sweep skips it without reading the bodies, exactly as evaluating it would.
#[derive(Clone, Copy)]
struct Open {
    slack: f64,
    seen: f64,
    margin: f64,
}

impl Open {
    const NONE: Open = Open {
        slack: f64::NAN,
        seen: 0.0,
        margin: 0.0,
    };

    #[inline]
    fn holds(&self, travel: f64) -> bool {
        self.slack - (travel - self.seen) * (1.0 + 1e-9) > self.margin
    }
}

/// How a body takes part in the sweeps.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Motion {
    /// No inverse mass or inertia: an impulse does not change it.
    Held { at_rest: bool },
    /// Inverse mass m⁻¹ I.
    Isotropic(f64),
    /// Any inverse mass (a wall on rails: n nᵀ / m).
    General,
}

impl Motion {
    fn of(d: &Dof) -> Self {
        let m = d.inv_mass;
        if m == Matrix3::zeros() && d.inv_inertia == Matrix3::zeros() {
            Motion::Held {
                at_rest: d.v == Vector3::zeros() && d.w == Vector3::zeros(),
            }
        } else if m == Matrix3::identity() * m[(0, 0)] {
            Motion::Isotropic(m[(0, 0)])
        } else {
            Motion::General
        }
    }
}

/// [`Dof::velocity_at`], zero for a body held at rest.
#[inline]
fn velocity(d: &Dof, m: Motion, r: &Vector3<f64>) -> Vector3<f64> {
    match m {
        Motion::Held { at_rest: true } => Vector3::zeros(),
        _ => d.velocity_at(r),
    }
}

/// [`Dof::push`] by what the body's inverse mass reduces to.
#[inline]
fn push(d: &mut Dof, m: Motion, p: &Vector3<f64>, r: &Vector3<f64>) {
    match m {
        Motion::Held { .. } => {}
        Motion::Isotropic(inv) => {
            d.v += p * inv;
            d.w += d.inv_inertia * r.cross(p);
        }
        Motion::General => d.push(p, r),
    }
}

/// The overlap recovery of a step, by split impulses: the end-of-step overlaps
/// g⁺ = g_p + hθu_n⁺ (at the velocities `dofs` that [`solve`] returned) are pushed apart by at
/// most `max_correction` each, through pseudo-velocities that move the bodies (by hθ times
/// them) but are never added to their velocities — so the recovery cannot inject kinetic
/// energy (unlike a velocity push-out, GAP_SGR_CLB-like, which threw grains out of a sparse
/// sample). A frictionless NLGS on the same Delassus blocks, starting from rest: points that
/// are open stay free to close by at most their gap. Returns each body's pseudo (v, ω), all
/// `None` when nothing overlaps, `max_correction` is 0 or the velocity push-out is chosen.
pub fn recover(
    dofs: &[Dof],
    points: &[ContactPoint],
    p: &NlgsOptions,
) -> Option<Vec<(Vector3<f64>, Vector3<f64>)>> {
    let h = p.dt;
    if p.max_correction <= 0.0 || p.velocity_recovery {
        return None;
    }
    let mut target = Vec::with_capacity(points.len());
    let mut any = false;
    for c in points {
        let n = c.frame.row(2).transpose();
        let un = n.dot(&(dofs[c.b].velocity_at(&c.rb) - dofs[c.a].velocity_at(&c.ra)));
        let end = c.gap + h * (1.0 - p.theta) * c.un_begin + h * p.theta * un;
        any |= end < 0.0;
        // u_c ≥ −max(g⁺, −δ)/(hθ): push an overlap out by ≤ δ, let an open point close.
        target.push(-end.max(-p.max_correction) / (h * p.theta));
    }
    if !any {
        return None;
    }
    let mut pseudo: Vec<Dof> = dofs
        .iter()
        .map(|d| Dof {
            v: Vector3::zeros(),
            w: Vector3::zeros(),
            ..*d
        })
        .collect();
    let wnn: Vec<(Vector3<f64>, f64)> = points
        .iter()
        .map(|c| {
            let n = c.frame.row(2).transpose();
            let k = dofs[c.a].compliance(&c.ra) + dofs[c.b].compliance(&c.rb);
            (n, n.dot(&(k * n)))
        })
        .collect();
    let mut r = vec![0.0; points.len()];
    for _ in 0..p.max_iterations.max(1) {
        let (mut change, mut total) = (0.0, 0.0);
        for (i, c) in points.iter().enumerate() {
            let (n, w) = wnn[i];
            if w <= 0.0 {
                continue;
            }
            let u = n.dot(&(pseudo[c.b].velocity_at(&c.rb) - pseudo[c.a].velocity_at(&c.ra)));
            let next = (r[i] + (target[i] - u) / w).max(0.0);
            let dr = next - r[i];
            if dr != 0.0 {
                let imp = n * dr;
                pseudo[c.b].push(&imp, &c.rb);
                pseudo[c.a].push(&-imp, &c.ra);
                r[i] = next;
                change += dr.abs();
            }
            total += next;
        }
        if total == 0.0 || change <= p.tolerance * total {
            break;
        }
    }
    Some(pseudo.iter().map(|d| (d.v, d.w)).collect())
}

/// Fixed-point steps of a sliding point's local problem per NLGS visit. Solving it to
/// round-off at every visit spends most of the solver's time on a q the next sweep changes
/// again; a few steps from the last impulse leave a converged answer as it was (at NLGS's
/// convergence the fixed point's step changes nothing either) and need fewer sweeps, not
/// more. Two was the fastest of one, two, three and five in `benches/dem_vs_lmgc90.rs`, and
/// gives the same packing as three in the loading-rate test of `tests/dem_compression.rs`
/// (the measurements are in CHANGELOG.md).
pub const SLIP_STEPS: usize = 2;

/// The impulse of one contact point given q, its local velocity without its own impulse
/// (the gap term added to q_n), so that u = q + W r: separation (r = 0 when q_n ≥ 0), stick
/// (r = −W⁻¹ q inside the cone) or slip (r_t = −μ r_n û_t, by at most `steps` steps of a
/// fixed point from `start`, with the tangential block split at its mean diagonal).
fn local_solve(
    w: &Matrix3<f64>,
    w_inv: Option<&Matrix3<f64>>,
    q: &Vector3<f64>,
    mu: f64,
    start: &Vector3<f64>,
    steps: usize,
) -> Vector3<f64> {
    if q.z >= 0.0 {
        return Vector3::zeros();
    }
    if mu <= 0.0 {
        return Vector3::new(0.0, 0.0, -q.z / w[(2, 2)]);
    }
    if let Some(inv) = w_inv {
        let r = -(inv * q);
        if r.z > 0.0 && r.x * r.x + r.y * r.y <= (mu * r.z) * (mu * r.z) {
            return r;
        }
    }
    let wt = 0.5 * (w[(0, 0)] + w[(1, 1)]);
    let mut r = *start;
    r.z = r.z.max(0.0);
    for _ in 0..steps {
        let rn = (-(q.z + w[(2, 0)] * r.x + w[(2, 1)] * r.y) / w[(2, 2)]).max(0.0);
        let ut_x = q.x + w[(0, 2)] * rn + (w[(0, 0)] - wt) * r.x + w[(0, 1)] * r.y;
        let ut_y = q.y + w[(1, 2)] * rn + w[(1, 0)] * r.x + (w[(1, 1)] - wt) * r.y;
        let (mut tx, mut ty) = (-ut_x / wt, -ut_y / wt);
        // Not hypot: glibc's is a fifth of the solver's time, and no overflow is possible here.
        let len = (tx * tx + ty * ty).sqrt();
        if len > mu * rn {
            let f = mu * rn / len;
            tx *= f;
            ty *= f;
        }
        let next = Vector3::new(tx, ty, rn);
        // |Δr| ≤ 1e-14 |r|, squared: no square roots on the loop's critical path.
        let done = (next - r).norm_squared() <= 1e-28 * next.norm_squared();
        r = next;
        if done {
            break;
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ball(m: f64, v: Vector3<f64>) -> Dof {
        Dof {
            inv_mass: Matrix3::identity() / m,
            inv_inertia: Matrix3::zeros(),
            v,
            w: Vector3::zeros(),
        }
    }

    fn fixed() -> Dof {
        Dof {
            inv_mass: Matrix3::zeros(),
            inv_inertia: Matrix3::zeros(),
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        }
    }

    fn point(a: usize, b: usize, gap: f64, un: f64, mu: f64) -> ContactPoint {
        ContactPoint {
            a,
            b,
            ra: Vector3::zeros(),
            rb: Vector3::zeros(),
            frame: local_frame(Vector3::z()),
            gap,
            un_begin: un,
            friction: mu,
            group: 0,
            r: Vector3::zeros(),
        }
    }

    #[test]
    fn open_points_skipped_by_their_bound_change_no_bit() {
        // A random scene: 40 grains (anisotropic inverse inertia) and a wall on rails, 400
        // points from touching to 2 mm open, some warm-started, under approach velocities.
        // Skipping open points by their drift bound gives the same velocities, impulses and
        // report bit for bit as evaluating every one, while skipping most visits.
        use rand::Rng;
        let mut rng = crate::random::stream(5, 2);
        let mut dofs: Vec<Dof> = (0..40)
            .map(|_| {
                let mut x = || {
                    Vector3::new(
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                    )
                };
                let (a, b, v, w) = (x(), x(), x() * 0.1, x() * 5.0);
                let inv_inertia =
                    Matrix3::identity() * 2e4 + a * a.transpose() * 1e4 + b * b.transpose() * 5e3;
                Dof {
                    inv_mass: Matrix3::identity() * 150.0,
                    inv_inertia,
                    v,
                    w,
                }
            })
            .collect();
        let n = Vector3::new(0.0, 0.3, 1.0).normalize();
        dofs.push(Dof {
            inv_mass: n * n.transpose() / 2.0,
            inv_inertia: Matrix3::zeros(),
            v: n * -0.05,
            w: Vector3::zeros(),
        });
        let mut points: Vec<ContactPoint> = (0..400)
            .map(|k| {
                let pair = k / 4;
                let a = pair % 41;
                let b = (a + 1 + pair % 7) % 41;
                let mut x = || {
                    Vector3::new(
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                    )
                };
                let (ra, rb, nrm) = (x() * 3e-3, x() * 3e-3, x());
                let mut c = point(a, b, 0.0, 0.0, 0.3);
                c.ra = ra;
                c.rb = rb;
                c.frame = local_frame(nrm.normalize());
                // Half nearly touching (the bound fails often), half wide open.
                c.gap = if k % 2 == 0 {
                    rng.gen_range(-1e-5..1e-4)
                } else {
                    rng.gen_range(1e-4..2e-3)
                };
                c.un_begin = rng.gen_range(-0.3..0.1);
                c.group = pair;
                if rng.gen_range(0.0..1.0) < 0.2 {
                    c.r = Vector3::new(0.0, 0.0, rng.gen_range(0.0..1e-4));
                }
                c
            })
            .collect();
        let p = NlgsOptions {
            tolerance: 1e-12,
            ..Default::default()
        };
        let (mut d1, mut p1) = (dofs.clone(), points.clone());
        let (plain, none) = sweeps(&mut d1, &mut p1, &p, false);
        let (bounded, skipped) = sweeps(&mut dofs, &mut points, &p, true);
        assert_eq!(none, 0);
        assert_eq!(plain, bounded);
        let bits = |v: &Vector3<f64>| v.map(f64::to_bits);
        for (x, y) in d1.iter().zip(&dofs) {
            assert_eq!((bits(&x.v), bits(&x.w)), (bits(&y.v), bits(&y.w)));
        }
        for (x, y) in p1.iter().zip(&points) {
            assert_eq!(bits(&x.r), bits(&y.r));
        }
        let visits = bounded.iterations * points.len();
        assert!(bounded.iterations > 10, "{bounded:?}");
        assert!(skipped * 4 > visits, "{skipped} of {visits} visits skipped");
    }

    #[test]
    fn the_local_law_separates_sticks_and_slips() {
        let w = Matrix3::identity() * 2.0;
        // Separating.
        assert_eq!(
            local_solve(
                &w,
                w.try_inverse().as_ref(),
                &Vector3::new(1.0, 0.0, 0.5),
                0.5,
                &Vector3::zeros(),
                50
            ),
            Vector3::zeros()
        );
        // Sticking: r = −q / 2 inside the cone.
        let r = local_solve(
            &w,
            w.try_inverse().as_ref(),
            &Vector3::new(0.1, 0.0, -1.0),
            0.5,
            &Vector3::zeros(),
            50,
        );
        assert!((r - Vector3::new(-0.05, 0.0, 0.5)).norm() < 1e-14);
        // Slipping: r_n = 0.5, |r_t| = μ r_n against the slip.
        let r = local_solve(
            &w,
            w.try_inverse().as_ref(),
            &Vector3::new(3.0, 4.0, -1.0),
            0.2,
            &Vector3::zeros(),
            50,
        );
        assert!((r.z - 0.5).abs() < 1e-12);
        assert!((r.x.hypot(r.y) - 0.1).abs() < 1e-12);
        assert!((r.x / r.y - 0.75).abs() < 1e-9 && r.x < 0.0);
    }

    #[test]
    fn the_overlap_recovery_moves_by_at_most_delta_and_never_changes_velocities() {
        let p = NlgsOptions {
            max_correction: 1e-4,
            ..Default::default()
        };
        let at_rest = vec![fixed(), ball(3.0, Vector3::zeros())];
        // 1 mm deep: pushed out by δ = 0.1 mm over the step (hθ · v_c = δ).
        let deep = recover(&at_rest, &[point(0, 1, -1e-3, 0.0, 0.3)], &p).unwrap();
        let moved = p.dt * p.theta * deep[1].0.z;
        assert!((moved - 1e-4).abs() < 1e-12, "{moved}");
        assert_eq!(deep[0].0, Vector3::zeros());
        // 0.03 mm: out by exactly that.
        let shallow = recover(&at_rest, &[point(0, 1, -3e-5, 0.0, 0.3)], &p).unwrap();
        assert!((p.dt * p.theta * shallow[1].0.z - 3e-5).abs() < 1e-12);
        // Open, or recovery off: nothing to do.
        assert!(recover(&at_rest, &[point(0, 1, 1e-5, 0.0, 0.3)], &p).is_none());
        let off = NlgsOptions::default();
        assert!(recover(&at_rest, &[point(0, 1, -1e-3, 0.0, 0.3)], &off).is_none());
    }

    #[test]
    fn an_impact_stops_the_normal_velocity_and_keeps_the_gap() {
        // A ball falling at 2 m/s onto a fixed wall, 1 mm away, h = 1 ms, θ = 1/2: the end gap
        // is exactly zero: g + h(u⁻ + u⁺)/2 = 0 gives u⁺ = −2g/h − u⁻ = 0.
        let mut dofs = vec![fixed(), ball(3.0, Vector3::new(0.0, 0.0, -2.0))];
        let mut pts = vec![point(0, 1, 1e-3, -2.0, 0.0)];
        let p = NlgsOptions::default();
        let rep = solve(&mut dofs, &mut pts, &p);
        assert!(rep.converged);
        assert!(dofs[1].v.norm() < 1e-12, "{:?}", dofs[1].v);
        assert!((pts[0].r.z - 6.0).abs() < 1e-12);
        // Far away (gap 1 m): nothing.
        let mut dofs = vec![fixed(), ball(3.0, Vector3::new(0.0, 0.0, -2.0))];
        let mut pts = vec![point(0, 1, 1.0, -2.0, 0.0)];
        solve(&mut dofs, &mut pts, &p);
        assert_eq!(pts[0].r, Vector3::zeros());
    }
}

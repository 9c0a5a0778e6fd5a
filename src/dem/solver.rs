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
//! stays below its margin to closing: what evaluating it would decide, bit for bit.
//!
//! A sweep runs either in the points' order ([`solve`]) or by blocks of slabs side by side on
//! rayon's threads ([`solve_in_slabs`]: a red–black Gauss–Seidel over pairs of neighbouring
//! slabs of the scene, as wide as a contact can reach, so that the blocks run at once touch
//! no common body that moves; the points of a wall on rails, which touches a whole layer,
//! last and in order). Both orders are fixed by the input alone: the results do not depend
//! on the thread count.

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
/// satisfy the contact laws to the tolerance. The sweeps visit the points in their order.
pub fn solve(dofs: &mut [Dof], points: &mut [ContactPoint], p: &NlgsOptions) -> NlgsResult {
    sweeps(dofs, points, p, None, true).0
}

/// [`solve`] with each sweep run side by side on rayon's threads, by blocks of slabs: first
/// the points within the slab pairs {0, 1}, {2, 3}, … (no two of these blocks share a body
/// that moves, so they run at once), then those across {1, 2}, {3, 4}, … (and {K − 1, 0} in a
/// periodic cell), then, one by one, the points of bodies outside every slab (a wall on
/// rails that touches a whole layer) and of bodies two or more slabs apart. The order is
/// fixed by the slabs alone, so the impulses and velocities are the same, bit for bit, on any
/// number of threads; it is not [`solve`]'s order (a red–black Gauss–Seidel over the blocks),
/// so the answer is another one within the tolerance.
pub fn solve_in_slabs(
    dofs: &mut [Dof],
    points: &mut [ContactPoint],
    p: &NlgsOptions,
    slabs: &Slabs,
) -> NlgsResult {
    sweeps(dofs, points, p, Some(slabs), true).0
}

/// Where the bodies lie for [`solve_in_slabs`]: each body's slab among `count` slabs of one
/// width along one axis, a width no contact spans (so a contact joins bodies in the same or
/// neighbouring slabs), `count` a multiple of 4 so that each phase holds an even number of
/// blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct Slabs {
    slab: Vec<Option<usize>>,
    count: usize,
    periodic: bool,
}

impl Slabs {
    /// Slabs at least `reach` wide (the largest distance between the reference points of two
    /// bodies in contact: 2 r_max + the alert distance) for bodies at coordinates `x` along
    /// the axis (`None` or non-finite: a body whose points are swept last, one by one), over
    /// `period` in a periodic cell or over the span of the coordinates. `None` when fewer than
    /// four slabs fit: nothing to run side by side.
    pub fn along(x: &[Option<f64>], reach: f64, period: Option<f64>) -> Option<Slabs> {
        if !(reach.is_finite() && reach > 0.0) {
            return None;
        }
        let finite = || x.iter().flatten().copied().filter(|v| v.is_finite());
        let (lo, span) = match period {
            Some(l) if l.is_finite() && l > 0.0 => (0.0, l),
            Some(_) => return None,
            None => {
                let lo = finite().fold(f64::INFINITY, f64::min);
                let hi = finite().fold(f64::NEG_INFINITY, f64::max);
                (lo, hi - lo)
            }
        };
        if !(span.is_finite() && span > 0.0) {
            return None;
        }
        let fit = (span / reach).floor().min(1e6) as usize;
        let count = fit - fit % 4;
        if count < 4 {
            return None;
        }
        let width = span / count as f64;
        let slab = x
            .iter()
            .map(|v| {
                let v = (*v)?;
                if !v.is_finite() {
                    return None;
                }
                let along = match period {
                    Some(l) => v.rem_euclid(l),
                    None => v - lo,
                };
                Some(((along / width).floor().max(0.0) as usize).min(count - 1))
            })
            .collect();
        Some(Slabs {
            slab,
            count,
            periodic: period.is_some(),
        })
    }

    /// The number of slabs.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The block a point between bodies `a` and `b` is swept in (block k holds slabs k and
    /// k + 1; even blocks in the first phase, odd in the second), `None` for the last,
    /// sequential one. A body held still (`held`) belongs to no slab: any block may read it.
    fn block_of(&self, a: usize, b: usize, held: impl Fn(usize) -> bool) -> Option<usize> {
        let side = |i: usize| -> Option<Option<usize>> {
            if held(i) {
                return Some(None);
            }
            match self.slab.get(i).copied().flatten() {
                Some(s) if s < self.count => Some(Some(s)),
                _ => None,
            }
        };
        let home = |s: usize| s - s % 2;
        let next = |s: usize| {
            if self.periodic {
                (s + 1) % self.count
            } else {
                s + 1
            }
        };
        match (side(a)?, side(b)?) {
            (None, None) => None,
            (Some(s), None) | (None, Some(s)) => Some(home(s)),
            (Some(s), Some(t)) if s == t => Some(home(s)),
            (Some(s), Some(t)) if next(s) == t => Some(s),
            (Some(s), Some(t)) if next(t) == s => Some(t),
            _ => None,
        }
    }
}

/// What the sweeps read of a body and never change.
struct Inertia {
    inv_mass: Matrix3<f64>,
    inv_inertia: Matrix3<f64>,
    motion: Motion,
    /// Bounds per unit impulse on |Δv| and per unit moment on |Δω| (see [`State::drift`]).
    rate: [f64; 2],
}

impl Inertia {
    fn of(d: &Dof) -> Self {
        let motion = Motion::of(d);
        let rate = match motion {
            Motion::Held { .. } => [0.0, 0.0],
            Motion::Isotropic(inv) => [inv.abs(), d.inv_inertia.norm()],
            Motion::General => [d.inv_mass.norm(), d.inv_inertia.norm()],
        };
        Inertia {
            inv_mass: d.inv_mass,
            inv_inertia: d.inv_inertia,
            motion,
            rate,
        }
    }
}

/// What the sweeps change of a body.
#[derive(Clone, Copy)]
struct State {
    v: Vector3<f64>,
    w: Vector3<f64>,
    /// How far the sweeps may have moved the velocity and the spin: Σ|Δv| and Σ|Δω| over the
    /// pushes so far, bounded above (‖M⁻¹‖_F |p| and ‖I⁻¹‖_F |r| |p|, the Frobenius norms
    /// bounding the spectral ones, |p| = |Δr| ≤ |Δr|₁). Both only grow.
    drift: [f64; 2],
}

impl State {
    /// [`Dof::velocity_at`], zero for a body held at rest.
    #[inline]
    fn velocity(&self, f: &Inertia, r: &Vector3<f64>) -> Vector3<f64> {
        match f.motion {
            Motion::Held { at_rest: true } => Vector3::zeros(),
            _ => self.v + self.w.cross(r),
        }
    }

    /// [`Dof::push`] by what the body's inverse mass reduces to, and its drift: a push of
    /// size `size` (|Δr|₁) at lever arm `lever` (|r|).
    #[inline]
    fn push(&mut self, f: &Inertia, p: &Vector3<f64>, r: &Vector3<f64>, lever: f64, size: f64) {
        match f.motion {
            Motion::Held { .. } => {}
            Motion::Isotropic(inv) => {
                self.v += p * inv;
                self.w += f.inv_inertia * r.cross(p);
            }
            Motion::General => {
                self.v += f.inv_mass * p;
                self.w += f.inv_inertia * r.cross(p);
            }
        }
        self.drift[0] += f.rate[0] * size;
        self.drift[1] += f.rate[1] * lever * size;
    }
}

/// One point as a block sweeps it: the point, where its bodies are among the block's, and
/// what does not change over the sweeps.
struct Item {
    c: ContactPoint,
    /// The point's index in the caller's slice.
    index: usize,
    /// Its bodies among the block's and its contact among the block's.
    la: usize,
    lb: usize,
    group: usize,
    /// The Delassus block W and W⁻¹ for the stick trial.
    w: Matrix3<f64>,
    w_inv: Option<Matrix3<f64>>,
    /// The gap term added to q_n.
    offset: f64,
    /// |r_a|, |r_b|.
    levers: [f64; 2],
    open: Open,
}

/// Points swept in order on a copy of their bodies' states.
struct Block {
    items: Vec<Item>,
    /// The block's bodies (indices into the solve's) and their states during a sweep.
    bodies: Vec<usize>,
    local: Vec<State>,
    /// Per contact: the change of its resultant impulse over a sweep, and the resultant.
    delta: Vec<Vector3<f64>>,
    resultant: Vec<Vector3<f64>>,
    skipped: usize,
}

impl Block {
    /// A block of `items` (their `la`, `lb` and `group` still the solve's indices, made the
    /// block's here).
    fn new(mut items: Vec<Item>, bodies_in_solve: usize, groups_in_solve: usize) -> Block {
        let mut body_at = vec![usize::MAX; bodies_in_solve];
        let mut group_at = vec![usize::MAX; groups_in_solve];
        let mut bodies = Vec::new();
        let mut groups = 0;
        for it in &mut items {
            for l in [&mut it.la, &mut it.lb] {
                if body_at[*l] == usize::MAX {
                    body_at[*l] = bodies.len();
                    bodies.push(*l);
                }
                *l = body_at[*l];
            }
            if group_at[it.group] == usize::MAX {
                group_at[it.group] = groups;
                groups += 1;
            }
            it.group = group_at[it.group];
        }
        let rest = State {
            v: Vector3::zeros(),
            w: Vector3::zeros(),
            drift: [0.0; 2],
        };
        Block {
            items,
            local: vec![rest; bodies.len()],
            bodies,
            delta: vec![Vector3::zeros(); groups],
            resultant: vec![Vector3::zeros(); groups],
            skipped: 0,
        }
    }

    fn gather(&mut self, state: &[State]) {
        for (l, &g) in self.local.iter_mut().zip(&self.bodies) {
            *l = state[g];
        }
    }

    /// The block's states back, but for bodies held still (the same in every block).
    fn scatter(&self, state: &mut [State], inertia: &[Inertia]) {
        for (l, &g) in self.local.iter().zip(&self.bodies) {
            if !matches!(inertia[g].motion, Motion::Held { .. }) {
                state[g] = *l;
            }
        }
    }

    /// One Gauss–Seidel sweep over the block's points: Σ‖ΔR‖ and Σ‖R‖ over its contacts.
    fn sweep(&mut self, inertia: &[Inertia], bounded: bool) -> (f64, f64) {
        self.delta.iter_mut().for_each(|d| *d = Vector3::zeros());
        self.resultant
            .iter_mut()
            .for_each(|d| *d = Vector3::zeros());
        let local = &mut self.local;
        for it in self.items.iter_mut() {
            let c = &mut it.c;
            let (fa, fb) = (&inertia[c.a], &inertia[c.b]);
            let lv = it.levers;
            let closed = c.r != Vector3::zeros();
            let travel = if closed {
                0.0
            } else {
                let (a, b) = (local[it.la].drift, local[it.lb].drift);
                a[0] + a[1] * lv[0] + b[0] + b[1] * lv[1]
            };
            if bounded && !closed && it.open.holds(travel) {
                self.skipped += 1;
                continue;
            }
            let (sa, sb) = (local[it.la], local[it.lb]);
            let rel = sb.velocity(fb, &c.rb) - sa.velocity(fa, &c.ra);
            if !closed {
                // An open point with no impulse stays so while its normal velocity and gap
                // term are not negative: its normal row alone decides (the row of the frame
                // product below, summed in the same order).
                let frame = &c.frame;
                let un = frame[(2, 0)] * rel.x + frame[(2, 1)] * rel.y + frame[(2, 2)] * rel.z;
                if un + it.offset >= 0.0 {
                    let size = l1(&sb.v) + l1(&sb.w) * lv[1] + l1(&sa.v) + l1(&sa.w) * lv[0];
                    it.open = Open {
                        slack: un + it.offset,
                        seen: travel,
                        margin: 1e-9 * (size + it.offset.abs()),
                    };
                    continue;
                }
            }
            let u = c.frame * rel;
            let mut q = u - it.w * c.r;
            q.z += it.offset;
            let r = local_solve(&it.w, it.w_inv.as_ref(), &q, c.friction, &c.r, SLIP_STEPS);
            let dr = r - c.r;
            if dr != Vector3::zeros() {
                let imp = c.frame.transpose() * dr;
                let size = l1(&dr);
                local[it.lb].push(fb, &imp, &c.rb, lv[1], size);
                local[it.la].push(fa, &-imp, &c.ra, lv[0], size);
                c.r = r;
                self.delta[it.group] += imp;
            }
            self.resultant[it.group] += c.frame.transpose() * r;
        }
        let change: f64 = self.delta.iter().map(|d| d.norm()).sum();
        let total: f64 = self.resultant.iter().map(|d| d.norm()).sum();
        (change, total)
    }
}

/// [`solve`] (`slabs` None) or [`solve_in_slabs`], skipping open points by their [`Open`]
/// bound or not (the same answer, bit for bit), and how many visits the bound skipped.
fn sweeps(
    dofs: &mut [Dof],
    points: &mut [ContactPoint],
    p: &NlgsOptions,
    slabs: Option<&Slabs>,
    bounded: bool,
) -> (NlgsResult, usize) {
    let h = p.dt;
    let mut items = Vec::with_capacity(points.len());
    for (index, c) in points.iter_mut().enumerate() {
        let k = dofs[c.a].compliance(&c.ra) + dofs[c.b].compliance(&c.rb);
        let w = c.frame * k * c.frame.transpose();
        // An open contact may close by at most its predicted gap over h (LMGC90's IQS_CLB:
        // the end gap g_p + hθu⁺ ≥ (1 − θ) g_p, so an approach slows and lands without the
        // θ-scheme's overshoot); an overlap is only kept from growing (u⁺ ≥ 0): its recovery
        // is a separate, position-only step ([`recover`]) that adds no kinetic energy.
        let predicted = c.gap + h * (1.0 - p.theta) * c.un_begin;
        let offset = if p.velocity_recovery {
            predicted.max(-p.max_correction) / (h * p.theta)
        } else {
            predicted.max(0.0) / h
        };
        if !(c.r.iter().all(|x| x.is_finite()) && c.r.z >= 0.0) {
            c.r = Vector3::zeros();
        }
        // Warm start: the previous step's impulses applied once.
        let imp = c.frame.transpose() * c.r;
        dofs[c.b].push(&imp, &c.rb);
        dofs[c.a].push(&-imp, &c.ra);
        items.push(Item {
            c: *c,
            index,
            la: c.a,
            lb: c.b,
            group: c.group,
            w,
            w_inv: w.try_inverse(),
            offset,
            levers: [c.ra.norm(), c.rb.norm()],
            open: Open::NONE,
        });
    }
    let mut report = NlgsResult::default();
    if points.is_empty() {
        report.converged = true;
        return (report, 0);
    }
    let groups = points.iter().map(|c| c.group + 1).max().unwrap_or(0);
    let inertia: Vec<Inertia> = dofs.iter().map(Inertia::of).collect();
    let mut state: Vec<State> = dofs
        .iter()
        .map(|d| State {
            v: d.v,
            w: d.w,
            drift: [0.0; 2],
        })
        .collect();
    let (mut blocks, phases) = schedule(items, &inertia, slabs, groups);
    // One block: its states are the solve's for the whole solve.
    let single = blocks.len() == 1;
    if single {
        blocks[0].gather(&state);
    }
    for it in 1..=p.max_iterations.max(1) {
        let (mut change, mut total) = (0.0, 0.0);
        for phase in &phases {
            let run = &mut blocks[phase.clone()];
            let sums: Vec<(f64, f64)> = if single {
                vec![run[0].sweep(&inertia, bounded)]
            } else if let [one] = run {
                one.gather(&state);
                let sums = one.sweep(&inertia, bounded);
                one.scatter(&mut state, &inertia);
                vec![sums]
            } else {
                use rayon::prelude::*;
                let st = &state;
                let fx = &inertia;
                let sums = run
                    .par_iter_mut()
                    .with_max_len(1)
                    .map(|b| {
                        b.gather(st);
                        b.sweep(fx, bounded)
                    })
                    .collect();
                for b in run.iter() {
                    b.scatter(&mut state, &inertia);
                }
                sums
            };
            for (c, t) in sums {
                change += c;
                total += t;
            }
        }
        report.iterations = it;
        report.residual = if total > 0.0 { change / total } else { 0.0 };
        if report.residual <= p.tolerance {
            report.converged = true;
            break;
        }
    }
    if single {
        blocks[0].scatter(&mut state, &inertia);
    }
    let mut skipped = 0;
    for b in &blocks {
        skipped += b.skipped;
        for it in &b.items {
            points[it.index].r = it.c.r;
        }
    }
    for (d, s) in dofs.iter_mut().zip(&state) {
        d.v = s.v;
        d.w = s.w;
    }
    (report, skipped)
}

/// The blocks a solve sweeps and its phases (ranges of blocks run side by side, in order):
/// with slabs, the even blocks, the odd ones, then the rest in order; without, one block.
fn schedule(
    items: Vec<Item>,
    inertia: &[Inertia],
    slabs: Option<&Slabs>,
    groups: usize,
) -> (Vec<Block>, Vec<std::ops::Range<usize>>) {
    let bodies = inertia.len();
    let mut blocks = Vec::new();
    let mut phases = Vec::new();
    match slabs {
        None => {
            blocks.push(Block::new(items, bodies, groups));
            phases.push(0..1);
        }
        Some(s) => {
            let held = |i: usize| matches!(inertia[i].motion, Motion::Held { .. });
            let mut by_block: Vec<Vec<Item>> = (0..=s.count).map(|_| Vec::new()).collect();
            for it in items {
                let k = s.block_of(it.c.a, it.c.b, held).unwrap_or(s.count);
                by_block[k].push(it);
            }
            let rest = by_block.pop().unwrap_or_default();
            // A phase of one block runs in sequence: its points go to the last block.
            let mut last = Vec::new();
            for parity in [0, 1] {
                let ks: Vec<usize> = (parity..s.count)
                    .step_by(2)
                    .filter(|&k| !by_block[k].is_empty())
                    .collect();
                if ks.len() == 1 {
                    last.append(&mut by_block[ks[0]]);
                } else if ks.len() > 1 {
                    let start = blocks.len();
                    for k in ks {
                        let b = std::mem::take(&mut by_block[k]);
                        blocks.push(Block::new(b, bodies, groups));
                    }
                    phases.push(start..blocks.len());
                }
            }
            last.extend(rest);
            if !last.is_empty() {
                blocks.push(Block::new(last, bodies, groups));
                phases.push(blocks.len() - 1..blocks.len());
            }
        }
    }
    (blocks, phases)
}

/// |x| + |y| + |z|, a bound on the Euclidean norm without a square root.
#[inline]
fn l1(v: &Vector3<f64>) -> f64 {
    v.x.abs() + v.y.abs() + v.z.abs()
}

/// An open point's last evaluation: its normal velocity plus gap term then (`slack`, ≥ 0),
/// the bodies' drift then (`seen`: Σ of [`State::drift`] weighted by the lever arms), and a
/// margin far above the rounding of both. While the drift since is below slack − margin the
/// point's normal row is still ≥ 0 and the point stays open: the sweep skips it without
/// reading the bodies, exactly as evaluating it would.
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

/// Inertia-point steps of a sliding point's local problem per NLGS visit. Solving it to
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
        let (plain, none) = sweeps(&mut d1, &mut p1, &p, None, false);
        let (bounded, skipped) = sweeps(&mut dofs, &mut points, &p, None, true);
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

    /// A periodic strip 10 long in x: 240 grains, a fixed floor and a wall on rails, points
    /// between grains less than 1 apart in x (pairs a step apart, some across the period),
    /// grains to the floor and the wall; the grains' x for slabs.
    fn strip(mu: f64) -> (Vec<Dof>, Vec<ContactPoint>, Vec<Option<f64>>) {
        use rand::Rng;
        let mut rng = crate::random::stream(9, 4);
        let n = 240;
        let mut xs: Vec<f64> = (0..n).map(|_| rng.gen_range(0.0..10.0)).collect();
        xs.sort_by(f64::total_cmp);
        let rand3 = |rng: &mut rand_chacha::ChaCha8Rng, s: f64| {
            Vector3::new(
                rng.gen_range(-s..s),
                rng.gen_range(-s..s),
                rng.gen_range(-s..s),
            )
        };
        let mut dofs: Vec<Dof> = (0..n)
            .map(|_| {
                let a = rand3(&mut rng, 1.0);
                Dof {
                    inv_mass: Matrix3::identity() * 150.0,
                    inv_inertia: Matrix3::identity() * 2e4 + a * a.transpose() * 1e4,
                    v: rand3(&mut rng, 0.1),
                    w: rand3(&mut rng, 5.0),
                }
            })
            .collect();
        dofs.push(fixed());
        let up = Vector3::z();
        dofs.push(Dof {
            inv_mass: up * up.transpose() / 2.0,
            inv_inertia: Matrix3::zeros(),
            v: up * -0.05,
            w: Vector3::zeros(),
        });
        let mut points = Vec::new();
        let mut add = |a: usize, b: usize, rng: &mut rand_chacha::ChaCha8Rng, group: usize| {
            let mut c = point(a, b, 0.0, 0.0, mu);
            c.ra = rand3(rng, 3e-3);
            c.rb = rand3(rng, 3e-3);
            c.frame = local_frame(rand3(rng, 1.0).normalize());
            c.gap = rng.gen_range(-1e-5..2e-4);
            c.un_begin = rng.gen_range(-0.3..0.1);
            c.group = group;
            if rng.gen_range(0.0..1.0) < 0.3 {
                c.r = Vector3::new(0.0, 0.0, rng.gen_range(0.0..1e-4));
            }
            points.push(c);
        };
        let mut group = 0;
        for i in 0..n {
            for step in [1, 3, 7] {
                let j = (i + step) % n;
                let dx = (xs[j] - xs[i]).rem_euclid(10.0);
                if dx < 1.0 {
                    for _ in 0..2 {
                        add(i, j, &mut rng, group);
                    }
                    group += 1;
                }
            }
            if i % 9 == 0 {
                add(n, i, &mut rng, group);
                group += 1;
            }
            if i % 11 == 0 {
                add(i, n + 1, &mut rng, group);
                group += 1;
            }
        }
        let x = xs.iter().map(|&x| Some(x)).chain([None, None]).collect();
        (dofs, points, x)
    }

    #[test]
    fn slabs_count_in_fours_and_wrap() {
        let x: Vec<Option<f64>> = vec![Some(0.5), Some(9.9), Some(-0.1), Some(4.0), None];
        let s = Slabs::along(&x, 1.0, Some(10.0)).unwrap();
        assert_eq!(s.count(), 8);
        // Width 1.25: −0.1 wraps to 9.9, the last slab.
        assert_eq!(s.slab, vec![Some(0), Some(7), Some(7), Some(3), None]);
        // Three slabs fit: none.
        assert!(Slabs::along(&x, 2.6, Some(10.0)).is_none());
        // Spanning the coordinates: 10 wide, 4 slabs of 2.5.
        let s = Slabs::along(&x, 2.4, None).unwrap();
        assert_eq!(s.count(), 4);
        assert_eq!(s.slab, vec![Some(0), Some(3), Some(0), Some(1), None]);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(Slabs::along(&x, bad, Some(10.0)).is_none());
        }
        assert!(Slabs::along(&x, 1.0, Some(f64::NAN)).is_none());
        assert!(Slabs::along(&[None, Some(1.0)], 0.1, None).is_none());
    }

    #[test]
    fn blocks_run_side_by_side_share_no_moving_body() {
        // The strip's schedule: two phases of several blocks each and the last; within a
        // phase no grain or the wall on rails is in two blocks; every point is swept once.
        let (dofs, points, x) = strip(0.3);
        let slabs = Slabs::along(&x, 1.0, Some(10.0)).unwrap();
        let inertia: Vec<Inertia> = dofs.iter().map(Inertia::of).collect();
        let items = points
            .iter()
            .enumerate()
            .map(|(index, c)| Item {
                c: *c,
                index,
                la: c.a,
                lb: c.b,
                group: c.group,
                w: Matrix3::identity(),
                w_inv: None,
                offset: 0.0,
                levers: [0.0; 2],
                open: Open::NONE,
            })
            .collect();
        let groups = points.iter().map(|c| c.group + 1).max().unwrap();
        let (blocks, phases) = schedule(items, &inertia, Some(&slabs), groups);
        assert_eq!(phases.len(), 3, "{phases:?}");
        assert!(phases[0].len() >= 2 && phases[1].len() >= 2);
        let mut swept = vec![0; points.len()];
        for phase in &phases {
            let mut owner = vec![usize::MAX; dofs.len()];
            for k in phase.clone() {
                for it in &blocks[k].items {
                    swept[it.index] += 1;
                    for body in [it.c.a, it.c.b] {
                        if matches!(inertia[body].motion, Motion::Held { .. }) {
                            continue;
                        }
                        assert!(owner[body] == usize::MAX || owner[body] == k, "{body}");
                        owner[body] = k;
                    }
                }
            }
        }
        assert!(swept.iter().all(|&n| n == 1));
        // The wall on rails' points are all in the last block.
        let last = &blocks[phases[2].start];
        let lid = dofs.len() - 1;
        let on_lid = points.iter().filter(|c| c.b == lid).count();
        assert!(on_lid > 10);
        assert_eq!(last.items.iter().filter(|it| it.c.b == lid).count(), on_lid);
    }

    #[test]
    fn slabs_give_the_same_bits_on_any_thread_count_and_the_sequential_answer() {
        let p = NlgsOptions {
            tolerance: 1e-9,
            max_iterations: 50000,
            ..Default::default()
        };
        let bits = |v: &Vector3<f64>| v.map(f64::to_bits);
        for mu in [0.0, 0.3] {
            let (dofs, points, x) = strip(mu);
            let slabs = Slabs::along(&x, 1.0, Some(10.0)).unwrap();
            let run = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let (mut d, mut c) = (dofs.clone(), points.clone());
                let rep = pool.install(|| solve_in_slabs(&mut d, &mut c, &p, &slabs));
                (d, c, rep)
            };
            let (d1, c1, r1) = run(1);
            assert!(r1.converged, "{r1:?}");
            for t in [2, 3] {
                let (d, c, r) = run(t);
                assert_eq!(r, r1);
                for (x, y) in d.iter().zip(&d1) {
                    assert_eq!((bits(&x.v), bits(&x.w)), (bits(&y.v), bits(&y.w)));
                }
                for (x, y) in c.iter().zip(&c1) {
                    assert_eq!(bits(&x.r), bits(&y.r));
                }
            }
            // The sequential order reaches the same velocities without friction (the
            // frictionless problem's velocities are unique), and with it within the
            // tolerance's reach; the order differs, so the bits do.
            let (mut d0, mut c0) = (dofs.clone(), points.clone());
            let r0 = solve(&mut d0, &mut c0, &p);
            assert!(r0.converged);
            let scale = d0.iter().map(|d| d.v.norm()).fold(0.0, f64::max);
            let off = d0
                .iter()
                .zip(&d1)
                .map(|(a, b)| (a.v - b.v).norm())
                .fold(0.0, f64::max);
            assert!(off > 0.0 && off < 1e-5 * scale, "μ {mu}: {off} of {scale}");
        }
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

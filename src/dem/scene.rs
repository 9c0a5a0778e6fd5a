//! A DEM scene: rigid convex grains, planar walls (fixed, or on rails along their normal under
//! an imposed force), an optional cell periodic in x and y, and the time step that ties the
//! broad phase, the narrow phase (both parallel over pairs with rayon, collected in a fixed
//! order) and the NSCD solver ([`super::solver`], its sweeps side by side over slabs along x
//! when four or more fit across the scene) together.
//!
//! Each contact point carries its own gap; impulses are warm-started from the previous step's
//! at the nearest point of the same pair. Positions follow the θ-scheme,
//! x⁺ = x⁻ + h(θ v⁺ + (1−θ) v⁻), orientations the exponential map of the θ angular velocity.

use super::body::{axis_angle, normalized, rotate, unit, Polyhedron, Pose};
use super::broad::{candidate_pairs, PeriodicCell};
use super::contact::{
    contact_by_hinted, contact_plane_by, points_by, with_near_points, Axis, Contact, ContactClass,
    Placed, PointRule,
};
use super::solver::{
    local_frame, recover, solve, solve_in_slabs, ContactPoint, Dof, NlgsOptions, NlgsResult, Slabs,
};
use crate::error::{GkError, Result};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rayon::prelude::*;
use std::collections::HashMap;

/// A contact's bodies and periodic image (cell periods), for warm starts.
type PairKey = (Entity, Entity, [i64; 2]);

/// Loaded contacts by class ([`Scene::class_counts`]): simple, double, triple.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClassCounts {
    /// By the class of the detected points under the scene's point rule.
    pub detected: [usize; 3],
    /// By the points LMGC90's PRPRx rule would give (`lmgc90_points`).
    pub lmgc90: [usize; 3],
    /// By the number of points that carry force.
    pub loaded_points: [usize; 3],
}

/// A grain: its body and its state.
#[derive(Clone, Debug)]
pub struct Grain {
    pub body: Polyhedron,
    pub pose: Pose,
    pub velocity: Vector3<f64>,
    /// Angular velocity (world frame).
    pub spin: Vector3<f64>,
    /// Held in place (a support block): infinite mass, never moves.
    pub fixed: bool,
}

impl Grain {
    pub fn at_rest(body: Polyhedron, pose: Pose) -> Self {
        Grain {
            body,
            pose,
            velocity: Vector3::zeros(),
            spin: Vector3::zeros(),
            fixed: false,
        }
    }

    /// A support block: a grain that never moves.
    pub fn fixed(body: Polyhedron, pose: Pose) -> Self {
        Grain {
            fixed: true,
            ..Grain::at_rest(body, pose)
        }
    }

    pub fn kinetic_energy(&self) -> f64 {
        if self.fixed {
            return 0.0;
        }
        let b = &self.body;
        let w = rotate(&self.pose.orientation.conjugate(), &self.spin);
        0.5 * b.mass * self.velocity.dot(&self.velocity)
            + 0.5
                * (b.inertia[0] * w[0] * w[0]
                    + b.inertia[1] * w[1] * w[1]
                    + b.inertia[2] * w[2] * w[2])
    }
}

/// How a wall moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallMotion {
    Fixed,
    /// On rails along its normal, with a mass and a constant force along its normal (> 0
    /// pushes towards the grains).
    Pushed {
        mass: f64,
        force: f64,
    },
}

/// A plane through `origin` with unit `normal` pointing into the grains' side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    pub origin: Vector3<f64>,
    pub normal: Vector3<f64>,
    pub motion: WallMotion,
    /// Velocity along the normal.
    pub velocity: f64,
    /// Friction coefficient of grain–wall contacts.
    pub friction: f64,
}

impl Wall {
    /// The fixed plane z = 0 facing up, with the given grain–wall friction.
    pub fn floor(friction: f64) -> Self {
        Wall {
            origin: Vector3::zeros(),
            normal: Vector3::z(),
            motion: WallMotion::Fixed,
            velocity: 0.0,
            friction,
        }
    }
}

/// What a step needs besides the bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneOptions {
    pub solver: NlgsOptions,
    /// Contacts are detected up to this gap.
    pub alert: f64,
    /// Which vertices make up a contact's touching features (grain–grain and grain–wall):
    /// grainkit's tolerance or LMGC90's PRPRx Cundall rule.
    pub points: PointRule,
    /// Grain–grain friction coefficient.
    pub friction: f64,
    pub gravity: Vector3<f64>,
}

impl SceneOptions {
    /// LMGC90's reference settings, what `gk_dem_options_default` gives C callers: dt = 2e-3 s,
    /// θ = 0.5, NLGS tolerance 1.666e-5 and 400 iterations, no overlap recovery (IQS_CLB),
    /// alert 1e-3, grainkit's feature tolerance 1e-3, no friction, no gravity.
    pub fn lmgc90_reference() -> Self {
        SceneOptions {
            solver: NlgsOptions {
                dt: 2e-3,
                max_correction: 0.0,
                ..NlgsOptions::default()
            },
            alert: 1e-3,
            points: PointRule::GRAINKIT,
            friction: 0.0,
            gravity: Vector3::zeros(),
        }
    }
}

/// A contact point carries force when its normal impulse exceeds this fraction of the
/// scene's impulse scale (F0·dt in the compression test; `Scene::impulse_scale`): one
/// threshold for every statistic (compression, `gk_dem_step_result`, `command.py`).
pub const FORCE_THRESHOLD: f64 = 1e-9;

/// A detected contact: A, B, the periodic shift of B, the contact, and its points under
/// LMGC90's default rule.
type Detected = (Entity, Entity, Vector3<f64>, Contact, usize);

/// Which body: grain index or wall index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Entity {
    Grain(usize),
    Wall(usize),
}

/// A contact of the last step with its solved impulses.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRecord {
    pub a: Entity,
    pub b: Entity,
    /// Periodic shift applied to B (grain pairs across the boundary).
    pub shift: Vector3<f64>,
    pub normal: Vector3<f64>,
    /// The touching features' points (1–4, which set `class`), then every other vertex of
    /// either body within the alert distance along the normal (held by the solver too).
    pub points: Vec<Vector3<f64>>,
    pub gaps: Vec<f64>,
    /// Impulse on B at each point in the world frame (−impulse on A).
    pub impulses: Vec<Vector3<f64>>,
    /// The class of the detected contact (its detected points, under `SceneOptions::points`).
    pub class: ContactClass,
    /// The points LMGC90's PRPRx detection gives the same pair on the same axis, with the
    /// `command.py` that `grainkit export lmgc90` writes for this scene: the scene's rule when
    /// it is LMGC90's, else [`PointRule::LMGC90`] (ν = 0.1). Its class as LMGC90 counts it
    /// (grain–wall contacts: the points above).
    pub lmgc90_points: usize,
}

impl ContactRecord {
    /// How many points carry a normal impulse above `min_impulse`.
    pub fn loaded_points(&self, min_impulse: f64) -> usize {
        self.normal_impulses().filter(|&r| r > min_impulse).count()
    }

    /// The normal impulse at each point.
    pub fn normal_impulses(&self) -> impl Iterator<Item = f64> + '_ {
        self.impulses.iter().map(|p| p.dot(&self.normal))
    }
}

/// What one step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepResult {
    pub time: f64,
    pub contacts: usize,
    pub points: usize,
    pub nlgs: NlgsResult,
    /// The slabs the solver's sweeps ran over side by side (`solver::solve_in_slabs`), 0
    /// when they ran in sequence (fewer than four fit across the scene).
    pub slabs: usize,
}

/// A scene and its clock.
#[derive(Clone, Debug)]
pub struct Scene {
    pub grains: Vec<Grain>,
    pub walls: Vec<Wall>,
    pub cell: Option<PeriodicCell>,
    pub params: SceneOptions,
    pub time: f64,
    pub steps: u64,
    /// Wall-clock seconds spent in each phase of [`Scene::step`] since the scene was made
    /// (for profiles and benchmarks; never part of a result).
    pub timing: StepTiming,
    contacts: Vec<ContactRecord>,
    /// The axis that separated each candidate grain pair that was apart at the last step.
    separations: HashMap<PairKey, Axis>,
}

/// Where a scene's steps spend their time, in seconds summed over the steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepTiming {
    /// Broad and narrow phase: candidate pairs, contact geometry and points.
    pub detection: f64,
    /// Bodies' free velocities, contact points' frames and warm starts.
    pub assembly: f64,
    /// NLGS and the overlap recovery.
    pub solver: f64,
    /// Records, positions and orientations, periodic wrapping.
    pub update: f64,
}

impl StepTiming {
    pub fn total(&self) -> f64 {
        self.detection + self.assembly + self.solver + self.update
    }
}

impl Scene {
    /// A scene, its parameters checked.
    pub fn new(
        grains: Vec<Grain>,
        walls: Vec<Wall>,
        cell: Option<PeriodicCell>,
        params: SceneOptions,
    ) -> Result<Self> {
        let s = &params.solver;
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        let valid = positive(s.dt)
            && s.theta > 0.0
            && s.theta <= 1.0
            && positive(s.tolerance)
            && s.max_iterations > 0
            && non_negative(s.max_correction)
            && non_negative(params.alert)
            && params.points.is_valid()
            && non_negative(params.friction)
            && params.gravity.iter().all(|g| g.is_finite());
        if !valid {
            return Err(GkError::InvalidArgument(format!(
                "scene parameters out of range: {params:?} (dt > 0, 0 < θ ≤ 1, tolerance > 0, \
                 iterations ≥ 1, alert, feature tolerance and friction ≥ 0)"
            )));
        }
        let walls = walls
            .into_iter()
            .enumerate()
            .map(|(i, w)| check_wall(i, w))
            .collect::<Result<Vec<_>>>()?;
        for (i, g) in grains.iter().enumerate() {
            check_grain(i, g)?;
        }
        let mut scene = Scene {
            grains,
            walls,
            cell,
            params,
            time: 0.0,
            steps: 0,
            timing: StepTiming::default(),
            contacts: Vec::new(),
            separations: HashMap::new(),
        };
        for g in &mut scene.grains {
            g.pose.orientation = normalized(&g.pose.orientation);
        }
        scene.wrap();
        Ok(scene)
    }

    /// Add a grain (its state checked; cell room checked at the next step); its index.
    pub fn add_grain(&mut self, mut g: Grain) -> Result<usize> {
        check_grain(self.grains.len(), &g)?;
        g.pose.orientation = normalized(&g.pose.orientation);
        if let Some(c) = self.cell {
            g.pose.position[0] = g.pose.position[0].rem_euclid(c.lx);
            g.pose.position[1] = g.pose.position[1].rem_euclid(c.ly);
        }
        self.grains.push(g);
        // Wall indices among the solver's bodies follow the grains: old records are stale.
        self.contacts.clear();
        Ok(self.grains.len() - 1)
    }

    /// Add a wall (checked, normal normalised); its index.
    pub fn add_wall(&mut self, w: Wall) -> Result<usize> {
        let w = check_wall(self.walls.len(), w)?;
        self.walls.push(w);
        Ok(self.walls.len() - 1)
    }

    /// The contacts of the last step (detected at its beginning) with their impulses.
    pub fn contacts(&self) -> &[ContactRecord] {
        &self.contacts
    }

    /// Contact points of the last step as LMGC90 counts its interactions: between grains, the
    /// points of LMGC90's PRPRx rule (`lmgc90_points`, without the near vertices grainkit
    /// holds too); between grains and walls, every point within the alert distance (PRPLx).
    pub fn contact_points(&self) -> (usize, usize) {
        let mut n = (0, 0);
        for c in &self.contacts {
            match c.a {
                Entity::Wall(_) => n.1 += c.points.len(),
                Entity::Grain(_) => n.0 += c.lmgc90_points,
            }
        }
        n
    }

    /// The impulse scale of the force threshold: the pushing walls' forces times dt (F0·dt in
    /// the compression test), else the weight of the free grains times dt, else the largest
    /// normal impulse of the last step.
    pub fn impulse_scale(&self) -> f64 {
        let h = self.params.solver.dt;
        let pushed: f64 = self
            .walls
            .iter()
            .map(|w| match w.motion {
                WallMotion::Pushed { force, .. } => force.abs(),
                WallMotion::Fixed => 0.0,
            })
            .sum();
        if pushed > 0.0 {
            return pushed * h;
        }
        let g = self.params.gravity.norm();
        let weight: f64 = self
            .grains
            .iter()
            .filter(|gr| !gr.fixed)
            .map(|gr| gr.body.mass * g)
            .sum();
        if weight > 0.0 {
            return weight * h;
        }
        self.contacts
            .iter()
            .flat_map(|c| c.normal_impulses())
            .fold(0.0, f64::max)
    }

    /// The normal impulse above which a contact point carries force, for every statistic:
    /// [`FORCE_THRESHOLD`] × [`Scene::impulse_scale`].
    pub fn force_threshold(&self) -> f64 {
        FORCE_THRESHOLD * self.impulse_scale()
    }

    /// The loaded contacts of the last step (a point's normal impulse above
    /// [`Scene::force_threshold`]) counted by class: the one count behind `gk_dem_step_result` (all
    /// contacts, walls included) and the compression's coordination numbers (`grains_only`).
    pub fn class_counts(&self, grains_only: bool) -> ClassCounts {
        super::contact_loads::class_counts(
            &super::contact_loads::step_loads(self),
            self.force_threshold(),
            grains_only,
        )
    }

    /// Total kinetic energy of the grains.
    pub fn kinetic_energy(&self) -> f64 {
        self.grains.iter().map(Grain::kinetic_energy).sum()
    }

    /// Force on each wall from the grains over the last step (along its normal, > 0 when the
    /// grains push on it).
    pub fn wall_forces(&self) -> Vec<f64> {
        let mut f = vec![0.0; self.walls.len()];
        for c in &self.contacts {
            if let Entity::Wall(k) = c.a {
                f[k] += c.normal_impulses().sum::<f64>() / self.params.solver.dt;
            }
        }
        f
    }

    /// Periodic positions back into the cell.
    fn wrap(&mut self) {
        if let Some(c) = self.cell {
            for g in &mut self.grains {
                let p = &mut g.pose.position;
                p[0] = p[0].rem_euclid(c.lx);
                p[1] = p[1].rem_euclid(c.ly);
            }
        }
    }

    /// The contacts within the alert distance, in a fixed order (grain pairs by index, then
    /// walls by grain), and the axis that separates each candidate pair that is apart (the
    /// next step's hints).
    fn detect(&self, alert: f64) -> Result<(Vec<Detected>, HashMap<PairKey, Axis>)> {
        let mut p = self.params;
        p.alert = alert;
        let p = &p;
        let placed: Vec<Placed> = self
            .grains
            .par_iter()
            .map(|g| Placed::new(&g.body, &g.pose))
            .collect();
        let centers: Vec<Vector3<f64>> = placed.iter().map(|g| g.center).collect();
        let radii: Vec<f64> = placed.iter().map(|g| g.radius).collect();
        let pairs = candidate_pairs(&centers, &radii, self.cell, p.alert)?;
        let tested: Vec<(PairKey, std::result::Result<Detected, Option<Axis>>)> = pairs
            .par_iter()
            .filter(|pair| !(self.grains[pair.a].fixed && self.grains[pair.b].fixed))
            .map(|pair| {
                let a = &placed[pair.a];
                let shifted;
                let b = if pair.shift == Vector3::zeros() {
                    &placed[pair.b]
                } else {
                    shifted = placed[pair.b].translated(pair.shift);
                    &shifted
                };
                let key = (
                    Entity::Grain(pair.a),
                    Entity::Grain(pair.b),
                    self.shift_key(pair.shift),
                );
                let hint = self.separations.get(&key).copied();
                let c = match contact_by_hinted(a, b, p.alert, p.points, hint) {
                    Ok(c) => c,
                    Err(axis) => return (key, Err(axis)),
                };
                let lmgc90 = match p.points {
                    PointRule::Cundall { .. } => c.points.len().min(4),
                    PointRule::Tolerance(_) => points_by(a, b, c.normal, c.gap, PointRule::LMGC90),
                };
                (
                    key,
                    Ok((
                        Entity::Grain(pair.a),
                        Entity::Grain(pair.b),
                        pair.shift,
                        with_near_points(c, a, b, p.alert),
                        lmgc90,
                    )),
                )
            })
            .collect();
        let mut found = Vec::with_capacity(tested.len());
        let mut separations = HashMap::new();
        for (key, t) in tested {
            match t {
                Ok(d) => found.push(d),
                Err(Some(axis)) => {
                    separations.insert(key, axis);
                }
                Err(None) => {}
            }
        }
        let walls: Vec<Detected> = placed
            .par_iter()
            .enumerate()
            .filter(|(i, _)| !self.grains[*i].fixed)
            .flat_map_iter(|(i, g)| {
                self.walls.iter().enumerate().filter_map(move |(k, w)| {
                    if (g.center - w.origin).dot(&w.normal) - g.radius > p.alert {
                        return None;
                    }
                    contact_plane_by(w.origin, w.normal, g, p.alert, p.points).map(|c| {
                        let c = with_near_vertices(c, w, g, p.alert);
                        let n = c.points.len();
                        (Entity::Wall(k), Entity::Grain(i), Vector3::zeros(), c, n)
                    })
                })
            })
            .collect();
        found.extend(walls);
        Ok((found, separations))
    }

    /// The alert distance, widened to twice the largest distance a body's surface can travel
    /// in one step, so no contact is first seen already interpenetrating.
    pub fn effective_alert(&self) -> f64 {
        let h = self.params.solver.dt;
        let grain = self
            .grains
            .iter()
            .map(|g| g.velocity.norm() + g.spin.norm() * g.body.radius)
            .fold(0.0, f64::max);
        let wall = self
            .walls
            .iter()
            .map(|w| w.velocity.abs())
            .fold(0.0, f64::max);
        let wide = self.params.alert.max(2.0 * h * (2.0 * grain + wall));
        // No wider than the periodic images allow (the broad phase's condition).
        match self.cell {
            Some(c) => {
                let rmax = self
                    .grains
                    .iter()
                    .map(|g| g.body.radius)
                    .fold(0.0, f64::max);
                let room = 0.999 * (0.5 * c.lx.min(c.ly) - 2.0 * rmax);
                wide.min(room.max(self.params.alert))
            }
            None => wide,
        }
    }

    /// The index of an entity among the solver's bodies: grains, then walls.
    fn dof_index(&self, e: Entity) -> usize {
        match e {
            Entity::Grain(i) => i,
            Entity::Wall(k) => self.grains.len() + k,
        }
    }

    /// Position of an entity's reference point (walls: their origin), B's shifted.
    fn reference(&self, e: Entity, shift: Vector3<f64>) -> Vector3<f64> {
        match e {
            Entity::Grain(i) => self.grains[i].pose.position + shift,
            Entity::Wall(k) => self.walls[k].origin,
        }
    }

    /// The solver's slabs along x for this step's bodies (grains, then walls, which lie in
    /// none: a fixed wall is read by any slab, a wall on rails is swept last), as wide as the
    /// farthest two grains in contact can be apart: `None` when fewer than four fit across
    /// the scene.
    fn slabs(&self, alert: f64) -> Option<Slabs> {
        let rmax = self
            .grains
            .iter()
            .map(|g| g.body.radius)
            .fold(0.0, f64::max);
        let reach = 2.0 * rmax + alert;
        let x: Vec<Option<f64>> = self
            .grains
            .iter()
            .map(|g| Some(g.pose.position[0]))
            .chain(self.walls.iter().map(|_| None))
            .collect();
        Slabs::along(&x, reach, self.cell.map(|c| c.lx))
    }

    /// Advance one time step. On an error (a periodic cell too small for the grains, a
    /// non-finite solution) the scene is left as it was.
    pub fn step(&mut self) -> Result<StepResult> {
        let p = self.params;
        let h = p.solver.dt;
        let theta = p.solver.theta;
        let clock = std::time::Instant::now();
        // The step's alert distance, for the detection and the solver's slabs.
        let alert = self.effective_alert();
        let (found, separations) = self.detect(alert)?;
        let detected = clock.elapsed().as_secs_f64();
        // Bodies at the beginning of the step.
        let mut dofs: Vec<Dof> = self
            .grains
            .iter()
            .map(|g| {
                if g.fixed {
                    return Dof {
                        inv_mass: Matrix3::zeros(),
                        inv_inertia: Matrix3::zeros(),
                        v: Vector3::zeros(),
                        w: Vector3::zeros(),
                    };
                }
                let r = rotation(g.pose.orientation);
                let b = &g.body;
                let inv_i = Matrix3::from_diagonal(&Vector3::new(
                    1.0 / b.inertia[0],
                    1.0 / b.inertia[1],
                    1.0 / b.inertia[2],
                ));
                Dof {
                    inv_mass: Matrix3::identity() / b.mass,
                    inv_inertia: r * inv_i * r.transpose(),
                    v: g.velocity,
                    w: g.spin,
                }
            })
            .collect();
        dofs.extend(self.walls.iter().map(|w| {
            let n = w.normal;
            let inv_mass = match w.motion {
                WallMotion::Fixed => Matrix3::zeros(),
                WallMotion::Pushed { mass, .. } => n * n.transpose() / mass,
            };
            Dof {
                inv_mass,
                inv_inertia: Matrix3::zeros(),
                v: n * w.velocity,
                w: Vector3::zeros(),
            }
        }));
        let begin: Vec<Dof> = dofs.clone();
        // Warm starts from the last step: pair key → (point, world impulse).
        let mut previous: HashMap<PairKey, Vec<_>> = HashMap::new();
        for c in &self.contacts {
            previous.insert(
                (c.a, c.b, self.shift_key(c.shift)),
                c.points
                    .iter()
                    .copied()
                    .zip(c.impulses.iter().copied())
                    .collect(),
            );
        }
        let mut points = Vec::new();
        let mut owner = Vec::new();
        for (ci, (ea, eb, shift, c, _)) in found.iter().enumerate() {
            let (ia, ib) = (self.dof_index(*ea), self.dof_index(*eb));
            let (xa, xb) = (
                self.reference(*ea, Vector3::zeros()),
                self.reference(*eb, *shift),
            );
            let n = c.normal;
            let frame = local_frame(n);
            let friction = match ea {
                Entity::Wall(k) => self.walls[*k].friction,
                Entity::Grain(_) => p.friction,
            };
            let old = previous.get(&(*ea, *eb, self.shift_key(*shift)));
            let reach = 0.1 * self.radius_of(*eb);
            for (x, &gap) in c.points.iter().zip(&c.gaps) {
                let ra = x - xa;
                let rb = x - xb;
                let un = n.dot(&(begin[ib].velocity_at(&rb) - begin[ia].velocity_at(&ra)));
                let r = old
                    .and_then(|o| {
                        o.iter()
                            .map(|(q, imp)| ((q - x).norm(), *imp))
                            .filter(|(d, _)| *d <= reach)
                            .min_by(|a, b| a.0.total_cmp(&b.0))
                    })
                    .map(|(_, imp)| {
                        let mut r = frame * imp;
                        r.z = r.z.max(0.0);
                        r
                    })
                    .unwrap_or_else(Vector3::zeros);
                points.push(ContactPoint {
                    a: ia,
                    b: ib,
                    ra,
                    rb,
                    frame,
                    gap,
                    un_begin: un,
                    friction,
                    group: ci,
                    r,
                });
                owner.push(ci);
            }
        }
        // Free velocities: gravity on grains, gyroscopic torque, wall forces.
        let g = p.gravity;
        for (i, gr) in self.grains.iter().enumerate() {
            if gr.fixed {
                continue;
            }
            let d = &mut dofs[i];
            let r = rotation(gr.pose.orientation);
            let b = &gr.body;
            let inertia = r * Matrix3::from_diagonal(&b.inertia) * r.transpose();
            let gyro = -d.w.cross(&(inertia * d.w));
            d.v += h * g;
            d.w += h * (d.inv_inertia * gyro);
        }
        for (k, w) in self.walls.iter().enumerate() {
            if let WallMotion::Pushed { mass, force } = w.motion {
                dofs[self.grains.len() + k].v += w.normal * (h * force / mass);
            }
        }
        let assembled = clock.elapsed().as_secs_f64();
        let slabs = self.slabs(alert);
        let report = match &slabs {
            Some(s) => solve_in_slabs(&mut dofs, &mut points, &p.solver, s),
            None => solve(&mut dofs, &mut points, &p.solver),
        };
        let pseudo = recover(&dofs, &points, &p.solver);
        let solved = clock.elapsed().as_secs_f64();
        // Records for statistics and the next warm start.
        let mut records: Vec<ContactRecord> = found
            .iter()
            .map(|(a, b, shift, c, lmgc90)| ContactRecord {
                a: *a,
                b: *b,
                shift: *shift,
                normal: c.normal,
                points: c.points.clone(),
                gaps: c.gaps.clone(),
                impulses: Vec::with_capacity(c.points.len()),
                class: c.class,
                lmgc90_points: *lmgc90,
            })
            .collect();
        for (pt, &ci) in points.iter().zip(&owner) {
            let imp = pt.frame.transpose() * pt.r;
            records[ci].impulses.push(imp);
        }
        // Nothing is changed before here, so a failed step leaves the scene as it was.
        if dofs
            .iter()
            .any(|d| !(d.v.iter().chain(d.w.iter()).all(|x| x.is_finite())))
        {
            return Err(GkError::Numerical(format!(
                "the velocities became non-finite at step {} (time step too large?)",
                self.steps + 1
            )));
        }
        // θ-scheme positions.
        for (i, gr) in self.grains.iter_mut().enumerate() {
            if gr.fixed {
                continue;
            }
            let (v0, w0) = (begin[i].v, begin[i].w);
            let (v1, w1) = (dofs[i].v, dofs[i].w);
            let (vc, wc) = pseudo.as_ref().map_or(Default::default(), |p| p[i]);
            let vt = (v1 + vc) * theta + v0 * (1.0 - theta);
            let wt = (w1 + wc) * theta + w0 * (1.0 - theta);
            gr.pose.position += vt * h;
            let angle = wt.norm() * h;
            if angle > 0.0 {
                let q = axis_angle(wt, angle).quaternion() * gr.pose.orientation.quaternion();
                gr.pose.orientation = normalized(&q);
            }
            gr.velocity = v1;
            gr.spin = w1;
        }
        let n = self.grains.len();
        for (k, w) in self.walls.iter_mut().enumerate() {
            let nrm = Vector3::from(w.normal);
            let u1 = dofs[n + k].v.dot(&nrm);
            let uc = pseudo.as_ref().map_or(0.0, |p| p[n + k].0.dot(&nrm));
            let s = h * (theta * (u1 + uc) + (1.0 - theta) * w.velocity);
            w.origin += w.normal * s;
            w.velocity = u1;
        }
        self.wrap();
        self.contacts = records;
        self.separations = separations;
        self.time += h;
        self.steps += 1;
        let t = &mut self.timing;
        t.detection += detected;
        t.assembly += assembled - detected;
        t.solver += solved - assembled;
        t.update += clock.elapsed().as_secs_f64() - solved;
        Ok(StepResult {
            time: self.time,
            contacts: self.contacts.len(),
            points: points.len(),
            nlgs: report,
            slabs: slabs.map_or(0, |s| s.count()),
        })
    }

    fn shift_key(&self, s: Vector3<f64>) -> [i64; 2] {
        match self.cell {
            Some(c) => [(s[0] / c.lx).round() as i64, (s[1] / c.ly).round() as i64],
            None => [0, 0],
        }
    }

    fn radius_of(&self, e: Entity) -> f64 {
        match e {
            Entity::Grain(i) => self.grains[i].body.radius,
            Entity::Wall(_) => f64::INFINITY,
        }
    }
}

fn check_wall(i: usize, w: Wall) -> Result<Wall> {
    let finite = |x: f64| x.is_finite();
    let ok_motion = match w.motion {
        WallMotion::Fixed => true,
        WallMotion::Pushed { mass, force } => finite(mass) && mass > 0.0 && finite(force),
    };
    if !(w.normal.norm() > 0.0
        && w.origin.iter().chain(&w.normal).all(|x| x.is_finite())
        && ok_motion
        && finite(w.velocity)
        && finite(w.friction)
        && w.friction >= 0.0)
    {
        return Err(GkError::InvalidArgument(format!(
            "wall {i} is invalid: {w:?} (finite origin, non-zero normal, mass > 0, friction ≥ 0)"
        )));
    }
    Ok(Wall {
        normal: unit(&w.normal),
        ..w
    })
}

fn check_grain(i: usize, g: &Grain) -> Result<()> {
    let q = g.pose.orientation;
    let n = q.w * q.w + q.i * q.i + q.j * q.j + q.k * q.k;
    if !(g
        .pose
        .position
        .iter()
        .chain(&g.velocity)
        .chain(&g.spin)
        .chain(&[q.w, q.i, q.j, q.k])
        .all(|x| x.is_finite())
        && n > 1e-24)
    {
        return Err(GkError::InvalidArgument(format!(
            "grain {i} has a non-finite state or a zero quaternion"
        )));
    }
    Ok(())
}

/// A wall contact with every vertex within the alert distance of the plane as a point of its
/// own (beyond the touching feature), so a spinning grain's next vertex is held before it
/// crosses the wall rather than one step late.
fn with_near_vertices(mut c: Contact, w: &Wall, g: &Placed, alert: f64) -> Contact {
    let h = w.origin.dot(&w.normal);
    for &v in &g.vertices {
        let gap = v.dot(&w.normal) - h;
        if gap <= alert
            && !c
                .points
                .iter()
                .any(|&q| (q - v).norm() < 1e-9 * g.radius + 0.5 * gap.abs())
        {
            c.points.push(v - w.normal * (0.5 * gap));
            c.gaps.push(gap);
        }
    }
    c
}

/// The rotation matrix of a unit quaternion (columns: the rotated axes).
fn rotation(q: UnitQuaternion<f64>) -> Matrix3<f64> {
    let c = |e: Vector3<f64>| rotate(&q, &e);
    Matrix3::from_columns(&[c(Vector3::x()), c(Vector3::y()), c(Vector3::z())])
}

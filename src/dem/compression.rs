//! Ouhbi et al. (2017)'s assembling test (§4, Table 3): one-dimensional compression of N convex grains
//! between two planes, periodic in x and y, no gravity. The grains start at rest where Ouhbi et al.
//! (2017) puts them — their circumscribed spheres deposited under gravity in the cell, each
//! replaced by its grain at a random orientation ([`super::deposition`]; or, the earlier
//! protocol, on a dilute square lattice: [`InitialState`]); the frictionless upper wall, on rails
//! along z with mass M, is pushed down by a constant force F0. M = F0 T²/2H0 unless given: the
//! mass the force alone would carry over the initial height H0 in the compression time T, so
//! T sets the loading rate. The run ends when the kinetic energy ratio K = E_c / (σ D³) (E_c
//! per grain, σ = F0/S, D the mean volume-equivalent diameter) is below a threshold and both
//! walls carry F0 to a tolerance (averaged over [`FORCE_WINDOW`]), or at a time limit.
//!
//! Statistics (as Ouhbi et al. (2017) reports them): solid fraction ρ = ΣV / (S·h); a contact carries
//! force when one of its points has a normal impulse above [`FORCE_THRESHOLD`]·F0·dt at the
//! last step (and, in `window_packing`, averaged over the equilibrium test's window:
//! [`super::contact_loads`]), and its
//! class is the number of its detected points (1 simple, 2 double, ≥ 3 triple) under the
//! scene's point rule, also as LMGC90's default PRPRx rule classes it (`z_lmgc90`) and by
//! force-carrying points; rattlers are Ouhbi et al.'s, grains carrying no force (x0 their share;
//! the grains with fewer than two force-carrying contacts, walls included, are reported
//! beside it); z1, z2, z3 are 2 N_k / N over the N non-rattlers, with N_k the force-carrying
//! grain–grain contacts of class k; the connectivity distribution P(Z) is the share of grains
//! with exactly Z force-carrying grain neighbours.

use super::body::{Polyhedron, Pose};
use super::broad::PeriodicCell;
use super::contact::PointRule;
use super::contact_loads::{class_counts, step_loads, ContactLoad, LoadWindow};
use super::scene::{Entity, Grain, Scene, SceneOptions, Wall, WallMotion};
use super::solver::NlgsOptions;
use crate::error::{GkError, Result};
use crate::geometry::hull::convex_hull;
use crate::mesh::TriMesh;
use crate::meshing::decimate::{decimate, DecimateOptions};
use nalgebra::Vector3;

/// The test's settings (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompressionOptions {
    /// Cell section lx × ly (m): Ouhbi et al. (2017) uses 0.3 × 0.3.
    pub section: [f64; 2],
    /// Force on the upper wall (N): 500.
    pub force: f64,
    /// Grain–grain friction (Ouhbi et al. 2017: 0, 0.3, 0.8); walls are frictionless.
    pub friction: f64,
    /// Grain density (kg/m³).
    pub density: f64,
    /// Upper wall mass (kg); `None`: the mass that the force alone would carry over the
    /// initial height in `compression_time` (M = F0 T² / 2H0), which sets the pace.
    pub wall_mass: Option<f64>,
    /// T of M = F0 T² / 2H0 (s). The default, 1.2 s, is in the rate-independent regime: at
    /// 30 grains a paired test over 16 deposits finds no effect of T = 1.2 against 2.4 s on
    /// ρ (−0.001 ± 0.009), where T = 0.3 s packs 0.024 looser than 1.2 s
    /// (`tests/dem_compression.rs`).
    pub compression_time: f64,
    pub dt: f64,
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Largest overlap recovered per step, relative to the mean grain radius (by positions
    /// only: see `solver::recover`).
    pub max_correction: f64,
    /// Recover overlaps by a velocity push-out (see `NlgsOptions::velocity_recovery`; not
    /// energy-safe, off by default: positions-only recovery and every vertex
    /// within the alert distance held keep the deepest transient overlap of the reduced test
    /// (lattice start) at 1.3–4.5 % of D, where the push-out let it reach 37 %).
    pub velocity_recovery: bool,
    /// Alert distance relative to the mean grain diameter.
    pub alert: f64,
    /// Which vertices make up a contact's touching features (see [`SceneOptions`]): grainkit's
    /// 1e-3 of the bounding radius, or LMGC90's PRPRx rule.
    pub points: PointRule,
    /// Equilibrium: K below this and both wall forces within `force_tolerance` × F0.
    pub kinetic_threshold: f64,
    pub force_tolerance: f64,
    /// Give up after this simulated time (s).
    pub max_time: f64,
    /// Orientation seed (and the deposition's lattice jitter).
    pub seed: u64,
    /// The initial state the upper wall compresses.
    pub initial: InitialState,
}

/// Where the grains start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InitialState {
    /// Ouhbi et al. (2017)'s: the circumscribed spheres deposited under gravity in the cell, each then
    /// replaced by its grain at a random orientation ([`super::deposition`]).
    #[default]
    DepositedSpheres,
    /// The circumscribed spheres on a square lattice filling the section, layer after layer
    /// (a dilute start, ρ ≈ 0.07–0.09, grainkit's earlier protocol).
    Lattice,
}

impl Default for CompressionOptions {
    fn default() -> Self {
        CompressionOptions {
            section: [0.3, 0.3],
            force: 500.0,
            friction: 0.3,
            density: 2700.0,
            wall_mass: None,
            compression_time: 1.2,
            dt: 2e-4,
            tolerance: 1.666e-5,
            max_iterations: 400,
            max_correction: 1e-3,
            velocity_recovery: false,
            alert: 0.02,
            points: PointRule::GRAINKIT,
            kinetic_threshold: 1e-5,
            force_tolerance: 0.02,
            max_time: 5.0,
            seed: 1,
            initial: InitialState::default(),
        }
    }
}

/// One row of the time series.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    pub step: u64,
    pub time: f64,
    pub solid_fraction: f64,
    pub z: [f64; 3],
    pub kinetic_ratio: f64,
    pub bottom_force: f64,
    pub top_force: f64,
    pub height: f64,
    pub contacts: usize,
    pub points: usize,
    pub iterations: usize,
    pub residual: f64,
}

impl Sample {
    pub const CSV_HEADER: &'static str = "step,time,solid_fraction,z1,z2,z3,kinetic_ratio,\
        bottom_force,top_force,height,contacts,points,nlgs_iterations,nlgs_residual";

    pub fn csv_row(&self) -> String {
        format!(
            "{},{:.6},{:.6},{:.4},{:.4},{:.4},{:.6e},{:.4},{:.4},{:.6},{},{},{},{:.3e}",
            self.step,
            self.time,
            self.solid_fraction,
            self.z[0],
            self.z[1],
            self.z[2],
            self.kinetic_ratio,
            self.bottom_force,
            self.top_force,
            self.height,
            self.contacts,
            self.points,
            self.iterations,
            self.residual
        )
    }
}

/// Coordination statistics of a packing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Packing {
    pub solid_fraction: f64,
    /// z1, z2, z3 over the non-rattlers: force-carrying grain–grain contacts classed by
    /// their detected points under the scene's point rule (`SceneOptions::points`).
    pub z: [f64; 3],
    /// The same contacts classed as LMGC90's default PRPRx detection classes them
    /// ([`PointRule::LMGC90`], what the exported `command.py` runs): comparable with
    /// LMGC90's z1–z3 by construction.
    pub z_lmgc90: [f64; 3],
    /// The same classed by the points that carry force (a stricter count: a face resting
    /// on three of its four corners stays triple, one on two becomes double).
    pub z_loaded: [f64; 3],
    /// x0, Ouhbi et al.'s rattlers (the default): grains carrying no force.
    pub rattler_fraction: f64,
    /// Grains with fewer than two force-carrying contacts (walls included). Without gravity
    /// a grain held by one contact is not in equilibrium, so the two differ by grains that
    /// touch one neighbour with a residual force (above the threshold, far below F0): 23 %
    /// against 47 % at μ = 0.3 and 13 % against 17 % at μ = 0.8 in the reduced test.
    pub rattler_fraction_below_two: f64,
    /// P(Z) for Z = 0, 1, 2, … force-carrying grain neighbours.
    pub connectivity: Vec<f64>,
}

/// Which grains count as rattlers (x0 and the normalisation of z1–z3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Rattlers {
    /// Ouhbi et al. (2017): grains carrying no force.
    #[default]
    Unloaded,
    /// Grains with fewer than two force-carrying contacts.
    BelowTwo,
}

/// What the run gave.
#[derive(Clone, Debug, PartialEq)]
pub struct CompressionResult {
    pub samples: Vec<Sample>,
    /// The final packing, its contacts' loads at the last step.
    pub packing: Packing,
    /// The same with the contacts' loads averaged over the last [`FORCE_WINDOW`] (the wall
    /// forces' window): resting contacts chatter ([`super::contact_loads`]), so the last
    /// step alone can leave loaded contacts out; with the force threshold as small as it is,
    /// the average counts every contact that carried force in any step of the window.
    pub window_packing: Packing,
    pub equilibrium: bool,
    pub steps: u64,
    pub time: f64,
    pub mean_diameter: f64,
    pub grains: usize,
    /// Bottom and top wall forces averaged over the last [`FORCE_WINDOW`].
    pub wall_forces: [f64; 2],
    /// The energy audit of the run ([`super::energy::Audit`]): the largest excess of the
    /// kinetic energy over its initial value plus the external work (J, ≤ 0 when none), and
    /// that budget.
    pub energy_excess: f64,
    pub energy_budget: f64,
}

/// Ouhbi et al. (2017)'s cell in units of its own grains: 300 grains in a 0.3 × 0.3 m section pressed
/// by F₀ = 500 N. The paper gives the grains' mean dimensions (L̄, Ī, S̄ = 29.6, 25.7, 21.6
/// mm), not their diameter; D₀ = (L̄ Ī S̄)^(1/3) = 25.4 mm, the volume-equivalent diameter of
/// an ellipsoid with those axes.
const SEED000_GRAINS: f64 = 300.0;
const SEED000_SECTION: f64 = 0.09;
const SEED000_FORCE: f64 = 500.0;
const SEED000_DIMENSIONS: [f64; 3] = [0.0296, 0.0257, 0.0216];

/// A periodic side must exceed twice the largest reach 2 r_max + alert; this much more.
const PERIOD_MARGIN: f64 = 1.1;

/// A compression cell sized to its grains: Ouhbi et al.'s grains per D² of section
/// (n D₀²/S₀ = 2.15: the same number of grain layers) and its stress σ₀ = F₀/S₀ = 5.56 kPa,
/// so that K = E_c/(σD³) and ρ mean what they mean in Ouhbi et al. (2017) whatever the grains' size.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Cell {
    /// Side of the square section (m).
    pub side: f64,
    /// Force on the upper wall (N): σ₀ × side².
    pub force: f64,
    /// The grains' mean volume-equivalent diameter D (m).
    pub diameter: f64,
    /// Grains per D² of section (2.15 unless the periodic minimum is larger).
    pub grains_per_d2: f64,
    /// The side is the smallest periodic cell the largest grain allows (2.2 × its reach
    /// 2 r_max + alert), not the scaled one: fewer layers than Ouhbi et al.'s.
    pub periodic_minimum: bool,
}

impl Cell {
    /// Fewer than 90 % of Ouhbi et al.'s grains per D² (the periodic minimum won by a margin
    /// that changes the sample: fewer layers of grains between the walls).
    pub fn fewer_layers(&self) -> bool {
        self.grains_per_d2 < 0.9 * seed000_grains_per_d2()
    }

    /// What [`Cell::fewer_layers`] means for the sample, in a sentence.
    pub fn periodic_minimum_warning(&self) -> String {
        format!(
            "the cell is the smallest periodic one the largest grain allows ({:.4} m), so it \
             holds {:.2} grains per D² of section, not Ouhbi et al. (2017)'s {:.2}: use more \
             grains for the paper's number of layers",
            self.side,
            self.grains_per_d2,
            seed000_grains_per_d2()
        )
    }
}

/// Ouhbi et al. (2017)'s stress on the upper wall, σ₀ = F₀/S₀ (Pa).
pub fn seed000_stress() -> f64 {
    SEED000_FORCE / SEED000_SECTION
}

/// Ouhbi et al. (2017)'s grains per D² of section, n D₀²/S₀.
pub fn seed000_grains_per_d2() -> f64 {
    let d0 = SEED000_DIMENSIONS.iter().product::<f64>().cbrt();
    SEED000_GRAINS * d0 * d0 / SEED000_SECTION
}

/// The cell for `bodies` (SI units) with an alert distance of `alert` × D: the section
/// holds Ouhbi et al.'s grains per D², the force gives Ouhbi et al.'s stress; a section too small
/// for the periodic images of the largest grain is widened to the smallest that works.
pub fn cell_for(bodies: &[Polyhedron], alert: f64) -> Result<Cell> {
    if bodies.is_empty() || !(alert.is_finite() && alert >= 0.0) {
        return Err(GkError::InvalidArgument(
            "a cell needs grains and an alert distance ≥ 0".into(),
        ));
    }
    let n = bodies.len() as f64;
    let d = mean_body_diameter(bodies.iter());
    let r_max = bodies.iter().map(|b| b.radius).fold(0.0, f64::max);
    let scaled = d * (n / seed000_grains_per_d2()).sqrt();
    let minimum = PERIOD_MARGIN * 2.0 * (2.0 * r_max + alert * d);
    let side = scaled.max(minimum);
    if !(side.is_finite() && side > 0.0) {
        return Err(GkError::InvalidArgument(format!(
            "grains of mean diameter {d} m give no cell"
        )));
    }
    Ok(Cell {
        side,
        force: seed000_stress() * side * side,
        diameter: d,
        grains_per_d2: n * d * d / (side * side),
        periodic_minimum: minimum > scaled,
    })
}

/// `o` with the section and force set for `bodies`: the scaled cell ([`cell_for`], at `o`'s
/// alert) unless `side` is given; a given side gets Ouhbi et al.'s stress unless `force` is given
/// too. Returns the options and the cell they describe.
pub fn sized(
    mut o: CompressionOptions,
    bodies: &[Polyhedron],
    side: Option<f64>,
    force: Option<f64>,
) -> Result<(CompressionOptions, Cell)> {
    let scaled = cell_for(bodies, o.alert)?;
    let mut cell = match side {
        None => scaled,
        Some(side) => Cell {
            side,
            force: seed000_stress() * side * side,
            grains_per_d2: bodies.len() as f64 * scaled.diameter * scaled.diameter / (side * side),
            periodic_minimum: false,
            ..scaled
        },
    };
    if let Some(f) = force {
        cell.force = f;
    }
    o.section = [cell.side, cell.side];
    o.force = cell.force;
    Ok((o, cell))
}

/// A grain ready for the test: its convex hull decimated to `faces` (when it has more) and
/// made convex again (decimation can dent a convex surface slightly). The decimation is the
/// quality preset (MeshLab's greedy order, then the fit): the hulls are small, so the
/// default's passes save no time here (300 grains of 2000 points: 2.7 s on 2 threads
/// either way), and at 30 faces they moved a grain's volume by 3 %, past what the DEM
/// tests measured on these grains allow.
pub fn prepare_grain(mesh: &TriMesh, faces: usize) -> Result<TriMesh> {
    let hull = convex_hull(mesh.vertices())?.mesh;
    if hull.face_count() <= faces {
        return Ok(hull);
    }
    let d = decimate(&hull, &DecimateOptions::quality(faces))?;
    Ok(convex_hull(d.mesh.vertices())?.mesh)
}

/// A grain mesh in `unit` metres per mesh unit (1e-3 for millimetres) as a DEM body of
/// `density` (kg/m³): the one conversion `dem compress`, `export lmgc90` and the pipeline use.
pub fn dem_body(mesh: &TriMesh, unit: f64, density: f64) -> Result<Polyhedron> {
    if !(unit.is_finite() && unit > 0.0) {
        return Err(GkError::InvalidArgument(format!(
            "the mesh unit must be positive metres (got {unit})"
        )));
    }
    let (v, f) = mesh.clone().into_parts();
    let v = v.iter().map(|p| p.map(|x| x * unit)).collect();
    Polyhedron::new(&TriMesh::new(v, f)?, density)
}

/// The index of the walls in the scene: bottom then top.
pub(crate) const BOTTOM: usize = 0;
pub(crate) const TOP: usize = 1;

/// The test's initial scene: bodies (SI units) at rest in random orientations where
/// `o.initial` puts them (Ouhbi et al.'s deposited spheres by default), the bottom wall fixed at
/// z = 0 and the pushed top wall just above the highest grain's circumscribed sphere.
pub fn deposit(bodies: Vec<Polyhedron>, o: &CompressionOptions) -> Result<Scene> {
    initial_state(bodies, o).map(|(scene, _)| scene)
}

/// [`deposit`], with the deposition's own report (how long the spheres fell, whether they
/// settled) when the initial state is the deposited spheres.
pub fn initial_state(
    bodies: Vec<Polyhedron>,
    o: &CompressionOptions,
) -> Result<(Scene, Option<super::deposition::Deposit>)> {
    if bodies.is_empty() {
        return Err(GkError::InvalidArgument("no grains to compress".into()));
    }
    let ok = |x: f64| x.is_finite() && x > 0.0;
    if !(ok(o.section[0])
        && ok(o.section[1])
        && ok(o.force)
        && ok(o.max_time)
        && ok(o.kinetic_threshold)
        && ok(o.force_tolerance))
        || o.wall_mass.is_some_and(|m| !ok(m))
    {
        return Err(GkError::InvalidArgument(format!(
            "compression options out of range: {o:?}"
        )));
    }
    let ct = o.compression_time;
    if !(ct.is_finite() && ct > 0.0) {
        return Err(GkError::InvalidArgument(format!(
            "compression time {ct} must be > 0"
        )));
    }
    let (grains, top, deposit) = match o.initial {
        InitialState::Lattice => {
            let (grains, top) = lattice(bodies, o)?;
            (grains, top, None)
        }
        InitialState::DepositedSpheres => {
            let (grains, top, d) = deposited(bodies, o)?;
            (grains, top, Some(d))
        }
    };
    let walls = vec![
        Wall::floor(0.0),
        Wall {
            origin: Vector3::new(0.0, 0.0, top),
            normal: -Vector3::z(),
            motion: WallMotion::Pushed {
                mass: o.wall_mass.unwrap_or(o.force * ct * ct / (2.0 * top)),
                force: o.force,
            },
            velocity: 0.0,
            friction: 0.0,
        },
    ];
    let d = mean_diameter(&grains);
    let params = SceneOptions {
        solver: NlgsOptions {
            dt: o.dt,
            theta: 0.5,
            tolerance: o.tolerance,
            max_iterations: o.max_iterations,
            max_correction: o.max_correction * 0.5 * d,
            velocity_recovery: o.velocity_recovery,
        },
        alert: o.alert * d,
        points: o.points,
        friction: o.friction,
        gravity: Vector3::zeros(),
    };
    let scene = Scene::new(
        grains,
        walls,
        Some(PeriodicCell {
            lx: o.section[0],
            ly: o.section[1],
        }),
        params,
    )?;
    Ok((scene, deposit))
}

/// The grains on a square lattice of their circumscribed spheres, layer after layer from the
/// bottom wall, at random orientations; and the height of the lattice's top.
fn lattice(bodies: Vec<Polyhedron>, o: &CompressionOptions) -> Result<(Vec<Grain>, f64)> {
    let rmax = bodies.iter().map(|b| b.radius).fold(0.0, f64::max);
    let spacing = 2.0 * rmax * 1.02;
    let nx = (o.section[0] / spacing).floor() as usize;
    let ny = (o.section[1] / spacing).floor() as usize;
    if nx == 0 || ny == 0 {
        return Err(GkError::InvalidArgument(format!(
            "section {:?} m is smaller than one grain's circumscribed sphere ({spacing} m): \
             are the meshes in mm (use a unit scale)?",
            o.section
        )));
    }
    let mut rng = crate::random::stream(o.seed, 0);
    let (dx, dy) = (o.section[0] / nx as f64, o.section[1] / ny as f64);
    let mut top = 0.0_f64;
    let grains: Vec<Grain> = bodies
        .into_iter()
        .enumerate()
        .map(|(i, b)| {
            let (layer, site) = (i / (nx * ny), i % (nx * ny));
            let z = spacing * (layer as f64 + 0.5);
            top = top.max(z + 0.5 * spacing);
            let position = Vector3::new(
                dx * ((site % nx) as f64 + 0.5),
                dy * ((site / nx) as f64 + 0.5),
                z,
            );
            Grain::at_rest(
                b,
                Pose {
                    position,
                    orientation: super::deposition::random_orientation(&mut rng),
                },
            )
        })
        .collect();
    Ok((grains, top))
}

/// Ouhbi et al. (2017)'s start: the circumscribed spheres deposited under gravity with the grains'
/// friction and time step, each replaced by its grain; the top just above the highest sphere.
fn deposited(
    bodies: Vec<Polyhedron>,
    o: &CompressionOptions,
) -> Result<(Vec<Grain>, f64, super::deposition::Deposit)> {
    let d = super::deposition::deposit_spheres(
        &bodies,
        o.section,
        o.density,
        &super::deposition::DepositionOptions {
            friction: o.friction,
            dt: o.dt,
            seed: o.seed,
            ..Default::default()
        },
    )?;
    let rmax = d.radii.iter().copied().fold(0.0, f64::max);
    let top = d
        .centres
        .iter()
        .zip(&d.radii)
        .map(|(c, r)| c[2] + r)
        .fold(0.0, f64::max)
        + 0.01 * rmax;
    Ok((
        super::deposition::grains_in_spheres(bodies, &d, o.seed),
        top,
        d,
    ))
}

/// Mean volume-equivalent diameter (6V/π)^(1/3).
pub fn mean_diameter(grains: &[Grain]) -> f64 {
    mean_body_diameter(grains.iter().map(|g| &g.body))
}

/// Mean volume-equivalent diameter (6V/π)^(1/3) of bodies (0 for none).
fn mean_body_diameter<'a>(bodies: impl ExactSizeIterator<Item = &'a Polyhedron>) -> f64 {
    let n = bodies.len().max(1) as f64;
    bodies
        .map(|b| (6.0 * b.volume / std::f64::consts::PI).cbrt())
        .sum::<f64>()
        / n
}

/// The packing statistics of a scene of the compression test at its last step: z1–z3 over
/// the non-rattlers of Ouhbi et al.'s definition ([`Rattlers::Unloaded`]).
pub fn packing(scene: &Scene) -> Packing {
    packing_with(scene, Rattlers::default())
}

/// [`packing`] of any scene: an error unless it has grains and the compression's two plates
/// (walls 0 and 1, the bottom one below the upper one).
pub fn try_packing(scene: &Scene) -> Result<Packing> {
    let ok = scene.walls.len() >= 2
        && !scene.grains.is_empty()
        && scene.walls[BOTTOM].normal[2] > 0.0
        && scene.walls[TOP].normal[2] < 0.0
        && scene.walls[TOP].origin[2] > scene.walls[BOTTOM].origin[2];
    if !ok {
        return Err(GkError::InvalidArgument(format!(
            "packing statistics need grains between a bottom plate (wall 0, normal up) and an \
             upper plate above it (wall 1, normal down): {} grains, {} walls",
            scene.grains.len(),
            scene.walls.len()
        )));
    }
    Ok(packing(scene))
}

/// [`packing`] with z1–z3 normalised over the non-rattlers of `rattlers`.
pub fn packing_with(scene: &Scene, rattlers: Rattlers) -> Packing {
    packing_of(scene, &step_loads(scene), rattlers)
}

/// The packing statistics with the contacts' loads `loads` (the last step's, or averaged
/// over a [`LoadWindow`]): a contact carries force when its load passes
/// [`Scene::force_threshold`].
pub fn packing_of(scene: &Scene, loads: &[ContactLoad], rattlers: Rattlers) -> Packing {
    let n = scene.grains.len();
    let height = scene.walls[TOP].origin[2] - scene.walls[BOTTOM].origin[2];
    let volume: f64 = scene.grains.iter().map(|g| g.body.volume).sum();
    let section = scene.cell.map_or(1.0, |c| c.lx * c.ly);
    let threshold = scene.force_threshold();
    let (contacts, neighbours) = carrying(n, loads, threshold);
    let unloaded = contacts.iter().filter(|&&c| c == 0).count();
    let below_two = contacts.iter().filter(|&&c| c < 2).count();
    let excluded = match rattlers {
        Rattlers::Unloaded => unloaded,
        Rattlers::BelowTwo => below_two,
    };
    let active = (n - excluded).max(1) as f64;
    let zmax = neighbours.iter().map(Vec::len).max().unwrap_or(0);
    let mut connectivity = vec![0.0; zmax + 1];
    for nb in &neighbours {
        connectivity[nb.len()] += 1.0 / n.max(1) as f64;
    }
    let per = |c: [usize; 3]| c.map(|c| 2.0 * c as f64 / active);
    let classes = class_counts(loads, threshold, true);
    Packing {
        solid_fraction: volume / (section * height),
        z: per(classes.detected),
        z_lmgc90: per(classes.lmgc90),
        z_loaded: per(classes.loaded_points),
        rattler_fraction: unloaded as f64 / n.max(1) as f64,
        rattler_fraction_below_two: below_two as f64 / n.max(1) as f64,
        connectivity,
    }
}

/// Force-carrying contacts of each grain (walls included) and its force-carrying grain
/// neighbours at the last step: a contact carries force when a point's normal impulse passes
/// [`Scene::force_threshold`]. The one count behind x0, z1–z3's normalisation, the
/// connectivity and ParaView's coordination field.
pub fn force_carrying(scene: &Scene) -> (Vec<usize>, Vec<Vec<usize>>) {
    carrying(
        scene.grains.len(),
        &step_loads(scene),
        scene.force_threshold(),
    )
}

/// [`force_carrying`] over `loads`.
fn carrying(n: usize, loads: &[ContactLoad], threshold: f64) -> (Vec<usize>, Vec<Vec<usize>>) {
    let mut contacts = vec![0usize; n];
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
    for c in loads {
        if c.impulse <= threshold {
            continue;
        }
        match (c.a, c.b) {
            (Entity::Grain(a), Entity::Grain(b)) => {
                contacts[a] += 1;
                contacts[b] += 1;
                if !neighbours[a].contains(&b) {
                    neighbours[a].push(b);
                    neighbours[b].push(a);
                }
            }
            (Entity::Wall(_), Entity::Grain(b)) => contacts[b] += 1,
            _ => {}
        }
    }
    (contacts, neighbours)
}

/// The state of the run as a time-series row.
pub fn sample(scene: &Scene, o: &CompressionOptions, report: &super::scene::StepResult) -> Sample {
    let p = packing(scene);
    let f = scene.wall_forces();
    let d = mean_diameter(&scene.grains);
    let sigma = o.force / (o.section[0] * o.section[1]);
    let ec = scene.kinetic_energy() / scene.grains.len() as f64;
    Sample {
        step: scene.steps,
        time: scene.time,
        solid_fraction: p.solid_fraction,
        z: p.z,
        kinetic_ratio: ec / (sigma * d * d * d),
        bottom_force: f[BOTTOM],
        top_force: f[TOP],
        height: scene.walls[TOP].origin[2] - scene.walls[BOTTOM].origin[2],
        contacts: report.contacts,
        points: report.points,
        iterations: report.nlgs.iterations,
        residual: report.nlgs.residual,
    }
}

pub use super::scene::FORCE_THRESHOLD;

/// The settings of LMGC90's `command.py` that reproduce this test on the scene's deck.
pub fn command_settings(
    scene: &Scene,
    o: &CompressionOptions,
) -> super::lmgc90::scripts::CommandOptions {
    super::lmgc90::scripts::CommandOptions {
        dt: o.dt,
        theta: scene.params.solver.theta,
        tolerance: o.tolerance,
        max_iterations: o.max_iterations,
        section: o.section,
        force: o.force,
        max_time: o.max_time,
        kinetic_threshold: o.kinetic_threshold,
        force_tolerance: o.force_tolerance,
        force_window: FORCE_WINDOW,
        mean_diameter: mean_diameter(&scene.grains),
        force_threshold: FORCE_THRESHOLD,
        cundall_neighbor: match o.points {
            PointRule::Cundall { neighbor } => neighbor,
            PointRule::Tolerance(_) => 0.1,
        },
    }
}

/// The time over which wall forces are averaged for the equilibrium test (s).
pub const FORCE_WINDOW: f64 = 0.02;

/// Run the compression to equilibrium (or `max_time`), calling `each` after every step (for
/// progress, CSV rows and snapshots), under the energy audit (an error, naming the step, if
/// the kinetic energy ever exceeds its initial value plus the work of the wall force). A time
/// series row is kept every `every` steps.
pub fn run(
    scene: &mut Scene,
    o: &CompressionOptions,
    every: u64,
    mut each: impl FnMut(&Scene, &Sample) -> Result<()>,
) -> Result<CompressionResult> {
    let mut samples = Vec::new();
    let mut equilibrium = false;
    let every = every.max(1);
    // Wall forces averaged over a window: NLGS stopped by its iteration cap leaves them
    // noisy step to step.
    let window = (FORCE_WINDOW / o.dt).ceil().max(1.0) as usize;
    let mut recent: std::collections::VecDeque<(f64, f64)> = Default::default();
    let mut averaged = [0.0; 2];
    let mut audit = super::energy::Audit::new(scene);
    let mut loads = LoadWindow::new(window);
    while scene.time < o.max_time {
        let report = scene.step()?;
        audit.record(scene)?;
        loads.push(scene);
        let s = sample(scene, o, &report);
        if scene.steps % every == 0 {
            samples.push(s);
        }
        each(scene, &s)?;
        recent.push_back((s.bottom_force, s.top_force));
        if recent.len() > window {
            recent.pop_front();
        }
        let m = recent.len() as f64;
        let bottom = recent.iter().map(|f| f.0).sum::<f64>() / m;
        let top = recent.iter().map(|f| f.1).sum::<f64>() / m;
        averaged = [bottom, top];
        let tol = o.force_tolerance * o.force;
        if recent.len() == window
            && s.kinetic_ratio < o.kinetic_threshold
            && (bottom - o.force).abs() < tol
            && (top - o.force).abs() < tol
        {
            equilibrium = true;
            if scene.steps % every != 0 {
                samples.push(s);
            }
            break;
        }
    }
    Ok(CompressionResult {
        samples,
        packing: packing(scene),
        window_packing: packing_of(scene, &loads.loads(), Rattlers::default()),
        equilibrium,
        steps: scene.steps,
        time: scene.time,
        mean_diameter: mean_diameter(&scene.grains),
        grains: scene.grains.len(),
        wall_forces: averaged,
        energy_excess: audit.max_excess,
        energy_budget: audit.initial + audit.max_work,
    })
}

/// The documents' form of the results (`dem compress`'s result.json, the pipeline's
/// summary): z as the papers' z1, z2, z3, the energy audit as one object, the time series
/// left to its CSV file.
#[cfg(feature = "serde")]
mod serialize {
    use super::{CompressionResult, Packing};
    use serde::ser::{Serialize, SerializeMap, Serializer};

    fn packing_entries<M: SerializeMap>(p: &Packing, m: &mut M) -> Result<(), M::Error> {
        m.serialize_entry("solid_fraction", &p.solid_fraction)?;
        for (i, z) in p.z.iter().enumerate() {
            m.serialize_entry(&format!("z{}", i + 1), z)?;
        }
        m.serialize_entry("z_lmgc90", &p.z_lmgc90)?;
        m.serialize_entry("z_loaded", &p.z_loaded)?;
        m.serialize_entry("rattler_fraction", &p.rattler_fraction)?;
        m.serialize_entry("rattler_fraction_below_two", &p.rattler_fraction_below_two)?;
        m.serialize_entry("connectivity", &p.connectivity)
    }

    impl Serialize for Packing {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut m = s.serialize_map(None)?;
            packing_entries(self, &mut m)?;
            m.end()
        }
    }

    #[derive(serde::Serialize)]
    struct Audit {
        max_excess: f64,
        budget: f64,
    }

    impl Serialize for CompressionResult {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut m = s.serialize_map(None)?;
            m.serialize_entry("grains", &self.grains)?;
            m.serialize_entry("equilibrium", &self.equilibrium)?;
            m.serialize_entry("time", &self.time)?;
            m.serialize_entry("steps", &self.steps)?;
            packing_entries(&self.packing, &mut m)?;
            m.serialize_entry("window", &self.window_packing)?;
            m.serialize_entry("wall_forces", &self.wall_forces)?;
            m.serialize_entry(
                "energy_audit",
                &Audit {
                    max_excess: self.energy_excess,
                    budget: self.energy_budget,
                },
            )?;
            m.serialize_entry("mean_diameter", &self.mean_diameter)?;
            m.end()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::cuboid;

    /// Cubes of volume-equivalent diameter `d` (m).
    fn cubes(n: usize, d: f64) -> Vec<Polyhedron> {
        let a = d * (std::f64::consts::PI / 6.0).cbrt();
        let b = Polyhedron::new(&cuboid(a, a, a), 2700.0).unwrap();
        vec![b; n]
    }

    #[test]
    fn seed_000s_grains_get_seed_000s_cell() {
        // 300 grains of D0 = (29.6 · 25.7 · 21.6)^(1/3) mm: the 0.3 m section and 500 N.
        let d0 = (0.0296f64 * 0.0257 * 0.0216).cbrt();
        let c = cell_for(&cubes(300, d0), 0.02).unwrap();
        assert!((c.side - 0.3).abs() < 1e-12, "{c:?}");
        assert!((c.force - 500.0).abs() < 1e-9, "{c:?}");
        assert!((c.diameter - d0).abs() < 1e-12 && !c.periodic_minimum);
        assert!((seed000_grains_per_d2() - 2.1544).abs() < 1e-4);
    }

    #[test]
    fn the_cell_scales_with_the_grains_and_keeps_the_stress() {
        // Grains half the size, four times as many per area: the same layers, the same σ.
        let c = cell_for(&cubes(300, 0.0127), 0.02).unwrap();
        assert!((c.grains_per_d2 - seed000_grains_per_d2()).abs() < 1e-9);
        assert!((c.force / (c.side * c.side) - seed000_stress()).abs() < 1e-9);
        assert!((c.side - 0.3 * 0.0127 / 0.025423).abs() < 1e-3, "{c:?}");
        // A few grains: the smallest periodic cell (2.2 × the reach), fewer layers, flagged.
        let few = cubes(4, 0.02);
        let c = cell_for(&few, 0.02).unwrap();
        let reach = 2.0 * few[0].radius + 0.02 * c.diameter;
        assert!(c.periodic_minimum && (c.side - 2.2 * reach).abs() < 1e-12);
        assert!(c.grains_per_d2 < seed000_grains_per_d2() && c.fewer_layers());
        // Overrides: a given side takes σ0, a given force is kept.
        let o = CompressionOptions::default();
        let (o1, c1) = sized(o, &few, Some(0.1), None).unwrap();
        assert_eq!(o1.section, [0.1, 0.1]);
        assert!((o1.force - seed000_stress() * 0.01).abs() < 1e-9 && !c1.periodic_minimum);
        let (o2, _) = sized(o, &few, None, Some(7.0)).unwrap();
        assert_eq!(o2.force, 7.0);
        assert!(cell_for(&[], 0.02).is_err() && cell_for(&few, f64::NAN).is_err());
    }
}

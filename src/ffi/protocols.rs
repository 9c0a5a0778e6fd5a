//! Ouhbi et al. (2017)'s compression test across the C boundary (`crate::protocols`): grain meshes made
//! DEM polyhedra (`gk_grain_prepare`), the whole test with a progress callback that can
//! cancel (`gk_compression_run`), and its initial state as an LMGC90 deck
//! (`gk_compression_export_lmgc90`).

use super::args::{deref, path, put, put_optional, slice, Callback};
use super::boundary::{boundary, new_handle, store_handle};
use super::dem::{gk_dem, gk_polyhedron};
use super::mesh::gk_mesh;
use super::status::{gk_status, invalid, FfiError};
use crate::dem::body::Polyhedron;
use crate::dem::compression::{CompressionOptions, InitialState, Packing, Sample};
use crate::dem::scene::WallMotion;
use crate::error::GkError;
use crate::protocols::{self, CompressionSetup, GrainPreparation, Observer};
use std::ffi::{c_char, c_void};

/// Ouhbi et al. (2017)'s initial state: the circumscribed spheres deposited under gravity, each replaced
/// by its grain at a random orientation.
pub const GK_INITIAL_SPHERES: u32 = 0;
/// A dilute square lattice of the circumscribed spheres.
pub const GK_INITIAL_LATTICE: u32 = 1;

/// How a grain mesh becomes a DEM body (`gk_grain_options_default`: 100 faces, mm, 2700
/// kg/m³).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_grain_options {
    /// Faces after decimation of the convex hull (≥ 4), which is then made convex again.
    pub faces: usize,
    /// Metres per mesh unit (1e-3: meshes in millimetres).
    pub unit: f64,
    /// Density (kg/m³).
    pub density: f64,
}

impl From<GrainPreparation> for gk_grain_options {
    fn from(p: GrainPreparation) -> Self {
        gk_grain_options {
            faces: p.faces,
            unit: p.unit,
            density: p.density,
        }
    }
}

impl From<&gk_grain_options> for GrainPreparation {
    fn from(o: &gk_grain_options) -> Self {
        GrainPreparation {
            faces: o.faces,
            unit: o.unit,
            density: o.density,
        }
    }
}

/// The library's grain preparation defaults (Ouhbi et al.'s 100 faces; meshes in mm; 2700 kg/m³).
#[no_mangle]
pub unsafe extern "C" fn gk_grain_options_default(out: *mut gk_grain_options) -> gk_status {
    boundary(|| put(out, GrainPreparation::default().into(), "out"))
}

/// A DEM grain from a closed mesh: its convex hull decimated to `options->faces` (NULL: the
/// defaults), made convex again and scaled to metres, in its principal frame. Free with
/// `gk_polyhedron_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_grain_prepare(
    mesh: *const gk_mesh,
    options: *const gk_grain_options,
    out: *mut *mut gk_polyhedron,
) -> gk_status {
    new_handle(out, || {
        let p = grain_options(options)?;
        Ok(gk_polyhedron {
            inner: protocols::prepare_grain(&deref(mesh, "mesh")?.inner, &p)?,
        })
    })
}

unsafe fn grain_options(o: *const gk_grain_options) -> Result<GrainPreparation, FfiError> {
    Ok(super::args::optional(o).map(Into::into).unwrap_or_default())
}

/// The compression test of Ouhbi et al. (2017), §4. `gk_compression_options_default`
/// fills the library's defaults.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_compression_options {
    /// Grain–grain friction coefficient (the plates are frictionless).
    pub friction: f64,
    /// Time step (s).
    pub dt: f64,
    /// Time over which the upper plate alone would travel the initial height (s): sets its
    /// mass M = F T²/2H0 (the default is in the rate-independent regime).
    pub compression_time: f64,
    /// Simulated time limit (s).
    pub max_time: f64,
    /// Equilibrium: K = E_c/(σD³) below this and both plates carrying the force within
    /// `force_tolerance` (relative), averaged over 0.02 s.
    pub kinetic_threshold: f64,
    pub force_tolerance: f64,
    /// NLGS tolerance and iteration cap.
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Orientation seed of the initial state (and its deposition's jitter).
    pub seed: u64,
    /// Cell side (m), periodic in x and y; 0: sized to the grains (Ouhbi et al.'s 2.15 grains per
    /// D² of section, at least the smallest periodic cell the largest grain allows).
    pub section: f64,
    /// Force on the upper plate (N); 0: Ouhbi et al.'s stress (500 N on 0.3 × 0.3 m) on the
    /// section.
    pub force: f64,
    /// `GK_INITIAL_SPHERES` or `GK_INITIAL_LATTICE`.
    pub initial: u32,
    /// The progress callback sees every this many steps (0 or 1: every step); the result's
    /// statistics do not depend on it.
    pub progress_every: u64,
}

impl From<&CompressionOptions> for gk_compression_options {
    fn from(o: &CompressionOptions) -> Self {
        gk_compression_options {
            friction: o.friction,
            dt: o.dt,
            compression_time: o.compression_time,
            max_time: o.max_time,
            kinetic_threshold: o.kinetic_threshold,
            force_tolerance: o.force_tolerance,
            tolerance: o.tolerance,
            max_iterations: o.max_iterations,
            seed: o.seed,
            section: 0.0,
            force: 0.0,
            initial: match o.initial {
                InitialState::DepositedSpheres => GK_INITIAL_SPHERES,
                InitialState::Lattice => GK_INITIAL_LATTICE,
            },
            progress_every: 1,
        }
    }
}

/// The library's defaults: μ = 0.3, dt = 2e-4 s, T = 1.2 s, 5 s limit, K < 1e-5 and 2 % on
/// the forces, NLGS 1.666e-5 / 400 iterations, seed 1, the cell sized to the grains, the
/// deposited spheres, progress every step.
#[no_mangle]
pub unsafe extern "C" fn gk_compression_options_default(
    out: *mut gk_compression_options,
) -> gk_status {
    boundary(|| put(out, (&CompressionOptions::default()).into(), "out"))
}

/// The library's setup from the C options (the library checks the values).
pub(crate) fn setup(o: &gk_compression_options) -> Result<CompressionSetup, FfiError> {
    let initial = match o.initial {
        GK_INITIAL_SPHERES => InitialState::DepositedSpheres,
        GK_INITIAL_LATTICE => InitialState::Lattice,
        k => {
            return Err(invalid(format!(
                "initial state {k} is not a GK_INITIAL_ value"
            )))
        }
    };
    let given = |x: f64| (x != 0.0).then_some(x);
    Ok(CompressionSetup {
        options: CompressionOptions {
            friction: o.friction,
            dt: o.dt,
            compression_time: o.compression_time,
            max_time: o.max_time,
            kinetic_threshold: o.kinetic_threshold,
            force_tolerance: o.force_tolerance,
            tolerance: o.tolerance,
            max_iterations: o.max_iterations,
            seed: o.seed,
            initial,
            ..CompressionOptions::default()
        },
        section: given(o.section),
        force: given(o.force),
        sample_every: 1,
    })
}

/// One step of the compression, as the progress callback sees it.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_compression_sample {
    pub step: u64,
    pub time: f64,
    pub solid_fraction: f64,
    /// K = E_c/(σD³).
    pub kinetic_ratio: f64,
    /// This step's plate forces (N).
    pub bottom_force: f64,
    pub top_force: f64,
    /// Distance between the plates (m).
    pub height: f64,
    pub points: usize,
    pub iterations: usize,
}

impl From<&Sample> for gk_compression_sample {
    fn from(s: &Sample) -> Self {
        gk_compression_sample {
            step: s.step,
            time: s.time,
            solid_fraction: s.solid_fraction,
            kinetic_ratio: s.kinetic_ratio,
            bottom_force: s.bottom_force,
            top_force: s.top_force,
            height: s.height,
            points: s.points,
            iterations: s.iterations,
        }
    }
}

/// A progress callback: called with a step's sample and the caller's `user` pointer; a
/// non-zero return stops the run (`GK_ERR_CANCELLED`). The sample is valid during the call.
#[allow(non_camel_case_types)]
pub type gk_compression_progress =
    Option<unsafe extern "C" fn(sample: *const gk_compression_sample, user: *mut c_void) -> i32>;

/// Coordination statistics of a packing (Ouhbi et al.'s Table 3 columns).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_packing {
    pub solid_fraction: f64,
    /// z1, z2, z3 over the non-rattlers by the contacts' detected points (grainkit's rule).
    pub z: [f64; 3],
    /// The same contacts classed as LMGC90's PRPRx detection classes them.
    pub z_lmgc90: [f64; 3],
    /// The same classed by their force-carrying points.
    pub z_loaded: [f64; 3],
    /// x0: grains carrying no force; and grains with fewer than two loaded contacts.
    pub rattler_fraction: f64,
    pub rattler_fraction_below_two: f64,
}

impl From<&Packing> for gk_packing {
    fn from(p: &Packing) -> Self {
        gk_packing {
            solid_fraction: p.solid_fraction,
            z: p.z,
            z_lmgc90: p.z_lmgc90,
            z_loaded: p.z_loaded,
            rattler_fraction: p.rattler_fraction,
            rattler_fraction_below_two: p.rattler_fraction_below_two,
        }
    }
}

/// What `gk_compression_run` gives.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_compression_result {
    pub grains: usize,
    /// Whether equilibrium was reached before `max_time`.
    pub equilibrium: bool,
    pub steps: u64,
    pub time: f64,
    /// The cell as run: its side (m) and the upper plate's force (N).
    pub section: f64,
    pub force: f64,
    pub mean_diameter: f64,
    /// Bottom and top plate forces averaged over the last 0.02 s (N).
    pub wall_forces: [f64; 2],
    /// The packing by the last step's contact loads, and by the loads averaged over the last
    /// 0.02 s (resting contacts chatter step to step).
    pub last: gk_packing,
    pub window: gk_packing,
    /// The energy audit: the largest excess of kinetic energy over its initial value plus
    /// the plate's work (J, ≤ 0 up to round-off), and that budget.
    pub energy_excess: f64,
    pub energy_budget: f64,
    /// Wall seconds of the deposition and of the compression; contact points and NLGS
    /// iterations per compression step.
    pub deposition_seconds: f64,
    pub compression_seconds: f64,
    pub contact_points_per_step: f64,
    pub nlgs_iterations_per_step: f64,
}

/// The C result of a compression test.
pub(crate) fn compression_result(t: &protocols::CompressionTest) -> gk_compression_result {
    let r = &t.result;
    let steps = r.steps.max(1) as f64;
    gk_compression_result {
        grains: r.grains,
        equilibrium: r.equilibrium,
        steps: r.steps,
        time: r.time,
        section: t.options.section[0],
        force: t.options.force,
        mean_diameter: r.mean_diameter,
        wall_forces: r.wall_forces,
        last: (&r.packing).into(),
        window: (&r.window_packing).into(),
        energy_excess: r.energy_excess,
        energy_budget: r.energy_budget,
        deposition_seconds: t.deposition_seconds,
        compression_seconds: t.compression_seconds,
        contact_points_per_step: t.contact_points as f64 / steps,
        nlgs_iterations_per_step: t.nlgs_iterations as f64 / steps,
    }
}

/// The C callback as an observer of the library's test.
struct Progress {
    callback: Callback<gk_compression_sample>,
    every: u64,
}

impl Observer for Progress {
    fn step(&mut self, scene: &crate::dem::scene::Scene, s: &Sample) -> crate::Result<()> {
        if !self.callback.is_set() || scene.steps % self.every.max(1) != 0 {
            return Ok(());
        }
        if self.callback.call(&s.into()) {
            return Err(GkError::Cancelled(format!(
                "the progress callback stopped the compression at step {}",
                s.step
            )));
        }
        Ok(())
    }
}

unsafe fn copy_grains(
    grains: *const *const gk_polyhedron,
    count: usize,
) -> Result<Vec<Polyhedron>, FfiError> {
    slice(grains, count, "grains")?
        .iter()
        .map(|&g| deref(g, "grains[i]").map(|g| g.inner.clone()))
        .collect()
}

/// Ouhbi et al. (2017)'s compression test of `count` grains (`gk_grain_prepare` makes them; SI units):
/// the cell, the deposited initial state, then the upper plate pushed to equilibrium under
/// the energy audit. `progress` (NULL: none) is called with `user` every
/// `options->progress_every` steps and may stop the run (`GK_ERR_CANCELLED`). The result
/// goes to `*out`; when `scene` is non-NULL, `*scene` receives the final scene as a new
/// `gk_dem` (grains first, then the bottom and upper plates; free with `gk_dem_free`), or
/// NULL on failure. The grains are copied; the caller keeps them.
#[no_mangle]
pub unsafe extern "C" fn gk_compression_run(
    grains: *const *const gk_polyhedron,
    count: usize,
    options: *const gk_compression_options,
    progress: gk_compression_progress,
    user: *mut c_void,
    out: *mut gk_compression_result,
    scene: *mut *mut gk_dem,
) -> gk_status {
    put_optional(scene, std::ptr::null_mut());
    boundary(|| {
        let o = deref(options, "options")?;
        let setup = setup(o)?;
        let bodies = copy_grains(grains, count)?;
        deref(out, "out")?;
        let mut observer = Progress {
            callback: Callback::new(progress, user),
            every: o.progress_every,
        };
        let t = protocols::compression_test(bodies, &setup, &mut observer)?;
        put(out, compression_result(&t), "out")?;
        if !scene.is_null() {
            let final_scene = gk_dem {
                inner: t.scene,
                series: None,
            };
            store_handle(scene, final_scene)?;
        }
        Ok(())
    })
}

/// What `gk_compression_deposit` gives: the cell and the deposition.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_deposition_result {
    pub grains: usize,
    /// The cell: its side (m), the upper plate's force (N), the grains' mean
    /// volume-equivalent diameter (m).
    pub section: f64,
    pub force: f64,
    pub mean_diameter: f64,
    /// The upper plate's mass M = F T²/2H0 (kg) and the initial height H0 between the
    /// plates (m).
    pub plate_mass: f64,
    pub height: f64,
    /// The deposited spheres (`GK_INITIAL_SPHERES`; 0 for the lattice): their solid fraction,
    /// whether they came to rest before the time limit, the simulated time and steps.
    pub sphere_solid_fraction: f64,
    pub settled: bool,
    pub time: f64,
    pub steps: u64,
    /// Wall seconds.
    pub seconds: f64,
}

/// The initial state `gk_compression_run` compresses, alone: the cell sized to the grains,
/// the circumscribed spheres deposited under gravity and each replaced by its grain (or the
/// lattice), between the fixed bottom plate (wall 0) and the upper plate (wall 1, pushed by
/// the force, no gravity). `*scene` receives it as a new `gk_dem` (free with `gk_dem_free`),
/// or NULL on failure; `*out` (may be NULL) the cell and the deposition's report. Stepping
/// the scene with `gk_dem_step` runs the compression. The grains are copied.
#[no_mangle]
pub unsafe extern "C" fn gk_compression_deposit(
    grains: *const *const gk_polyhedron,
    count: usize,
    options: *const gk_compression_options,
    out: *mut gk_deposition_result,
    scene: *mut *mut gk_dem,
) -> gk_status {
    put_optional(scene, std::ptr::null_mut());
    boundary(|| {
        let setup = setup(deref(options, "options")?)?;
        deref(scene as *const *mut gk_dem, "scene")?;
        let d = protocols::deposit(copy_grains(grains, count)?, &setup)?;
        if !out.is_null() {
            let s = &d.scene;
            let height = s.walls[1].origin[2] - s.walls[0].origin[2];
            let mass = match s.walls[1].motion {
                WallMotion::Pushed { mass, .. } => mass,
                WallMotion::Fixed => 0.0,
            };
            let dep = d.deposit.iter().next();
            put(
                out,
                gk_deposition_result {
                    grains: s.grains.len(),
                    section: d.options.section[0],
                    force: d.options.force,
                    mean_diameter: d.cell.diameter,
                    plate_mass: mass,
                    height,
                    sphere_solid_fraction: dep.map_or(0.0, |x| x.solid_fraction),
                    settled: dep.is_some_and(|x| x.settled),
                    time: dep.map_or(0.0, |x| x.time),
                    steps: dep.map_or(0, |x| x.steps),
                    seconds: d.seconds,
                },
                "out",
            )?;
        }
        store_handle(
            scene,
            gk_dem {
                inner: d.scene,
                series: None,
            },
        )
    })
}

/// The initial state `gk_compression_run` would compress, written as an LMGC90 deck: the
/// DATBOX folder `datbox` (created), with `command.py` (the same compression in LMGC90's
/// chipy) and `gen_sample.py` beside it. Files are written atomically.
#[no_mangle]
pub unsafe extern "C" fn gk_compression_export_lmgc90(
    grains: *const *const gk_polyhedron,
    count: usize,
    options: *const gk_compression_options,
    datbox: *const c_char,
) -> gk_status {
    boundary(|| {
        let setup = setup(deref(options, "options")?)?;
        let dir = path(datbox, "datbox")?;
        protocols::lmgc90_deck(copy_grains(grains, count)?, &setup, &dir)?;
        Ok(())
    })
}

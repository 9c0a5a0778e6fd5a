//! LMGC90 decks across the C boundary (`crate::protocols::deck_run`): a DATBOX folder (and
//! the state an LMGC90 run reached) as a `gk_dem` scene to step (`gk_lmgc90_read`), or run
//! for a number of steps under the energy audit with a progress callback that can cancel
//! (`gk_lmgc90_run`), as `grainkit dem run` runs it.

use super::args::{deref, optional, path, put, put_optional, Callback};
use super::boundary::{boundary, new_handle, store_handle};
use super::dem::gk_dem;
use super::protocols::gk_packing;
use super::status::{gk_status, invalid, FfiError};
use crate::dem::broad::PeriodicCell;
use crate::dem::contact::PointRule;
use crate::dem::lmgc90::convert::{scene_from_deck, RunOptions};
use crate::dem::scene::Scene;
use crate::dem::solver::NlgsOptions;
use crate::error::GkError;
use crate::protocols::{self, DeckObserver, DeckSample};
use std::ffi::{c_char, c_void};
use std::path::PathBuf;

/// Contact points: vertices within 1e-3 of the larger bounding radius of each support plane
/// (grainkit's rule).
pub const GK_POINTS_GRAINKIT: u32 = 0;
/// Contact points: LMGC90's PRPRx Cundall rule (within ν·ℓ of the common plane,
/// ν = `cundall_neighbor`), what LMGC90's own run of the deck detects.
pub const GK_POINTS_LMGC90: u32 = 1;

/// How a deck is run (LMGC90 takes these from its computation script, not the DATBOX).
/// `gk_lmgc90_options_default` fills LMGC90's reference run.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_lmgc90_options {
    /// Time step (s), θ of the Moreau–Jean scheme, NLGS tolerance and iteration cap.
    pub dt: f64,
    pub theta: f64,
    pub tolerance: f64,
    pub max_iterations: usize,
    /// `GK_POINTS_GRAINKIT` or `GK_POINTS_LMGC90`, and ν of the latter.
    pub contact_points: u32,
    pub cundall_neighbor: f64,
    /// Non-zero: `gravity` (m/s²) replaces the deck's (BULK_BEHAV.DAT).
    pub override_gravity: u32,
    pub gravity: [f64; 3],
    /// Periods in x and y, as chipy's SetPeriodicCondition; both 0: not periodic.
    pub period: [f64; 2],
}

/// LMGC90's reference run: dt = 1e-4 s, θ = 0.5, NLGS 1.666e-5 / 1000 iterations,
/// grainkit's contact points (ν = 0.1 for LMGC90's), the deck's gravity, no periodic cell.
#[no_mangle]
pub unsafe extern "C" fn gk_lmgc90_options_default(out: *mut gk_lmgc90_options) -> gk_status {
    boundary(|| {
        let s = RunOptions::default();
        let PointRule::Cundall { neighbor } = PointRule::LMGC90 else {
            return Err(invalid("LMGC90's point rule has no neighbour distance"));
        };
        put(
            out,
            gk_lmgc90_options {
                dt: s.solver.dt,
                theta: s.solver.theta,
                tolerance: s.solver.tolerance,
                max_iterations: s.solver.max_iterations,
                contact_points: GK_POINTS_GRAINKIT,
                cundall_neighbor: neighbor,
                override_gravity: 0,
                gravity: [0.0; 3],
                period: [0.0; 2],
            },
            "out",
        )
    })
}

/// The library's settings from the C ones (NULL: the defaults; the library checks values).
unsafe fn settings(s: *const gk_lmgc90_options) -> Result<RunOptions, FfiError> {
    let Some(s) = optional(s) else {
        return Ok(RunOptions::default());
    };
    let points = match s.contact_points {
        GK_POINTS_GRAINKIT => PointRule::GRAINKIT,
        GK_POINTS_LMGC90 => PointRule::Cundall {
            neighbor: s.cundall_neighbor,
        },
        k => {
            return Err(invalid(format!(
                "contact_points {k} is not a GK_POINTS_ value"
            )))
        }
    };
    Ok(RunOptions {
        solver: NlgsOptions {
            dt: s.dt,
            theta: s.theta,
            tolerance: s.tolerance,
            max_iterations: s.max_iterations,
            ..RunOptions::default().solver
        },
        points,
        gravity: (s.override_gravity != 0).then_some(s.gravity),
        cell: PeriodicCell::from_periods(s.period)?,
    })
}

unsafe fn deck_paths(
    datbox: *const c_char,
    dof: *const c_char,
) -> Result<(PathBuf, Option<PathBuf>), FfiError> {
    let dir = path(datbox, "datbox")?;
    let dof = if dof.is_null() {
        None
    } else {
        Some(path(dof, "dof")?)
    };
    Ok((dir, dof))
}

/// The deck in the DATBOX folder `datbox` as a scene: its POLYR bodies with no driven dofs
/// are the grains (in the deck's order), POLYR bodies with all six dofs held are fixed
/// grains, its PLANx plates the walls (in the deck's order; a plate driven by a constant
/// force along its normal is a pushed wall). `dof` (NULL: DATBOX/DOF.INI) is a DOF file to
/// start from instead (LMGC90's OUTBOX/DOF.LAST or a DOF.OUT.n). `settings` NULL: the
/// defaults. Step it with `gk_dem_step`; free with `gk_dem_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_lmgc90_read(
    datbox: *const c_char,
    dof: *const c_char,
    settings: *const gk_lmgc90_options,
    out: *mut *mut gk_dem,
) -> gk_status {
    new_handle(out, || {
        let s = self::settings(settings)?;
        let (dir, dof) = deck_paths(datbox, dof)?;
        let deck = protocols::read_deck(&dir, dof.as_deref())?;
        Ok(gk_dem {
            inner: scene_from_deck(&deck, &s)?.scene,
            series: None,
        })
    })
}

/// One step of a deck run, as the progress callback sees it.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_lmgc90_sample {
    pub step: u64,
    pub time: f64,
    /// Kinetic energy and the external forces' work since the start (J).
    pub kinetic_energy: f64,
    pub work: f64,
    pub grain_grain_points: usize,
    pub grain_wall_points: usize,
    pub nlgs_iterations: usize,
}

impl From<&DeckSample> for gk_lmgc90_sample {
    fn from(s: &DeckSample) -> Self {
        gk_lmgc90_sample {
            step: s.step,
            time: s.time,
            kinetic_energy: s.kinetic_energy,
            work: s.work,
            grain_grain_points: s.grain_grain_points,
            grain_wall_points: s.grain_wall_points,
            nlgs_iterations: s.nlgs_iterations,
        }
    }
}

/// A deck run's progress callback: called with a step's sample and the caller's `user`
/// pointer; a non-zero return stops the run (`GK_ERR_CANCELLED`). The sample is valid
/// during the call.
#[allow(non_camel_case_types)]
pub type gk_lmgc90_progress =
    Option<unsafe extern "C" fn(sample: *const gk_lmgc90_sample, user: *mut c_void) -> i32>;

/// What `gk_lmgc90_run` gives.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_lmgc90_result {
    pub bodies: usize,
    pub grains: usize,
    pub walls: usize,
    pub steps: u64,
    pub time: f64,
    /// The energy audit: kinetic energy at the end, the external forces' work, and the
    /// largest excess of kinetic energy over its initial value plus that work (J; ≤ 0 up to
    /// round-off: the run fails otherwise).
    pub kinetic_energy: f64,
    pub external_work: f64,
    pub energy_excess: f64,
    /// A compression deck (grains between a bottom plate and an upper one, at least one
    /// step): non-zero, and its packing by the last step's loads and by the loads averaged
    /// over the last 0.02 s.
    pub has_packing: u32,
    pub last: gk_packing,
    pub window: gk_packing,
    /// Wall seconds of the steps; contact points and NLGS iterations per step.
    pub seconds: f64,
    pub contact_points_per_step: f64,
    pub nlgs_iterations_per_step: f64,
}

/// The C callback as an observer of the library's run.
struct Progress(Callback<gk_lmgc90_sample>);

impl DeckObserver for Progress {
    fn step(&mut self, _: &Scene, s: &DeckSample) -> crate::Result<()> {
        if self.0.call(&s.into()) {
            return Err(GkError::Cancelled(format!(
                "the progress callback stopped the deck run at step {}",
                s.step
            )));
        }
        Ok(())
    }
}

/// Runs the deck in `datbox` (and `dof`, as `gk_lmgc90_read`) for `steps` steps with
/// `settings` (NULL: the defaults) under the energy audit, as `grainkit dem run` does.
/// `progress` (NULL: none) is called with `user` after every step and may stop the run
/// (`GK_ERR_CANCELLED`). The result goes to `*out`; when `scene` is non-NULL, `*scene`
/// receives the final scene as a new `gk_dem` (free with `gk_dem_free`), or NULL on failure.
#[no_mangle]
pub unsafe extern "C" fn gk_lmgc90_run(
    datbox: *const c_char,
    dof: *const c_char,
    settings: *const gk_lmgc90_options,
    steps: u64,
    progress: gk_lmgc90_progress,
    user: *mut c_void,
    out: *mut gk_lmgc90_result,
    scene: *mut *mut gk_dem,
) -> gk_status {
    put_optional(scene, std::ptr::null_mut());
    boundary(|| {
        let s = self::settings(settings)?;
        let (dir, dof) = deck_paths(datbox, dof)?;
        deref(out, "out")?;
        let deck = protocols::read_deck(&dir, dof.as_deref())?;
        let mut observer = Progress(Callback::new(progress, user));
        let r = protocols::run_deck(&deck, &s, steps, &mut observer)?;
        let n = steps.max(1) as f64;
        let sc = &r.scene.scene;
        put(
            out,
            gk_lmgc90_result {
                bodies: deck.bodies.len(),
                grains: sc.grains.len(),
                walls: sc.walls.len(),
                steps: sc.steps,
                time: sc.time,
                kinetic_energy: r.kinetic_energy,
                external_work: r.external_work,
                energy_excess: r.energy_excess,
                has_packing: r.packing.is_some() as u32,
                last: r.packing.iter().map(Into::into).next().unwrap_or_default(),
                window: r.window.iter().map(Into::into).next().unwrap_or_default(),
                seconds: r.seconds,
                contact_points_per_step: r.contact_points as f64 / n,
                nlgs_iterations_per_step: r.nlgs_iterations as f64 / n,
            },
            "out",
        )?;
        if !scene.is_null() {
            store_handle(
                scene,
                gk_dem {
                    inner: r.scene.scene,
                    series: None,
                },
            )?;
        }
        Ok(())
    })
}

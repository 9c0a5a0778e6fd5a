//! The whole chain across the C boundary (`crate::protocols::pipeline`): scans or closed
//! surfaces in, a `gk_pipeline` handle out (`gk_pipeline_run`), whose parts are handed out
//! by getters: the run's numbers and its compression test (`gk_pipeline_result`), the POD
//! model, every mesh of every stage, the KS tables, the warnings, the DEM scenes and the
//! LMGC90 deck of the initial state.

use super::args::{copy_out, deref, path, put, slice, Callback};
use super::boundary::{boundary, free_handle, new_handle};
use super::cloud::gk_cloud;
use super::dem::gk_dem;
use super::descriptors::{gk_ks_row, ks_rows};
use super::mesh::gk_mesh;
use super::pod::gk_pod_model;
use super::protocols::{compression_result, gk_compression_options, gk_compression_result};
use super::status::{gk_status, invalid, FfiError};
use crate::dem::compression::{Cell, CompressionOptions, Sample};
use crate::dem::scene::Scene;
use crate::error::GkError;
use crate::protocols::compression_test::Observer;
use crate::protocols::pipeline::{
    pipeline, GrainInput, Pipeline, PipelineObserver, PipelineOptions, Stage,
};
use std::ffi::{c_char, c_void};

/// Opaque result of a pipeline run: every stage's output. Read-only once made; the getters
/// may be called from several threads at once.
#[allow(non_camel_case_types)]
pub struct gk_pipeline {
    inner: Pipeline,
}

/// `gk_pipeline_event::stage` values, in the order the stages run.
pub const GK_PIPELINE_STAGE_SURFACES: u32 = 0;
pub const GK_PIPELINE_STAGE_POD: u32 = 1;
pub const GK_PIPELINE_STAGE_GENERATION: u32 = 2;
pub const GK_PIPELINE_STAGE_DESCRIPTORS: u32 = 3;
pub const GK_PIPELINE_STAGE_GENERATORS: u32 = 4;
pub const GK_PIPELINE_STAGE_MESHING: u32 = 5;
pub const GK_PIPELINE_STAGE_DEM: u32 = 6;

/// `gk_pipeline_mesh` populations.
/// The input grains' closed surfaces in their principal frames (mesh units).
pub const GK_PIPELINE_SURFACES: u32 = 0;
/// The scanned grains' star meshes at every mode, and at the k modes generation used.
pub const GK_PIPELINE_SCANNED: u32 = 1;
pub const GK_PIPELINE_SCANNED_K: u32 = 2;
/// The generated grains' star meshes.
pub const GK_PIPELINE_GENERATED: u32 = 3;
/// The DEM grains: each meshed generated grain's convex hull (mesh units, not metres).
pub const GK_PIPELINE_DEM_GRAINS: u32 = 4;

/// The pipeline's settings (`gk_pipeline_options_default` fills the library's defaults).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_pipeline_options {
    /// Isotropic directions of the radii (Ouhbi et al. 2017: d ≈ 800).
    pub directions: usize,
    /// Generation uses the fewest modes k with ε(k) at most this, in (0, 1).
    pub error_level: f64,
    /// Grains generated; 0: as many as usable inputs, and at least `dem_grains`.
    pub generated: usize,
    /// Generated grains meshed and compressed (≥ 2).
    pub dem_grains: usize,
    pub seed: u64,
    /// Non-zero: run the four generators side by side on the model.
    pub compare_generators: i32,
    /// A time-series row is kept every this many DEM steps.
    pub sample_every: u64,
    /// The compression test; its `section` and `force` must be 0 (the cell is sized to the
    /// meshed grains). `progress_every` sets how often the callback sees a DEM step.
    pub compression: gk_compression_options,
}

/// The library's defaults: 800 directions, ε ≤ 5 %, 40 DEM grains, seed 1, the generators
/// compared, a time-series row every 10 steps, `gk_compression_options_default`'s test with
/// a 3 s time limit and progress every 100 steps.
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_options_default(out: *mut gk_pipeline_options) -> gk_status {
    boundary(|| {
        let d = PipelineOptions::default();
        let mut compression = gk_compression_options::from(&d.compression);
        compression.progress_every = 100;
        put(
            out,
            gk_pipeline_options {
                directions: d.directions,
                error_level: d.error_level,
                generated: d.generated.unwrap_or(0),
                dem_grains: d.dem_grains,
                seed: d.seed,
                compare_generators: d.compare_generators.into(),
                sample_every: d.sample_every,
                compression,
            },
            "out",
        )
    })
}

/// The library's options from the C ones (the library checks the values).
fn pipeline_options(o: &gk_pipeline_options) -> Result<PipelineOptions, FfiError> {
    let setup = super::protocols::setup(&o.compression)?;
    if setup.section.is_some() || setup.force.is_some() {
        return Err(invalid(
            "the pipeline sizes the cell to its grains: compression.section and \
             compression.force must be 0",
        ));
    }
    Ok(PipelineOptions {
        directions: o.directions,
        error_level: o.error_level,
        generated: (o.generated != 0).then_some(o.generated),
        dem_grains: o.dem_grains,
        seed: o.seed,
        compare_generators: o.compare_generators != 0,
        sample_every: o.sample_every,
        compression: setup.options,
        ..PipelineOptions::default()
    })
}

/// What the progress callback sees: a stage starting (`step` 0, `items` its grains), or a
/// step of the DEM stage (`step` > 0, the simulated `time`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_pipeline_event {
    /// A `GK_PIPELINE_STAGE_*` value.
    pub stage: u32,
    pub items: usize,
    pub step: u64,
    pub time: f64,
}

/// A progress callback: called on the calling thread with an event and the caller's `user`
/// pointer; a non-zero return stops the run (`GK_ERR_CANCELLED`). The event is valid during
/// the call.
#[allow(non_camel_case_types)]
pub type gk_pipeline_progress =
    Option<unsafe extern "C" fn(event: *const gk_pipeline_event, user: *mut c_void) -> i32>;

struct Progress {
    callback: Callback<gk_pipeline_event>,
    every: u64,
}

impl Progress {
    fn send(&self, e: gk_pipeline_event) -> crate::Result<()> {
        if self.callback.call(&e) {
            return Err(GkError::Cancelled(format!(
                "the progress callback stopped the pipeline at stage {} (step {})",
                e.stage, e.step
            )));
        }
        Ok(())
    }
}

impl Observer for Progress {
    fn initial(&mut self, _: &Scene, _: &CompressionOptions, _: &Cell) -> crate::Result<()> {
        Ok(())
    }
    fn step(&mut self, scene: &Scene, s: &Sample) -> crate::Result<()> {
        if !self.callback.is_set() || scene.steps % self.every.max(1) != 0 {
            return Ok(());
        }
        self.send(gk_pipeline_event {
            stage: GK_PIPELINE_STAGE_DEM,
            items: 0,
            step: s.step,
            time: s.time,
        })
    }
}

impl PipelineObserver for Progress {
    fn stage(&mut self, stage: Stage, items: usize) -> crate::Result<()> {
        self.send(gk_pipeline_event {
            stage: stage.index() as u32,
            items,
            step: 0,
            time: 0.0,
        })
    }
}

/// Ouhbi et al. (2017)'s whole chain on `n_scans` scans (point clouds: outliers removed,
/// surfaces reconstructed) followed by `n_surfaces` closed surfaces (used as they are), in
/// that order as the inputs: surfaces in their principal frames → POD → generation →
/// descriptors and KS → the meshing chain → the compression test. Either array may be NULL
/// when its count is 0; at least 3 inputs must give surfaces (the others are left out, and
/// counted in `gk_pipeline_result::skipped`). `progress` (NULL: none) is called with `user`
/// as each stage starts and every `options->compression.progress_every` DEM steps, and may
/// stop the run (`GK_ERR_CANCELLED`). On success `*out` receives a new `gk_pipeline` the
/// caller owns (free with `gk_pipeline_free`); the inputs are copied, the caller keeps them.
#[no_mangle]
#[allow(clippy::too_many_arguments)] // two input arrays, options, a callback and its pointer
pub unsafe extern "C" fn gk_pipeline_run(
    scans: *const *const gk_cloud,
    n_scans: usize,
    surfaces: *const *const gk_mesh,
    n_surfaces: usize,
    options: *const gk_pipeline_options,
    progress: gk_pipeline_progress,
    user: *mut c_void,
    out: *mut *mut gk_pipeline,
) -> gk_status {
    new_handle(out, || {
        let c = deref(options, "options")?;
        let o = pipeline_options(c)?;
        let mut inputs = Vec::with_capacity(n_scans.saturating_add(n_surfaces));
        if n_scans > 0 {
            for &s in slice(scans, n_scans, "scans")? {
                inputs.push(GrainInput::Scan(deref(s, "scans[i]")?.inner.clone()));
            }
        }
        if n_surfaces > 0 {
            for &m in slice(surfaces, n_surfaces, "surfaces")? {
                inputs.push(GrainInput::Surface(deref(m, "surfaces[i]")?.inner.clone()));
            }
        }
        let mut observer = Progress {
            callback: Callback::new(progress, user),
            every: c.compression.progress_every,
        };
        Ok(gk_pipeline {
            inner: pipeline(&inputs, &o, &mut observer, &|| {})?,
        })
    })
}

/// What a pipeline run gave, in numbers.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_pipeline_result {
    /// Inputs given, inputs whose surface failed (left out), and the grains the POD holds.
    pub inputs: usize,
    pub skipped: usize,
    pub grains: usize,
    /// The POD: its directions, δ1 (the first mode's share), the modes k generation used
    /// and ε(k), the kernel bandwidth multiplier.
    pub directions: usize,
    pub delta1: f64,
    pub modes: usize,
    pub epsilon_k: f64,
    pub multiplier: f64,
    /// Grains generated; DEM grains meshed and compressed, generated grains the meshing
    /// chain failed on; the meshing chain's mean relative Hausdorff distance (last
    /// decimation to the subdivided surface).
    pub generated: usize,
    pub dem_grains: usize,
    pub unmeshed: usize,
    pub hausdorff_mean: f64,
    /// Warnings (`gk_pipeline_warning` reads them).
    pub warnings: usize,
    /// The compression test.
    pub compression: gk_compression_result,
}

/// The run's numbers and its compression test.
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_info(
    p: *const gk_pipeline,
    out: *mut gk_pipeline_result,
) -> gk_status {
    boundary(|| {
        let p = &deref(p, "p")?.inner;
        let m = &p.model;
        let h: Vec<f64> = p.chains.iter().map(|c| c.hausdorff_last).collect();
        put(
            out,
            gk_pipeline_result {
                inputs: p.surfaces.len() + p.skipped.len(),
                skipped: p.skipped.len(),
                grains: p.surfaces.len(),
                directions: m.dimension(),
                delta1: m.delta1(),
                modes: p.modes,
                epsilon_k: m.epsilon(p.modes),
                multiplier: p.multiplier,
                generated: p.generated.len(),
                dem_grains: p.chains.len(),
                unmeshed: p.unmeshed.len(),
                hausdorff_mean: h.iter().sum::<f64>() / h.len().max(1) as f64,
                warnings: p.warnings.len(),
                compression: compression_result(&p.compression),
            },
            "out",
        )
    })
}

/// A copy of the run's POD model as a new `gk_pod_model` (free with `gk_pod_model_free`).
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_model(
    p: *const gk_pipeline,
    out: *mut *mut gk_pod_model,
) -> gk_status {
    new_handle(out, || {
        let p = &deref(p, "p")?.inner;
        Ok(gk_pod_model {
            inner: p.model.clone(),
            triangles: p.quadrature.triangles.clone().into(),
        })
    })
}

/// The number of meshes of a population (a `GK_PIPELINE_*` value) in `*count`.
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_mesh_count(
    p: *const gk_pipeline,
    population: u32,
    count: *mut usize,
) -> gk_status {
    boundary(|| {
        let n = meshes(&deref(p, "p")?.inner, population)?.len();
        put(count, n, "count")
    })
}

/// Mesh `index` of a population (a `GK_PIPELINE_*` value) as a new `gk_mesh` (free with
/// `gk_mesh_free`).
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_mesh(
    p: *const gk_pipeline,
    population: u32,
    index: usize,
    out: *mut *mut gk_mesh,
) -> gk_status {
    new_handle(out, || {
        let all = meshes(&deref(p, "p")?.inner, population)?;
        let m = all.get(index).ok_or_else(|| {
            invalid(format!(
                "mesh {index} of population {population}, which holds {}",
                all.len()
            ))
        })?;
        Ok(gk_mesh {
            inner: (*m).clone(),
        })
    })
}

fn meshes(p: &Pipeline, population: u32) -> Result<Vec<&crate::TriMesh>, FfiError> {
    Ok(match population {
        GK_PIPELINE_SURFACES => p.surfaces.iter().map(|s| &s.mesh).collect(),
        GK_PIPELINE_SCANNED => p.scanned.iter().collect(),
        GK_PIPELINE_SCANNED_K => p.scanned_k.iter().collect(),
        GK_PIPELINE_GENERATED => p.generated.iter().collect(),
        GK_PIPELINE_DEM_GRAINS => p.chains.iter().map(|c| &c.hull).collect(),
        k => {
            return Err(invalid(format!(
                "population {k} is not a GK_PIPELINE_ value"
            )))
        }
    })
}

/// The KS table of the generated grains against the scanned grains at k modes
/// (`all_modes` 0: the population the estimate models) or with every mode (non-zero: the
/// truncation included). Rows go to `rows` (room for `capacity`; NULL: only `*count` is
/// set), their number to `*count`, at most `GK_KS_ROWS_MAX`.
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_ks(
    p: *const gk_pipeline,
    all_modes: i32,
    rows: *mut gk_ks_row,
    capacity: usize,
    count: *mut usize,
) -> gk_status {
    boundary(|| {
        let p = &deref(p, "p")?.inner;
        let table = if all_modes != 0 {
            &p.ks_all_modes
        } else {
            &p.ks
        };
        copy_out(&ks_rows(table), rows, capacity, count)
    })
}

/// Warning `index` (< `gk_pipeline_result::warnings`) as a NUL-terminated UTF-8 sentence in
/// `buf` (room for `capacity` bytes; NULL: only `*length` is set); `*length` is its size in
/// bytes with the NUL.
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_warning(
    p: *const gk_pipeline,
    index: usize,
    buf: *mut c_char,
    capacity: usize,
    length: *mut usize,
) -> gk_status {
    boundary(|| {
        let w = &deref(p, "p")?.inner.warnings;
        let text = w
            .get(index)
            .ok_or_else(|| invalid(format!("warning {index} of a run with {}", w.len())))?;
        let bytes: Vec<c_char> = text
            .bytes()
            .chain(std::iter::once(0))
            .map(|b| b as c_char)
            .collect();
        copy_out(&bytes, buf, capacity, length)
    })
}

/// The DEM scene as a new `gk_dem` (free with `gk_dem_free`): the initial state before the
/// compression (`initial` non-zero; the LMGC90 deck's) or the final one. Grains first
/// (metres), then the bottom and upper plates.
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_scene(
    p: *const gk_pipeline,
    initial: i32,
    out: *mut *mut gk_dem,
) -> gk_status {
    new_handle(out, || {
        let p = &deref(p, "p")?.inner;
        let scene = if initial != 0 {
            &p.initial
        } else {
            &p.compression.scene
        };
        Ok(gk_dem {
            inner: scene.clone(),
            series: None,
        })
    })
}

/// The DEM initial state as an LMGC90 deck: the DATBOX folder `datbox` (created), with
/// `command.py` (the same compression in LMGC90) and `gen_sample.py` beside it.
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_export_lmgc90(
    p: *const gk_pipeline,
    datbox: *const c_char,
) -> gk_status {
    boundary(|| {
        let p = &deref(p, "p")?.inner;
        p.write_lmgc90(&path(datbox, "datbox")?)?;
        Ok(())
    })
}

/// Releases a pipeline run (NULL is accepted).
#[no_mangle]
pub unsafe extern "C" fn gk_pipeline_free(p: *mut gk_pipeline) {
    free_handle(p)
}

//! The generation study across the C boundary (`crate::study::generation`): a population's
//! POD model prepared once (`gk_generation_study_new`), one cell per call (k modes, a
//! generator, a seed: the twelve descriptors' KS tests against the scanned grains at k and at
//! all modes, and the nearest-neighbour test for copies), and the verdict over a group of
//! seeds (`gk_generation_summarize`).

use super::args::{deref, put, slice};
use super::boundary::{boundary, free_handle, new_handle};
use super::descriptors::{descriptor_name, GK_KS_ROWS_MAX};
use super::generate::{GK_KERNEL_GAUSSIAN, GK_KERNEL_PLOM, GK_KERNEL_SOIZE, GK_KERNEL_SOIZE_FACES};
use super::pod::gk_pod_model;
use super::status::{gk_status, invalid, FfiError};
use crate::study::generation::{
    summarize, Cell, Comparison, Distinctness, GenerationStudy, Method, DESCRIPTORS,
};
use std::ffi::c_char;

/// Opaque prepared population: a copy of the model, its star-mesh triangulation and the
/// descriptors of its training grains (at all modes, and at each k a cell asked for).
/// Cells may be computed from several threads at once on one handle.
#[allow(non_camel_case_types)]
pub struct gk_generation_study {
    inner: GenerationStudy,
}

/// One descriptor's comparison in a generation cell.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_generation_row {
    /// The descriptor's name (NUL-terminated), as `gk_ks_row::descriptor`.
    pub descriptor: [c_char; 32],
    /// KS D and p: generated grains against the scanned grains reconstructed at k modes.
    pub d_k: f64,
    pub p_k: f64,
    /// KS D and p: generated grains against the scanned grains with every mode.
    pub d_all: f64,
    pub p_all: f64,
    /// Generated / scanned-at-k mean and standard deviation.
    pub mean_ratio: f64,
    pub sd_ratio: f64,
}

/// How far the generated grains lie from the scanned ones (Euclidean distances between k
/// POD coefficients, the quadrature-weighted L² distance of the radius functions).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_generation_distinctness {
    /// Median over scanned grains of the distance to the nearest other scanned grain.
    pub scanned_median: f64,
    /// Smallest and median over generated grains of the distance to the nearest scanned one.
    pub generated_min: f64,
    pub generated_median: f64,
    /// Share of generated grains nearer a scanned grain than half `scanned_median` (copies);
    /// in a summary, the largest share over the seeds.
    pub copies: f64,
}

/// One cell of the study: a population, k, a generator and a seed.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_generation_cell {
    /// Training grains N, modes k, generated grains.
    pub grains: usize,
    pub modes: usize,
    pub generated: usize,
    /// The generator, a `GK_KERNEL_*` value.
    pub kernel: u32,
    pub seed: u64,
    /// The twelve descriptors, in `gk_descriptors`' order.
    pub rows: [gk_generation_row; GK_KS_ROWS_MAX],
    pub distinctness: gk_generation_distinctness,
}

/// The verdict on a group of cells (one population, k and generator, several seeds): the
/// medians over the seeds, and the bar every descriptor must clear.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_generation_verdict {
    pub grains: usize,
    pub modes: usize,
    pub kernel: u32,
    pub seeds: usize,
    /// Per descriptor, the median of each statistic over the seeds.
    pub rows: [gk_generation_row; GK_KS_ROWS_MAX],
    /// Medians of the distances; `copies` the largest share over the seeds.
    pub distinctness: gk_generation_distinctness,
    /// Descriptors whose median p against the scanned grains at k exceeds 0.05.
    pub passing: usize,
    /// Median sd ratios of convexity and of the large-face count.
    pub convexity_sd: f64,
    pub large_faces_sd: f64,
    /// 1 when every descriptor passes, both sd ratios are within a factor 1.25 and no seed
    /// drew a copy; else 0.
    pub holds: u32,
}

fn method(kernel: u32) -> Result<Method, FfiError> {
    Ok(match kernel {
        GK_KERNEL_SOIZE => Method::Kde,
        GK_KERNEL_GAUSSIAN => Method::Gaussian,
        GK_KERNEL_PLOM => Method::Plom,
        GK_KERNEL_SOIZE_FACES => Method::KdeFaces,
        k => return Err(invalid(format!("unknown kernel {k}"))),
    })
}

fn kernel(m: Method) -> u32 {
    match m {
        Method::Kde => GK_KERNEL_SOIZE,
        Method::Gaussian => GK_KERNEL_GAUSSIAN,
        Method::Plom => GK_KERNEL_PLOM,
        Method::KdeFaces => GK_KERNEL_SOIZE_FACES,
    }
}

fn row(c: &Comparison) -> gk_generation_row {
    gk_generation_row {
        descriptor: descriptor_name(c.descriptor),
        d_k: c.d_k,
        p_k: c.p_k,
        d_all: c.d_all,
        p_all: c.p_all,
        mean_ratio: c.mean_ratio,
        sd_ratio: c.sd_ratio,
    }
}

fn rows(c: &[Comparison]) -> Result<[gk_generation_row; GK_KS_ROWS_MAX], FfiError> {
    let v: Vec<gk_generation_row> = c.iter().map(row).collect();
    v.try_into()
        .map_err(|_| invalid("a generation cell has one row per descriptor"))
}

fn distinctness(d: &Distinctness) -> gk_generation_distinctness {
    gk_generation_distinctness {
        scanned_median: d.scanned_median,
        generated_min: d.generated_min,
        generated_median: d.generated_median,
        copies: d.copies,
    }
}

/// A C cell back to the library's, its descriptors named by position.
fn cell_of(c: &gk_generation_cell) -> Result<Cell, FfiError> {
    let d = &c.distinctness;
    Ok(Cell {
        grains: c.grains,
        modes: c.modes,
        method: method(c.kernel)?,
        generated: c.generated,
        rows: c
            .rows
            .iter()
            .zip(DESCRIPTORS)
            .map(|(r, name)| Comparison {
                descriptor: name,
                d_k: r.d_k,
                p_k: r.p_k,
                d_all: r.d_all,
                p_all: r.p_all,
                mean_ratio: r.mean_ratio,
                sd_ratio: r.sd_ratio,
            })
            .collect(),
        distinctness: Distinctness {
            scanned_median: d.scanned_median,
            generated_min: d.generated_min,
            generated_median: d.generated_median,
            copies: d.copies,
        },
    })
}

/// Prepares the study of `model`'s training grains (the scanned grains): copies the model
/// and describes every training grain as a star mesh over the directions' triangulation.
/// Free with `gk_generation_study_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_generation_study_new(
    model: *const gk_pod_model,
    out: *mut *mut gk_generation_study,
) -> gk_status {
    new_handle(out, || {
        let m = deref(model, "model")?;
        let triangles = m.triangles()?.to_vec();
        Ok(gk_generation_study {
            inner: GenerationStudy::new(m.inner.clone(), triangles)?,
        })
    })
}

/// Releases a prepared study. NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn gk_generation_study_free(study: *mut gk_generation_study) {
    free_handle(study)
}

/// One cell into `*out`: `generated` grains (≥ 2) drawn at `modes` = k modes (1 ≤ k ≤ the
/// model's) by `kernel` (`GK_KERNEL_*`, default bandwidth, PLoM at its defaults and only for
/// k < N − 1) from population `seed`, described and compared with the training grains at k
/// and at all modes. The same arguments give the same cell, whatever the thread count.
#[no_mangle]
pub unsafe extern "C" fn gk_generation_study_cell(
    study: *const gk_generation_study,
    modes: usize,
    kernel: u32,
    generated: usize,
    seed: u64,
    out: *mut gk_generation_cell,
) -> gk_status {
    boundary(|| {
        let s = &deref(study, "study")?.inner;
        deref(out, "out")?;
        let c = s.cell(modes, method(kernel)?, generated, Default::default(), seed)?;
        let cell = gk_generation_cell {
            grains: c.grains,
            modes: c.modes,
            generated: c.generated,
            kernel: self::kernel(c.method),
            seed,
            rows: rows(&c.rows)?,
            distinctness: distinctness(&c.distinctness),
        };
        put(out, cell, "out")
    })
}

/// The verdict over `count` cells (≥ 1) of one group (the same training grains N, k and
/// kernel; typically several seeds): medians per statistic, the largest share of copies, and
/// the bar (every descriptor's median p_k > 0.05, convexity's and the large-face count's sd
/// ratios within a factor 1.25, no copies).
#[no_mangle]
pub unsafe extern "C" fn gk_generation_summarize(
    cells: *const gk_generation_cell,
    count: usize,
    out: *mut gk_generation_verdict,
) -> gk_status {
    boundary(|| {
        let c = slice(cells, count, "cells")?;
        deref(out, "out")?;
        let Some(first) = c.first() else {
            return Err(invalid("a summary needs at least one cell"));
        };
        if let Some(i) = c.iter().position(|x| {
            (x.grains, x.modes, x.kernel) != (first.grains, first.modes, first.kernel)
        }) {
            return Err(invalid(format!(
                "cells[{i}] is of another group (N, k, kernel) than cells[0]"
            )));
        }
        let group = c
            .iter()
            .map(|x| Ok((String::new(), x.seed, cell_of(x)?)))
            .collect::<Result<Vec<_>, FfiError>>()?;
        let s = summarize(&group)
            .pop()
            .ok_or_else(|| invalid("an empty group"))?;
        let summary = gk_generation_verdict {
            grains: s.grains,
            modes: s.modes,
            kernel: kernel(s.method),
            seeds: s.seeds,
            rows: rows(&s.rows)?,
            distinctness: distinctness(&s.distinctness),
            passing: s.bar.passing,
            convexity_sd: s.bar.convexity_sd,
            large_faces_sd: s.bar.large_faces_sd,
            holds: u32::from(s.bar.holds),
        };
        put(out, summary, "out")
    })
}

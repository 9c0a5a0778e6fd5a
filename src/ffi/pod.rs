//! `gk_pod_model`: POD shape models across the C boundary.

use super::args::{copy_out, deref, path, put, slice};
use super::boundary::{boundary, free_handle, new_handle};
use super::status::{gk_status, invalid, FfiError};
use crate::pod::{file, PodModel};
use std::ffi::c_char;

/// Opaque POD shape model (Ouhbi et al. 2017, §2).
#[allow(non_camel_case_types)]
pub struct gk_pod_model {
    pub(crate) inner: PodModel,
    /// The directions' spherical Delaunay triangulation, computed on first use.
    pub(crate) triangles: std::sync::OnceLock<Vec<[u32; 3]>>,
}

impl gk_pod_model {
    /// The star meshes' connectivity (the convex hull of the directions).
    pub(crate) fn triangles(&self) -> crate::error::Result<&[[u32; 3]]> {
        if let Some(t) = self.triangles.get() {
            return Ok(t);
        }
        let t = self.inner.star_triangles()?;
        Ok(self.triangles.get_or_init(|| t))
    }
}

unsafe fn out_model(
    out: *mut *mut gk_pod_model,
    f: impl FnOnce() -> Result<PodModel, FfiError>,
) -> gk_status {
    new_handle(out, || {
        Ok(gk_pod_model {
            inner: f()?,
            triangles: std::sync::OnceLock::new(),
        })
    })
}

/// Fits a model to `n_grains` × `n_directions` radii (row-major, grain by grain) on the unit
/// `directions` (3 doubles each) with quadrature `weights` (NULL: 4π/d each).
#[no_mangle]
pub unsafe extern "C" fn gk_pod_fit(
    radii: *const f64,
    n_grains: usize,
    directions: *const f64,
    weights: *const f64,
    n_directions: usize,
    out: *mut *mut gk_pod_model,
) -> gk_status {
    out_model(out, || {
        let total = n_grains
            .checked_mul(n_directions)
            .ok_or_else(|| invalid("sizes overflow"))?;
        let r = slice(radii, total, "radii")?;
        let d = slice(directions, 3 * n_directions, "directions")?;
        let w = if weights.is_null() {
            crate::sphere::quadrature::uniform_weights(n_directions)?
        } else {
            slice(weights, n_directions, "weights")?.to_vec()
        };
        let rows: Vec<Vec<f64>> = r
            .chunks_exact(n_directions.max(1))
            .map(|c| c.to_vec())
            .collect();
        let dirs = d.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        Ok(PodModel::fit(&rows, dirs, w)?)
    })
}

/// Loads a model file written by `gk_pod_save` or `grainkit pod fit`.
#[no_mangle]
pub unsafe extern "C" fn gk_pod_load(
    file: *const c_char,
    out: *mut *mut gk_pod_model,
) -> gk_status {
    out_model(out, || Ok(file::load(path(file, "path")?)?))
}

/// Saves a model (versioned little-endian binary with checksum; temporary file + rename).
#[no_mangle]
pub unsafe extern "C" fn gk_pod_save(model: *const gk_pod_model, file: *const c_char) -> gk_status {
    boundary(|| {
        Ok(file::save(
            path(file, "path")?,
            &deref(model, "model")?.inner,
        )?)
    })
}

/// Releases a model. NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn gk_pod_model_free(model: *mut gk_pod_model) {
    free_handle(model)
}

/// The former name of `gk_pod_model_free`, kept for programs linked against it.
#[no_mangle]
pub unsafe extern "C" fn gk_pod_free(model: *mut gk_pod_model) {
    free_handle(model)
}

/// Sizes: grains n, directions d, modes r = min(n, d); δ1 = ‖A‖/(√n‖r̄‖). Any pointer may be NULL.
#[no_mangle]
pub unsafe extern "C" fn gk_pod_info(
    model: *const gk_pod_model,
    grains: *mut usize,
    directions: *mut usize,
    modes: *mut usize,
    delta1: *mut f64,
) -> gk_status {
    boundary(|| {
        let m = &deref(model, "model")?.inner;
        if !grains.is_null() {
            put(grains, m.grains(), "grains")?;
        }
        if !directions.is_null() {
            put(directions, m.dimension(), "directions")?;
        }
        if !modes.is_null() {
            put(modes, m.singular_values.len(), "modes")?;
        }
        if !delta1.is_null() {
            put(delta1, m.delta1(), "delta1")?;
        }
        Ok(())
    })
}

/// Two-call copy of the singular values σ_1 ≥ σ_2 ≥ ….
#[no_mangle]
pub unsafe extern "C" fn gk_pod_singular_values(
    model: *const gk_pod_model,
    values: *mut f64,
    capacity: usize,
    count: *mut usize,
) -> gk_status {
    boundary(|| {
        copy_out(
            &deref(model, "model")?.inner.singular_values,
            values,
            capacity,
            count,
        )
    })
}

/// ε(k) = Σ_{l>k} σ_l² / Σ σ_l² into `*epsilon`.
#[no_mangle]
pub unsafe extern "C" fn gk_pod_epsilon(
    model: *const gk_pod_model,
    k: usize,
    epsilon: *mut f64,
) -> gk_status {
    boundary(|| put(epsilon, deref(model, "model")?.inner.epsilon(k), "epsilon"))
}

/// Training grain `grain` reconstructed with `k` modes into `radii` (d doubles).
#[no_mangle]
pub unsafe extern "C" fn gk_pod_reconstruct(
    model: *const gk_pod_model,
    grain: usize,
    k: usize,
    radii: *mut f64,
) -> gk_status {
    boundary(|| {
        let m = &deref(model, "model")?.inner;
        let r = m.try_reconstruct_grain(grain, k)?;
        if radii.is_null() {
            return Err(FfiError::Null("radii"));
        }
        copy_out(&r, radii, m.dimension(), &mut 0usize)
    })
}

/// Coefficients c = Vᵀ(r − r̄) of a grain given by its d radii, into `coefficients`
/// (r = min(n, d) doubles).
#[no_mangle]
pub unsafe extern "C" fn gk_pod_project(
    model: *const gk_pod_model,
    radii: *const f64,
    coefficients: *mut f64,
) -> gk_status {
    boundary(|| {
        let m = &deref(model, "model")?.inner;
        let c = m.project(slice(radii, m.dimension(), "radii")?)?;
        if coefficients.is_null() {
            return Err(FfiError::Null("coefficients"));
        }
        copy_out(&c, coefficients, c.len(), &mut 0usize)
    })
}

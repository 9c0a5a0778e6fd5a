//! `gk_sh`: spherical-harmonic grains across the C boundary (anm files, coefficients, radii,
//! fitting, dense and parametric meshes).

use super::args::{copy_out, deref, path, put, put_optional, slice};
use super::boundary::{boundary, free_handle, new_handle};
use super::mesh::{gk_mesh, out_mesh};
use super::status::{gk_status, invalid, FfiError};
use crate::sh::eval::ShSurface;
use crate::sh::fit::fit;
use crate::sh::legendre::tri_len;
use crate::sh::mesh::dense_mesh;
use crate::sh::parametric::{parametric_mesh, ParametricMethod};
use crate::sh::{anm, Complex, ShCoefficients};
use std::ffi::c_char;

/// Opaque spherical-harmonic surface r(θ, φ) = Σ a_nm Y_n^m (complex, orthonormal,
/// Condon–Shortley phase; θ polar from +z, φ azimuth).
#[allow(non_camel_case_types)]
pub struct gk_sh {
    pub(crate) surface: ShSurface,
}

/// `gk_sh_mesh_parametric` method 2 of the simplification comparison: uniform θ–φ grid.
pub const GK_SH_GRID: u32 = 0;
/// `gk_sh_mesh_parametric` method 3 of the simplification comparison: θ chosen per meridian for equal chords.
pub const GK_SH_EQUAL_ARC: u32 = 1;

unsafe fn out_sh(
    out: *mut *mut gk_sh,
    f: impl FnOnce() -> Result<ShCoefficients, FfiError>,
) -> gk_status {
    new_handle(out, || {
        Ok(gk_sh {
            surface: ShSurface::new(f()?),
        })
    })
}

/// Reads a NIST `anm` file (lines `n m Re Im`), checking completeness and the conjugate
/// symmetry a(n,−m) = (−1)^m conj(a(n,m)). Free the handle with `gk_sh_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_sh_read(file: *const c_char, out: *mut *mut gk_sh) -> gk_status {
    out_sh(out, || Ok(anm::read(path(file, "path")?)?))
}

/// Writes the coefficients as an `anm` file (every |m| ≤ n, m from n down to −n).
#[no_mangle]
pub unsafe extern "C" fn gk_sh_write(sh: *const gk_sh, file: *const c_char) -> gk_status {
    boundary(|| {
        Ok(anm::write(
            path(file, "path")?,
            deref(sh, "sh")?.surface.coefficients(),
        )?)
    })
}

/// Creates a surface from `count` doubles holding Re, Im of a_nm for 0 ≤ m ≤ n ≤ degree in
/// the order (0,0), (1,0), (1,1), (2,0), … (count = (degree+1)(degree+2)); negative orders
/// follow by symmetry. The a_n0 must be real.
#[no_mangle]
pub unsafe extern "C" fn gk_sh_from_coefficients(
    degree: usize,
    re_im: *const f64,
    count: usize,
    out: *mut *mut gk_sh,
) -> gk_status {
    out_sh(out, || {
        if degree > 1000 {
            return Err(invalid(format!("degree {degree} is absurd (max 1000)")));
        }
        let need = 2 * tri_len(degree);
        if count != need {
            return Err(invalid(format!(
                "degree {degree} needs {need} doubles, got {count}"
            )));
        }
        let v = slice(re_im, count, "re_im")?;
        let a = v
            .chunks_exact(2)
            .map(|c| Complex::new(c[0], c[1]))
            .collect();
        Ok(ShCoefficients::new(degree, a)?)
    })
}

/// Releases a surface. NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn gk_sh_free(sh: *mut gk_sh) {
    free_handle(sh)
}

/// Stores the maximum degree N in `*degree`.
#[no_mangle]
pub unsafe extern "C" fn gk_sh_degree(sh: *const gk_sh, degree: *mut usize) -> gk_status {
    boundary(|| put(degree, deref(sh, "sh")?.surface.degree(), "degree"))
}

/// Two-call copy of the coefficients as Re, Im pairs in the layout of
/// `gk_sh_from_coefficients` (`*count` = (N+1)(N+2) doubles).
#[no_mangle]
pub unsafe extern "C" fn gk_sh_get_coefficients(
    sh: *const gk_sh,
    re_im: *mut f64,
    capacity: usize,
    count: *mut usize,
) -> gk_status {
    boundary(|| {
        let c = deref(sh, "sh")?.surface.coefficients().coefficients();
        let flat: Vec<f64> = c.iter().flat_map(|z| [z.re, z.im]).collect();
        copy_out(&flat, re_im, capacity, count)
    })
}

/// Evaluates r at `n` directions given as (θ, φ) pairs in `theta_phi` (2n doubles) into
/// `radii` (n doubles, caller-allocated). Parallel.
#[no_mangle]
pub unsafe extern "C" fn gk_sh_radii(
    sh: *const gk_sh,
    theta_phi: *const f64,
    n: usize,
    radii: *mut f64,
) -> gk_status {
    boundary(|| {
        let s = &deref(sh, "sh")?.surface;
        let tp = slice(
            theta_phi,
            n.checked_mul(2).ok_or_else(|| invalid("n overflows"))?,
            "theta_phi",
        )?;
        if tp.iter().any(|x| !x.is_finite()) {
            return Err(invalid("non-finite angle"));
        }
        let pairs: Vec<[f64; 2]> = tp.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        if radii.is_null() && n > 0 {
            return Err(FfiError::Null("radii"));
        }
        let r = s.radii(&pairs);
        copy_out(&r, radii, n, &mut 0usize)
    })
}

/// Least-squares fit up to `degree` of `n` radii at (θ, φ) pairs, weighted by `weights`
/// (n doubles, e.g. quadrature weights; NULL for equal weights). Needs n ≥ (degree+1)².
/// `relative_error` (may be NULL) receives Σ w (r − r̂)² / Σ w r².
#[no_mangle]
pub unsafe extern "C" fn gk_sh_fit(
    theta_phi: *const f64,
    radii: *const f64,
    weights: *const f64,
    n: usize,
    degree: usize,
    out: *mut *mut gk_sh,
    relative_error: *mut f64,
) -> gk_status {
    out_sh(out, || {
        let tp = slice(
            theta_phi,
            n.checked_mul(2).ok_or_else(|| invalid("n overflows"))?,
            "theta_phi",
        )?;
        let r = slice(radii, n, "radii")?;
        let w = if weights.is_null() {
            None
        } else {
            Some(slice(weights, n, "weights")?)
        };
        let pairs: Vec<[f64; 2]> = tp.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        let f = fit(&pairs, r, w, degree)?;
        put_optional(relative_error, f.relative_squared_error);
        Ok(f.coefficients)
    })
}

/// Dense closed, outward, star-shaped mesh with 20·frequency² triangles: a geodesic sphere
/// whose vertices are moved to r(u)·u. `GK_ERR_DEGENERATE` when r ≤ 0 somewhere.
#[no_mangle]
pub unsafe extern "C" fn gk_sh_mesh_dense(
    sh: *const gk_sh,
    frequency: usize,
    out: *mut *mut gk_mesh,
) -> gk_status {
    out_mesh(out, || {
        Ok(dense_mesh(&deref(sh, "sh")?.surface, frequency)?)
    })
}

/// The simplification comparison's parametric mesh with `divisions` N in θ and φ: `GK_SH_GRID` (method 2) or
/// `GK_SH_EQUAL_ARC` (method 3). Pole vertices are single, so the closed mesh has 2N(N−1)
/// faces; the paper's count 2N² adds the 2N zero-area pole triangles.
#[no_mangle]
pub unsafe extern "C" fn gk_sh_mesh_parametric(
    sh: *const gk_sh,
    method: u32,
    divisions: usize,
    out: *mut *mut gk_mesh,
) -> gk_status {
    out_mesh(out, || {
        let m = match method {
            GK_SH_GRID => ParametricMethod::Grid,
            GK_SH_EQUAL_ARC => ParametricMethod::EqualArc,
            other => return Err(invalid(format!("unknown parametric method {other}"))),
        };
        Ok(parametric_mesh(&deref(sh, "sh")?.surface, m, divisions)?.mesh)
    })
}

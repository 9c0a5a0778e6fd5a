//! Shape descriptors across the C boundary: all descriptors of a mesh, local features and
//! face detection on a point set, and the two-sample KS test.

use super::args::{copy_out, deref, optional_slice_mut, put, put_optional, slice, slice_mut};
use super::boundary::boundary;
use super::mesh::gk_mesh;
use super::status::{gk_status, invalid, FfiError};
use crate::descriptors::faces::{detect_faces, FaceOptions};
use crate::descriptors::local::local_features;
use crate::descriptors::population::{compare_meshes, describe_meshes, SCALARS};
use crate::descriptors::stats::{ks_2samp, KsMethod};
use crate::descriptors::{describe, DescribeOptions, Descriptors};
use std::ffi::c_char;

/// Options of the descriptors; fill with `gk_descriptor_options_default` first.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_descriptor_options {
    /// Neighbours per point for normals and surface variation, the point included (9).
    pub k: usize,
    /// DBSCAN link threshold on ‖n_i − n_j‖ (0.116).
    pub epsilon: f64,
    /// DBSCAN core-point size, the point included (5).
    pub min_points: usize,
    /// Clusters with more points are large faces (50).
    pub large_face_points: usize,
    /// Unclustered points with surface variation above this are edges (0.05).
    pub edge_sigma: f64,
    /// Skip local features and faces in `gk_mesh_descriptors` (large_faces = -1).
    pub skip_faces: bool,
}

/// Every descriptor of a closed mesh. Dimensions are [L, I, S] with L ≥ I ≥ S; flatness S/I,
/// elongation I/L, aspect ratio S/L and the simplification comparison's A/C, B/C use the OBB dimensions.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_descriptors {
    pub volume: f64,
    pub area: f64,
    pub mean_radius: f64,
    pub sphericity: f64,
    pub convexity: f64,
    pub equivalent_diameter: f64,
    pub dims_pca: [f64; 3],
    pub dims_obb: [f64; 3],
    pub dims_caliper: [f64; 3],
    pub flatness: f64,
    pub elongation: f64,
    pub aspect_ratio: f64,
    pub obb_ac: f64,
    pub obb_bc: f64,
    /// Number of large faces on the mesh vertices (-1 when skipped).
    pub large_faces: i64,
    /// Fraction of the vertices in large faces (NaN when skipped).
    pub zeta_lf: f64,
}

impl gk_descriptor_options {
    /// The library's options (which `describe` checks).
    fn to_rust(self) -> DescribeOptions {
        DescribeOptions {
            k: self.k,
            faces: FaceOptions {
                epsilon: self.epsilon,
                min_points: self.min_points,
                large_face_points: self.large_face_points,
                edge_sigma: self.edge_sigma,
            },
            skip_faces: self.skip_faces,
        }
    }
}

impl From<&Descriptors> for gk_descriptors {
    fn from(d: &Descriptors) -> Self {
        gk_descriptors {
            volume: d.volume,
            area: d.area,
            mean_radius: d.mean_radius,
            sphericity: d.sphericity,
            convexity: d.convexity,
            equivalent_diameter: d.equivalent_diameter,
            dims_pca: d.dims.pca,
            dims_obb: d.dims.obb,
            dims_caliper: d.dims.caliper,
            flatness: d.flatness,
            elongation: d.elongation,
            aspect_ratio: d.aspect_ratio,
            obb_ac: d.obb_ac,
            obb_bc: d.obb_bc,
            large_faces: d.large_faces.map_or(-1, |x| x as i64),
            zeta_lf: d.zeta_lf.unwrap_or(f64::NAN),
        }
    }
}

/// The library's options from the C ones (NULL: the defaults), checked by the library.
unsafe fn describe_options(o: *const gk_descriptor_options) -> Result<DescribeOptions, FfiError> {
    let opts = super::args::optional(o).map_or_else(DescribeOptions::default, |o| o.to_rust());
    opts.check()?;
    Ok(opts)
}

/// Fills `*out` with the default options (Ouhbi et al.'s values).
#[no_mangle]
pub unsafe extern "C" fn gk_descriptor_options_default(
    out: *mut gk_descriptor_options,
) -> gk_status {
    boundary(|| {
        let d = DescribeOptions::default();
        put(
            out,
            gk_descriptor_options {
                k: d.k,
                epsilon: d.faces.epsilon,
                min_points: d.faces.min_points,
                large_face_points: d.faces.large_face_points,
                edge_sigma: d.faces.edge_sigma,
                skip_faces: d.skip_faces,
            },
            "out",
        )
    })
}

/// Computes every descriptor of a closed, outward-oriented mesh (`options` may be NULL for
/// the defaults). `GK_ERR_INVALID_MESH` when the mesh is not closed and oriented.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_descriptors(
    mesh: *const gk_mesh,
    options: *const gk_descriptor_options,
    out: *mut gk_descriptors,
) -> gk_status {
    boundary(|| {
        let m = deref(mesh, "mesh")?;
        let opts = describe_options(options)?;
        put(out, (&describe(&m.inner, &opts)?).into(), "out")
    })
}

/// Local features and faces of `n` points (xyz-interleaved): normals oriented away from
/// `center` (3 doubles; NULL for the points' centroid) into `normals` (3n doubles), surface
/// variation into `sigma` (n doubles), DBSCAN cluster labels (-1 = none) into `labels`
/// (n int32) and classes (0 large face, 1 small face, 2 edge, 3 rest) into `classes`
/// (n uint8). Any output may be NULL. `large_faces` and `zeta_lf` may be NULL.
#[no_mangle]
#[allow(clippy::too_many_arguments)] // one flat C signature, every output optional
pub unsafe extern "C" fn gk_points_local_features(
    xyz: *const f64,
    n: usize,
    center: *const f64,
    options: *const gk_descriptor_options,
    normals: *mut f64,
    sigma: *mut f64,
    labels: *mut i32,
    classes: *mut u8,
    large_faces: *mut usize,
    zeta_lf: *mut f64,
) -> gk_status {
    boundary(|| {
        let p = slice(
            xyz,
            n.checked_mul(3).ok_or_else(|| invalid("n overflows"))?,
            "xyz",
        )?;
        if p.iter().any(|x| !x.is_finite()) {
            return Err(invalid("non-finite coordinate"));
        }
        let pts: Vec<[f64; 3]> = p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let opts = describe_options(options)?;
        let c = if center.is_null() {
            let mut c = [0.0; 3];
            for q in &pts {
                for k in 0..3 {
                    c[k] += q[k] / n.max(1) as f64;
                }
            }
            c
        } else {
            let s = slice(center, 3, "center")?;
            [s[0], s[1], s[2]]
        };
        let lf = local_features(&pts, opts.k, c);
        let fa = detect_faces(&lf, &opts.faces);
        if let Some(o) = optional_slice_mut(normals, 3 * n, "normals")? {
            o.copy_from_slice(lf.normals.as_flattened());
        }
        if let Some(o) = optional_slice_mut(sigma, n, "sigma")? {
            o.copy_from_slice(&lf.surface_variation);
        }
        if let Some(o) = optional_slice_mut(labels, n, "labels")? {
            o.copy_from_slice(&fa.labels);
        }
        if let Some(o) = optional_slice_mut(classes, n, "classes")? {
            for (x, c) in o.iter_mut().zip(&fa.classes) {
                *x = *c as u8;
            }
        }
        put_optional(large_faces, fa.large_faces);
        put_optional(zeta_lf, fa.zeta_lf);
        Ok(())
    })
}

/// Two-sided two-sample Kolmogorov–Smirnov test (scipy `ks_2samp` semantics: exact p-value
/// up to 10,000 samples, asymptotic beyond). `exact` (may be NULL) tells which was used.
#[no_mangle]
pub unsafe extern "C" fn gk_ks_2samp(
    a: *const f64,
    na: usize,
    b: *const f64,
    nb: usize,
    statistic: *mut f64,
    pvalue: *mut f64,
    exact: *mut bool,
) -> gk_status {
    boundary(|| {
        let r = ks_2samp(slice(a, na, "a")?, slice(b, nb, "b")?)?;
        put(statistic, r.statistic, "statistic")?;
        put(pvalue, r.pvalue, "pvalue")?;
        if !exact.is_null() {
            put(exact, r.method == KsMethod::Exact, "exact")?;
        }
        Ok(())
    })
}

/// The most rows `gk_population_ks` gives: one per scalar descriptor.
pub const GK_KS_ROWS_MAX: usize = 12;

// One row per scalar descriptor, and every name fits `gk_ks_row::descriptor` with its NUL.
const _: () = {
    assert!(GK_KS_ROWS_MAX == SCALARS.len());
    let mut i = 0;
    while i < SCALARS.len() {
        assert!(SCALARS[i].len() < 32);
        i += 1;
    }
};

/// A scalar descriptor's name as a NUL-terminated C string (every name fits, checked above).
pub(crate) fn descriptor_name(name: &str) -> [c_char; 32] {
    let mut out = [0 as c_char; 32];
    for (d, s) in out.iter_mut().zip(name.bytes().take(31)) {
        *d = s as c_char;
    }
    out
}

/// Meshes given as an array of handles, copied (a population's members).
unsafe fn meshes(
    m: *const *const gk_mesh,
    n: usize,
    name: &'static str,
) -> Result<Vec<crate::mesh::TriMesh>, FfiError> {
    slice(m, n, name)?
        .iter()
        .map(|&h| deref(h, name).map(|h| h.inner.clone()))
        .collect()
}

/// Every descriptor of `count` closed meshes (`options` NULL: the defaults), described in
/// parallel, into `out` (`count` structs, in input order). The first mesh that cannot be
/// described fails the call, named in `gk_last_error()` (`mesh[i]: …`).
#[no_mangle]
pub unsafe extern "C" fn gk_population_describe(
    meshes: *const *const gk_mesh,
    count: usize,
    options: *const gk_descriptor_options,
    out: *mut gk_descriptors,
) -> gk_status {
    boundary(|| {
        let opts = describe_options(options)?;
        let m = self::meshes(meshes, count, "meshes")?;
        let o = slice_mut(out, count, "out")?;
        let d = describe_meshes(&m, &opts, &|i| format!("mesh[{i}]"), &|| {})?;
        for (slot, d) in o.iter_mut().zip(&d) {
            *slot = d.into();
        }
        Ok(())
    })
}

/// One row of a KS comparison of two populations.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_ks_row {
    /// The descriptor's name (NUL-terminated): volume, area, mean_radius, sphericity,
    /// convexity, flatness, elongation, aspect_ratio, obb_ac, obb_bc, large_faces, zeta_lf.
    pub descriptor: [c_char; 32],
    /// The two-sample KS statistic D and its p-value (scipy's `ks_2samp`).
    pub statistic: f64,
    pub pvalue: f64,
    /// The values compared on each side.
    pub n_a: usize,
    pub n_b: usize,
}

/// A KS table as C rows.
pub(crate) fn ks_rows(table: &[crate::descriptors::population::KsRow]) -> Vec<gk_ks_row> {
    table
        .iter()
        .map(|r| gk_ks_row {
            descriptor: descriptor_name(r.descriptor),
            statistic: r.statistic,
            pvalue: r.pvalue,
            n_a: r.n_a,
            n_b: r.n_b,
        })
        .collect()
}

/// The comparison of two populations of grains (Ouhbi et al. 2017): every mesh of `a` and `b` described
/// (as `gk_population_describe`; `a[i]` or `b[i]` names a mesh that fails), then the
/// two-sample Kolmogorov–Smirnov test of each scalar descriptor both have. Rows go to `rows`
/// (room for `capacity`; NULL: only `*count` is set) and their number to `*count`, at most
/// `GK_KS_ROWS_MAX`, so a buffer of that size always suffices.
#[no_mangle]
#[allow(clippy::too_many_arguments)] // two populations, options and a caller buffer
pub unsafe extern "C" fn gk_population_ks(
    a: *const *const gk_mesh,
    n_a: usize,
    b: *const *const gk_mesh,
    n_b: usize,
    options: *const gk_descriptor_options,
    rows: *mut gk_ks_row,
    capacity: usize,
    count: *mut usize,
) -> gk_status {
    boundary(|| {
        let opts = describe_options(options)?;
        let (ma, mb) = (meshes(a, n_a, "a")?, meshes(b, n_b, "b")?);
        deref(count, "count")?;
        copy_out(
            &ks_rows(&compare_meshes(&ma, &mb, &opts)?),
            rows,
            capacity,
            count,
        )
    })
}

//! Scan preprocessing, directions and radii across the C boundary: the path from a point
//! cloud or a mesh to one row of the radii matrix that `gk_pod_fit` takes.

use super::args::{deref, optional, put, slice, slice_mut};
use super::boundary::boundary;
use super::cloud::gk_cloud;
use super::mesh::{gk_mesh, out_mesh};
use super::status::{gk_status, invalid, FfiError};
use crate::pod::radii::principal_radii;
use crate::scan::{preprocess, AlphaOptions, Mesher, OutlierOptions, RadialOptions, ScanOptions};
use crate::sphere::quadrature::isotropic;

/// `gk_scan_options.mesher`: the grain-aware α-shape of the denoised points (the default).
pub const GK_MESHER_ALPHA: u32 = 0;
/// `gk_scan_options.mesher`: radial binning (star-shaped grains only; faster, coarser).
pub const GK_MESHER_RADIAL: u32 = 1;

/// Scan preprocessing options (`gk_scan_options_default` fills the defaults).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_scan_options {
    /// Statistical outlier removal: neighbours k (0 skips the removal) and the ratio α of the
    /// rule "mean k-NN distance > μ + α·σ".
    pub outlier_neighbours: usize,
    pub outlier_std_ratio: f64,
    /// `GK_MESHER_ALPHA` or `GK_MESHER_RADIAL`.
    pub mesher: u32,
    /// α-shape mesher: neighbours of the local-plane projection that denoises the points
    /// first (0: none).
    pub smoothing_neighbours: usize,
    /// Radial binning: target points per bin, geodesic frequency bounds, centre updates at
    /// most, and the 1-ring median filter.
    pub points_per_bin: f64,
    pub min_frequency: usize,
    pub max_frequency: usize,
    pub max_iterations: usize,
    pub median_filter: bool,
    /// Both meshers' coverage check, on a sphere of `coverage_points_per_bin` points per bin:
    /// the largest hole (connected unseen bins) allowed, as a fraction of its bins; a larger
    /// one is a partial scan (`GK_ERR_DEGENERATE`).
    pub coverage_points_per_bin: f64,
    pub max_hole_fraction: f64,
}

/// What `gk_cloud_reconstruct` did.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_scan_result {
    pub points_in: usize,
    pub outliers_removed: usize,
    /// The mesher used, and for the α-shape mesher the α (a squared radius; 0 for radial).
    pub mesher: u32,
    pub alpha: f64,
    /// Radial binning only (0 for the α-shape mesher): bins (= vertices of the mesh) and
    /// those no point fell into, and the centre updates made.
    pub bins: usize,
    pub empty_bins: usize,
    pub iterations: usize,
    /// Bins of the coverage sphere and the largest connected set of unseen ones.
    pub coverage_bins: usize,
    pub largest_hole: usize,
    /// Centre of mass of the reconstructed surface, and its principal axes (rows).
    pub centre_of_mass: [f64; 3],
    pub principal_axes: [f64; 9],
    pub volume: f64,
}

impl From<&ScanOptions> for gk_scan_options {
    fn from(o: &ScanOptions) -> Self {
        let out = o.outliers.unwrap_or_default();
        let (mesher, a, r) = match o.mesher {
            Mesher::Alpha(a) => (GK_MESHER_ALPHA, a, RadialOptions::default()),
            Mesher::Radial(r) => (GK_MESHER_RADIAL, AlphaOptions::default(), r),
        };
        let (coverage_points_per_bin, max_hole_fraction) = match o.mesher {
            Mesher::Alpha(a) => (a.coverage_points_per_bin, a.max_hole_fraction),
            Mesher::Radial(r) => (r.coverage_points_per_bin, r.max_hole_fraction),
        };
        gk_scan_options {
            outlier_neighbours: o.outliers.map_or(0, |x| x.neighbours),
            outlier_std_ratio: out.std_ratio,
            mesher,
            smoothing_neighbours: a.smoothing_neighbours,
            points_per_bin: r.points_per_bin,
            min_frequency: r.min_frequency,
            max_frequency: r.max_frequency,
            max_iterations: r.max_iterations,
            median_filter: r.median_filter,
            coverage_points_per_bin,
            max_hole_fraction,
        }
    }
}

impl TryFrom<&gk_scan_options> for ScanOptions {
    type Error = FfiError;
    fn try_from(o: &gk_scan_options) -> Result<Self, FfiError> {
        let mesher = match o.mesher {
            GK_MESHER_ALPHA => Mesher::Alpha(AlphaOptions {
                smoothing_neighbours: o.smoothing_neighbours,
                coverage_points_per_bin: o.coverage_points_per_bin,
                max_hole_fraction: o.max_hole_fraction,
            }),
            GK_MESHER_RADIAL => Mesher::Radial(RadialOptions {
                points_per_bin: o.points_per_bin,
                min_frequency: o.min_frequency,
                max_frequency: o.max_frequency,
                max_iterations: o.max_iterations,
                median_filter: o.median_filter,
                coverage_points_per_bin: o.coverage_points_per_bin,
                max_hole_fraction: o.max_hole_fraction,
            }),
            m => return Err(invalid(format!("unknown mesher {m}"))),
        };
        Ok(ScanOptions {
            outliers: (o.outlier_neighbours > 0).then_some(OutlierOptions {
                neighbours: o.outlier_neighbours,
                std_ratio: o.outlier_std_ratio,
            }),
            mesher,
        })
    }
}

/// Fills `*out` with the default options (outliers: k = 16, α = 2; the α-shape mesher with
/// 10-neighbour smoothing; radial binning's fields: 4 points per bin, frequency 4..64, 4
/// centre updates, median filter on; holes up to 2 % of the bins of a 16-points-per-bin
/// coverage sphere).
#[no_mangle]
pub unsafe extern "C" fn gk_scan_options_default(out: *mut gk_scan_options) -> gk_status {
    boundary(|| put(out, (&ScanOptions::standard()).into(), "out"))
}

/// Preprocesses a scan: statistical outlier removal, then the closed surface in the scan's
/// pose, by the grain-aware α-shape of the denoised points (default) or radial binning. `options` may be NULL
/// (defaults), `report` may be NULL. `*out` receives a new mesh (free with `gk_mesh_free`).
#[no_mangle]
pub unsafe extern "C" fn gk_cloud_reconstruct(
    cloud: *const gk_cloud,
    options: *const gk_scan_options,
    out: *mut *mut gk_mesh,
    report: *mut gk_scan_result,
) -> gk_status {
    out_mesh(out, || {
        let c = &deref(cloud, "cloud")?.inner;
        let o = match optional(options) {
            Some(o) => ScanOptions::try_from(o)?,
            None => ScanOptions::standard(),
        };
        let p = preprocess(c, &o)?;
        let cov = p.reconstruction.coverage();
        let radial = p.reconstruction.radial();
        if !report.is_null() {
            put(
                report,
                gk_scan_result {
                    points_in: p.points_in,
                    outliers_removed: p.outliers_removed,
                    mesher: match radial {
                        Some(_) => GK_MESHER_RADIAL,
                        None => GK_MESHER_ALPHA,
                    },
                    alpha: p.reconstruction.alpha().unwrap_or(0.0),
                    bins: radial.map_or(0, |r| r.bins),
                    empty_bins: radial.map_or(0, |r| r.empty_bins),
                    iterations: radial.map_or(0, |r| r.iterations),
                    coverage_bins: cov.bins,
                    largest_hole: cov.largest_hole,
                    centre_of_mass: p.mass.centroid,
                    principal_axes: *p
                        .mass
                        .principal_axes
                        .as_flattened()
                        .first_chunk()
                        .expect("9"),
                    volume: p.mass.volume,
                },
                "report",
            )?;
        }
        Ok(p.mesh)
    })
}

/// `n` isotropic unit directions by Riesz-energy repulsion (deterministic; Ouhbi et al. (2017) uses
/// n ≈ 800) into `directions` (3n doubles), and their spherical Voronoi areas (sum 4π) into
/// `weights` (n doubles; may be NULL).
#[no_mangle]
pub unsafe extern "C" fn gk_sphere_directions(
    n: usize,
    directions: *mut f64,
    weights: *mut f64,
) -> gk_status {
    boundary(|| {
        let q = isotropic(n)?;
        let d = slice_mut(directions, 3 * n, "directions")?;
        d.copy_from_slice(q.directions.as_flattened());
        if !weights.is_null() {
            slice_mut(weights, n, "weights")?.copy_from_slice(&q.weights);
        }
        Ok(())
    })
}

/// Radii of a closed mesh along `n` unit `directions` of its principal frame, about its
/// centre of mass (Ouhbi et al. 2017, §2): one row of the POD radii matrix, into `radii` (n doubles).
/// `multi_hit_rays` (may be NULL) receives the rays that crossed the surface more than once
/// (not star-shaped there; the outermost hit is kept).
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_principal_radii(
    mesh: *const gk_mesh,
    directions: *const f64,
    n: usize,
    radii: *mut f64,
    multi_hit_rays: *mut usize,
) -> gk_status {
    boundary(|| {
        let m = &deref(mesh, "mesh")?.inner;
        let total = n
            .checked_mul(3)
            .ok_or_else(|| invalid("direction count overflows"))?;
        let d = slice(directions, total, "directions")?;
        let dirs: Vec<[f64; 3]> = d.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let out = slice_mut(radii, n, "radii")?;
        let s = principal_radii(m, &dirs)?;
        out.copy_from_slice(&s.radii);
        if !multi_hit_rays.is_null() {
            put(multi_hit_rays, s.multi_hit_rays, "multi_hit_rays")?;
        }
        Ok(())
    })
}

//! The default scan mesher: the grain's surface as an α-shape (Ouhbi et al. 2017, §4, step 1). The
//! outlier-free points are denoised by projection onto their local planes ([`super::smooth`]),
//! tetrahedralised ([`crate::meshing::delaunay`]), and the grain-aware α is chosen: enclosed
//! voids filled, the smallest α whose solid is one closed, manifold, genus-0 surface
//! ([`AlphaShape::grain_alpha`]). Unlike radial binning this makes no star-shape assumption
//! and keeps the scan's own resolution (a vertex per surface point). A scan that leaves a
//! large cap of directions from the surface's centre of mass unseen is rejected as partial
//! ([`super::coverage`]).

use super::coverage::{coverage, Coverage};
use super::radial::{frequency_for, RadialOptions};
use super::smooth::project_to_local_planes;
use crate::error::{GkError, Result};
use crate::geometry::mass::mass_properties;
use crate::kernel::vector::{norm, scale, sub};
use crate::mesh::{Point3, TriMesh};
use crate::meshing::alpha_shape::AlphaShape;
use crate::meshing::delaunay::Delaunay;

/// α-shape meshing parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaOptions {
    /// Neighbours of the local-plane projection (0: mesh the points as they are).
    pub smoothing_neighbours: usize,
    /// Coverage check: a coverage sphere of about this many points per bin, and the largest
    /// connected set of unseen bins allowed as a fraction of its bins.
    pub coverage_points_per_bin: f64,
    pub max_hole_fraction: f64,
}

impl Default for AlphaOptions {
    fn default() -> Self {
        AlphaOptions {
            smoothing_neighbours: 10,
            coverage_points_per_bin: 16.0,
            max_hole_fraction: 0.02,
        }
    }
}

/// A surface meshed by the grain α.
#[derive(Clone, Debug)]
pub struct AlphaReconstruction {
    pub mesh: TriMesh,
    /// The α used (a squared radius, mm²) and the smallest α that puts every point in the solid.
    pub alpha: f64,
    pub alpha_solid: f64,
    /// Distinct points triangulated.
    pub points: usize,
    pub coverage: Coverage,
}

/// Meshes an (outlier-free) scan as the grain-aware α-shape of its denoised points.
pub fn reconstruct(points: &[Point3], o: &AlphaOptions) -> Result<AlphaReconstruction> {
    if !(o.coverage_points_per_bin.is_finite() && o.coverage_points_per_bin > 0.0)
        || o.max_hole_fraction.is_nan()
        || o.smoothing_neighbours > 1000
    {
        return Err(GkError::InvalidArgument(
            "α-shape meshing: coverage points per bin must be positive, hole fraction a \
             number, smoothing neighbours at most 1000"
                .into(),
        ));
    }
    if points.len() < 100 {
        return Err(GkError::InvalidArgument(format!(
            "surface reconstruction needs at least 100 points (got {})",
            points.len()
        )));
    }
    let p = project_to_local_planes(points, o.smoothing_neighbours);
    let dt = Delaunay::new(&p)?;
    let shape = AlphaShape::new(&dt);
    let (alpha, mesh) = shape.grain_alpha()?;
    let centre = mass_properties(&mesh)?.centroid;
    let co = RadialOptions {
        points_per_bin: o.coverage_points_per_bin,
        ..Default::default()
    };
    let dirs = dt.points().iter().filter_map(|&q| {
        let v = sub(q, centre);
        let r = norm(v);
        (r > 0.0).then(|| scale(v, 1.0 / r))
    });
    let cov = coverage(dirs, frequency_for(dt.points().len(), &co));
    cov.check(o.max_hole_fraction)?;
    Ok(AlphaReconstruction {
        mesh,
        alpha,
        alpha_solid: shape.alpha_solid(),
        points: dt.points().len(),
        coverage: cov,
    })
}

//! From a raw scan to a closed grain surface in its principal frame (seed 000 §2's input):
//! - [`outliers`]: statistical outlier removal (k-NN mean-distance rule);
//! - [`radial`]: surface reconstruction of a star-shaped grain by radial binning with median
//!   filtering (until the α-shape mesher lands);
//! - [`align`]: centre of mass and principal axes of the closed surface, and the move there.
//!
//! [`preprocess`] chains them: cloud → inliers → closed mesh (scan pose) + mass properties.

pub mod align;
pub mod outliers;
pub mod radial;

use crate::error::Result;
use crate::geometry::mass::{mass_properties, MassProperties};
use crate::mesh::{PointCloud, TriMesh};
pub use outliers::OutlierOptions;
pub use radial::RadialOptions;

/// What [`preprocess`] does.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScanOptions {
    /// `None` skips outlier removal.
    pub outliers: Option<OutlierOptions>,
    pub radial: RadialOptions,
}

impl ScanOptions {
    /// Outlier removal with its defaults, then radial binning with its defaults.
    pub fn standard() -> Self {
        ScanOptions {
            outliers: Some(OutlierOptions::default()),
            radial: RadialOptions::default(),
        }
    }
}

/// A preprocessed scan.
#[derive(Clone, Debug)]
pub struct Preprocessed {
    /// The closed, outward surface in the scan's pose.
    pub mesh: TriMesh,
    /// Its mass properties (centre of mass, principal axes).
    pub mass: MassProperties,
    pub points_in: usize,
    pub outliers_removed: usize,
    pub reconstruction: radial::RadialReconstruction,
}

/// Outlier removal, then surface reconstruction, then the surface's mass properties.
pub fn preprocess(cloud: &PointCloud, o: &ScanOptions) -> Result<Preprocessed> {
    let pts = cloud.points();
    let (inliers, removed) = match &o.outliers {
        Some(oo) => {
            let split = outliers::statistical_outliers(pts, oo)?;
            (split.kept_points(pts), split.removed())
        }
        None => (pts.to_vec(), 0),
    };
    let rec = radial::reconstruct(&inliers, &o.radial)?;
    let mass = mass_properties(&rec.mesh)?;
    Ok(Preprocessed {
        mesh: rec.mesh.clone(),
        mass,
        points_in: pts.len(),
        outliers_removed: removed,
        reconstruction: rec,
    })
}

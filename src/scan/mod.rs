//! From a raw scan to a closed grain surface in its principal frame (Ouhbi et al. 2017, §2's input):
//! - [`outliers`]: statistical outlier removal (k-NN mean-distance rule);
//! - [`smooth`]: denoising by projection onto local planes;
//! - [`alpha_mesh`]: the default mesher, the grain-aware α-shape of the denoised points;
//! - [`radial`]: the alternative mesher for star-shaped grains, radial binning with median
//!   filtering (a fixed geodesic resolution, ten times faster);
//! - [`coverage`]: the partial-scan check both meshers apply;
//! - [`align`]: centre of mass and principal axes of the closed surface, and the move there.
//!
//! [`preprocess`] chains them: cloud → inliers → closed mesh (scan pose) + mass properties.

pub mod align;
pub mod alpha_mesh;
pub mod coverage;
pub mod outliers;
pub mod radial;
pub mod smooth;

use crate::error::Result;
use crate::geometry::mass::{mass_properties, MassProperties};
use crate::mesh::{PointCloud, TriMesh};
pub use alpha_mesh::AlphaOptions;
pub use coverage::Coverage;
pub use outliers::OutlierOptions;
pub use radial::RadialOptions;

/// How the inliers become a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mesher {
    /// The grain-aware α-shape of the denoised points (the default).
    Alpha(AlphaOptions),
    /// Radial binning (star-shaped grains only).
    Radial(RadialOptions),
}

impl Default for Mesher {
    fn default() -> Self {
        Mesher::Alpha(AlphaOptions::default())
    }
}

/// What [`preprocess`] does; the default is [`ScanOptions::standard`] (outliers removed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScanOptions {
    /// `None` skips outlier removal.
    pub outliers: Option<OutlierOptions>,
    pub mesher: Mesher,
}

impl ScanOptions {
    /// Outlier removal with its defaults, then the α-shape mesher with its defaults.
    pub fn standard() -> Self {
        ScanOptions {
            outliers: Some(OutlierOptions::default()),
            mesher: Mesher::default(),
        }
    }

    /// Outlier removal with its defaults, then radial binning with `radial`.
    pub fn radial(radial: RadialOptions) -> Self {
        ScanOptions {
            mesher: Mesher::Radial(radial),
            ..Self::standard()
        }
    }
}

impl Default for ScanOptions {
    /// [`ScanOptions::standard`]: a default that kept the outliers would mesh them as spikes.
    fn default() -> Self {
        Self::standard()
    }
}

/// How the surface was obtained.
#[derive(Clone, Debug)]
pub enum Reconstruction {
    Alpha(alpha_mesh::AlphaReconstruction),
    Radial(radial::RadialReconstruction),
}

impl Reconstruction {
    pub fn mesh(&self) -> &TriMesh {
        match self {
            Reconstruction::Alpha(a) => &a.mesh,
            Reconstruction::Radial(r) => &r.mesh,
        }
    }

    /// The partial-scan check's coverage sphere and largest hole.
    pub fn coverage(&self) -> Coverage {
        match self {
            Reconstruction::Alpha(a) => a.coverage,
            Reconstruction::Radial(r) => Coverage {
                bins: r.coverage_bins,
                largest_hole: r.largest_hole,
            },
        }
    }

    /// The α used, for the α-shape mesher.
    pub fn alpha(&self) -> Option<f64> {
        match self {
            Reconstruction::Alpha(a) => Some(a.alpha),
            Reconstruction::Radial(_) => None,
        }
    }

    /// The binning's details, for the radial mesher.
    pub fn radial(&self) -> Option<&radial::RadialReconstruction> {
        match self {
            Reconstruction::Alpha(_) => None,
            Reconstruction::Radial(r) => Some(r),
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
    pub reconstruction: Reconstruction,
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
    let rec = match &o.mesher {
        Mesher::Alpha(a) => Reconstruction::Alpha(alpha_mesh::reconstruct(&inliers, a)?),
        Mesher::Radial(r) => Reconstruction::Radial(radial::reconstruct(&inliers, r)?),
    };
    let mass = mass_properties(rec.mesh())?;
    Ok(Preprocessed {
        mesh: rec.mesh().clone(),
        mass,
        points_in: pts.len(),
        outliers_removed: removed,
        reconstruction: rec,
    })
}

//! Shape descriptors of grains, as both seeds use them to judge every step:
//! - [`global`]: volume, area, mean radius, sphericity, convexity, equivalent diameter, and
//!   Ouhbi et al.'s radial-quadrature forms (eq. 11);
//! - [`dimensions`]: L ≥ I ≥ S by `pca`, `obb` and `caliper`, with flatness, elongation,
//!   aspect ratio and the simplification comparison's OBB ratios;
//! - [`local`]: k-NN PCA normals and surface variation; [`faces`]: DBSCAN faces and edges;
//! - [`stats`]: two-sample Kolmogorov–Smirnov tests and histograms; [`population`]: the
//!   descriptors of many files and the KS comparison of two populations.
//!
//! [`describe`] computes them all for a closed mesh; the shape ratios use the OBB dimensions.

pub mod dimensions;
pub mod faces;
pub mod global;
pub mod local;
pub mod population;
pub mod stats;

use crate::error::{GkError, Result};
use crate::geometry::mass::mass_properties;
use crate::mesh::TriMesh;
use dimensions::Dimensions;
use faces::{detect_faces, FaceOptions};

/// Options of [`describe`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DescribeOptions {
    /// Neighbours for the local features (the point itself included).
    pub k: usize,
    pub faces: FaceOptions,
    /// Skip the local features and faces (global and dimensional descriptors only).
    pub skip_faces: bool,
}

impl Default for DescribeOptions {
    fn default() -> Self {
        DescribeOptions {
            k: 9,
            faces: FaceOptions::default(),
            skip_faces: false,
        }
    }
}

impl DescribeOptions {
    /// The options' range: k in 3..=1000 neighbours, a finite DBSCAN ε ≥ 0 and a finite
    /// edge threshold.
    pub fn check(&self) -> Result<()> {
        let f = &self.faces;
        let ok = (3..=1000).contains(&self.k)
            && f.epsilon.is_finite()
            && f.epsilon >= 0.0
            && f.edge_sigma.is_finite();
        if !ok {
            return Err(GkError::InvalidArgument(format!(
                "descriptor options out of range (k in 3..=1000, epsilon finite and ≥ 0, a \
                 finite edge threshold): k = {}, epsilon = {}, edge threshold = {}",
                self.k, f.epsilon, f.edge_sigma
            )));
        }
        Ok(())
    }
}

/// Every descriptor of one grain.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Descriptors {
    pub volume: f64,
    pub area: f64,
    pub mean_radius: f64,
    pub sphericity: f64,
    pub convexity: f64,
    pub equivalent_diameter: f64,
    pub dims: Dimensions,
    /// S/I, I/L, S/L from the OBB dimensions.
    pub flatness: f64,
    pub elongation: f64,
    pub aspect_ratio: f64,
    /// The simplification comparison's OBB ratios with C the largest, A the middle and B the smallest side.
    pub obb_ac: f64,
    pub obb_bc: f64,
    /// Faces on the mesh vertices (None when skipped).
    pub large_faces: Option<usize>,
    pub zeta_lf: Option<f64>,
}

/// All descriptors of a closed, outward-oriented mesh (checked).
pub fn describe(mesh: &TriMesh, opts: &DescribeOptions) -> Result<Descriptors> {
    opts.check()?;
    let mp = mass_properties(mesh)?;
    let (dims, hull) = dimensions::dimensions(mesh, &mp)?;
    let v_hull = crate::geometry::mass::integrate(&hull).volume;
    let [l, i, s] = dims.obb;
    let (large_faces, zeta_lf) = if opts.skip_faces {
        (None, None)
    } else {
        let lf = local::local_features(mesh.vertices(), opts.k, mp.centroid);
        let fa = detect_faces(&lf, &opts.faces);
        (Some(fa.large_faces), Some(fa.zeta_lf))
    };
    Ok(Descriptors {
        volume: mp.volume,
        area: mp.area,
        mean_radius: global::mean_radius(mp.volume, mp.area),
        sphericity: global::sphericity(mp.volume, mp.area),
        convexity: mp.volume / v_hull,
        equivalent_diameter: global::equivalent_diameter(mp.volume),
        dims,
        flatness: s / i,
        elongation: i / l,
        aspect_ratio: s / l,
        obb_ac: i / l,
        obb_bc: s / l,
        large_faces,
        zeta_lf,
    })
}

//! The POD shape model of Ouhbi et al. (2017) (§2, eqs. 1–10): grains as radii on d directions about
//! their centroid in their principal frame; the mean grain r̄; the fluctuation matrix
//! A = R − r̄ (n × d); its thin SVD A = U Σ Vᵀ; modes = columns of V; coefficients = UΣ;
//! truncation error ε(k) = Σ_{l>k} σ_l² / Σ σ_l² and information E(k) = 1 − ε(k);
//! δ1 = ‖A‖ / (√n ‖r̄‖); reconstruction with k modes and projection c = Vᵀ(r − r̄).
//!
//! - [`radii`]: radii of a closed mesh along directions (BVH ray casting from the centroid,
//!   in the principal frame, outermost hit, multi-hit rays counted);
//! - [`model`]: the model; [`file`](mod@file): its versioned binary file.

pub mod file;
pub mod model;
pub mod radii;

pub use model::PodModel;

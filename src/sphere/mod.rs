//! Directions on the unit sphere for radial grain descriptions (Ouhbi et al. 2017, §2: d ≈ 800
//! isotropic directions by point repulsion):
//! - [`directions`]: Fibonacci points and Riesz-energy (s = 1) repulsion from them;
//! - [`quadrature`]: spherical Voronoi areas as quadrature weights (sum 4π) and the spherical
//!   Delaunay triangulation (the convex hull of the directions), the connectivity of every
//!   star-shaped grain mesh built on them.

pub mod directions;
pub mod quadrature;

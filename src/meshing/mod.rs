//! Volume meshing of point sets:
//! - [`delaunay`]: the 3D Delaunay tetrahedralisation (incremental Bowyer–Watson on exact
//!   predicates with symbolic perturbation), and its exact validation.

pub mod alpha_shape;
pub mod delaunay;

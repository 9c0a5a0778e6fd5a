//! Volume meshing of point sets:
//! - [`delaunay`]: the 3D Delaunay tetrahedralisation (incremental Bowyer–Watson on exact
//!   predicates with symbolic perturbation), and its exact validation;
//! - [`alpha_shape`]: regularized α-shapes on it (CGAL's semantics) and the grain-aware α;
//! - [`cell_boundary`]: the boundary of a set of its cells as a closed manifold mesh;
//! - [`subdivide`]: Loop subdivision of triangle meshes;
//! - [`hausdorff`]: sampled Hausdorff distance between surfaces (MeshLab's semantics).

pub mod alpha_shape;
pub mod cell_boundary;
pub mod delaunay;
pub mod hausdorff;
pub mod subdivide;

//! Volume meshing of point sets:
//! - [`delaunay`]: the 3D Delaunay tetrahedralisation (incremental Bowyer–Watson on exact
//!   predicates with symbolic perturbation), and its exact validation;
//! - [`alpha_shape`]: regularized α-shapes on it (CGAL's semantics) and the grain-aware α;
//! - [`cell_boundary`]: the boundary of a set of its cells as a closed manifold mesh;
//! - [`quadric`]: Garland–Heckbert error quadrics;
//! - [`decimate`]: quadric edge-collapse decimation with MeshLab's options;
//! - [`fast_collapse`]: quadric edge collapse in passes (the fast preset, closed meshes);
//! - [`simplify`]: the default decimation, MeshLab's collapse then a fit to the input;
//! - [`refit`]: fitting a coarse mesh's vertices to the dense surface it approximates;
//! - [`subdivide`]: Loop subdivision of triangle meshes;
//! - [`hausdorff`]: sampled Hausdorff distance between surfaces (MeshLab's semantics).

pub mod alpha_shape;
pub mod cell_boundary;
pub mod decimate;
pub mod delaunay;
pub mod fast_collapse;
pub mod hausdorff;
pub mod quadric;
pub mod refit;
pub mod simplify;
pub mod subdivide;

//! # grainkit
//!
//! Real grains (railway ballast, gravel, sand) from 3D scans to DEM-ready polyhedra, and new
//! grains statistically equivalent to the scanned ones. A Rust library with a C ABI
//! (`include/grainkit.h`) for DEM codes written in C, C++ and Fortran.
//!
//! Module map (each layer uses only the ones above it):
//! - [`mesh`]: [`TriMesh`] and [`PointCloud`], file formats ([`mesh::io`]), topology,
//!   validation ([`mesh::validate`]) and repair ([`mesh::repair`]), reference solids.
//! - [`geometry`]: exact predicates, mass properties ([`geometry::mass`]), convex hull
//!   ([`geometry::hull`]).
//! - [`ffi`]: the C ABI, thin wrappers that hold no algorithms.

// Numerical kernels index several arrays with one loop variable; iterator chains would hide
// the indices the algorithms are written in.
#![allow(clippy::needless_range_loop)]

pub mod dem;
pub mod descriptors;
pub mod error;
pub mod ffi;
#[doc(hidden)]
pub mod fuzzing;
pub mod generate;
pub mod geometry;
pub mod limits;
pub mod mesh;
pub mod meshing;
pub mod pod;
pub mod random;
pub mod report;
pub mod scan;
pub mod sh;
pub mod sphere;
pub mod study;
pub mod synth;

pub use error::{GkError, Result};
pub use geometry::hull::{convex_hull, ConvexHull};
pub use geometry::mass::{mass_properties, MassProperties};
pub use mesh::repair::{repair, RepairOptions, RepairSummary};
pub use mesh::validate::{report, require_closed_oriented, MeshReport};
pub use mesh::{PointCloud, TriMesh};

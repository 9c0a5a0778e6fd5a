//! # grainkit
//!
//! Real grains (railway ballast, gravel, sand) from 3D scans to DEM-ready polyhedra, and new
//! grains statistically equivalent to the scanned ones. A Rust library with a C ABI
//! (`include/grainkit.h`) for DEM codes written in C, C++ and Fortran.
//!
//! Module map, by layer: a module uses only modules of lower layers (`tests/layers.rs`
//! checks every `crate::` path in `src/` against this list).
//! 0. [`error`] (status and error types), [`random`] (per-object seeded streams).
//! 1. [`limits`]: documented size limits, checked before allocation.
//! 2. [`kernel`]: points, vectors, exact predicates, 2D polygon tools, k-d tree, bounding
//!    boxes and finite-coordinate checks.
//! 3. [`mesh`]: [`TriMesh`] and [`PointCloud`], file formats ([`mesh::io`]), topology,
//!    validation ([`mesh::validate`]) and repair ([`mesh::repair`]), reference solids.
//! 4. [`geometry`]: mass properties ([`geometry::mass`]), convex hull ([`geometry::hull`]),
//!    bounding volume hierarchy ([`geometry::bvh`]).
//! 5. [`sphere`]: isotropic directions and their quadrature.
//! 6. [`sh`] (spherical harmonics), [`pod`] (the POD shape model), [`descriptors`] (shape
//!    descriptors and KS statistics), [`synth`] (built-in grains and scans), [`meshing`]
//!    (Delaunay, α-shapes, Loop, quadric decimation, Hausdorff).
//! 7. [`dem`] (convex polyhedra, contacts, NSCD, compression, LMGC90 decks), [`scan`] (scan
//!    cleaning and surfaces), [`generate`] (KDE, face-preserving KDE, Gaussian, PLoM
//!    generators).
//! 8. [`study`] (the simplification and generation studies), [`ffi`] (the C ABI, thin
//!    wrappers that hold no algorithms).
//! 9. `fuzzing` (feature `fuzzing`): the fuzz targets' bodies.

// Numerical kernels index several arrays with one loop variable; iterator chains would hide
// the indices the algorithms are written in.
#![allow(clippy::needless_range_loop)]

pub mod dem;
pub mod descriptors;
pub mod error;
pub mod ffi;
#[cfg(feature = "fuzzing")]
#[doc(hidden)]
pub mod fuzzing;
pub mod generate;
pub mod geometry;
pub mod kernel;
pub mod limits;
pub mod mesh;
pub mod meshing;
pub mod pod;
pub mod random;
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

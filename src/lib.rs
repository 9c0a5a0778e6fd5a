//! # grainkit
//!
//! Real grains (railway ballast, gravel, sand) from 3D scans to DEM-ready polyhedra, and new
//! grains statistically equivalent to the scanned ones. A Rust library with a C ABI
//! (`include/grainkit.h`) for DEM codes written in C, C++ and Fortran.
//!
//! ## The chain in one example
//!
//! Scans of a few built-in crushed-rock grains become closed surfaces, their radii along
//! isotropic directions a POD shape model, the model new grains, and a new grain a decimated
//! convex polyhedron ready for the DEM:
//!
//! ```
//! use grainkit::{
//!     convex_hull, decimate, preprocess, principal_radii, repulsion, synth, voronoi_quadrature,
//!     DecimateOptions, GenerateOptions, Generator, GrainPreparation, PodModel, ScanOptions,
//!     SynthOptions,
//! };
//!
//! # fn main() -> grainkit::Result<()> {
//! // Scans → surfaces (outliers removed, α-shape) → radii along 200 directions.
//! let synth_options = SynthOptions { points: 10_000, ..Default::default() };
//! let q = voronoi_quadrature(&repulsion(200, 50))?;
//! let mut radii = Vec::new();
//! for i in 0..6 {
//!     let g = synth::grain(1, i, &synth_options)?;
//!     let surface = preprocess(&g.scan, &ScanOptions::default())?.mesh;
//!     radii.push(principal_radii(&surface, &q.directions)?.radii);
//! }
//! // The POD shape model (the SVD of the radii: Ouhbi et al. 2017, §2).
//! let model = PodModel::fit(&radii, q.directions.clone(), q.weights.clone())?;
//! assert!(model.delta1() > 0.0 && model.delta1() < 1.0);
//! // A new grain from the kernel density estimate of 3 modes' coefficients.
//! let g = Generator::new(&model, &GenerateOptions { modes: 3, ..Default::default() })?;
//! let grain = model.mesh(&g.draw(7, 0)?.radii, &q.triangles)?;
//! // Its convex hull decimated to 50 faces (MeshLab's quadric edge collapse and a fit)…
//! let hull = convex_hull(grain.vertices())?.mesh;
//! let coarse = decimate(&hull, &DecimateOptions::to_faces(50))?;
//! assert_eq!(coarse.mesh.face_count(), 50);
//! // …and a DEM body as the compression test makes one: hull, 100 faces at most, mm → m,
//! // granite's 2700 kg/m³.
//! let body = grainkit::prepare_grain(&coarse.mesh, &GrainPreparation::default())?;
//! assert!(body.mass > 0.0 && body.radius > 0.0);
//! # Ok(())
//! # }
//! ```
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
//! 8. [`study`] (the simplification and generation studies).
//! 9. [`protocols`] (Ouhbi et al. 2017's protocols: the whole pipeline, the meshing chain,
//!    the compression test from meshes to statistics, LMGC90 decks: what the CLI, the C ABI
//!    and Python run).
//! 10. [`ffi`] (the C ABI, thin wrappers that hold no algorithms).
//! 11. `fuzzing` (feature `fuzzing`): the fuzz targets' bodies.

// Numerical kernels index several arrays with one loop variable; iterator chains would hide
// the indices the algorithms are written in.
#![allow(clippy::needless_range_loop)]

pub mod dem;
pub mod descriptors;
pub mod error;
// The C ABI's entry points: Rust callers use the Rust API above them.
#[doc(hidden)]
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
pub mod protocols;
pub mod random;
pub mod scan;
pub mod sh;
pub mod sphere;
pub mod study;
pub mod synth;

// The front door: what a user of the chain needs, by stage. Paths below these stay free to
// move; `tests/public_api.rs` runs the whole chain through these names alone.
pub use error::{GkError, Result};
// Scans → surfaces, directions, POD.
pub use pod::{radii::principal_radii, PodModel};
pub use scan::{preprocess, ScanOptions};
pub use sphere::{
    directions::repulsion,
    quadrature::{voronoi_quadrature, Quadrature},
};
// Generation and descriptors.
pub use descriptors::population::{
    compare_meshes, describe_files, describe_meshes, ks_table, DescribedFile, KsRow, Outcome,
};
pub use descriptors::{describe, DescribeOptions, Descriptors};
pub use generate::{GenerateOptions, GeneratedGrain, Generator};
// Meshing.
pub use meshing::alpha_shape::AlphaShape;
pub use meshing::decimate::{decimate, DecimateOptions, Decimation};
pub use meshing::delaunay::Delaunay;
pub use meshing::hausdorff::{hausdorff, Sampling};
pub use meshing::subdivide::loop_subdivide;
// DEM.
pub use dem::body::{Polyhedron, Pose};
pub use dem::compression::{CompressionOptions, CompressionResult, Packing};
pub use dem::scene::{Scene, SceneOptions};
// The protocols: the whole chain, the meshing chain, the compression test, LMGC90 decks.
pub use geometry::hull::{convex_hull, ConvexHull};
pub use geometry::mass::{mass_properties, MassProperties};
pub use mesh::io::{read_cloud, read_mesh, write_cloud, write_mesh, WriteOptions};
pub use mesh::repair::{repair, RepairOptions, RepairResult};
pub use mesh::validate::{report, require_closed_oriented, MeshCheck};
pub use mesh::{PointCloud, TriMesh};
pub use protocols::{
    compression_test, deposit, lmgc90_deck, meshing_chain, pipeline, prepare_grain, prepare_grains,
    read_deck, run_deck, CompressionSetup, CompressionTest, GrainInput, GrainPreparation,
    MeshingChain, Pipeline, PipelineObserver, PipelineOptions,
};
pub use synth::SynthOptions;

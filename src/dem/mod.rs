//! Discrete-element building blocks (LMGC90's conventions, docs/design.md §5):
//! - [`body`]: rigid convex polyhedra (mass, principal inertia, local frame) and poses;
//! - [`broad`]: the broad phase (a cell grid over bounding spheres, periodic images in x, y);
//! - [`contact`]: the narrow phase between two convex polyhedra — gap, normal, contact points
//!   and LMGC90's PRPRx classes (simple, double, triple);
//! - [`solver`]: Non-Smooth Contact Dynamics (Moreau–Jean θ-scheme, NLGS on Signorini and
//!   Coulomb);
//! - [`scene`]: grains, walls and the periodic cell stepped in time;
//! - [`compression`]: Ouhbi et al.'s 1D compression test and its statistics;
//! - [`contact_loads`]: which contacts carry force, averaged over the last steps;
//! - [`deposition`]: Ouhbi et al.'s initial state, the grains' circumscribed spheres deposited
//!   under gravity;
//! - [`energy`]: the energy audit (kinetic energy against the work of external forces);
//! - [`paraview`]: snapshots for ParaView (grains, walls and the contact network as VTK XML
//!   PolyData, a `.pvd` time series);
//! - [`lmgc90`]: LMGC90 decks (DATBOX written and read in its fixed columns, scenes from
//!   decks, chipy and pylmgc90 scripts).
//!
//! One vocabulary, nalgebra's: `Vector3<f64>` for points, directions and velocities,
//! `UnitQuaternion<f64>` for orientations, `Matrix3<f64>` for inertia (both re-exported here).
//! The rotation helpers in [`body`] (`rotate`, `axis_angle`, `normalized`, `unit`) keep the
//! rounding the DEM has always had, so trajectories did not move when the vocabulary did.
//! Meshes come in as the kernel's `[f64; 3]` (`TriMesh`), and LMGC90 decks keep their files'
//! plain arrays; both are converted where a body or a scene is built.

pub mod body;
pub mod broad;
pub mod compression;
pub mod contact;
pub mod contact_loads;
pub mod deposition;
pub mod energy;
pub mod lmgc90;
pub mod paraview;
pub mod scene;
pub mod solver;

pub use nalgebra::{Matrix3, UnitQuaternion, Vector3};

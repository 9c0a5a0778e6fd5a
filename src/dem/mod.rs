//! Discrete-element building blocks (issue 9, LMGC90's conventions, DESIGN.md §5):
//! - [`body`]: rigid convex polyhedra (mass, principal inertia, local frame) and poses;
//! - [`broad`]: the broad phase (a cell grid over bounding spheres, periodic images in x, y);
//! - [`contact`]: the narrow phase between two convex polyhedra — gap, normal, contact points
//!   and LMGC90's PRPRx classes (simple, double, triple).

pub mod body;
pub mod broad;
pub mod contact;

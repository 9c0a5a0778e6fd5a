//! The geometry kernel: exact predicates, vector helpers, mass properties and convex hulls.

pub mod bvh;
pub mod hull;
pub mod kdtree;
pub mod mass;
pub mod polygon;
pub mod predicates;
pub mod vector;

//! Reproductions of the seed papers' studies:
//! - [`simplification`]: seed 001's comparison of mesh simplifications of SH grains.

pub mod simplification;

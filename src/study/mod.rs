//! Reproductions of the two papers' studies:
//! - [`simplification`]: the simplification comparison's study of mesh simplifications of SH grains;
//! - [`generation`]: Ouhbi et al.'s Table 2 extended to generation and every descriptor.

pub mod generation;
pub mod simplification;

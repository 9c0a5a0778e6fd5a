//! Seed 000's protocols as library calls, above `dem`, `meshing` and `generate`: what the
//! command line, the C ABI and the Python binding all run, so that each caller gets the same
//! chain, the same loop and the same errors.
//!
//! - [`compression_test()`]: grain meshes → DEM polyhedra ([`prepare_grains`]) → the cell,
//!   the deposition and the compression to equilibrium (Ouhbi et al., "3D particle shape
//!   modelling and optimization through proper orthogonal decomposition", Granular Matter
//!   2017, §4), watched by an [`Observer`]; the same initial state as an LMGC90 deck
//!   ([`lmgc90_deck`]).

pub mod compression_test;

pub use compression_test::{
    compression_test, lmgc90_deck, prepare_grain, prepare_grains, CompressionSetup,
    CompressionTest, GrainPreparation, Observer,
};

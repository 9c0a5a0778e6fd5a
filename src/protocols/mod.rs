//! Ouhbi et al. (2017)'s protocols as library calls, above `dem`, `meshing` and `generate`: what the
//! command line, the C ABI and the Python binding all run, so that each caller gets the same
//! chain, the same loop and the same errors.
//!
//! - [`compression_test()`]: grain meshes → DEM polyhedra ([`prepare_grains`]) → the cell,
//!   the deposition and the compression to equilibrium (Ouhbi et al., "3D particle shape
//!   modelling and optimization through proper orthogonal decomposition", Granular Matter
//!   2017, §4), watched by an [`Observer`]; the same initial state as an LMGC90 deck
//!   ([`lmgc90_deck`]); the initial state alone ([`deposit`]).
//! - [`meshing_chain()`]: a grain's points → α-shape → Loop subdivision → quadric decimation
//!   to each target → convex hull (Ouhbi et al. 2017, §3; the pipeline's meshing stage).
//! - [`pipeline()`]: the whole chain on grains in memory, scans → POD → generation →
//!   descriptors and KS → meshing → compression test, each stage watched by a
//!   [`PipelineObserver`].
//! - [`run_deck`]: an LMGC90 deck ([`read_deck`]: a DATBOX, and the state an LMGC90 run
//!   reached) run in grainkit's solver under the energy audit, watched by a
//!   [`DeckObserver`], with the packing statistics of a compression deck.

pub mod compression_test;
pub mod deck_run;
pub mod meshing_chain;
pub mod pipeline;

pub use compression_test::{
    compression_test, deposit, lmgc90_deck, prepare_grain, prepare_grains, CompressionSetup,
    CompressionTest, Deposition, GrainPreparation, Observer,
};
pub use deck_run::{read_deck, run_deck, DeckObserver, DeckRun, DeckSample};
pub use meshing_chain::{meshing_chain, MeshingChain};
pub use pipeline::{
    pipeline, GrainInput, Pipeline, PipelineObserver, PipelineOptions, Stage, Surface,
};

//! One module per family of commands: each command parses its arguments (`crate::cli`),
//! calls the library and prints.

pub mod deck;
pub mod dem;
pub mod demo;
pub mod describe;
pub mod generate;
pub mod mesh;
pub mod meshing;
pub mod pipeline;
pub mod pod;
pub mod scan;
pub mod sh;
pub mod study;

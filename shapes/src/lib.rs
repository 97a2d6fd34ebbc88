//! Generated meshes for vtile's tests, its demo and its benchmarks, and a
//! plain Dijkstra: the benchmarks' yardstick and the tests' Voronoi oracle.
//!
//! Nothing here is part of the core's API: the core (`vtile`) compiles the
//! generators into its own unit tests only.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod dijkstra;
mod generators;

pub use generators::*;

//! vtile: vertex-based Voronoi tiling and Delaunay base meshes of triangle
//! meshes of arbitrary topological type.
//!
//! The pipeline (see `ARCHITECTURE.md`): validate → connectivity → tiling →
//! base mesh → retriangulation → verify. [`tile`] runs the first five;
//! [`verify()`] checks a result from its outputs alone.
//!
//! ```
//! let mesh = vtile::TriMesh::from_f64(
//!     &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
//!     &[[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
//! );
//! let tiling = vtile::tile(&mesh, &vtile::Options::default()).unwrap();
//! let report = vtile::verify(&mesh, &tiling);
//! assert!(report.is_ok(), "{report}");
//! ```
//!
//! Everything else (the connectivity, the growth, the border bookkeeping) is
//! private: the API below is the whole contract. The C API lives in the crate
//! `vtile-capi`, the command line in `vtile-cli`, the generated test meshes in
//! `vtile-shapes`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![deny(rustdoc::broken_intra_doc_links)]

mod base_mesh;
mod colors;
mod connectivity;
mod ids;
mod mesh;
mod parallel;
pub mod param;
mod retriangulate;
mod rng;
mod tiling;
mod topology;
mod validate;
mod verify;

pub use colors::{tile_colors, NO_TILE_COLOR};
pub use ids::{FaceId, TileId, VertexId};
pub use mesh::{MeshError, TriMesh, MAX_COORDINATE};
pub use rng::SplitMix64;
pub use tiling::{
    tile, tile_with_progress, Error, Method, NewVertex, Options, RunStats, Seeds, TileStats,
    Tiling, TriplePoints,
};
pub use topology::{summarize, Summary};
pub use verify::{tile_verified, verify, verify_at_cut_ratio, Report};

/// The crate version, as in `Cargo.toml`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

// The core's own unit tests use the generated meshes of `vtile-shapes`,
// compiled into the test build so that they make this crate's `TriMesh`.
#[cfg(test)]
extern crate self as vtile;
#[cfg(test)]
mod generator_tests;
#[cfg(test)]
#[path = "../shapes/src/generators.rs"]
#[allow(dead_code)]
mod shapes;

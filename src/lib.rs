//! vtile: vertex-based Voronoi tiling and Delaunay base meshes of triangle
//! meshes of arbitrary topological type.
//!
//! The pipeline (see `ARCHITECTURE.md`): validate → connectivity → tiling →
//! base mesh → retriangulation → verify. [`tile`] runs the first five;
//! [`verify::verify`] checks a result from its outputs alone.
//!
//! ```
//! let mesh = vtile::shapes::torus(24, 12, 1.0, 0.4);
//! let tiling = vtile::tile(&mesh, &vtile::Options::default()).unwrap();
//! let report = vtile::verify::verify(&mesh, &tiling, 0.1);
//! assert!(report.is_ok(), "{report}");
//! ```
#![warn(missing_docs)]
#![deny(rustdoc::broken_intra_doc_links)]

pub mod base_mesh;
pub mod colors;
pub mod connectivity;
pub mod ffi;
pub mod ids;
pub mod mesh;
pub mod param;
pub mod retriangulate;
pub mod rng;
pub mod shapes;
pub mod tiling;
pub mod topology;
pub mod verify;

pub use ids::{ComponentId, EdgeId, FaceId, TileId, VertexId};
pub use mesh::{MeshError, TriMesh};
pub use tiling::{
    tile, tile_with_progress, Error, Method, NewVertex, Options, RunStats, TileStats, Tiling,
};

/// The crate version, as in `Cargo.toml`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

//! The tiler: seeds, growth with restarts, and the post-growth repairs.
pub mod growth;
mod types;
pub use types::*;

use crate::mesh::TriMesh;

/// Tiles `mesh` (see the crate documentation).
pub fn tile(mesh: &TriMesh, options: &Options) -> Result<Tiling, Error> {
    tile_with_progress(mesh, options, &mut |_, _| {})
}

/// [`tile`], reporting progress as (fraction in 0..=1, stage name).
pub fn tile_with_progress(
    _mesh: &TriMesh,
    _options: &Options,
    _progress: &mut dyn FnMut(f32, &str),
) -> Result<Tiling, Error> {
    Err(Error::Unsupported("not yet".into()))
}

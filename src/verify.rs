//! Independent verifier (in progress).
use crate::{mesh::TriMesh, tiling::Tiling};
/// Result of [`verify`].
#[derive(Debug, Default, Clone)]
pub struct Report {
    /// Failures found.
    pub failures: Vec<String>,
}
impl Report {
    /// Whether nothing failed.
    pub fn is_ok(&self) -> bool {
        self.failures.is_empty()
    }
}
impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.failures)
    }
}
/// Checks `tiling` of `mesh` from its outputs alone.
pub fn verify(_mesh: &TriMesh, _tiling: &Tiling, _cut_ratio: f64) -> Report {
    Report::default()
}

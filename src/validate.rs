//! The one gate into the pipeline: a mesh is checked once, here, and the
//! connectivity it yields is what every later stage trusts.

use crate::connectivity::{check_indices, Connectivity, FaceRings};
use crate::ids::VertexId;
use crate::mesh::{MeshError, TriMesh, MAX_COORDINATE};

/// Validates `mesh` and builds its connectivity. Checks, in this order: empty
/// mesh, index out of range, non-finite coordinate, repeated index, duplicate
/// triangle, non-manifold edge, non-manifold vertex. Unreferenced vertices,
/// several components, boundaries, any genus, inconsistent orientation and
/// non-orientable surfaces are all valid.
pub fn validate(mesh: &TriMesh) -> Result<Connectivity, MeshError> {
    validate_beside(mesh, |_| ()).map(|(conn, ())| conn)
}

/// [`validate`], and `beside` run on the faces around each vertex as soon as
/// they are known ([`Connectivity::build_beside`]): not run on a refused mesh.
pub fn validate_beside<R: Send>(
    mesh: &TriMesh,
    beside: impl FnOnce(&FaceRings) -> R + Send,
) -> Result<(Connectivity, R), MeshError> {
    check_positions(mesh)?;
    Connectivity::build_beside(mesh.positions.len(), &mesh.triangles, beside)
}

/// [`validate`], the edges numbered only when first asked for
/// ([`Connectivity::build_edges_on_demand`]): for a run that starts on the
/// rings while another thread numbers them. The same checks and errors.
pub fn validate_edges_on_demand(mesh: &TriMesh) -> Result<Connectivity, MeshError> {
    check_positions(mesh)?;
    Connectivity::build_edges_on_demand(mesh.positions.len(), &mesh.triangles)
}

/// Indices in range (reported first), then every coordinate finite and
/// within range.
fn check_positions(mesh: &TriMesh) -> Result<(), MeshError> {
    check_indices(mesh.positions.len(), &mesh.triangles)?;
    let mut nonfinite = mesh
        .positions
        .iter()
        .enumerate()
        .filter(|(_, p)| !(p.is_finite() && p.abs().max_element() <= MAX_COORDINATE));
    if let Some((v, _)) = nonfinite.next() {
        return Err(MeshError::NonFiniteCoordinate {
            vertex: VertexId::from(v),
            count: 1 + nonfinite.count(),
        });
    }
    Ok(())
}

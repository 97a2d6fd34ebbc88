//! The Delaunay base mesh: the dual of the tiling. One vertex per tile, at its
//! seed; one triangle per triple point (an input triangle whose corners lie in
//! three tiles), oriented like that triangle.

use crate::connectivity::Connectivity;
use crate::ids::{FaceId, TileId, VertexId};
use crate::mesh::TriMesh;
use glam::DVec3;

/// Builds the base mesh and, per base triangle, the input triangle it comes from.
pub fn build(
    conn: &Connectivity,
    pos: &[DVec3],
    labels: &[TileId],
    seeds: &[VertexId],
) -> (TriMesh, Vec<FaceId>) {
    let mut mesh = TriMesh {
        positions: seeds.iter().map(|s| pos[s.idx()]).collect(),
        triangles: Vec::new(),
    };
    let mut source = Vec::new();
    for f in 0..conn.face_count() {
        let f = FaceId::from(f);
        let [a, b, c] = conn.face(f);
        let (x, y, z) = (labels[a.idx()], labels[b.idx()], labels[c.idx()]);
        if x != y && y != z && x != z {
            mesh.triangles.push([x.0, y.0, z.0]);
            source.push(f);
        }
    }
    // Kept for the whole result: no room to grow (up to half of it).
    mesh.triangles.shrink_to_fit();
    source.shrink_to_fit();
    (mesh, source)
}

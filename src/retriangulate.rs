//! The retriangulated mesh: the input split so that tile borders are mesh
//! edges. An edge whose ends lie in different tiles gets its midpoint; a
//! triangle touching several tiles gets its centroid and is split into a fan
//! around it, so every output triangle lies in one tile. The input vertices
//! come first, unmoved and in input order, then the midpoints (by edge), then
//! the centroids (by triangle). Orientation of each input triangle is kept.

use crate::connectivity::Connectivity;
use crate::ids::{FaceId, TileId, VertexId};
use crate::mesh::{centroid, midpoint, TriMesh};
use glam::DVec3;

/// Where a vertex of the retriangulated mesh that is not an input vertex comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NewVertex {
    /// Midpoint of the input edge joining these two vertices (smaller first).
    EdgeMidpoint(VertexId, VertexId),
    /// Centroid of this input triangle.
    FaceCentroid(FaceId),
}

/// The retriangulated mesh with its maps.
pub struct Retriangulated {
    /// The mesh.
    pub mesh: TriMesh,
    /// Tile of every triangle.
    pub face_tile: Vec<TileId>,
    /// Input triangle of every triangle.
    pub face_source: Vec<FaceId>,
    /// Origin of every vertex after the input ones.
    pub new_vertex_source: Vec<NewVertex>,
}

/// Splits the input along the borders of `labels`.
pub fn build(conn: &Connectivity, pos: &[DVec3], labels: &[TileId]) -> Retriangulated {
    let nv = pos.len();
    let mut positions = pos.to_vec();
    let mut new_vertex_source = Vec::new();
    let mut edge_mid = vec![u32::MAX; conn.edge_count()];
    for e in 0..conn.edge_count() {
        let [a, b] = conn.edge(e.into());
        if labels[a.idx()] != labels[b.idx()] {
            edge_mid[e] = positions.len() as u32;
            positions.push(midpoint(pos[a.idx()], pos[b.idx()]));
            new_vertex_source.push(NewVertex::EdgeMidpoint(a, b));
        }
    }
    let mut triangles = Vec::with_capacity(conn.face_count());
    let mut face_tile = Vec::with_capacity(conn.face_count());
    let mut face_source = Vec::with_capacity(conn.face_count());
    for f in 0..conn.face_count() {
        let fid = FaceId::from(f);
        let t = conn.face(fid);
        let l = [labels[t[0].idx()], labels[t[1].idx()], labels[t[2].idx()]];
        if l[0] == l[1] && l[1] == l[2] {
            triangles.push([t[0].0, t[1].0, t[2].0]);
            face_tile.push(l[0]);
            face_source.push(fid);
            continue;
        }
        let c = positions.len() as u32;
        positions.push(centroid(pos[t[0].idx()], pos[t[1].idx()], pos[t[2].idx()]));
        new_vertex_source.push(NewVertex::FaceCentroid(fid));
        let fe = conn.face_edges(fid);
        for i in 0..3 {
            let (v, w) = (t[i].0, t[(i + 1) % 3].0);
            let m = edge_mid[fe[i].idx()];
            if m == u32::MAX {
                triangles.push([v, w, c]);
                face_tile.push(l[i]);
                face_source.push(fid);
            } else {
                triangles.push([v, m, c]);
                face_tile.push(l[i]);
                face_source.push(fid);
                triangles.push([m, w, c]);
                face_tile.push(l[(i + 1) % 3]);
                face_source.push(fid);
            }
        }
    }
    debug_assert!(positions.len() >= nv);
    Retriangulated {
        mesh: TriMesh {
            positions,
            triangles,
        },
        face_tile,
        face_source,
        new_vertex_source,
    }
}

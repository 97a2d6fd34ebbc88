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
    let size = Size::count(conn, labels);
    let new_vertices = size.midpoints + size.split_faces;
    let mut positions = Vec::with_capacity(pos.len() + new_vertices);
    positions.extend_from_slice(pos);
    let mut out = Retriangulated {
        mesh: TriMesh {
            positions,
            triangles: Vec::with_capacity(size.triangles),
        },
        face_tile: Vec::with_capacity(size.triangles),
        face_source: Vec::with_capacity(size.triangles),
        new_vertex_source: Vec::with_capacity(new_vertices),
    };
    let edge_mid = out.add_edge_midpoints(conn, pos, labels);
    for f in 0..conn.face_count() {
        out.add_face(conn, pos, labels, &edge_mid, FaceId::from(f));
    }
    debug_assert_eq!(out.mesh.triangles.len(), size.triangles);
    debug_assert_eq!(out.mesh.positions.len(), pos.len() + new_vertices);
    out
}

/// What the retriangulated mesh holds, counted first so that every array is
/// allocated once at its size (grown by doubling, they would hold up to
/// twice that, which is most of the verifier's peak on meshes split a lot).
struct Size {
    midpoints: usize,
    split_faces: usize,
    triangles: usize,
}

impl Size {
    fn count(conn: &Connectivity, labels: &[TileId]) -> Self {
        let split_edge = |e: crate::ids::EdgeId| {
            let [a, b] = conn.edge(e);
            labels[a.idx()] != labels[b.idx()]
        };
        let midpoints = (0..conn.edge_count())
            .filter(|&e| split_edge(e.into()))
            .count();
        let (mut split_faces, mut triangles) = (0, 0);
        for f in 0..conn.face_count() {
            // A split face: three fan triangles and one more per split side.
            let split_sides = conn
                .face_edges(FaceId::from(f))
                .into_iter()
                .filter(|&e| split_edge(e))
                .count();
            if split_sides == 0 {
                triangles += 1;
            } else {
                split_faces += 1;
                triangles += 3 + split_sides;
            }
        }
        Size {
            midpoints,
            split_faces,
            triangles,
        }
    }
}

impl Retriangulated {
    /// A midpoint on every edge whose ends lie in different tiles, in edge
    /// order; per edge, its midpoint (`INVALID`: none).
    fn add_edge_midpoints(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        labels: &[TileId],
    ) -> Vec<VertexId> {
        let mut edge_mid = vec![VertexId::INVALID; conn.edge_count()];
        for (e, mid) in edge_mid.iter_mut().enumerate() {
            let [a, b] = conn.edge(e.into());
            if labels[a.idx()] != labels[b.idx()] {
                *mid = VertexId::from(self.mesh.positions.len());
                self.mesh
                    .positions
                    .push(midpoint(pos[a.idx()], pos[b.idx()]));
                self.new_vertex_source.push(NewVertex::EdgeMidpoint(a, b));
            }
        }
        edge_mid
    }

    /// Face `f` as it is when its corners share a tile; otherwise a fan around
    /// its centroid, one triangle per corner and side, split at midpoints.
    fn add_face(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        labels: &[TileId],
        edge_mid: &[VertexId],
        f: FaceId,
    ) {
        let t = conn.face(f);
        let l = [labels[t[0].idx()], labels[t[1].idx()], labels[t[2].idx()]];
        if l[0] == l[1] && l[1] == l[2] {
            self.push_triangle([t[0].0, t[1].0, t[2].0], l[0], f);
            return;
        }
        let c = self.mesh.positions.len() as u32;
        self.mesh
            .positions
            .push(centroid(pos[t[0].idx()], pos[t[1].idx()], pos[t[2].idx()]));
        self.new_vertex_source.push(NewVertex::FaceCentroid(f));
        let fe = conn.face_edges(f);
        for i in 0..3 {
            let (v, w) = (t[i].0, t[(i + 1) % 3].0);
            let m = edge_mid[fe[i].idx()];
            if m.is_valid() {
                self.push_triangle([v, m.0, c], l[i], f);
                self.push_triangle([m.0, w, c], l[(i + 1) % 3], f);
            } else {
                self.push_triangle([v, w, c], l[i], f);
            }
        }
    }

    fn push_triangle(&mut self, tri: [u32; 3], tile: TileId, source: FaceId) {
        self.mesh.triangles.push(tri);
        self.face_tile.push(tile);
        self.face_source.push(source);
    }
}

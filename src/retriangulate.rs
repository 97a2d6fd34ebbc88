//! The retriangulated mesh: the input split so that tile borders are mesh
//! edges. An edge whose ends lie in different tiles gets its midpoint; a
//! triangle touching several tiles gets its centroid and is split into a fan
//! around it, so every output triangle lies in one tile. The input vertices
//! come first, unmoved and in input order, then the midpoints (by edge), then
//! the centroids (by triangle). Orientation of each input triangle is kept.

use crate::connectivity::Connectivity;
use crate::ids::{EdgeId, FaceId, TileId, VertexId};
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

/// Splits the input along the borders of `labels`. In ranges of edges and
/// of faces, one per thread where that pays: each range's new vertices and
/// triangles are counted first, so each fills its own part of the arrays,
/// where one pass over the edges, then the faces, would put them.
pub fn build(conn: &Connectivity, pos: &[DVec3], labels: &[TileId]) -> Retriangulated {
    let parts = crate::parallel::parts(conn.face_count());
    let edge_ranges = crate::parallel::balanced_ranges(conn.edge_count(), parts, |e| e as u64);
    let face_ranges = crate::parallel::balanced_ranges(conn.face_count(), parts, |f| f as u64);
    // The edge arrays read once (not asked for at each edge).
    let ends = conn.edge_list();
    let split = |e: EdgeId| {
        let [a, b] = ends[e.idx()];
        labels[a.idx()] != labels[b.idx()]
    };
    let counts = crate::parallel::map(parts, |i| {
        let midpoints = edge_ranges[i].clone().filter(|&e| split(e.into())).count();
        (
            midpoints,
            Size::of_faces(conn, face_ranges[i].clone(), &split),
        )
    });
    let midpoints: usize = counts.iter().map(|c| c.0).sum();
    let split_faces: usize = counts.iter().map(|c| c.1.split_faces).sum();
    let triangles: usize = counts.iter().map(|c| c.1.triangles).sum();

    let nv = pos.len();
    let mut positions = Vec::with_capacity(nv + midpoints + split_faces);
    positions.extend_from_slice(pos);
    positions.resize(nv + midpoints + split_faces, DVec3::ZERO);
    let mut new_vertex_source =
        vec![NewVertex::FaceCentroid(FaceId::INVALID); midpoints + split_faces];
    let (mid_pos, centroid_pos) = positions[nv..].split_at_mut(midpoints);
    let (mid_source, centroid_source) = new_vertex_source.split_at_mut(midpoints);

    // The midpoints, by edge.
    let mut edge_mid = vec![VertexId::INVALID; conn.edge_count()];
    let mids = NewVertices::parts(mid_pos, mid_source, nv, counts.iter().map(|c| c.0));
    let edge_mid_parts =
        crate::parallel::split_lengths(&mut edge_mid, edge_ranges.iter().map(|r| r.len()));
    let parts_e: Vec<_> = mids.into_iter().zip(edge_mid_parts).collect();
    crate::parallel::map_parts(parts_e, |i, (mut verts, edge_mid)| {
        for (e, mid) in edge_ranges[i].clone().zip(edge_mid.iter_mut()) {
            if split(e.into()) {
                let [a, b] = ends[e];
                let p = midpoint(pos[a.idx()], pos[b.idx()]);
                *mid = verts.push(p, NewVertex::EdgeMidpoint(a, b));
            }
        }
    });

    // The faces, whole or split around their centroids.
    let mut mesh_triangles = vec![[0u32; 3]; triangles];
    let mut face_tile = vec![TileId::INVALID; triangles];
    let mut face_source = vec![FaceId::INVALID; triangles];
    let centroids = NewVertices::parts(
        centroid_pos,
        centroid_source,
        nv + midpoints,
        counts.iter().map(|c| c.1.split_faces),
    );
    let lengths = || counts.iter().map(|c| c.1.triangles);
    let tris = crate::parallel::split_lengths(&mut mesh_triangles, lengths())
        .into_iter()
        .zip(crate::parallel::split_lengths(&mut face_tile, lengths()))
        .zip(crate::parallel::split_lengths(&mut face_source, lengths()))
        .map(|((tri, tile), source)| NewTriangles {
            tri,
            tile,
            source,
            written: 0,
        });
    let parts_f: Vec<_> = centroids.into_iter().zip(tris).collect();
    let edge_mid = &edge_mid;
    crate::parallel::map_parts(parts_f, |i, (mut verts, mut tris)| {
        for f in face_ranges[i].clone() {
            add_face(
                conn,
                pos,
                labels,
                edge_mid,
                FaceId::from(f),
                &mut verts,
                &mut tris,
            );
        }
        debug_assert_eq!(verts.written, verts.pos.len());
        debug_assert_eq!(tris.written, tris.tri.len());
    });
    Retriangulated {
        mesh: TriMesh {
            positions,
            triangles: mesh_triangles,
        },
        face_tile,
        face_source,
        new_vertex_source,
    }
}

/// What a range of faces adds to the retriangulated mesh, counted first
/// so that every array is allocated once at its size (grown by doubling,
/// they would hold up to twice that, which is most of the verifier's peak
/// on meshes split a lot).
struct Size {
    split_faces: usize,
    triangles: usize,
}

impl Size {
    fn of_faces(
        conn: &Connectivity,
        faces: std::ops::Range<usize>,
        split: &impl Fn(EdgeId) -> bool,
    ) -> Self {
        let (mut split_faces, mut triangles) = (0, 0);
        let face_edges = conn.face_edge_list();
        for f in faces {
            // A split face: three fan triangles and one more per split side.
            let split_sides = face_edges[f].into_iter().filter(|&e| split(e)).count();
            if split_sides == 0 {
                triangles += 1;
            } else {
                split_faces += 1;
                triangles += 3 + split_sides;
            }
        }
        Size {
            split_faces,
            triangles,
        }
    }
}

/// A range's part of the new vertices: numbered from `next`.
struct NewVertices<'a> {
    next: u32,
    pos: &'a mut [DVec3],
    source: &'a mut [NewVertex],
    written: usize,
}

impl<'a> NewVertices<'a> {
    /// `pos` and `source` cut into consecutive parts of `lengths`, the
    /// first numbered from `first`.
    fn parts(
        pos: &'a mut [DVec3],
        source: &'a mut [NewVertex],
        first: usize,
        lengths: impl Iterator<Item = usize> + Clone,
    ) -> Vec<Self> {
        let mut next = first as u32;
        crate::parallel::split_lengths(pos, lengths.clone())
            .into_iter()
            .zip(crate::parallel::split_lengths(source, lengths))
            .map(|(pos, source)| {
                let part = NewVertices {
                    next,
                    pos,
                    source,
                    written: 0,
                };
                next += part.pos.len() as u32;
                part
            })
            .collect()
    }

    fn push(&mut self, p: DVec3, source: NewVertex) -> VertexId {
        self.pos[self.written] = p;
        self.source[self.written] = source;
        self.written += 1;
        self.next += 1;
        VertexId(self.next - 1)
    }
}

/// A range's part of the triangles, with their tiles and input faces.
struct NewTriangles<'a> {
    tri: &'a mut [[u32; 3]],
    tile: &'a mut [TileId],
    source: &'a mut [FaceId],
    written: usize,
}

impl NewTriangles<'_> {
    fn push(&mut self, tri: [u32; 3], tile: TileId, source: FaceId) {
        self.tri[self.written] = tri;
        self.tile[self.written] = tile;
        self.source[self.written] = source;
        self.written += 1;
    }
}

/// Face `f` as it is when its corners share a tile; otherwise a fan around
/// its centroid, one triangle per corner and side, split at midpoints.
fn add_face(
    conn: &Connectivity,
    pos: &[DVec3],
    labels: &[TileId],
    edge_mid: &[VertexId],
    f: FaceId,
    verts: &mut NewVertices,
    tris: &mut NewTriangles,
) {
    let t = conn.face(f);
    let l = [labels[t[0].idx()], labels[t[1].idx()], labels[t[2].idx()]];
    if l[0] == l[1] && l[1] == l[2] {
        tris.push([t[0].0, t[1].0, t[2].0], l[0], f);
        return;
    }
    let c = verts
        .push(
            centroid(pos[t[0].idx()], pos[t[1].idx()], pos[t[2].idx()]),
            NewVertex::FaceCentroid(f),
        )
        .0;
    let fe = conn.face_edges(f);
    for i in 0..3 {
        let (v, w) = (t[i].0, t[(i + 1) % 3].0);
        let m = edge_mid[fe[i].idx()];
        if m.is_valid() {
            tris.push([v, m.0, c], l[i], f);
            tris.push([m.0, w, c], l[(i + 1) % 3], f);
        } else {
            tris.push([v, w, c], l[i], f);
        }
    }
}

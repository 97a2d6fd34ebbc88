//! The tiler's view of tile borders, computed from the vertex labels: cuts
//! (borders shared by two tiles), triple points and boundary arcs. The tiler
//! uses it for the post-growth checks of condition (4), the simplicial-surface
//! checks on the base mesh, condition (5), and the per-tile statistics.
//!
//! In the derived-neighbourhood tiling a border runs through midpoints of
//! edges whose ends lie in different tiles and centroids of the faces that
//! touch several tiles: a segment joins the midpoint of such an edge to the
//! centroid of each face on it. A face with three tiles is a triple point
//! (where three cuts end); a boundary edge with two tiles is where a cut meets
//! the mesh boundary. Every other node has two segments, so the segments form
//! chains: the cuts.

use crate::connectivity::Connectivity;
use crate::ids::{EdgeId, FaceId, TileId, VertexId};
use glam::DVec3;

/// Where a cut ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutEnd {
    /// At the centroid of a face with three tiles.
    Triple(FaceId),
    /// At the midpoint of a boundary edge.
    Boundary(EdgeId),
}

/// A cut: a maximal border chain between two tiles.
#[derive(Clone, Debug)]
pub struct Cut {
    /// The two tiles, smaller id first.
    pub tiles: [TileId; 2],
    /// Its two ends; `None` when the cut closes into a loop.
    pub ends: Option<[CutEnd; 2]>,
    /// Length along the border.
    pub length: f64,
    /// Its segments in order, as (face, edge) pairs, in `Borders::segments`.
    pub segments: std::ops::Range<usize>,
}

/// Border structure of a labelling.
#[derive(Debug, Default)]
pub struct Borders {
    /// All cuts.
    pub cuts: Vec<Cut>,
    /// Segments of all cuts, (face, edge), each cut's contiguous.
    pub segments: Vec<(FaceId, EdgeId)>,
    /// Faces with three tiles, and the cuts ending at each (one per pair).
    pub triples: Vec<(FaceId, [usize; 3])>,
    /// Per tile: runs of boundary vertices in the tile, as (loop, start, len).
    pub boundary_arcs: Vec<Vec<(usize, usize, usize)>>,
    /// Per tile: length of its part of the mesh boundary.
    pub boundary_length: Vec<f64>,
}

/// Midpoint of an edge and centroid of a face.
fn midpoint(pos: &[DVec3], conn: &Connectivity, e: EdgeId) -> DVec3 {
    let [a, b] = conn.edge(e);
    (pos[a.idx()] + pos[b.idx()]) * 0.5
}
fn centroid(pos: &[DVec3], conn: &Connectivity, f: FaceId) -> DVec3 {
    let [a, b, c] = conn.face(f);
    (pos[a.idx()] + pos[b.idx()] + pos[c.idx()]) / 3.0
}

/// Whether the face has corners in more than one tile.
#[inline]
pub fn is_border_face(conn: &Connectivity, label: &[TileId], f: FaceId) -> bool {
    let [a, b, c] = conn.face(f);
    let (la, lb, lc) = (label[a.idx()], label[b.idx()], label[c.idx()]);
    la != lb || lb != lc
}

impl Borders {
    /// Computes the borders of `label` from the faces in `border_faces`
    /// (every face with corners in more than one tile, in any order).
    /// `visited` is scratch of one byte per face, all zero, left all zero.
    pub fn compute(
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        tile_count: usize,
        border_faces: &[FaceId],
        visited: &mut [u8],
    ) -> Borders {
        let mut b = Borders {
            boundary_arcs: vec![Vec::new(); tile_count],
            boundary_length: vec![0.0; tile_count],
            ..Default::default()
        };
        let lab = |v: VertexId| label[v.idx()];
        let edge_is_border = |e: EdgeId| {
            let [x, y] = conn.edge(e);
            lab(x) != lab(y)
        };
        let slot_of =
            |f: FaceId, e: EdgeId| conn.face_edges(f).iter().position(|&x| x == e).unwrap_or(0);
        let is_triple = |f: FaceId| {
            let [x, y, z] = conn.face(f);
            lab(x) != lab(y) && lab(y) != lab(z) && lab(x) != lab(z)
        };
        // Walks a cut, marking its segments visited (a bit per face slot).
        // `from_boundary`: the walk enters face `f0` from the boundary edge in
        // slot `i0`; otherwise it leaves `f0` through slot `i0`. Returns the end
        // reached (`None` when it comes back to its start: a closed cut).
        let walk = |b: &mut Borders,
                    visited: &mut [u8],
                    f0: FaceId,
                    i0: usize,
                    from_boundary: bool|
         -> (Option<CutEnd>, f64) {
            let mut len = 0.0;
            let mut f = f0;
            let mut i = i0;
            // Arrives at face g through slot j: ends there or picks the exit.
            let arrive =
                |b: &mut Borders, visited: &mut [u8], g: FaceId, j: usize, len: &mut f64| {
                    let e = conn.face_edges(g)[j];
                    visited[g.idx()] |= 1 << j;
                    b.segments.push((g, e));
                    *len += (midpoint(pos, conn, e) - centroid(pos, conn, g)).length();
                    if is_triple(g) {
                        return Err(Some(CutEnd::Triple(g)));
                    }
                    let fe = conn.face_edges(g);
                    match (0..3).find(|&k| k != j && edge_is_border(fe[k])) {
                        Some(k) if visited[g.idx()] & (1 << k) == 0 => Ok(k),
                        _ => Err(None),
                    }
                };
            if from_boundary {
                match arrive(b, visited, f, i, &mut len) {
                    Ok(k) => i = k,
                    Err(end) => return (end, len),
                }
            }
            loop {
                let e = conn.face_edges(f)[i];
                visited[f.idx()] |= 1 << i;
                b.segments.push((f, e));
                len += (midpoint(pos, conn, e) - centroid(pos, conn, f)).length();
                let [f1, f2] = conn.edge_faces(e);
                let g = if f1 == f { f2 } else { f1 };
                if !g.is_valid() {
                    return (Some(CutEnd::Boundary(e)), len);
                }
                let j = slot_of(g, e);
                match arrive(b, visited, g, j, &mut len) {
                    Ok(k) => {
                        f = g;
                        i = k;
                    }
                    Err(end) => return (end, len),
                }
            }
        };
        let pair = |e: EdgeId| {
            let [x, y] = conn.edge(e);
            let (p, q) = (lab(x), lab(y));
            if p < q {
                [p, q]
            } else {
                [q, p]
            }
        };
        // Cuts from triple points, then from the boundary, then closed loops.
        let mut triple_index = Vec::new();
        for &f in border_faces {
            if is_triple(f) {
                triple_index.push(f);
            }
        }
        triple_index.sort_unstable();
        let mut cut_at_triple: Vec<[usize; 3]> = vec![[usize::MAX; 3]; triple_index.len()];
        let find_triple = |t: &[FaceId], f: FaceId| t.binary_search(&f).ok();
        let mut starts: Vec<(FaceId, usize, CutEnd)> = Vec::new();
        for &f in &triple_index {
            for i in 0..3 {
                starts.push((f, i, CutEnd::Triple(f)));
            }
        }
        let mut boundary_starts: Vec<(FaceId, usize, CutEnd)> = Vec::new();
        for &f in border_faces {
            for (i, &e) in conn.face_edges(f).iter().enumerate() {
                if conn.is_boundary_edge(e) && edge_is_border(e) {
                    boundary_starts.push((f, i, CutEnd::Boundary(e)));
                }
            }
        }
        boundary_starts.sort_unstable_by_key(|s| (s.0, s.1));
        starts.extend(boundary_starts);
        for (f, i, start_end) in starts {
            if visited[f.idx()] & (1 << i) != 0 {
                continue;
            }
            let e = conn.face_edges(f)[i];
            let s0 = b.segments.len();
            let from_boundary = matches!(start_end, CutEnd::Boundary(_));
            let (end, len) = walk(&mut b, visited, f, i, from_boundary);
            let ci = b.cuts.len();
            let end = end.unwrap_or(start_end);
            for ce in [start_end, end] {
                if let CutEnd::Triple(t) = ce {
                    if let Some(ti) = find_triple(&triple_index, t) {
                        let [x, y, z] = conn.face(t);
                        let labs = [lab(x), lab(y), lab(z)];
                        // Slot by the tile not on this cut.
                        let p = pair(e);
                        let k = labs.iter().position(|l| !p.contains(l)).unwrap_or(0);
                        cut_at_triple[ti][k] = ci;
                    }
                }
            }
            b.cuts.push(Cut {
                tiles: pair(e),
                ends: Some([start_end, end]),
                length: len,
                segments: s0..b.segments.len(),
            });
        }
        for &f in border_faces {
            for i in 0..3 {
                let e = conn.face_edges(f)[i];
                if visited[f.idx()] & (1 << i) == 0 && edge_is_border(e) {
                    let s0 = b.segments.len();
                    let (_, len) = walk(&mut b, visited, f, i, false);
                    b.cuts.push(Cut {
                        tiles: pair(e),
                        ends: None,
                        length: len,
                        segments: s0..b.segments.len(),
                    });
                }
            }
        }
        for &f in border_faces {
            visited[f.idx()] = 0;
        }
        b.triples = triple_index.into_iter().zip(cut_at_triple).collect();

        // Boundary arcs: runs of equal tiles along each boundary loop.
        for (li, lp) in conn.boundary_loops().iter().enumerate() {
            let n = lp.len();
            for k in 0..n {
                let (v, w) = (lp[k], lp[(k + 1) % n]);
                let len = (pos[v.idx()] - pos[w.idx()]).length();
                if lab(v) == lab(w) {
                    b.boundary_length[lab(v).idx()] += len;
                } else {
                    b.boundary_length[lab(v).idx()] += 0.5 * len;
                    b.boundary_length[lab(w).idx()] += 0.5 * len;
                }
            }
            for (start, len) in super::checks::cyclic_runs(n, |k| lab(lp[k])) {
                b.boundary_arcs[lab(lp[start]).idx()].push((li, start, len));
            }
        }
        b
    }
}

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
//!
//! [`BorderCache`] keeps them up to date as tiles change, walking again only
//! the cuts through faces whose corners changed tile, and reports each change
//! ([`CacheEvent`]) to the checks kept on them ([`super::kept_checks`]).
//! `Borders::compute` builds them from scratch, and `BorderCache::borders`
//! lists the kept ones exactly as `compute` does: both are the self-check's
//! reference (tests only).

use super::marks::{Bits, Marks};
use crate::connectivity::Connectivity;
#[cfg(test)]
use crate::ids::{CutId, LoopId};
use crate::ids::{EdgeId, FaceId, TileId, VertexId};
use glam::DVec3;
use vtile_prefetch::prefetch;

/// Not among the changed vertices (see [`Changed::position`]).
pub const NOT_CHANGED: u32 = u32::MAX;

/// The vertices whose tile changed since the last update, in the order they
/// changed, each once, and each one's place in that list.
pub struct Changed<'a> {
    pub list: &'a [VertexId],
    /// Per vertex, its index in `list`, or [`NOT_CHANGED`].
    pub position: &'a [u32],
}

/// Where a cut ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutEnd {
    /// At the centroid of a face with three tiles.
    Triple(FaceId),
    /// At the midpoint of a boundary edge.
    Boundary(EdgeId),
}

/// A cut: a maximal border chain between two tiles.
#[cfg(test)]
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

/// A triple point: a face whose corners are in three tiles.
#[cfg(test)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BorderTriple {
    /// The face.
    pub face: FaceId,
    /// The cut ending here opposite each corner's tile (between the other
    /// two corners' tiles), by index in `Borders::cuts`; `CutId::INVALID`
    /// where none is known.
    pub cuts: [CutId; 3],
}

/// A run of consecutive boundary vertices in one tile.
#[cfg(test)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoundaryArc {
    /// The boundary loop it lies on.
    pub boundary_loop: LoopId,
    /// Its first vertex, by position in the loop.
    pub start: usize,
    /// Its number of vertices.
    pub len: usize,
}

/// Border structure of a labelling.
#[cfg(test)]
#[derive(Debug, Default)]
pub struct Borders {
    /// All cuts.
    pub cuts: Vec<Cut>,
    /// Segments of all cuts, (face, edge), each cut's contiguous.
    pub segments: Vec<(FaceId, EdgeId)>,
    /// Faces with three tiles, and the cuts ending at each (one per pair).
    pub triples: Vec<BorderTriple>,
    /// Per tile: runs of boundary vertices in the tile.
    pub boundary_arcs: Vec<Vec<BoundaryArc>>,
    /// Per tile: length of its part of the mesh boundary.
    pub boundary_length: Vec<f64>,
    /// From `BorderCache::borders`: each cut's id in the cache, whose
    /// [`BorderCache::segments`] it has (`segments` is then empty).
    pub ids: Vec<u32>,
}

/// Centroid of face `f`.
pub fn face_centroid(conn: &Connectivity, pos: &[DVec3], f: FaceId) -> DVec3 {
    let [p, q, r] = conn.face(f);
    crate::mesh::centroid(pos[p.idx()], pos[q.idx()], pos[r.idx()])
}

/// Length of the border segment from the midpoint of edge `e` to the
/// centroid of face `f`.
pub fn segment_length(conn: &Connectivity, pos: &[DVec3], f: FaceId, e: EdgeId) -> f64 {
    let [a, b] = conn.edge(e);
    let m = crate::mesh::midpoint(pos[a.idx()], pos[b.idx()]);
    (m - face_centroid(conn, pos, f)).length()
}

/// Whether the face has corners in more than one tile.
#[inline]
pub fn is_border_face(conn: &Connectivity, label: &[TileId], f: FaceId) -> bool {
    let [a, b, c] = conn.face(f);
    let (la, lb, lc) = (label[a.idx()], label[b.idx()], label[c.idx()]);
    la != lb || lb != lc
}

/// Whether the face's three corners are in three tiles: a triple point.
#[inline]
fn is_triple(conn: &Connectivity, label: &[TileId], f: FaceId) -> bool {
    let [x, y, z] = conn.face(f).map(|v| label[v.idx()]);
    x != y && y != z && x != z
}

/// Whether the edge's ends are in two tiles.
#[inline]
fn edge_is_border(conn: &Connectivity, label: &[TileId], e: EdgeId) -> bool {
    let [x, y] = conn.edge(e);
    label[x.idx()] != label[y.idx()]
}

/// The tiles of the ends of edge `e`, smaller first.
fn tile_pair(conn: &Connectivity, label: &[TileId], e: EdgeId) -> [TileId; 2] {
    let [x, y] = conn.edge(e);
    let (p, q) = (label[x.idx()], label[y.idx()]);
    if p < q {
        [p, q]
    } else {
        [q, p]
    }
}

/// The corner slot of triple point `f` whose tile is not one of `tiles`
/// (a cut's): where that cut is filed at `f`.
#[cfg(test)]
fn opposite_slot(conn: &Connectivity, label: &[TileId], f: FaceId, tiles: [TileId; 2]) -> usize {
    conn.face(f)
        .iter()
        .position(|v| !tiles.contains(&label[v.idx()]))
        .expect("a triple point has a tile on neither side of each of its cuts")
}

/// The other border slot of face `f` than `i` (a face that is no triple
/// point has two).
fn other_border_slot(conn: &Connectivity, label: &[TileId], f: FaceId, i: usize) -> Option<usize> {
    let fe = conn.face_edges(f);
    (0..3).find(|&k| k != i && edge_is_border(conn, label, fe[k]))
}

#[cfg(test)]
impl Borders {
    /// No cuts, no triple points; empty arcs and zero boundary lengths for
    /// `tile_count` tiles.
    fn empty(tile_count: usize) -> Borders {
        Borders {
            boundary_arcs: vec![Vec::new(); tile_count],
            boundary_length: vec![0.0; tile_count],
            ..Default::default()
        }
    }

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
        let mut b = Borders::empty(tile_count);
        let triple_faces = triple_faces(conn, label, border_faces);
        let mut cut_at_triple = vec![[CutId::INVALID; 3]; triple_faces.len()];
        // Cuts from triple points, then from the boundary, then closed loops.
        for (f, i, start_end) in cut_starts(conn, label, border_faces, &triple_faces) {
            if visited[f.idx()] & (1 << i) != 0 {
                continue;
            }
            let from_boundary = matches!(start_end, CutEnd::Boundary(_));
            let (end, cut) = b.walk_marking(conn, pos, label, f, i, from_boundary, visited);
            let end = end.unwrap_or(start_end);
            for ce in [start_end, end] {
                if let CutEnd::Triple(t) = ce {
                    let ti = triple_faces
                        .binary_search(&t)
                        .expect("every triple point is a border face");
                    cut_at_triple[ti][opposite_slot(conn, label, t, cut.tiles)] =
                        CutId::from(b.cuts.len());
                }
            }
            b.cuts.push(Cut {
                ends: Some([start_end, end]),
                ..cut
            });
        }
        for &f in border_faces {
            for i in 0..3 {
                let e = conn.face_edges(f)[i];
                if visited[f.idx()] & (1 << i) == 0 && edge_is_border(conn, label, e) {
                    let (_, cut) = b.walk_marking(conn, pos, label, f, i, false, visited);
                    b.cuts.push(cut);
                }
            }
        }
        for &f in border_faces {
            visited[f.idx()] = 0;
        }
        b.triples = triple_faces
            .into_iter()
            .zip(cut_at_triple)
            .map(|(face, cuts)| BorderTriple { face, cuts })
            .collect();
        boundary_arcs(conn, pos, label, &mut b);
        b
    }

    /// Walks one cut with [`walk_cut`] into `self.segments`, marking its
    /// face slots in `visited`: the end reached, and the cut (no ends yet).
    #[allow(clippy::too_many_arguments)]
    fn walk_marking(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        f: FaceId,
        i: usize,
        from_boundary: bool,
        visited: &mut [u8],
    ) -> (Option<CutEnd>, Cut) {
        let s0 = self.segments.len();
        let (end, length) = walk_cut(conn, pos, label, f, i, from_boundary, &mut self.segments);
        for &(g, e) in &self.segments[s0..] {
            visited[g.idx()] |= 1 << slot_of(conn, g, e);
        }
        let cut = Cut {
            tiles: tile_pair(conn, label, conn.face_edges(f)[i]),
            ends: None,
            length,
            segments: s0..self.segments.len(),
        };
        (end, cut)
    }
}

/// The triple points among `border_faces`, sorted.
#[cfg(test)]
fn triple_faces(conn: &Connectivity, label: &[TileId], border_faces: &[FaceId]) -> Vec<FaceId> {
    let mut t: Vec<FaceId> = border_faces
        .iter()
        .copied()
        .filter(|&f| is_triple(conn, label, f))
        .collect();
    t.sort_unstable();
    t
}

/// Where `Borders::compute` starts walking cuts, in order: every slot of
/// every triple point, then every border slot on the boundary (by face and
/// slot), each with the end it starts from.
#[cfg(test)]
fn cut_starts(
    conn: &Connectivity,
    label: &[TileId],
    border_faces: &[FaceId],
    triple_faces: &[FaceId],
) -> Vec<(FaceId, usize, CutEnd)> {
    let mut starts: Vec<(FaceId, usize, CutEnd)> = Vec::new();
    for &f in triple_faces {
        for i in 0..3 {
            starts.push((f, i, CutEnd::Triple(f)));
        }
    }
    let mut boundary_starts: Vec<(FaceId, usize, CutEnd)> = Vec::new();
    for &f in border_faces {
        for (i, &e) in conn.face_edges(f).iter().enumerate() {
            if conn.is_boundary_edge(e) && edge_is_border(conn, label, e) {
                boundary_starts.push((f, i, CutEnd::Boundary(e)));
            }
        }
    }
    boundary_starts.sort_unstable_by_key(|&(f, i, _)| (f, i));
    starts.extend(boundary_starts);
    starts
}

/// Positive lengths in decreasing order (their bit patterns increase with them).
pub(super) fn longer_first(length: f64) -> u64 {
    !length.to_bits()
}

const NONE: u32 = u32::MAX;
/// Marks a triple point in [`BorderCache`]'s per-face array.
const TRIPLE: u32 = 1 << 31;

/// Walks one cut as `Borders::compute` does, appending its segments to
/// `segs`: from face `f0`, entering it through the boundary edge in slot `i0`
/// (`from_boundary`) or leaving it through slot `i0`. Returns the end reached
/// (`None` when it comes back to `f0`: a closed cut) and the length, summed in
/// walk order. The same start gives bit for bit the same cut.
fn walk_cut(
    conn: &Connectivity,
    pos: &[DVec3],
    label: &[TileId],
    f0: FaceId,
    i0: usize,
    from_boundary: bool,
    segs: &mut Vec<(FaceId, EdgeId)>,
) -> (Option<CutEnd>, f64) {
    let mut len = 0.0;
    let end = walk_segments(conn, pos, label, f0, i0, from_boundary, |g, e, l| {
        segs.push((g, e));
        len += l;
    });
    (end, len)
}

/// [`walk_cut`]'s walk: hands each segment, in walk order, with its length
/// to `seg`, and returns the end reached.
fn walk_segments(
    conn: &Connectivity,
    pos: &[DVec3],
    label: &[TileId],
    f0: FaceId,
    i0: usize,
    from_boundary: bool,
    mut seg: impl FnMut(FaceId, EdgeId, f64),
) -> Option<CutEnd> {
    let mut f = f0;
    let mut i = i0;
    let mut push = |g: FaceId, e: EdgeId| seg(g, e, segment_length(conn, pos, g, e));
    // Having arrived at face g through slot j: ends there or picks the exit.
    let exit = |g: FaceId, j: usize| {
        if is_triple(conn, label, g) {
            return Err(Some(CutEnd::Triple(g)));
        }
        match other_border_slot(conn, label, g, j) {
            // Back at the start face, about to leave it again: closed (a
            // walk from the boundary is a path and never comes back).
            Some(k) if !(g == f0 && k == i0 && !from_boundary) => Ok(k),
            _ => Err(None),
        }
    };
    if from_boundary {
        push(f, conn.face_edges(f)[i]);
        match exit(f, i) {
            Ok(k) => i = k,
            Err(end) => return end,
        }
    }
    loop {
        let e = conn.face_edges(f)[i];
        push(f, e);
        let Some(g) = conn.face_across(f, e) else {
            return Some(CutEnd::Boundary(e));
        };
        let j = slot_of(conn, g, e);
        push(g, e);
        match exit(g, j) {
            Ok(k) => {
                f = g;
                i = k;
            }
            Err(end) => return end,
        }
    }
}

/// The slot of edge `e` in face `f`, which it is an edge of.
#[inline]
fn slot_of(conn: &Connectivity, f: FaceId, e: EdgeId) -> usize {
    conn.edge_slot(f, e)
        .expect("a cut's segment edge is an edge of its face")
}

/// Scratch of [`cut_through`]: the two halves of a cut walked from one of
/// its faces, each segment with its length, and the cut they join into.
#[derive(Clone, Debug, Default)]
struct HalfWalks {
    segs: [Vec<(FaceId, EdgeId)>; 2],
    lens: [Vec<f64>; 2],
    joined: Vec<(FaceId, EdgeId)>,
}

/// The cut through slot `i` of border face `f` (`triple`: `f` is a triple
/// point), as `Borders::compute` walks it from where it starts it: the
/// smaller of its ends as (kind, face, slot), triple points before the
/// boundary; a closed cut from `f` itself (walked again from its start when
/// listed). Walked once each way from `f` and joined in the order of a walk
/// from the start, its length summed in that order: bit for bit that walk,
/// in one walk's steps where finding the start first took two.
fn cut_through(
    conn: &Connectivity,
    pos: &[DVec3],
    label: &[TileId],
    f: FaceId,
    i: usize,
    triple: bool,
    w: &mut HalfWalks,
) -> CutRec {
    let half = |w: &mut HalfWalks, k: usize, slot: usize| {
        let (segs, lens) = (&mut w.segs[k], &mut w.lens[k]);
        segs.clear();
        lens.clear();
        walk_segments(conn, pos, label, f, slot, false, |g, e, l| {
            segs.push((g, e));
            lens.push(l);
        })
    };
    let Some(end_a) = half(w, 0, i) else {
        let length = w.lens[0].iter().fold(0.0, |acc, l| acc + l);
        return CutRec {
            tiles: tile_pair(conn, label, w.segs[0][0].1),
            ends: None,
            length,
            segs: Segs::new(&w.segs[0]),
            start: None,
        };
    };
    // A triple end by its arrival slot, a boundary end by the slot of its
    // boundary edge.
    let start_of = |end: CutEnd, segs: &[(FaceId, EdgeId)]| {
        let (last_face, last_edge) = *segs.last().expect("a walk has a segment");
        match end {
            CutEnd::Triple(g) => CutStart {
                from: StartAt::Triple,
                face: g.0,
                slot: slot_of(conn, g, last_edge) as u32,
            },
            CutEnd::Boundary(e) => CutStart {
                from: StartAt::Boundary,
                face: last_face.0,
                slot: slot_of(conn, last_face, e) as u32,
            },
        }
    };
    let start_a = start_of(end_a, &w.segs[0]);
    // The halves in the order of the walk from the start (`back` reversed,
    // then `ahead`; no `ahead` when the start is `f`, a triple point), and
    // the ends: the start's, then the other.
    let (back, ahead, start, ends) = if triple {
        let at_f = CutStart {
            from: StartAt::Triple,
            face: f.0,
            slot: i as u32,
        };
        if start_a <= at_f {
            (Some(0), None, start_a, [end_a, CutEnd::Triple(f)])
        } else {
            (None, Some(0), at_f, [CutEnd::Triple(f), end_a])
        }
    } else {
        let other = other_border_slot(conn, label, f, i)
            .expect("a border face that is no triple point has two border slots");
        let end_b = half(w, 1, other).expect("a cut with one end has two");
        let start_b = start_of(end_b, &w.segs[1]);
        if start_a <= start_b {
            (Some(0), Some(1), start_a, [end_a, end_b])
        } else {
            (Some(1), Some(0), start_b, [end_b, end_a])
        }
    };
    w.joined.clear();
    let mut length = 0.0;
    if let Some(k) = back {
        w.joined.extend(w.segs[k].iter().rev());
        length = w.lens[k].iter().rev().fold(length, |acc, l| acc + l);
    }
    if let Some(k) = ahead {
        w.joined.extend_from_slice(&w.segs[k]);
        length = w.lens[k].iter().fold(length, |acc, l| acc + l);
    }
    CutRec {
        tiles: tile_pair(conn, label, w.joined[0].1),
        ends: Some(ends),
        length,
        segs: Segs::new(&w.joined),
        start: Some(start),
    }
}

/// What a cut is walked from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum StartAt {
    /// A triple point (these cuts come first).
    Triple,
    /// The boundary.
    Boundary,
}

/// Where `Borders::compute` starts a cut that is no loop; ordered as it
/// lists them: by kind, face, then slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CutStart {
    from: StartAt,
    face: u32,
    slot: u32,
}

/// One cut kept by [`BorderCache`].
#[derive(Clone, Debug)]
struct CutRec {
    tiles: [TileId; 2],
    ends: Option<[CutEnd; 2]>,
    length: f64,
    segs: Segs,
    /// Where `Borders::compute` starts it, which orders the cuts; closed
    /// cuts (`None`) come last, ordered by the border face list.
    start: Option<CutStart>,
}

/// A kept cut's segments: up to two in place (most cuts of a fine tiling,
/// every cut of a triangle soup), more in a slice of exactly their number;
/// so no cut holds an allocation it does not need, or room to grow.
#[derive(Clone, Debug)]
enum Segs {
    Few(u8, [(FaceId, EdgeId); 2]),
    Many(Box<[(FaceId, EdgeId)]>),
}

impl Segs {
    fn new(segs: &[(FaceId, EdgeId)]) -> Self {
        if segs.len() <= 2 {
            let mut few = [(FaceId::INVALID, EdgeId::INVALID); 2];
            few[..segs.len()].copy_from_slice(segs);
            Segs::Few(segs.len() as u8, few)
        } else {
            Segs::Many(segs.into())
        }
    }

    fn as_slice(&self) -> &[(FaceId, EdgeId)] {
        match self {
            Segs::Few(n, few) => &few[..*n as usize],
            Segs::Many(many) => many,
        }
    }
}

/// A kept cut without its segments: what the kept checks read.
#[derive(Clone, Copy, Debug)]
pub struct CutSummary {
    /// The two tiles, smaller first.
    pub tiles: [TileId; 2],
    /// Its ends; `None` for a closed cut.
    pub ends: Option<[CutEnd; 2]>,
    /// Its length (of a closed cut: as last walked).
    pub length: f64,
    /// Where it is walked from, which orders the cuts; `None`: closed.
    pub start: Option<CutStart>,
}

/// A change to the kept borders, in the order made, for whoever keeps
/// something derived from them up to date ([`super::kept_checks`]).
#[derive(Clone, Copy, Debug)]
pub enum CacheEvent {
    /// The cut with this id was walked and filed.
    CutAdded(u32),
    /// A cut was dropped: its id and what it was are at this index of the
    /// removed cuts [`BorderCache::take_events`] gives (events stay small:
    /// the first check files every cut of the mesh).
    CutRemoved(u32),
    /// This face became a triple point (or was one again after a change),
    /// filed under this entry ([`BorderCache::triple_entry`]).
    TripleAdded(FaceId, u32),
    /// This face was a triple point and its corners changed tile; its entry.
    TripleRemoved(FaceId, u32),
}

/// The borders of a labelling, kept up to date as labels change: after a
/// restart only the cuts through faces whose corners changed tile are walked
/// again, so its cost is the changed region's, not the mesh's.
/// `BorderCache::borders` gives exactly what `Borders::compute` gives (the
/// same cuts in the same order, each walked from the same start), without the
/// segments, which [`BorderCache::segments`] gives per cut.
#[derive(Clone, Debug)]
pub struct BorderCache {
    /// Per face: the cut through it (border faces that are no triple point),
    /// or, for a triple point, `TRIPLE` and its entry in `triples`. One
    /// array, so that a face costs one look whatever it is.
    face_cut: Vec<u32>,
    /// A bit per face: whether `face_cut` files anything (what a listing asks
    /// of every face around a changed vertex; 1/32 of `face_cut`'s size, so
    /// it mostly stays in cache).
    filed: Bits,
    /// Per triple point entry: the cut through each edge slot; its face.
    triples: Vec<[u32; 3]>,
    triple_face: Vec<u32>,
    free_triples: Vec<u32>,
    cuts: Vec<Option<CutRec>>,
    free: Vec<u32>,
    order: std::collections::BTreeMap<CutStart, u32>,
    closed: std::collections::BTreeSet<u32>,
    /// The closed cuts walked from where the listing walks them, in the
    /// order the check picks them: longest first, then by that face's place
    /// in the border face list; the others are in `closed_dirty`.
    closed_index: std::collections::BTreeSet<(u64, u32, u32)>,
    /// Per cut id: for a closed cut in `closed_index`, the face it was walked
    /// from and that face's place in the border face list.
    closed_from: Vec<Option<(FaceId, u32)>>,
    /// Closed cuts to walk again before the next check (new, or their first
    /// face in the list may have changed); may hold stale ids.
    closed_dirty: Vec<u32>,
    marks: Marks,
    faces: Vec<FaceId>,
    walks: HalfWalks,
    /// The changes since [`BorderCache::take_events`] was last called.
    events: Vec<CacheEvent>,
    removed: Vec<(u32, CutSummary)>,
}

impl BorderCache {
    /// A cache for a mesh with no borders yet (every label equal or unset).
    pub fn new(conn: &Connectivity) -> Self {
        BorderCache {
            face_cut: vec![NONE; conn.face_count()],
            filed: Bits::new(conn.face_count()),
            triples: Vec::new(),
            triple_face: Vec::new(),
            free_triples: Vec::new(),
            cuts: Vec::new(),
            free: Vec::new(),
            order: Default::default(),
            closed: Default::default(),
            closed_index: Default::default(),
            closed_from: Vec::new(),
            closed_dirty: Vec::new(),
            marks: Marks::new(conn.face_count()),
            faces: Vec::new(),
            walks: HalfWalks::default(),
            events: Vec::new(),
            removed: Vec::new(),
        }
    }

    /// The changes made since the last call, in order (and forgets them).
    pub fn take_events(
        &mut self,
        into: &mut Vec<CacheEvent>,
        removed: &mut Vec<(u32, CutSummary)>,
    ) {
        into.clear();
        std::mem::swap(into, &mut self.events);
        removed.clear();
        std::mem::swap(removed, &mut self.removed);
    }

    /// Every kept cut in the order `Borders::compute` lists them when no
    /// cut is closed (as in a valid tiling; closed cuts, if any, come last
    /// by id, as last walked).
    pub fn cuts_in_order(&self) -> impl Iterator<Item = CutSummary> + '_ {
        self.order
            .values()
            .chain(self.closed.iter())
            .map(|&id| self.cut(id))
    }

    /// The kept cut with id `id`.
    pub fn cut(&self, id: u32) -> CutSummary {
        let c = self.cuts[id as usize].as_ref().expect("a kept cut");
        CutSummary {
            tiles: c.tiles,
            ends: c.ends,
            length: c.length,
            start: c.start,
        }
    }

    /// The cut through each edge slot of triple point `f` (`u32::MAX`: none).
    pub fn triple_slots(&self, f: FaceId) -> Option<[u32; 3]> {
        self.triple_entry(f).map(|t| self.triples[t])
    }

    /// The entry of face `f`, if it is a triple point: a small number,
    /// reused once the face is no triple point any more.
    #[inline]
    pub fn triple_entry(&self, f: FaceId) -> Option<usize> {
        let c = self.face_cut[f.idx()];
        (c != NONE && c & TRIPLE != 0).then_some((c & !TRIPLE) as usize)
    }

    /// Files face `f` as a triple point with no cuts yet.
    fn add_triple(&mut self, f: FaceId) {
        let t = match self.free_triples.pop() {
            Some(t) => t,
            None => {
                self.triples.push([NONE; 3]);
                self.triple_face.push(NONE);
                (self.triples.len() - 1) as u32
            }
        };
        self.triples[t as usize] = [NONE; 3];
        self.triple_face[t as usize] = f.0;
        self.file(f, TRIPLE | t);
        self.events.push(CacheEvent::TripleAdded(f, t));
    }

    /// Files `c` (a cut id, `TRIPLE` and an entry, or `NONE`) at face `f`.
    #[inline]
    fn file(&mut self, f: FaceId, c: u32) {
        self.face_cut[f.idx()] = c;
        self.filed.set(f.idx(), c != NONE);
    }

    /// Unfiles triple point `f`: its cuts, by slot.
    fn remove_triple(&mut self, f: FaceId, t: usize) -> [u32; 3] {
        self.file(f, NONE);
        self.triple_face[t] = NONE;
        self.free_triples.push(t as u32);
        self.events.push(CacheEvent::TripleRemoved(f, t as u32));
        self.triples[t]
    }

    /// The closed cuts in the order `Borders::compute` lists them, each
    /// walked again from where it does (so their lengths are its, to the bit).
    #[cfg(test)]
    pub fn walk_closed_cuts(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        border_slot: &[u32],
    ) -> Vec<u32> {
        let order = self.closed_cuts_in_order(conn, label, border_slot);
        order
            .into_iter()
            .map(|(_, _, id)| {
                self.walk_closed_again(conn, pos, label, border_slot, id);
                id
            })
            .collect()
    }

    /// Notes faces that changed place in the border face list (`moved`,
    /// `border_slot` the places now), after [`Self::update`]: a closed cut
    /// through one is walked again before the next check if that face may now
    /// be its first in the list, or was and moved back. Places only move
    /// down but when a trial is undone; each move costs a look.
    pub fn faces_moved(&mut self, moved: &[FaceId], border_slot: &[u32]) {
        for &g in moved {
            let c = self.face_cut[g.idx()];
            if c == NONE || c & TRIPLE != 0 {
                continue;
            }
            let Some((from, slot)) = self.closed_from[c as usize] else {
                continue; // open, or closed and walked again anyway
            };
            let now = border_slot[g.idx()];
            let length = self.cuts[c as usize].as_ref().expect("a closed cut").length;
            if g == from && now < slot {
                // Still the first: the same walk, a new place in the order.
                self.closed_index.remove(&(longer_first(length), slot, c));
                self.closed_index.insert((longer_first(length), now, c));
                self.closed_from[c as usize] = Some((from, now));
            } else if g == from || now < slot {
                self.closed_index.remove(&(longer_first(length), slot, c));
                self.closed_from[c as usize] = None;
                self.closed_dirty.push(c);
            }
        }
    }

    /// For the tiler's self-check: every closed cut filed in `closed_index`
    /// is filed under its first face in the border face list now, at that
    /// face's place, and with the length of a walk from there, to the bit;
    /// the others wait in `closed_dirty`.
    #[cfg(test)]
    pub fn check_closed_index(
        &self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        border_slot: &[u32],
    ) {
        let mut filed = 0;
        for &id in &self.closed {
            let Some((from, slot)) = self.closed_from[id as usize] else {
                assert!(
                    self.closed_dirty.contains(&id),
                    "closed cut {id} neither filed nor due"
                );
                continue;
            };
            filed += 1;
            let (now, i, f) = self.closed_start(conn, label, border_slot, id);
            assert_eq!((f, now), (from, slot), "closed cut {id}'s first face");
            let (_, len) = walk_cut(conn, pos, label, f, i, false, &mut Vec::new());
            let c = self.cuts[id as usize].as_ref().expect("a closed cut");
            assert_eq!(
                len.to_bits(),
                c.length.to_bits(),
                "closed cut {id}'s length"
            );
            assert!(
                self.closed_index.contains(&(longer_first(len), slot, id)),
                "closed cut {id} not filed"
            );
        }
        assert_eq!(filed, self.closed_index.len(), "stale closed cuts filed");
    }

    /// The longest closed cut, ties to the first `Borders::compute` lists
    /// (the first of `walk_closed_cuts`'s with the greatest length),
    /// walked from where that listing walks it: what the checks ask of the
    /// closed cuts. Each closed cut is walked again only when new or when its
    /// first face in the border face list may have changed
    /// ([`Self::faces_moved`]), so a check costs what changed, not every
    /// closed cut of the mesh (one per closed part, thousands on a scan with
    /// floating parts, until each is repaired).
    pub fn longest_closed_cut(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        border_slot: &[u32],
    ) -> Option<u32> {
        for id in std::mem::take(&mut self.closed_dirty) {
            let live = matches!(&self.cuts[id as usize], Some(c) if c.start.is_none());
            if live && self.closed_from[id as usize].is_none() {
                self.walk_closed_again(conn, pos, label, border_slot, id);
            }
        }
        self.closed_index.first().map(|&(_, _, id)| id)
    }

    /// Walks the closed cut `id` again from where the listing walks it (its
    /// first face in the border face list, `border_slot`), keeping its
    /// segments and length, and files it in `closed_index`.
    fn walk_closed_again(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        border_slot: &[u32],
        id: u32,
    ) {
        let (slot, i, f) = self.closed_start(conn, label, border_slot, id);
        let mut segs = std::mem::take(&mut self.walks.joined);
        segs.clear();
        let (_, len) = walk_cut(conn, pos, label, f, i, false, &mut segs);
        let c = self.cuts[id as usize].as_mut().expect("a closed cut");
        if let Some((_, old)) = self.closed_from[id as usize] {
            self.closed_index.remove(&(longer_first(c.length), old, id));
        }
        self.closed_index.insert((longer_first(len), slot, id));
        self.closed_from[id as usize] = Some((f, slot));
        c.segs = Segs::new(&segs);
        c.length = len;
        self.walks.joined = segs;
    }

    fn remove_cut(&mut self, c: u32) {
        let Some(rec) = self.cuts[c as usize].take() else {
            return;
        };
        self.events
            .push(CacheEvent::CutRemoved(self.removed.len() as u32));
        self.removed.push((
            c,
            CutSummary {
                tiles: rec.tiles,
                ends: rec.ends,
                length: rec.length,
                start: rec.start,
            },
        ));
        for &(g, _) in rec.segs.as_slice() {
            if self.face_cut[g.idx()] == c {
                self.file(g, NONE);
            }
            if let Some(t) = self.triple_entry(g) {
                for x in self.triples[t].iter_mut().filter(|x| **x == c) {
                    *x = NONE;
                }
            }
            if self.marks.mark(g.idx()) {
                self.faces.push(g);
            }
        }
        match rec.start {
            Some(start) => {
                self.order.remove(&start);
            }
            None => {
                self.closed.remove(&c);
                if let Some((_, slot)) = self.closed_from[c as usize].take() {
                    self.closed_index
                        .remove(&(longer_first(rec.length), slot, c));
                }
            }
        }
        self.free.push(c);
    }

    /// Brings the cuts up to date after the tiles of `changed` vertices (and
    /// only theirs) changed; `label` is the new labelling, `is_border` says
    /// which faces have corners in more than one tile under it.
    pub fn update(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        changed: &Changed,
        is_border: &Bits,
    ) {
        self.marks.new_pass();
        self.faces.clear();
        // A pass over the faces costs a look at each (one sequential pass)
        // and a few at each border face; one over the changed rings, a few
        // scattered looks per ring entry. (The border faces are counted only
        // for an update that may pay: a count reads a word per 64 faces.)
        let (rings, faces) = (6 * changed.list.len(), conn.face_count() / 8);
        if rings > faces && rings > faces + 16 * is_border.count() {
            self.list_by_faces(conn, changed, is_border);
        } else {
            self.list_by_rings(conn, changed.list, is_border);
        }
        #[cfg(test)]
        if super::border_self_check() {
            self.check_listing(conn, changed, is_border);
        }
        self.update_listed(conn, pos, label);
    }

    /// The faces to update: each valid face around a changed vertex that is
    /// a border face or has a cut filed, once, in ring order of the changed
    /// vertices in turn.
    fn list_by_rings(&mut self, conn: &Connectivity, changed: &[VertexId], is_border: &Bits) {
        let offs = conn.ring_offsets();
        for (i, &v) in changed.iter().enumerate() {
            // The vertices come in growth order, all over the mesh: their
            // faces are asked for ahead, in two steps.
            if let Some(&w) = changed.get(i + 16) {
                prefetch(offs, w.idx());
            }
            if let Some(&w) = changed.get(i + 8) {
                prefetch(conn.ring_faces_flat(), offs[w.idx()] as usize);
            }
            for &f in conn.ring_faces(v) {
                // A face inside one tile with no cut filed has nothing to
                // update: it is left out (two bits, which stay in cache, not
                // its three corners' tiles), the others keep their order.
                if f.is_valid() && self.may_change(f, is_border) && self.marks.mark(f.idx()) {
                    self.faces.push(f);
                }
            }
        }
    }

    /// What [`Self::list_by_rings`] lists, from a pass over the faces: each
    /// border face or face with a cut filed that has a changed corner, in the
    /// order the rings would first reach it (its earliest changed corner,
    /// then its place in that corner's ring). The work is the faces' number
    /// and the borders', not the changed rings'.
    fn list_by_faces(&mut self, conn: &Connectivity, changed: &Changed, is_border: &Bits) {
        // First the faces (one pass), then their corners, which are anywhere
        // in the mesh: asked for a few faces ahead. (Rare: no scratch kept.)
        let candidates: Vec<FaceId> = (0..self.face_cut.len())
            .map(FaceId::from)
            .filter(|&f| self.may_change(f, is_border))
            .collect();
        let tris = conn.triangles();
        let mut keyed: Vec<(u64, FaceId)> = Vec::new();
        for (i, &f) in candidates.iter().enumerate() {
            if let Some(&g) = candidates.get(i + 8) {
                prefetch(tris, g.idx());
            }
            if let Some(&g) = candidates.get(i + 4) {
                for v in conn.face(g) {
                    prefetch(changed.position, v.idx());
                }
            }
            let (at, v) = conn
                .face(f)
                .into_iter()
                .map(|v| (changed.position[v.idx()], v))
                .min()
                .expect("a face has corners");
            if at == NOT_CHANGED {
                continue;
            }
            let k = conn
                .ring_faces(v)
                .iter()
                .position(|&g| g == f)
                .expect("a face is in the rings of its corners");
            keyed.push(((u64::from(at) << 32) | k as u64, f));
        }
        keyed.sort_unstable();
        for &(_, f) in &keyed {
            self.marks.mark(f.idx());
            self.faces.push(f);
        }
    }

    /// Whether face `f` may need its cuts walked again when a corner
    /// changes tile: it is a border face, or a cut is filed through it.
    #[inline]
    fn may_change(&self, f: FaceId, is_border: &Bits) -> bool {
        is_border.get(f.idx()) || self.filed.get(f.idx())
    }

    /// Both listings agree (the self-check: every update of the tests that
    /// run it).
    #[cfg(test)]
    fn check_listing(&mut self, conn: &Connectivity, changed: &Changed, is_border: &Bits) {
        for (i, v) in changed.list.iter().enumerate() {
            assert_eq!(
                changed.position[v.idx()] as usize,
                i,
                "a changed vertex's place"
            );
        }
        let listed = std::mem::take(&mut self.faces);
        for by_faces in [true, false] {
            self.marks.new_pass();
            self.faces.clear();
            if by_faces {
                self.list_by_faces(conn, changed, is_border);
            } else {
                self.list_by_rings(conn, changed.list, is_border);
            }
            assert_eq!(
                self.faces, listed,
                "the listings of changed faces differ (by faces: {by_faces})"
            );
        }
        self.marks.new_pass();
        for f in &listed {
            self.marks.mark(f.idx());
        }
        self.faces = listed;
    }

    /// The rest of [`Self::update`], the faces to update listed.
    fn update_listed(&mut self, conn: &Connectivity, pos: &[DVec3], label: &[TileId]) {
        // Remove every cut through a changed face; their faces join the list.
        let dirty = self.faces.len();
        for k in 0..dirty {
            let f = self.faces[k];
            if let Some(t) = self.triple_entry(f) {
                for c in self.remove_triple(f, t) {
                    if c != NONE {
                        self.remove_cut(c);
                    }
                }
            } else if self.face_cut[f.idx()] != NONE {
                self.remove_cut(self.face_cut[f.idx()]);
            }
        }
        for k in 0..self.faces.len() {
            let f = self.faces[k];
            if self.triple_entry(f).is_none() && is_triple(conn, label, f) {
                self.add_triple(f);
            }
        }
        // Walk every border slot left without a cut. Slot i joins corners i
        // and i + 1: its tiles read from the face's corners, not its edge.
        for k in 0..self.faces.len() {
            let f = self.faces[k];
            let l = conn.face(f).map(|v| label[v.idx()]);
            for i in 0..3 {
                debug_assert_eq!(
                    l[i] != l[(i + 1) % 3],
                    edge_is_border(conn, label, conn.face_edges(f)[i])
                );
                if l[i] == l[(i + 1) % 3] {
                    continue;
                }
                let assigned = match self.triple_entry(f) {
                    Some(t) => self.triples[t][i] != NONE,
                    None => self.face_cut[f.idx()] != NONE,
                };
                if !assigned {
                    self.add_cut(conn, pos, label, f, i);
                }
            }
        }
    }

    /// For the tiler's self-check: every kept cut owns its faces, and each of
    /// its edges is a border.
    #[doc(hidden)]
    pub fn debug_check(&self, conn: &Connectivity, label: &[TileId], what: &str) {
        if let Some(f) =
            (0..self.face_cut.len()).find(|&f| self.filed.get(f) != (self.face_cut[f] != NONE))
        {
            panic!(
                "{what}: face {f}'s filed bit disagrees with its entry {}",
                self.face_cut[f]
            );
        }
        for (id, c) in self.cuts.iter().enumerate() {
            let Some(c) = c else { continue };
            for &(g, e) in c.segs.as_slice() {
                let owned = match self.triple_entry(g) {
                    Some(t) => self.triples[t][slot_of(conn, g, e)] == id as u32,
                    None => self.face_cut[g.idx()] == id as u32,
                };
                let [x, y] = conn.edge(e);
                assert!(
                    owned && label[x.idx()] != label[y.idx()],
                    "{what}: cut {id} lost face {g:?} (owned {owned}) {c:?}"
                );
            }
        }
    }

    /// Finds the cut through slot `i` of border face `f`, walks it from where
    /// `Borders::compute` would, and records it.
    fn add_cut(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        f: FaceId,
        i: usize,
    ) {
        let triple = self.triple_entry(f).is_some();
        let rec = cut_through(conn, pos, label, f, i, triple, &mut self.walks);
        self.record(conn, rec);
    }

    /// Files `rec` under a free id: at its faces, in the order of cuts.
    fn record(&mut self, conn: &Connectivity, rec: CutRec) {
        let id = match self.free.pop() {
            Some(id) => id,
            None => {
                self.cuts.push(None);
                self.closed_from.push(None);
                (self.cuts.len() - 1) as u32
            }
        };
        // Fewer cuts than 2^31: three per face at most, and the memory check
        // refuses meshes of that size long before.
        assert!(id & TRIPLE == 0, "more than 2^31 cuts");
        for &(g, e) in rec.segs.as_slice() {
            match self.triple_entry(g) {
                Some(t) => self.triples[t][slot_of(conn, g, e)] = id,
                None => self.file(g, id),
            }
        }
        match rec.start {
            Some(start) => {
                self.order.insert(start, id);
            }
            None => {
                self.closed.insert(id);
                self.closed_dirty.push(id);
            }
        }
        self.cuts[id as usize] = Some(rec);
        self.events.push(CacheEvent::CutAdded(id));
    }

    /// The segments of the cut with id `id` (see `Borders::ids`).
    pub fn segments(&self, id: u32) -> &[(FaceId, EdgeId)] {
        self.cuts[id as usize]
            .as_ref()
            .map_or(&[], |c| c.segs.as_slice())
    }

    /// The borders, as `Borders::compute` gives them but without segments
    /// (`Borders::ids` names each cut's id here). `border_slot` is the slot
    /// of every border face in the tiler's border face list, which orders the
    /// closed cuts (each is walked again from its first face in that list).
    #[cfg(test)]
    pub fn borders(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        tile_count: usize,
        border_slot: &[u32],
    ) -> Borders {
        let mut b = Borders::empty(tile_count);
        // Per cache id: its index in `b.cuts`.
        let mut index = vec![NONE; self.cuts.len()];
        for &id in self.order.values() {
            self.list_cut(&mut b, &mut index, id);
        }
        for id in self.walk_closed_cuts(conn, pos, label, border_slot) {
            self.list_cut(&mut b, &mut index, id);
        }
        b.triples = self.triple_points(conn, label, &index);
        boundary_arcs(conn, pos, label, &mut b);
        b
    }

    /// Appends the kept cut `id` to `b.cuts` (without segments).
    #[cfg(test)]
    fn list_cut(&self, b: &mut Borders, index: &mut [u32], id: u32) {
        let c = self.cuts[id as usize].as_ref().expect("listed cut");
        index[id as usize] = b.cuts.len() as u32;
        b.cuts.push(Cut {
            tiles: c.tiles,
            ends: c.ends,
            length: c.length,
            segments: 0..0,
        });
        b.ids.push(id);
    }

    /// The closed cuts in the order `Borders::compute` finds them, each as
    /// where it walks it from: (slot, face, cache id).
    #[cfg(test)]
    fn closed_cuts_in_order(
        &self,
        conn: &Connectivity,
        label: &[TileId],
        border_slot: &[u32],
    ) -> Vec<(usize, FaceId, u32)> {
        let mut closed: Vec<(u32, u32, usize, FaceId)> = self
            .closed
            .iter()
            .map(|&id| {
                let (slot, i, f) = self.closed_start(conn, label, border_slot, id);
                (slot, id, i, f)
            })
            .collect();
        closed.sort_unstable_by_key(|c| c.0);
        closed.into_iter().map(|(_, id, i, f)| (i, f, id)).collect()
    }

    /// Where `Borders::compute` walks the closed cut `id` from: its first
    /// face in the border face list (`border_slot`), that face's first border
    /// slot; as (place in the list, slot, face).
    fn closed_start(
        &self,
        conn: &Connectivity,
        label: &[TileId],
        border_slot: &[u32],
        id: u32,
    ) -> (u32, usize, FaceId) {
        let c = self.cuts[id as usize].as_ref().expect("a closed cut");
        let (slot, f) = c
            .segs
            .as_slice()
            .iter()
            .map(|&(g, _)| (border_slot[g.idx()], g))
            .min()
            .expect("a cut has segments");
        let fe = conn.face_edges(f);
        let i = (0..3)
            .find(|&k| edge_is_border(conn, label, fe[k]))
            .expect("a face of a cut has a border slot");
        (slot, i, f)
    }

    /// The triple points, by face, with their cuts' indices in the list
    /// (`index`, per cache id).
    #[cfg(test)]
    fn triple_points(
        &self,
        conn: &Connectivity,
        label: &[TileId],
        index: &[u32],
    ) -> Vec<BorderTriple> {
        let mut by_face: Vec<(u32, usize)> = (0..self.triples.len())
            .filter(|&t| self.triple_face[t] != NONE)
            .map(|t| (self.triple_face[t], t))
            .collect();
        by_face.sort_unstable();
        by_face
            .into_iter()
            .map(|(f, t)| {
                let slots = &self.triples[t];
                let face = FaceId(f);
                let mut cuts = [CutId::INVALID; 3];
                for &c in slots.iter().filter(|&&c| c != NONE) {
                    let t = self.cuts[c as usize].as_ref().expect("listed cut").tiles;
                    cuts[opposite_slot(conn, label, face, t)] = CutId(index[c as usize]);
                }
                BorderTriple { face, cuts }
            })
            .collect()
    }
}

/// Boundary arcs and lengths per tile: runs of equal tiles along each loop.
#[cfg(test)]
fn boundary_arcs(conn: &Connectivity, pos: &[DVec3], label: &[TileId], b: &mut Borders) {
    let lab = |v: VertexId| label[v.idx()];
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
            b.boundary_arcs[lab(lp[start]).idx()].push(BoundaryArc {
                boundary_loop: LoopId::from(li),
                start,
                len,
            });
        }
    }
}

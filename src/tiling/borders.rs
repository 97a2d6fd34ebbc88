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
//! [`Borders::compute`] builds them from scratch; [`BorderCache`] keeps them
//! up to date as tiles change, walking again only the cuts through faces
//! whose corners changed tile, and lists exactly what `compute` would.

use super::marks::Marks;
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
    /// From [`BorderCache::borders`]: each cut's id in the cache, whose
    /// [`BorderCache::segments`] it has (`segments` is then empty).
    pub ids: Vec<u32>,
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

        boundary_arcs(conn, pos, label, &mut b);
        b
    }
}

const NONE: u32 = u32::MAX;

/// Walks one cut as [`Borders::compute`] does, appending its segments to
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
    let lab = |v: VertexId| label[v.idx()];
    let edge_is_border = |e: EdgeId| {
        let [x, y] = conn.edge(e);
        lab(x) != lab(y)
    };
    let is_triple = |f: FaceId| {
        let [x, y, z] = conn.face(f);
        lab(x) != lab(y) && lab(y) != lab(z) && lab(x) != lab(z)
    };
    let mut len = 0.0;
    let mut f = f0;
    let mut i = i0;
    // Arrives at face g through slot j: ends there or picks the exit.
    let arrive = |segs: &mut Vec<(FaceId, EdgeId)>, g: FaceId, j: usize, len: &mut f64| {
        let e = conn.face_edges(g)[j];
        segs.push((g, e));
        *len += (midpoint(pos, conn, e) - centroid(pos, conn, g)).length();
        if is_triple(g) {
            return Err(Some(CutEnd::Triple(g)));
        }
        let fe = conn.face_edges(g);
        match (0..3).find(|&k| k != j && edge_is_border(fe[k])) {
            // Back at the start face, about to leave it again: closed (a
            // walk from the boundary is a path and never comes back).
            Some(k) if !(g == f0 && k == i0 && !from_boundary) => Ok(k),
            _ => Err(None),
        }
    };
    if from_boundary {
        match arrive(segs, f, i, &mut len) {
            Ok(k) => i = k,
            Err(end) => return (end, len),
        }
    }
    loop {
        let e = conn.face_edges(f)[i];
        segs.push((f, e));
        len += (midpoint(pos, conn, e) - centroid(pos, conn, f)).length();
        let [f1, f2] = conn.edge_faces(e);
        let g = if f1 == f { f2 } else { f1 };
        if !g.is_valid() {
            return (Some(CutEnd::Boundary(e)), len);
        }
        let j = slot_of(conn, g, e);
        match arrive(segs, g, j, &mut len) {
            Ok(k) => {
                f = g;
                i = k;
            }
            Err(end) => return (end, len),
        }
    }
}

#[inline]
fn slot_of(conn: &Connectivity, f: FaceId, e: EdgeId) -> usize {
    conn.face_edges(f).iter().position(|&x| x == e).unwrap_or(0)
}

/// One cut kept by [`BorderCache`].
#[derive(Clone, Debug)]
struct CutRec {
    tiles: [TileId; 2],
    ends: Option<[CutEnd; 2]>,
    length: f64,
    segs: Vec<(FaceId, EdgeId)>,
    /// Where [`Borders::compute`] starts it, which orders the cuts: (0, face,
    /// slot) from a triple point, (1, face, slot) from the boundary; closed
    /// cuts (`None`) come last, ordered by the border face list.
    key: Option<(u32, u32)>,
    kind: u8,
}

/// The borders of a labelling, kept up to date as labels change: after a
/// restart only the cuts through faces whose corners changed tile are walked
/// again, so its cost is the changed region's, not the mesh's.
/// [`BorderCache::borders`] gives exactly what [`Borders::compute`] gives (the
/// same cuts in the same order, each walked from the same start), without the
/// segments, which [`BorderCache::segments`] gives per cut.
#[derive(Clone, Debug)]
pub struct BorderCache {
    /// Per face: the cut through it (border faces that are no triple point).
    face_cut: Vec<u32>,
    /// Per triple point face: the cut through each edge slot.
    triple_cuts: std::collections::BTreeMap<u32, [u32; 3]>,
    cuts: Vec<Option<CutRec>>,
    free: Vec<u32>,
    order: std::collections::BTreeMap<(u8, u32, u32), u32>,
    closed: std::collections::BTreeSet<u32>,
    marks: Marks,
    faces: Vec<FaceId>,
    scratch: Vec<(FaceId, EdgeId)>,
}

impl BorderCache {
    /// A cache for a mesh with no borders yet (every label equal or unset).
    pub fn new(conn: &Connectivity) -> Self {
        BorderCache {
            face_cut: vec![NONE; conn.face_count()],
            triple_cuts: Default::default(),
            cuts: Vec::new(),
            free: Vec::new(),
            order: Default::default(),
            closed: Default::default(),
            marks: Marks::new(conn.face_count()),
            faces: Vec::new(),
            scratch: Vec::new(),
        }
    }

    fn remove_cut(&mut self, c: u32) {
        let Some(rec) = self.cuts[c as usize].take() else {
            return;
        };
        for &(g, _) in &rec.segs {
            if self.face_cut[g.idx()] == c {
                self.face_cut[g.idx()] = NONE;
            }
            if let Some(t) = self.triple_cuts.get_mut(&g.0) {
                for x in t.iter_mut().filter(|x| **x == c) {
                    *x = NONE;
                }
            }
            if self.marks.mark(g.idx()) {
                self.faces.push(g);
            }
        }
        match rec.key {
            Some((f, i)) => {
                self.order.remove(&(rec.kind, f, i));
            }
            None => {
                self.closed.remove(&c);
            }
        }
        self.free.push(c);
        self.scratch = rec.segs;
    }

    /// Brings the cuts up to date after the tiles of `changed` vertices (and
    /// only theirs) changed; `label` is the new labelling.
    pub fn update(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        changed: &[VertexId],
    ) {
        let lab = |v: VertexId| label[v.idx()];
        let is_triple = |f: FaceId| {
            let [x, y, z] = conn.face(f);
            lab(x) != lab(y) && lab(y) != lab(z) && lab(x) != lab(z)
        };
        let edge_is_border = |e: EdgeId| {
            let [x, y] = conn.edge(e);
            lab(x) != lab(y)
        };
        self.marks.new_pass();
        self.faces.clear();
        for &v in changed {
            for &f in conn.ring_faces(v) {
                if f.is_valid() && self.marks.mark(f.idx()) {
                    self.faces.push(f);
                }
            }
        }
        // Remove every cut through a changed face; their faces join the list.
        let dirty = self.faces.len();
        for k in 0..dirty {
            let f = self.faces[k];
            let c = self.face_cut[f.idx()];
            if c != NONE {
                self.remove_cut(c);
            }
            if let Some(t) = self.triple_cuts.remove(&f.0) {
                for c in t {
                    if c != NONE {
                        self.remove_cut(c);
                    }
                }
            }
        }
        for k in 0..self.faces.len() {
            let f = self.faces[k];
            if is_triple(f) {
                self.triple_cuts.entry(f.0).or_insert([NONE; 3]);
            }
        }
        // Walk every border slot left without a cut.
        for k in 0..self.faces.len() {
            let f = self.faces[k];
            for i in 0..3 {
                let e = conn.face_edges(f)[i];
                if !edge_is_border(e) {
                    continue;
                }
                let assigned = match self.triple_cuts.get(&f.0) {
                    Some(t) => t[i] != NONE,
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
        for (id, c) in self.cuts.iter().enumerate() {
            let Some(c) = c else { continue };
            for &(g, e) in &c.segs {
                let owned = match self.triple_cuts.get(&g.0) {
                    Some(t) => t[slot_of(conn, g, e)] == id as u32,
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
    /// [`Borders::compute`] would, and records it.
    fn add_cut(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        f: FaceId,
        i: usize,
    ) {
        let mut segs = std::mem::take(&mut self.scratch);
        segs.clear();
        let triple = self.triple_cuts.contains_key(&f.0);
        // One direction, then (from a face inside the cut) the other.
        let (end1, _) = walk_cut(conn, pos, label, f, i, false, &mut segs);
        let last1 = *segs.last().expect("a walk has a segment");
        let start = match end1 {
            None => None, // closed: walked again from its start when listed
            Some(end1) => {
                // Ends as (kind, face, slot): a triple end by its arrival slot,
                // a boundary end by the slot of its boundary edge.
                let end_of = |end: CutEnd, last: (FaceId, EdgeId)| match end {
                    CutEnd::Triple(g) => (0u8, g.0, slot_of(conn, g, last.1) as u32),
                    CutEnd::Boundary(e) => (1u8, last.0 .0, slot_of(conn, last.0, e) as u32),
                };
                let e1 = end_of(end1, last1);
                let e2 = if triple {
                    (0u8, f.0, i as u32)
                } else {
                    let fe = conn.face_edges(f);
                    let lab = |v: VertexId| label[v.idx()];
                    let other = (0..3)
                        .find(|&k| {
                            let [x, y] = conn.edge(fe[k]);
                            k != i && lab(x) != lab(y)
                        })
                        .unwrap_or(i);
                    segs.clear();
                    let (end2, _) = walk_cut(conn, pos, label, f, other, false, &mut segs);
                    let last2 = *segs.last().expect("a walk has a segment");
                    end_of(end2.unwrap_or(CutEnd::Triple(f)), last2)
                };
                Some(e1.min(e2))
            }
        };
        segs.clear();
        let (kind, key, (end, length)) = match start {
            Some((kind, g, j)) => (
                kind,
                Some((g, j)),
                walk_cut(
                    conn,
                    pos,
                    label,
                    FaceId(g),
                    j as usize,
                    kind == 1,
                    &mut segs,
                ),
            ),
            None => (2, None, walk_cut(conn, pos, label, f, i, false, &mut segs)),
        };
        let first = segs[0];
        let start_end = match start {
            Some((0, g, _)) => CutEnd::Triple(FaceId(g)),
            Some(_) => CutEnd::Boundary(first.1),
            None => CutEnd::Triple(f), // unused: closed
        };
        let [x, y] = conn.edge(first.1);
        let (p, q) = (label[x.idx()], label[y.idx()]);
        let rec = CutRec {
            tiles: if p < q { [p, q] } else { [q, p] },
            ends: end.map(|e| [start_end, e]),
            length,
            segs,
            key,
            kind,
        };
        let id = match self.free.pop() {
            Some(id) => id,
            None => {
                self.cuts.push(None);
                (self.cuts.len() - 1) as u32
            }
        };
        for &(g, e) in &rec.segs {
            match self.triple_cuts.get_mut(&g.0) {
                Some(t) => t[slot_of(conn, g, e)] = id,
                None => self.face_cut[g.idx()] = id,
            }
        }
        match key {
            Some((g, j)) => {
                self.order.insert((kind, g, j), id);
            }
            None => {
                self.closed.insert(id);
            }
        }
        self.cuts[id as usize] = Some(rec);
    }

    /// The segments of the cut with id `id` (see [`Borders::ids`]).
    pub fn segments(&self, id: u32) -> &[(FaceId, EdgeId)] {
        self.cuts[id as usize].as_ref().map_or(&[], |c| &c.segs)
    }

    /// The borders, as [`Borders::compute`] gives them but without segments
    /// (`Borders::ids` names each cut's id here). `border_slot` is the slot
    /// of every border face in the tiler's border face list, which orders the
    /// closed cuts (each is walked again from its first face in that list).
    pub fn borders(
        &mut self,
        conn: &Connectivity,
        pos: &[DVec3],
        label: &[TileId],
        tile_count: usize,
        border_slot: &[u32],
    ) -> Borders {
        let mut b = Borders {
            boundary_arcs: vec![Vec::new(); tile_count],
            boundary_length: vec![0.0; tile_count],
            ..Default::default()
        };
        let mut index = vec![NONE; self.cuts.len()];
        for &id in self.order.values() {
            index[id as usize] = b.cuts.len() as u32;
            let c = self.cuts[id as usize].as_ref().expect("listed cut");
            b.cuts.push(Cut {
                tiles: c.tiles,
                ends: c.ends,
                length: c.length,
                segments: 0..0,
            });
            b.ids.push(id);
        }
        // Closed cuts: from the first face (in the border face list) of each.
        let lab = |v: VertexId| label[v.idx()];
        let mut closed: Vec<(u32, u32, usize, FaceId)> = self
            .closed
            .iter()
            .map(|&id| {
                let c = self.cuts[id as usize].as_ref().expect("listed cut");
                let (slot, f) = c
                    .segs
                    .iter()
                    .map(|&(g, _)| (border_slot[g.idx()], g))
                    .min()
                    .expect("a cut has segments");
                let fe = conn.face_edges(f);
                let i = (0..3)
                    .find(|&k| {
                        let [x, y] = conn.edge(fe[k]);
                        lab(x) != lab(y)
                    })
                    .unwrap_or(0);
                (slot, id, i, f)
            })
            .collect();
        closed.sort_unstable_by_key(|c| c.0);
        for (_, id, i, f) in closed {
            let c = self.cuts[id as usize].as_mut().expect("listed cut");
            c.segs.clear();
            let (_, len) = walk_cut(conn, pos, label, f, i, false, &mut c.segs);
            c.length = len;
            index[id as usize] = b.cuts.len() as u32;
            b.cuts.push(Cut {
                tiles: c.tiles,
                ends: None,
                length: len,
                segments: 0..0,
            });
            b.ids.push(id);
        }
        for (&f, slots) in &self.triple_cuts {
            let mut at = [usize::MAX; 3];
            let [x, y, z] = conn.face(FaceId(f));
            let labs = [lab(x), lab(y), lab(z)];
            for &c in slots {
                if c == NONE {
                    continue;
                }
                let t = self.cuts[c as usize].as_ref().expect("listed cut").tiles;
                let k = labs.iter().position(|l| !t.contains(l)).unwrap_or(0);
                at[k] = index[c as usize] as usize;
            }
            b.triples.push((FaceId(f), at));
        }
        boundary_arcs(conn, pos, label, &mut b);
        b
    }
}

/// Boundary arcs and lengths per tile: runs of equal tiles along each loop.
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
            b.boundary_arcs[lab(lp[start]).idx()].push((li, start, len));
        }
    }
}

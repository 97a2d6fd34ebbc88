//! Connectivity of a triangle mesh, apart from its geometry: undirected edges,
//! cyclically ordered one-rings (open fans at boundary vertices), boundary loops
//! and connected components. Nothing here looks at a coordinate.
//!
//! Orientation is not assumed: rings are ordered by adjacency through faces, so
//! inconsistently oriented and non-orientable surfaces are handled alike.

use crate::ids::{ComponentId, EdgeId, FaceId, VertexId};
use crate::mesh::MeshError;
use std::sync::OnceLock;
use vtile_prefetch::prefetch;

/// Connectivity of a validated manifold triangle mesh.
#[derive(Clone, Debug)]
pub struct Connectivity {
    vertex_count: usize,
    triangles: Vec<[u32; 3]>,
    /// The numbered edges: built with the rest, or when first asked for
    /// ([`Self::build_edges_on_demand`]), by whichever thread asks first
    /// (the others wait for it).
    edges: OnceLock<Edges>,
    rings: Rings,
    boundary_loops: BoundaryLoops,
    vertex_component: Vec<ComponentId>,
    component_count: usize,
}

/// The first offender of one kind and the count of all of them: what an error
/// that names one element and counts the rest needs.
struct Offenders<T> {
    first: Option<T>,
    count: usize,
}

impl<T> Offenders<T> {
    fn new() -> Self {
        Offenders {
            first: None,
            count: 0,
        }
    }

    /// Counts `item`, keeping the first one seen.
    fn note(&mut self, item: T) {
        if self.first.is_none() {
            self.first = Some(item);
        }
        self.count += 1;
    }

    /// Counts `item`, keeping the smallest by `key` (the first on ties).
    fn note_min<K: Ord>(&mut self, item: T, key: impl Fn(&T) -> K) {
        if self.first.as_ref().is_none_or(|m| key(&item) < key(m)) {
            self.first = Some(item);
        }
        self.count += 1;
    }
}

/// The first checks of any triangle list over `vertex_count` vertices: not
/// empty, sizes that fit 32-bit indices, every index in range.
pub fn check_indices(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    let (nv, nf) = (vertex_count, triangles.len());
    if nv == 0 || nf == 0 {
        return Err(MeshError::Empty {
            vertices: nv,
            triangles: nf,
        });
    }
    if nv >= u32::MAX as usize || nf >= u32::MAX as usize / 3 {
        // Indices are u32 with u32::MAX reserved; report as out of range.
        return Err(MeshError::IndexOutOfRange {
            triangle: FaceId(0),
            index: u32::MAX,
            vertex_count: nv,
            count: nf,
        });
    }
    let mut bad = triangles
        .iter()
        .enumerate()
        .filter_map(|(f, t)| t.iter().find(|&&i| i as usize >= nv).map(|&i| (f, i)));
    if let Some((f, index)) = bad.next() {
        return Err(MeshError::IndexOutOfRange {
            triangle: FaceId::from(f),
            index,
            vertex_count: nv,
            count: 1 + bad.count(),
        });
    }
    Ok(())
}

/// No triangle uses a vertex twice.
fn check_repeated_corners(triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    let mut repeated = Offenders::new();
    for (f, t) in triangles.iter().enumerate() {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            repeated.note(f);
        }
    }
    match repeated.first {
        Some(f) => Err(MeshError::RepeatedIndex {
            triangle: FaceId::from(f),
            count: repeated.count,
        }),
        None => Ok(()),
    }
}

/// The faces at each vertex, in increasing order (CSR).
pub(crate) struct VertexFaces {
    offset: Vec<u32>,
    faces: Vec<FaceId>,
}

impl VertexFaces {
    /// By counting sort, so the faces of each vertex stay in increasing order.
    /// Indices must be in range.
    pub(crate) fn build(vertex_count: usize, triangles: &[[u32; 3]]) -> Self {
        let mut offset = vec![0u32; vertex_count + 1];
        // The corners of a triangle are anywhere among the vertices: their
        // counters (then where their faces go) are asked for a few
        // triangles ahead.
        for (f, t) in triangles.iter().enumerate() {
            if let Some(ahead) = triangles.get(f + 16) {
                for &i in ahead {
                    prefetch(&offset, i as usize + 1);
                }
            }
            for &i in t {
                offset[i as usize + 1] += 1;
            }
        }
        for v in 0..vertex_count {
            offset[v + 1] += offset[v];
        }
        let mut fill = offset.clone();
        let mut faces = vec![FaceId::INVALID; 3 * triangles.len()];
        for (f, t) in triangles.iter().enumerate() {
            if let Some(ahead) = triangles.get(f + 16) {
                for &i in ahead {
                    prefetch(&fill, i as usize);
                }
            }
            if let Some(ahead) = triangles.get(f + 8) {
                for &i in ahead {
                    prefetch(&faces, fill[i as usize] as usize);
                }
            }
            for &i in t {
                faces[fill[i as usize] as usize] = FaceId::from(f);
                fill[i as usize] += 1;
            }
        }
        VertexFaces { offset, faces }
    }

    fn vertex_count(&self) -> usize {
        self.offset.len() - 1
    }

    pub(crate) fn of(&self, v: usize) -> &[FaceId] {
        &self.faces[self.offset[v] as usize..self.offset[v + 1] as usize]
    }
}

/// A face seen from its smallest corner: the other two corners, sorted.
/// Ordered by corners, then face, so repeats sort next to each other, the
/// earlier face first.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct FaceFromSmallest {
    second: u32,
    third: u32,
    face: u32,
}

/// A repeated triangle: the later face and the earlier one it repeats.
#[derive(Clone, Copy)]
struct Repeat {
    later: usize,
    first: usize,
}

/// No two triangles have the same three vertices: faces are grouped by their
/// smallest vertex and sorted by the other two.
fn check_duplicate_triangles(
    triangles: &[[u32; 3]],
    vertex_faces: &VertexFaces,
) -> Result<(), MeshError> {
    let mut scratch: Vec<FaceFromSmallest> = Vec::new();
    let mut repeats = Offenders::new();
    for v in 0..vertex_faces.vertex_count() {
        scratch.clear();
        for &f in vertex_faces.of(v) {
            let mut t = triangles[f.idx()];
            t.sort_unstable();
            if t[0] as usize == v {
                scratch.push(FaceFromSmallest {
                    second: t[1],
                    third: t[2],
                    face: f.0,
                });
            }
        }
        scratch.sort_unstable();
        for w in scratch.windows(2) {
            if (w[0].second, w[0].third) == (w[1].second, w[1].third) {
                let repeat = Repeat {
                    later: w[1].face as usize,
                    first: w[0].face as usize,
                };
                repeats.note_min(repeat, |r| r.later);
            }
        }
    }
    match repeats.first {
        Some(r) => Err(MeshError::DuplicateTriangle {
            triangle: FaceId::from(r.later),
            first: FaceId::from(r.first),
            count: repeats.count,
        }),
        None => Ok(()),
    }
}

/// One step along the link of a vertex `v`: the face `(v, a, b)` leads from
/// the link neighbour `a` to `to` (= `b`).
#[derive(Clone, Copy)]
struct LinkStep {
    face: u32,
    to: u32,
}

/// A neighbour in the link of a vertex, with its first two steps and its
/// degree (the number of faces on the edge to it: 1 or 2 when manifold).
#[derive(Clone, Copy)]
struct LinkNeighbour {
    vertex: u32,
    steps: [LinkStep; 2],
    degree: u32,
}

impl LinkNeighbour {
    /// The steps recorded (at most two).
    fn steps(&self) -> &[LinkStep] {
        &self.steps[..(self.degree as usize).min(2)]
    }
}

/// A non-manifold edge: its ends (smaller first) and its number of faces.
#[derive(Clone, Copy)]
struct CrowdedEdge {
    a: u32,
    b: u32,
    triangles: usize,
}

/// A vertex whose faces form several fans.
#[derive(Clone, Copy)]
struct BowTie {
    vertex: u32,
    fans: usize,
}

/// Links up to this size are searched in place rather than indexed.
const SMALL_LINK: usize = 16;

/// The link of one vertex at a time, with scratch reused across vertices:
/// everything costs the vertex's valence, never the vertex count.
struct Link {
    neighbours: Vec<LinkNeighbour>,
    /// Per mesh vertex, its index in `neighbours` (`u32::MAX`: not a
    /// neighbour), filled only for a link of more than `SMALL_LINK`
    /// neighbours (`indexed`); smaller ones are searched in place, which
    /// stays in cache.
    slot_of: Vec<u32>,
    indexed: bool,
    visited: Vec<bool>,
}

/// One fan walked around a vertex.
struct Fan {
    /// Whether it is open (the vertex is on the boundary).
    open: bool,
    /// Number of link neighbours it visits.
    walked: usize,
}

impl Link {
    fn new(vertex_count: usize) -> Self {
        Link {
            neighbours: Vec::new(),
            slot_of: vec![u32::MAX; vertex_count],
            indexed: false,
            visited: Vec::new(),
        }
    }

    /// Gathers the link of `v`: one step each way per face `(v, a, b)`.
    fn gather(&mut self, v: usize, faces: &[FaceId], triangles: &[[u32; 3]]) {
        self.neighbours.clear();
        for &f in faces {
            let t = triangles[f.idx()];
            let k = t
                .iter()
                .position(|&i| i as usize == v)
                .expect("a face listed at a vertex has it as a corner");
            let a = t[(k + 1) % 3];
            let b = t[(k + 2) % 3];
            for (x, y) in [(a, b), (b, a)] {
                let s = self.slot(x);
                let n = &mut self.neighbours[s];
                if (n.degree as usize) < 2 {
                    n.steps[n.degree as usize] = LinkStep { face: f.0, to: y };
                }
                n.degree += 1;
            }
        }
        self.visited.clear();
        self.visited.resize(self.neighbours.len(), false);
    }

    /// The slot of neighbour `x`, if it is one.
    #[inline]
    fn find(&self, x: u32) -> Option<usize> {
        if self.indexed {
            let s = self.slot_of[x as usize];
            (s != u32::MAX).then_some(s as usize)
        } else {
            self.neighbours.iter().position(|n| n.vertex == x)
        }
    }

    /// The slot of neighbour `x`, made on its first sight.
    fn slot(&mut self, x: u32) -> usize {
        if let Some(s) = self.find(x) {
            return s;
        }
        if self.indexed {
            self.slot_of[x as usize] = self.neighbours.len() as u32;
        } else if self.neighbours.len() == SMALL_LINK {
            for (i, n) in self.neighbours.iter().enumerate() {
                self.slot_of[n.vertex as usize] = i as u32;
            }
            self.slot_of[x as usize] = self.neighbours.len() as u32;
            self.indexed = true;
        }
        self.neighbours.push(LinkNeighbour {
            vertex: x,
            steps: [LinkStep {
                face: u32::MAX,
                to: u32::MAX,
            }; 2],
            degree: 0,
        });
        self.neighbours.len() - 1
    }

    /// Forgets the slots of this link (the scratch is clean for the next).
    fn clear_slots(&mut self) {
        if self.indexed {
            for n in &self.neighbours {
                self.slot_of[n.vertex as usize] = u32::MAX;
            }
            self.indexed = false;
        }
    }

    /// Whether two faces of this link may have the same three vertices: a
    /// neighbour reached twice with the same step, or an edge in more than
    /// two faces. A repeated triangle always shows so at its corners.
    fn may_repeat_a_triangle(&self) -> bool {
        self.neighbours
            .iter()
            .any(|n| n.degree > 2 || (n.degree == 2 && n.steps[0].to == n.steps[1].to))
    }

    /// Notes the edges from `v` in more than two faces, each once (from its
    /// smaller end); whether `v` has any.
    fn note_crowded_edges(&self, v: usize, crowded: &mut Offenders<CrowdedEdge>) -> bool {
        let mut any = false;
        for n in &self.neighbours {
            if n.degree > 2 {
                any = true;
                if (v as u32) < n.vertex {
                    let edge = CrowdedEdge {
                        a: v as u32,
                        b: n.vertex,
                        triangles: n.degree as usize,
                    };
                    crowded.note_min(edge, |e| (e.a, e.b));
                }
            }
        }
        any
    }

    /// Walks one fan, appending its neighbours and the faces between them to
    /// the ring arrays. It starts at an end of an open fan (smallest vertex
    /// id) if any, otherwise at the neighbour of smallest id: deterministic.
    fn walk_fan(&mut self, ring_vertex: &mut Vec<VertexId>, ring_face: &mut Vec<FaceId>) -> Fan {
        let nb = &self.neighbours;
        let start = nb
            .iter()
            .enumerate()
            .filter(|(_, n)| n.degree == 1)
            .min_by_key(|(_, n)| n.vertex)
            .or_else(|| nb.iter().enumerate().min_by_key(|(_, n)| n.vertex))
            .map(|(i, _)| i)
            .expect("a referenced vertex has a non-empty link");
        let open = nb[start].degree == 1;
        let mut cur = start;
        let mut prev_face = u32::MAX;
        self.visited[cur] = true;
        let mut walked = 1usize;
        ring_vertex.push(VertexId(nb[cur].vertex));
        loop {
            let Some(step) = nb[cur].steps().iter().find(|s| s.face != prev_face) else {
                ring_face.push(FaceId::INVALID);
                break;
            };
            ring_face.push(FaceId(step.face));
            let next = self.find(step.to).expect("a link step ends at a neighbour");
            if self.visited[next] {
                break; // closed the cycle back at the start
            }
            self.visited[next] = true;
            walked += 1;
            ring_vertex.push(VertexId(step.to));
            prev_face = step.face;
            cur = next;
        }
        Fan { open, walked }
    }

    /// Number of fans the walk did not visit (for the message).
    fn count_other_fans(&mut self) -> usize {
        let mut fans = 0;
        let mut rest: Vec<usize> = (0..self.neighbours.len())
            .filter(|&i| !self.visited[i])
            .collect();
        while let Some(s0) = rest.pop() {
            if self.visited[s0] {
                continue;
            }
            fans += 1;
            let mut stack = vec![s0];
            self.visited[s0] = true;
            while let Some(c) = stack.pop() {
                for step in self.neighbours[c].steps() {
                    let next = self.find(step.to).expect("a link step ends at a neighbour");
                    if !self.visited[next] {
                        self.visited[next] = true;
                        stack.push(next);
                    }
                }
            }
        }
        fans
    }
}

/// The rings of a range of vertices, with what their links showed.
struct RingsPart {
    /// Per vertex of the range, where its ring starts in `vertex`.
    offset: Vec<u32>,
    vertex: Vec<VertexId>,
    face: Vec<FaceId>,
    boundary_vertex: Vec<bool>,
    crowded: Offenders<CrowdedEdge>,
    bow_ties: Offenders<BowTie>,
    may_repeat: bool,
}

impl RingsPart {
    /// The rings of the vertices `range`; `first` makes room for every ring
    /// of the mesh, so that the other parts are appended without growing.
    fn build(
        range: std::ops::Range<usize>,
        triangles: &[[u32; 3]],
        vertex_faces: &VertexFaces,
        first: bool,
    ) -> Self {
        // A ring has a vertex per face at its centre, and one more if it is
        // an open fan: at most the corners and one per vertex, so the arrays
        // never grow (doubling would hold twice as much).
        let room = if first {
            3 * triangles.len() + vertex_faces.vertex_count()
        } else {
            (vertex_faces.offset[range.end] - vertex_faces.offset[range.start]) as usize
                + range.len()
        };
        let mut part = RingsPart {
            offset: Vec::with_capacity(range.len() + usize::from(first)),
            vertex: Vec::with_capacity(room),
            face: Vec::with_capacity(room),
            boundary_vertex: Vec::with_capacity(range.len()),
            crowded: Offenders::new(),
            bow_ties: Offenders::new(),
            may_repeat: false,
        };
        let mut link = Link::new(vertex_faces.vertex_count());
        let end = range.end;
        for v in range {
            // A vertex's faces are anywhere in the triangle list: asked for
            // a few vertices ahead.
            if v + 4 < end {
                for &f in vertex_faces.of(v + 4) {
                    prefetch(triangles, f.idx());
                }
            }
            link.gather(v, vertex_faces.of(v), triangles);
            part.may_repeat |= link.may_repeat_a_triangle();
            part.offset.push(part.vertex.len() as u32);
            let crowded_here = link.note_crowded_edges(v, &mut part.crowded);
            let mut open = false;
            // After a non-manifold edge no ring is needed: it is reported.
            if !link.neighbours.is_empty() && !crowded_here && part.crowded.first.is_none() {
                let fan = link.walk_fan(&mut part.vertex, &mut part.face);
                if fan.walked < link.neighbours.len() {
                    let fans = 1 + link.count_other_fans();
                    part.bow_ties.note(BowTie {
                        vertex: v as u32,
                        fans,
                    });
                }
                open = fan.open;
            }
            part.boundary_vertex.push(open);
            link.clear_slots();
        }
        part
    }
}

/// The faces around each vertex, in ring order (`INVALID` closing an open
/// fan), and which vertices are on the boundary: what
/// [`Connectivity::build_beside`] hands over before the edges are numbered.
/// [`Connectivity`] answers the same (see [`AroundVertices`]).
pub struct FaceRings<'a> {
    offset: &'a [u32],
    face: &'a [FaceId],
    boundary_vertex: &'a [bool],
}

/// The faces around vertices, as [`FaceRings`] and [`Connectivity`] answer.
pub trait AroundVertices: Sync {
    /// Number of vertices (referenced or not).
    fn vertex_count(&self) -> usize;
    /// The faces around `v`, in ring order (see [`Connectivity::ring_faces`]).
    fn ring_faces(&self, v: VertexId) -> &[FaceId];
    /// Whether `v` is on the mesh boundary.
    fn is_boundary_vertex(&self, v: VertexId) -> bool;
}

impl AroundVertices for FaceRings<'_> {
    fn vertex_count(&self) -> usize {
        self.boundary_vertex.len()
    }
    #[inline]
    fn ring_faces(&self, v: VertexId) -> &[FaceId] {
        &self.face[self.offset[v.idx()] as usize..self.offset[v.idx() + 1] as usize]
    }
    #[inline]
    fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.boundary_vertex[v.idx()]
    }
}

impl AroundVertices for Connectivity {
    fn vertex_count(&self) -> usize {
        Connectivity::vertex_count(self)
    }
    #[inline]
    fn ring_faces(&self, v: VertexId) -> &[FaceId] {
        Connectivity::ring_faces(self, v)
    }
    #[inline]
    fn is_boundary_vertex(&self, v: VertexId) -> bool {
        Connectivity::is_boundary_vertex(self, v)
    }
}

/// The ordered one-rings (CSR), as [`Connectivity`] keeps them.
#[derive(Clone, Debug)]
struct Rings {
    /// CSR offsets into the ring arrays, one per vertex plus one.
    offset: Vec<u32>,
    /// Neighbours of each vertex in cyclic (or fan) order.
    vertex: Vec<VertexId>,
    /// `face[k]` lies between `vertex[k]` and `vertex[k + 1]` (cyclically);
    /// `INVALID` after the last neighbour of an open fan.
    face: Vec<FaceId>,
    boundary_vertex: Vec<bool>,
}

impl Rings {
    /// For each vertex v, the link is the graph on its neighbours with one
    /// edge (a, b) per face (v, a, b). Manifold: every neighbour has link
    /// degree 1 or 2 (the edge v-a lies in 1 or 2 faces) and the link is one
    /// path or one cycle. Non-manifold edges are reported before non-manifold
    /// vertices. Also says whether some link may hold a repeated triangle
    /// ([`Link::may_repeat_a_triangle`]), which the caller reports first.
    fn build(
        triangles: &[[u32; 3]],
        vertex_faces: &VertexFaces,
    ) -> (Result<Self, MeshError>, bool) {
        let nv = vertex_faces.vertex_count();
        // Vertex ranges of about equal numbers of corners, one per thread:
        // each link depends on its vertex's faces only.
        let ranges = crate::parallel::balanced_ranges(
            nv,
            crate::parallel::parts(3 * triangles.len()),
            |v| vertex_faces.offset[v] as u64,
        );
        let mut parts = crate::parallel::map(ranges.len(), |i| {
            RingsPart::build(ranges[i].clone(), triangles, vertex_faces, i == 0)
        })
        .into_iter();
        let mut rings = parts.next().expect("at least one part");
        let mut crowded = std::mem::replace(&mut rings.crowded, Offenders::new());
        let mut bow_ties = std::mem::replace(&mut rings.bow_ties, Offenders::new());
        let mut may_repeat = rings.may_repeat;
        for p in parts {
            let base = rings.vertex.len() as u32;
            rings.offset.extend(p.offset.iter().map(|&o| base + o));
            rings.boundary_vertex.extend_from_slice(&p.boundary_vertex);
            rings.vertex.extend_from_slice(&p.vertex);
            rings.face.extend_from_slice(&p.face);
            // As one pass over the vertices would: the smallest crowded
            // edge, the first bow-tie in vertex order, every one counted.
            if let Some(e) = p.crowded.first {
                crowded.note_min(e, |e| (e.a, e.b));
                crowded.count += p.crowded.count - 1;
            }
            if let Some(b) = p.bow_ties.first {
                bow_ties.note(b);
                bow_ties.count += p.bow_ties.count - 1;
            }
            may_repeat |= p.may_repeat;
        }
        if let Some(e) = crowded.first {
            let error = MeshError::NonManifoldEdge {
                edge: (VertexId(e.a), VertexId(e.b)),
                triangles: e.triangles,
                count: crowded.count,
            };
            return (Err(error), may_repeat);
        }
        if let Some(b) = bow_ties.first {
            let error = MeshError::NonManifoldVertex {
                vertex: VertexId(b.vertex),
                fans: b.fans,
                count: bow_ties.count,
            };
            return (Err(error), may_repeat);
        }
        rings.offset.push(rings.vertex.len() as u32);
        rings.vertex.shrink_to_fit();
        rings.face.shrink_to_fit();
        let RingsPart {
            offset,
            vertex,
            face,
            boundary_vertex,
            ..
        } = rings;
        (
            Ok(Rings {
                offset,
                vertex,
                face,
                boundary_vertex,
            }),
            may_repeat,
        )
    }

    fn vertex_count(&self) -> usize {
        self.boundary_vertex.len()
    }

    #[inline]
    fn range(&self, v: usize) -> std::ops::Range<usize> {
        self.offset[v] as usize..self.offset[v + 1] as usize
    }

    /// The faces on the edge from the centre of `ring` to its entry `k`.
    fn faces_on_edge(&self, ring: std::ops::Range<usize>, k: usize) -> [FaceId; 2] {
        faces_on_ring_edge(&self.face, ring, k)
    }
}

/// The faces on the edge from the centre of `ring` (in the flat ring faces
/// `face`) to its entry `k`: `face[k]` and the one before it (cyclically),
/// the valid ones first.
fn faces_on_ring_edge(face: &[FaceId], ring: std::ops::Range<usize>, k: usize) -> [FaceId; 2] {
    let f1 = face[k];
    let f0 = if k > ring.start {
        face[k - 1]
    } else {
        face[ring.end - 1]
    };
    match (f0.is_valid(), f1.is_valid()) {
        (true, true) => [f0, f1],
        (true, false) => [f0, FaceId::INVALID],
        (false, true) => [f1, FaceId::INVALID],
        (false, false) => [FaceId::INVALID, FaceId::INVALID],
    }
}

/// Which edge of triangle `t` joins `a` and `b`: edge `i` joins corners `i`
/// and `i + 1`.
fn edge_slot_of(t: &[u32; 3], a: u32, b: u32) -> usize {
    (0..3)
        .find(|&i| {
            let (x, y) = (t[i], t[(i + 1) % 3]);
            (x == a && y == b) || (x == b && y == a)
        })
        .expect("a face on a ring edge has that edge")
}

/// Asks for the triangles and face edges of the faces around `v`, which the
/// edge passes read next (the faces of a ring are anywhere in the list).
#[inline(always)]
fn prefetch_faces(face_edges: &[[EdgeId; 3]], triangles: &[[u32; 3]], rings: &Rings, v: usize) {
    if v < rings.vertex_count() {
        for &f in &rings.face[rings.range(v)] {
            prefetch(triangles, f.idx());
            prefetch(face_edges, f.idx());
        }
    }
}

/// The undirected edges, as [`Connectivity`] keeps them.
#[derive(Clone)]
struct Edges {
    /// Edge `e` joins `edges[e][0] < edges[e][1]`.
    edges: Vec<[VertexId; 2]>,
    /// The one or two faces on each edge (the second is `INVALID` on the boundary).
    edge_faces: Vec<[FaceId; 2]>,
    /// `face_edges[f][i]` joins corners `i` and `i + 1` of `f`.
    face_edges: Vec<[EdgeId; 3]>,
    /// How long numbering them took, in milliseconds.
    ms: f64,
}

/// The edges, not how long they took (so that two connectivities of one
/// mesh print alike).
impl std::fmt::Debug for Edges {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Edges")
            .field("edges", &self.edges)
            .field("edge_faces", &self.edge_faces)
            .field("face_edges", &self.face_edges)
            .finish()
    }
}

impl Edges {
    /// Edges numbered from their smaller endpoint, in ring order. The edge
    /// of a ring entry is not kept: it is read through a face on it
    /// ([`Connectivity::ring_edges`]), in constant time whatever the
    /// valences.
    fn build(triangles: &[[u32; 3]], rings: &Rings) -> Self {
        Self::build_in(EdgeRoom::for_mesh(triangles, rings), triangles, rings)
    }

    /// [`Self::build`] in the arrays of `room`.
    fn build_in(room: EdgeRoom, triangles: &[[u32; 3]], rings: &Rings) -> Self {
        let t = std::time::Instant::now();
        let mut edges = room.0;
        edges
            .face_edges
            .resize(triangles.len(), [EdgeId::INVALID; 3]);
        edges.number_from_smaller_ends(triangles, rings);
        edges.ms = t.elapsed().as_secs_f64() * 1e3;
        edges
    }

    fn number_from_smaller_ends(&mut self, triangles: &[[u32; 3]], rings: &Rings) {
        for v in 0..rings.vertex_count() {
            prefetch_faces(&self.face_edges, triangles, rings, v + 4);
            let ring = rings.range(v);
            for k in ring.clone() {
                let a = rings.vertex[k];
                if (v as u32) >= a.0 {
                    continue;
                }
                let e = EdgeId::from(self.edges.len());
                self.edges.push([VertexId::from(v), a]);
                let pair = rings.faces_on_edge(ring.clone(), k);
                self.edge_faces.push(pair);
                for f in pair.into_iter().filter(|f| f.is_valid()) {
                    let t = &triangles[f.idx()];
                    self.face_edges[f.idx()][edge_slot_of(t, v as u32, a.0)] = e;
                }
            }
        }
    }
}

/// Room for a mesh's edges: the arrays, allocated and not yet written.
/// Allocated on the thread that will free them (an allocator keeps a
/// thread's freed memory for that thread: arrays made on a helper thread
/// and freed on the main one are not reused by the main one's next arrays,
/// whose pages are then new, each a page fault, again).
pub struct EdgeRoom(Edges);

impl EdgeRoom {
    fn for_mesh(triangles: &[[u32; 3]], rings: &Rings) -> Self {
        EdgeRoom(Edges {
            edges: Vec::with_capacity(rings.vertex.len() / 2 + 1),
            edge_faces: Vec::with_capacity(rings.vertex.len() / 2 + 1),
            face_edges: Vec::with_capacity(triangles.len()),
            ms: 0.0,
        })
    }
}

/// The boundary loops, one after the other in one array (no allocation per
/// loop: a triangle soup has one loop per triangle).
#[derive(Clone, Debug, Default)]
pub struct BoundaryLoops {
    /// Where each loop starts in `vertex`, and one more.
    start: Vec<u32>,
    vertex: Vec<VertexId>,
}

impl BoundaryLoops {
    /// Number of loops.
    pub fn len(&self) -> usize {
        self.start.len() - 1
    }
    /// Number of vertices on all loops (and of boundary edges).
    pub fn vertex_count(&self) -> usize {
        self.vertex.len()
    }
    /// The loops, in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[VertexId]> + '_ {
        self.start
            .windows(2)
            .map(|w| &self.vertex[w[0] as usize..w[1] as usize])
    }
}

impl std::ops::Index<usize> for BoundaryLoops {
    type Output = [VertexId];
    /// The vertices of loop `l`, in order along it.
    fn index(&self, l: usize) -> &[VertexId] {
        &self.vertex[self.start[l] as usize..self.start[l + 1] as usize]
    }
}

/// Boundary loops, each started at its smallest vertex and walked from the
/// first neighbour of its open fan.
fn boundary_loops(rings: &Rings) -> BoundaryLoops {
    let nv = rings.vertex_count();
    let mut loops = BoundaryLoops {
        start: vec![0],
        vertex: Vec::new(),
    };
    let mut on_loop = vec![false; nv];
    for v in 0..nv {
        if !rings.boundary_vertex[v] || on_loop[v] {
            continue;
        }
        loops.vertex.push(VertexId::from(v));
        on_loop[v] = true;
        let mut prev = VertexId::from(v);
        let mut cur = rings.vertex[rings.offset[v] as usize];
        while cur.idx() != v {
            on_loop[cur.idx()] = true;
            loops.vertex.push(cur);
            let ring = rings.range(cur.idx());
            let (first, last) = (rings.vertex[ring.start], rings.vertex[ring.end - 1]);
            let next = if first != prev { first } else { last };
            prev = cur;
            cur = next;
        }
        loops.start.push(loops.vertex.len() as u32);
    }
    loops.vertex.shrink_to_fit();
    loops
}

/// Connected components, as [`Connectivity`] keeps them.
struct Components {
    vertex: Vec<ComponentId>,
    count: usize,
}

/// Components, numbered by their smallest vertex: a union-find over the
/// vertices, triangle by triangle (read in order; a search along the rings
/// jumps around memory), each set's root its smallest vertex (the larger
/// root goes under the smaller, so every parent is smaller than its child).
fn components(triangles: &[[u32; 3]], rings: &Rings) -> Components {
    let nv = rings.vertex_count();
    let mut parent: Vec<u32> = (0..nv as u32).collect();
    let find = |parent: &mut [u32], mut x: u32| -> u32 {
        while parent[x as usize] != x {
            let up = parent[parent[x as usize] as usize];
            parent[x as usize] = up;
            x = up;
        }
        x
    };
    for (i, t) in triangles.iter().enumerate() {
        if let Some(ahead) = triangles.get(i + 8) {
            for &c in ahead {
                prefetch(&parent, c as usize);
            }
        }
        let r0 = find(&mut parent, t[0]);
        for &c in &t[1..] {
            let (r0, rc) = (find(&mut parent, r0), find(&mut parent, c));
            if r0 != rc {
                parent[r0.max(rc) as usize] = r0.min(rc);
            }
        }
    }
    // In increasing order: a root takes the next number, any other vertex
    // its parent's (smaller, so already numbered), which is its root's.
    let mut count = 0usize;
    for v in 0..nv {
        let p = parent[v] as usize;
        parent[v] = if rings.range(v).is_empty() {
            ComponentId::INVALID.0
        } else if p == v {
            count += 1;
            (count - 1) as u32
        } else {
            parent[p]
        };
    }
    let vertex: Vec<ComponentId> = parent.into_iter().map(ComponentId).collect();
    Components { vertex, count }
}

impl Connectivity {
    /// Builds the connectivity of `triangles` over `vertex_count` vertices,
    /// refusing anything that is not a manifold simplicial surface (with
    /// boundary). Unreferenced vertices are allowed: they have an empty ring.
    pub fn build(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Self, MeshError> {
        Self::build_beside(vertex_count, triangles, |_| ()).map(|(conn, ())| conn)
    }

    /// [`Self::build`], and `beside` run on the faces around each vertex
    /// once they are known, on the thread that otherwise only waits while the
    /// edges are numbered (which takes one). Not run when the mesh is refused.
    pub fn build_beside<R: Send>(
        vertex_count: usize,
        triangles: &[[u32; 3]],
        beside: impl FnOnce(&FaceRings) -> R + Send,
    ) -> Result<(Self, R), MeshError> {
        let rings = Self::checked_rings(vertex_count, triangles)?;
        // The edges, and beside them the loops, the components (which need
        // only the rings) and the connectivity's copy of the triangles, on
        // two threads where that pays.
        let face_rings = FaceRings {
            offset: &rings.offset,
            face: &rings.face,
            boundary_vertex: &rings.boundary_vertex,
        };
        let (edges, ((boundary_loops, components, triangles), beside)) = crate::parallel::join(
            crate::parallel::parts(3 * triangles.len()) > 1,
            || Edges::build(triangles, &rings),
            || (Self::rest(triangles, &rings), beside(&face_rings)),
        );
        let conn = Connectivity {
            vertex_count,
            triangles,
            edges: OnceLock::from(edges),
            rings,
            boundary_loops,
            vertex_component: components.vertex,
            component_count: components.count,
        };
        Ok((conn, beside))
    }

    /// [`Self::build`], but the edges numbered only when first asked for,
    /// by the thread that asks first ([`Self::number_edges_in`]): work that
    /// needs only the rings, the loops and the components (a growth) can
    /// start while another thread numbers them.
    pub fn build_edges_on_demand(
        vertex_count: usize,
        triangles: &[[u32; 3]],
    ) -> Result<Self, MeshError> {
        let rings = Self::checked_rings(vertex_count, triangles)?;
        let (boundary_loops, components, triangles) = Self::rest(triangles, &rings);
        Ok(Connectivity {
            vertex_count,
            triangles,
            edges: OnceLock::new(),
            rings,
            boundary_loops,
            vertex_component: components.vertex,
            component_count: components.count,
        })
    }

    /// Room for the edges, to hand to [`Self::number_edges_in`] on another
    /// thread (allocated on this one, which will free them).
    pub fn edge_room(&self) -> EdgeRoom {
        EdgeRoom::for_mesh(&self.triangles, &self.rings)
    }

    /// How long numbering the edges took (milliseconds), once they are.
    pub fn edge_numbering_ms(&self) -> Option<f64> {
        self.edges.get().map(|e| e.ms)
    }

    /// Numbers the edges in `room` if no thread has yet (waits if one is at
    /// it; `room` is then let go).
    pub fn number_edges_in(&self, room: EdgeRoom) {
        self.edges
            .get_or_init(|| Edges::build_in(room, &self.triangles, &self.rings));
    }

    #[inline]
    fn edge_arrays(&self) -> &Edges {
        self.edges
            .get_or_init(|| Edges::build(&self.triangles, &self.rings))
    }

    /// The loops, the components and a copy of the triangles.
    fn rest(triangles: &[[u32; 3]], rings: &Rings) -> (BoundaryLoops, Components, Vec<[u32; 3]>) {
        (
            boundary_loops(rings),
            components(triangles, rings),
            triangles.to_vec(),
        )
    }

    /// The mesh's rings, once it has passed every check.
    fn checked_rings(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Rings, MeshError> {
        check_indices(vertex_count, triangles)?;
        check_repeated_corners(triangles)?;
        let vertex_faces = VertexFaces::build(vertex_count, triangles);
        // Repeated triangles are reported before what the rings find, and
        // looked for only where a link shows one may be (a sort per vertex
        // saved on every valid mesh).
        let (rings, may_repeat) = Rings::build(triangles, &vertex_faces);
        if may_repeat {
            check_duplicate_triangles(triangles, &vertex_faces)?;
        }
        let rings = rings?;
        drop(vertex_faces);
        Ok(rings)
    }

    /// Number of vertices (referenced or not).
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }
    /// Number of triangles.
    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }
    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.edge_arrays().edges.len()
    }
    /// Every face's corners, in face order.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    /// Corners of face `f`.
    #[inline]
    pub fn face(&self, f: FaceId) -> [VertexId; 3] {
        let t = self.triangles[f.idx()];
        [VertexId(t[0]), VertexId(t[1]), VertexId(t[2])]
    }
    /// Endpoints of edge `e`, smaller first.
    #[inline]
    pub fn edge(&self, e: EdgeId) -> [VertexId; 2] {
        self.edge_arrays().edges[e.idx()]
    }
    /// Every edge's endpoints, by edge id (for passes over all edges: one
    /// look at whether the edges are numbered, not one per edge).
    pub fn edge_list(&self) -> &[[VertexId; 2]] {
        &self.edge_arrays().edges
    }
    /// Every face's edges, by face id (see [`Self::face_edges`]).
    pub fn face_edge_list(&self) -> &[[EdgeId; 3]] {
        &self.edge_arrays().face_edges
    }
    /// Every edge's faces, by edge id (see [`Self::edge_faces`]).
    pub fn edge_face_list(&self) -> &[[FaceId; 2]] {
        &self.edge_arrays().edge_faces
    }
    /// Faces on edge `e`; the second is `INVALID` on a boundary edge.
    #[inline]
    pub fn edge_faces(&self, e: EdgeId) -> [FaceId; 2] {
        self.edge_arrays().edge_faces[e.idx()]
    }
    /// The face across edge `e` from face `f` (`e` an edge of `f`); `None`
    /// on a boundary edge.
    #[inline]
    pub fn face_across(&self, f: FaceId, e: EdgeId) -> Option<FaceId> {
        let [a, b] = self.edge_arrays().edge_faces[e.idx()];
        debug_assert!(a == f || b == f, "edge {e} is not an edge of face {f}");
        let other = if a == f { b } else { a };
        other.is_valid().then_some(other)
    }
    /// Which corner of face `f` vertex `v` is: `face(f)[slot] == v`.
    #[inline]
    pub fn corner_slot(&self, f: FaceId, v: VertexId) -> Option<usize> {
        self.triangles[f.idx()].iter().position(|&x| x == v.0)
    }
    /// Which edge of face `f` edge `e` is: `face_edges(f)[slot] == e`.
    #[inline]
    pub fn edge_slot(&self, f: FaceId, e: EdgeId) -> Option<usize> {
        self.edge_arrays().face_edges[f.idx()]
            .iter()
            .position(|&x| x == e)
    }
    /// Whether `e` lies in one face only.
    #[inline]
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        !self.edge_arrays().edge_faces[e.idx()][1].is_valid()
    }
    /// Edges of face `f`: edge `i` joins corners `i` and `i + 1`.
    #[inline]
    pub fn face_edges(&self, f: FaceId) -> [EdgeId; 3] {
        self.edge_arrays().face_edges[f.idx()]
    }
    /// Neighbours of `v` in cyclic order (fan order from one boundary
    /// neighbour to the other at a boundary vertex).
    #[inline]
    pub fn ring(&self, v: VertexId) -> &[VertexId] {
        &self.rings.vertex[self.ring_range(v)]
    }
    /// Faces around `v`: entry `k` lies between ring neighbours `k` and `k + 1`;
    /// the last entry is `INVALID` at a boundary vertex.
    #[inline]
    pub fn ring_faces(&self, v: VertexId) -> &[FaceId] {
        &self.rings.face[self.ring_range(v)]
    }
    /// Edges from `v` to its ring neighbours, in ring order.
    #[inline]
    pub fn ring_edges(&self, v: VertexId) -> impl Iterator<Item = EdgeId> + '_ {
        let r = self.ring_range(v);
        r.clone().map(move |k| self.ring_edge_at(v, r.clone(), k))
    }

    /// The edge from `v` to its ring entry `k` (a flat index in `ring`),
    /// read through a face on it.
    #[inline]
    fn ring_edge_at(&self, v: VertexId, ring: std::ops::Range<usize>, k: usize) -> EdgeId {
        let [f, _] = faces_on_ring_edge(&self.rings.face, ring, k);
        let t = &self.triangles[f.idx()];
        self.edge_arrays().face_edges[f.idx()][edge_slot_of(t, v.0, self.rings.vertex[k].0)]
    }
    /// Position of `v`'s ring in the flat ring arrays.
    #[inline]
    pub fn ring_range(&self, v: VertexId) -> std::ops::Range<usize> {
        self.rings.range(v.idx())
    }
    /// Flat CSR offsets of the rings (`vertex_count + 1` entries).
    pub fn ring_offsets(&self) -> &[u32] {
        &self.rings.offset
    }
    /// All ring faces, flat (see [`Self::ring_offsets`]).
    pub fn ring_faces_flat(&self) -> &[FaceId] {
        &self.rings.face
    }
    /// All ring neighbours, flat (see [`Self::ring_offsets`]).
    pub fn ring_vertices_flat(&self) -> &[VertexId] {
        &self.rings.vertex
    }
    /// Whether `v` lies on the mesh boundary.
    #[inline]
    pub fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.rings.boundary_vertex[v.idx()]
    }
    /// Whether `v` is in no triangle.
    #[inline]
    pub fn is_unreferenced(&self, v: VertexId) -> bool {
        self.rings.range(v.idx()).is_empty()
    }
    /// Boundary loops as cyclic vertex sequences.
    pub fn boundary_loops(&self) -> &BoundaryLoops {
        &self.boundary_loops
    }
    /// Component of `v` (`INVALID` if unreferenced).
    #[inline]
    pub fn vertex_component(&self, v: VertexId) -> ComponentId {
        self.vertex_component[v.idx()]
    }
    /// Component of `f`.
    #[inline]
    pub fn face_component(&self, f: FaceId) -> ComponentId {
        // Its corners' (not kept per face: 4 bytes per triangle).
        self.vertex_component[self.triangles[f.idx()][0] as usize]
    }
    /// Number of connected components.
    pub fn component_count(&self) -> usize {
        self.component_count
    }
    /// The edge joining `a` and `b`, if any.
    pub fn find_edge(&self, a: VertexId, b: VertexId) -> Option<EdgeId> {
        let r = self.ring_range(a);
        self.rings.vertex[r.clone()]
            .iter()
            .position(|&x| x == b)
            .map(|k| self.ring_edge_at(a, r.clone(), r.start + k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use crate::shapes;

    /// Built in several parts (one per thread), the connectivity is the one
    /// built in one, and so is the error of a mesh that is not manifold.
    #[test]
    fn parts_build_what_one_pass_builds() {
        let mut several = shapes::torus(10, 6, 1.0, 0.3);
        several.append(&shapes::moebius(12, 2));
        several.append(&shapes::disc_with_holes(3));
        several.append(&shapes::single_triangle());
        let mut crowded = shapes::disc(3, 8);
        let n = crowded.vertex_count() as u32;
        crowded.positions.push(glam::DVec3::Z);
        let t0 = crowded.triangles[5];
        crowded.triangles.push([t0[0], t0[1], n]);
        let mut bow_ties = shapes::disc(2, 6);
        bow_ties.append(&shapes::disc(2, 6));
        // The second disc's centre glued to vertex 1 of the first, its last
        // (outer) vertex to the first's centre: two bow-ties, no edge shared.
        let half = bow_ties.vertex_count() as u32 / 2;
        let last = 2 * half - 1;
        for t in &mut bow_ties.triangles[..] {
            for c in t.iter_mut() {
                if *c == half {
                    *c = 1;
                } else if *c == last {
                    *c = 0;
                }
            }
        }
        let meshes = [
            shapes::subdivide_midpoint(&shapes::icosphere(2)),
            shapes::strip(40, 1),
            shapes::klein_bottle(12, 8),
            shapes::triangle_soup(50, 1),
            several,
            crowded,
            bow_ties,
        ];
        for (i, m) in meshes.iter().enumerate() {
            let one = crate::parallel::with_parts(1, || {
                Connectivity::build(m.vertex_count(), &m.triangles)
            });
            match i {
                5 => assert!(
                    matches!(one, Err(MeshError::NonManifoldEdge { .. })),
                    "{one:?}"
                ),
                6 => assert!(
                    matches!(one, Err(MeshError::NonManifoldVertex { count: 2, .. })),
                    "{one:?}"
                ),
                _ => assert!(one.is_ok(), "mesh {i}: {one:?}"),
            }

            for parts in 2..5 {
                let split = crate::parallel::with_parts(parts, || {
                    Connectivity::build(m.vertex_count(), &m.triangles)
                });
                assert_eq!(
                    format!("{split:?}"),
                    format!("{one:?}"),
                    "mesh {i} in {parts} parts"
                );
            }

            // The edges numbered on demand: the same error, or the same
            // connectivity once numbered, whether by the first question
            // or on another thread in room made here.
            let on_demand = || Connectivity::build_edges_on_demand(m.vertex_count(), &m.triangles);
            let asked = on_demand().inspect(|c| {
                c.edge_count();
            });
            assert_eq!(format!("{asked:?}"), format!("{one:?}"), "mesh {i} asked");
            let beside = on_demand().inspect(|c| {
                let room = c.edge_room();
                std::thread::scope(|s| {
                    s.spawn(|| c.number_edges_in(room));
                });
            });
            assert_eq!(format!("{beside:?}"), format!("{one:?}"), "mesh {i} beside");
        }
    }

    /// Components numbered by their smallest vertex, as a plain search over
    /// the triangles finds them, whatever the vertex numbering.
    #[test]
    fn components_are_numbered_by_their_smallest_vertex() {
        let mut m = shapes::torus(10, 6, 1.0, 0.3);
        m.append(&shapes::moebius(12, 2));
        m.append(&shapes::disc(2, 8));
        m.append(&shapes::tetrahedron());
        m.append(&shapes::single_triangle());
        let nv = m.vertex_count();
        let mut rng = SplitMix64(3);
        for round in 0..5 {
            // A random renumbering, with two unreferenced vertices.
            let mut perm: Vec<u32> = (0..nv as u32 + 2).collect();
            for i in (1..perm.len()).rev() {
                perm.swap(i, rng.below(i + 1));
            }
            let tris: Vec<[u32; 3]> = m
                .triangles
                .iter()
                .map(|t| t.map(|v| perm[v as usize]))
                .collect();
            let conn = Connectivity::build(nv + 2, &tris).unwrap();
            // The reference: vertices joined by a triangle, searched from
            // the smallest unlabelled one.
            let mut adj = vec![Vec::new(); nv + 2];
            for t in &tris {
                for k in 0..3 {
                    adj[t[k] as usize].push(t[(k + 1) % 3] as usize);
                    adj[t[(k + 1) % 3] as usize].push(t[k] as usize);
                }
            }
            let mut want = vec![usize::MAX; nv + 2];
            let mut count = 0;
            for v in 0..nv + 2 {
                if want[v] != usize::MAX || adj[v].is_empty() {
                    continue;
                }
                let mut stack = vec![v];
                want[v] = count;
                while let Some(u) = stack.pop() {
                    for &w in &adj[u] {
                        if want[w] == usize::MAX {
                            want[w] = count;
                            stack.push(w);
                        }
                    }
                }
                count += 1;
            }
            assert_eq!(conn.component_count(), 5, "round {round}");
            for (v, &w) in want.iter().enumerate() {
                let c = conn.vertex_component(VertexId::from(v));
                if w == usize::MAX {
                    assert!(!c.is_valid(), "round {round}: vertex {v}");
                } else {
                    assert_eq!(c.idx(), w, "round {round}: vertex {v}");
                }
            }
            for (f, t) in tris.iter().enumerate() {
                assert_eq!(
                    conn.face_component(FaceId::from(f)).idx(),
                    want[t[0] as usize]
                );
            }
        }
    }
}

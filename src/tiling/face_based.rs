//! The face-based tiling of Eck et al., the paper's baseline (its §2): seeds
//! are faces; tiles grow over the dual graph (faces adjacent across edges,
//! weighted by the distance between centroids) by a multi-source Dijkstra.
//! A face joins its nearest tile unless that breaks condition (1) (the tile
//! stays a disk) or (2) (a face on the boundary joins only a tile seeded on
//! the boundary); then it becomes a seed and growth restarts from scratch.
//! After growth: condition (3) (at most three tiles at an interior vertex, two
//! at a boundary vertex; repaired by a seed on a face at the offending
//! vertex), condition (4) and the simplicial base mesh (a seed on a face next
//! to the middle of the offending cut or boundary arc, shared with the
//! vertex-based method through [`super::checks`]), and (5) (a seed on a face
//! of the tile where its two short cuts meet).
//!
//! It can fail, which is the paper's point: when (3) fails at a vertex whose
//! faces are all seeds already, no new seed can help. Then it stops with
//! [`Error::MethodFailed`] instead of looping.

use super::checks::{self, ArcView, BorderView, CutView, Seeder, TriplePoint};
use super::growth::relax;
use super::restart::{self, CutRatioStep, Reason, Restarts};
use super::{Error, Options, RunStats};
use crate::connectivity::Connectivity;
use crate::ids::{ComponentId, CutId, EdgeId, FaceId, TileId, VertexId};
use crate::rng::SplitMix64;
use glam::DVec3;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A face-based tiling.
pub struct FaceTiling {
    /// Tile of every face.
    pub face_tile: Vec<TileId>,
    /// Seed face of every tile.
    pub seeds: Vec<FaceId>,
    /// Per tile: its share of the mesh boundary (for the statistics).
    pub boundary_length: Vec<f64>,
    /// Cut lengths, for the statistics.
    pub cuts: Vec<CutView>,
    /// Base triangles: the three tiles around each triple-point vertex, in
    /// the input's orientation there, and the vertex.
    pub base_triangles: Vec<([TileId; 3], VertexId)>,
}

struct FaceTiler<'a> {
    conn: &'a Connectivity,
    pos: &'a [DVec3],
    centroid: Vec<DVec3>,
    boundary_face: Vec<bool>,
    seeds: Vec<FaceId>,
    is_seed: Vec<bool>,
    tile: Vec<TileId>,
    dist: Vec<f64>,
    options: &'a Options,
    /// The borders of the last complete growth.
    checked: Option<FaceBorders>,
    /// Condition (5) repairs left (Eck et al. give no bound).
    budget_5: Option<usize>,
    /// Growth passes so far, for the progress.
    tried: u32,
}

/// A triple point of a face tiling: an interior vertex with three tiles.
struct FaceTriple {
    vertex: VertexId,
    point: TriplePoint,
}

/// A cut of a face tiling, as walked.
struct FaceCut {
    /// Its edges in order.
    edges: Vec<EdgeId>,
    view: CutView,
    /// The vertices it runs between; `None` when it closes into a loop.
    ends: Option<[VertexId; 2]>,
}

/// Why a face cannot join its nearest tile.
enum Stop {
    Disk(FaceId),
    BoundarySeed(FaceId),
}

/// The border structure of a face tiling.
struct FaceBorders {
    /// Per cut: its edges in order.
    cut_edges: Vec<Vec<EdgeId>>,
    view_cuts: Vec<CutView>,
    /// Per triple point: its tiles in ring order and the cuts opposite.
    triples: Vec<TriplePoint>,
    /// Per triple point: the vertex where its three tiles meet.
    triple_vertices: Vec<VertexId>,
    arcs: Vec<Vec<ArcView<FaceId>>>,
    boundary_length: Vec<f64>,
}

impl<'a> FaceTiler<'a> {
    fn add_seed(&mut self, f: FaceId) {
        debug_assert!(!self.is_seed[f.idx()]);
        self.is_seed[f.idx()] = true;
        self.seeds.push(f);
    }

    /// One growth pass from all seeds; stops at the first face that cannot join.
    fn grow(&mut self) -> Result<(), Stop> {
        let nf = self.conn.face_count();
        self.tile.iter_mut().for_each(|t| *t = TileId::INVALID);
        self.dist.iter_mut().for_each(|d| *d = f64::INFINITY);
        let mut cand = vec![TileId::INVALID; nf];
        let mut heap = BinaryHeap::new();
        for (i, &s) in self.seeds.iter().enumerate() {
            self.dist[s.idx()] = 0.0;
            cand[s.idx()] = TileId::from(i);
            heap.push(Reverse((0f64.to_bits(), s.0)));
        }
        while let Some(Reverse((db, f))) = heap.pop() {
            let f = FaceId(f);
            if self.tile[f.idx()].is_valid() || db != self.dist[f.idx()].to_bits() {
                continue;
            }
            let t = cand[f.idx()];
            if !self.is_seed[f.idx()] {
                if self.boundary_face[f.idx()] && !self.boundary_face[self.seeds[t.idx()].idx()] {
                    return Err(Stop::BoundarySeed(f));
                }
                if !self.keeps_disk(f, t) {
                    return Err(Stop::Disk(f));
                }
            }
            self.tile[f.idx()] = t;
            let d = f64::from_bits(db);
            for e in self.conn.face_edges(f) {
                let Some(g) = self.conn.face_across(f, e) else {
                    continue;
                };
                if self.tile[g.idx()].is_valid() {
                    continue;
                }
                let nd = relax(
                    d,
                    (self.centroid[f.idx()] - self.centroid[g.idx()]).length(),
                );
                if nd < self.dist[g.idx()] {
                    self.dist[g.idx()] = nd;
                    cand[g.idx()] = t;
                    heap.push(Reverse((nd.to_bits(), g.0)));
                }
            }
        }
        Ok(())
    }

    /// Whether tile `t` stays a disk when face `f` joins it: `f` must meet
    /// it in one arc of its boundary (one or two edges, and with one edge the
    /// opposite corner not in the tile).
    fn keeps_disk(&self, f: FaceId, t: TileId) -> bool {
        let fe = self.conn.face_edges(f);
        let in_tile = |g: FaceId| self.tile[g.idx()] == t;
        let shared: Vec<usize> = (0..3)
            .filter(|&i| self.conn.face_across(f, fe[i]).is_some_and(in_tile))
            .collect();
        match shared.len() {
            2 => true,
            1 => {
                let corner = self.conn.face(f)[(shared[0] + 2) % 3];
                !self
                    .conn
                    .ring_faces(corner)
                    .iter()
                    .any(|g| g.is_valid() && self.tile[g.idx()] == t)
            }
            _ => false,
        }
    }

    /// Tiles around vertex `v` in ring order, each once.
    fn tiles_at(&self, v: VertexId, out: &mut Vec<TileId>) {
        out.clear();
        for &f in self.conn.ring_faces(v) {
            if f.is_valid() && !out.contains(&self.tile[f.idx()]) {
                out.push(self.tile[f.idx()]);
            }
        }
    }

    /// Condition (3): the vertex with the most tiles beyond the limit.
    fn worst_meeting(&self) -> Option<VertexId> {
        let mut tiles = Vec::new();
        let mut worst: Option<(usize, VertexId)> = None;
        for v in 0..self.conn.vertex_count() {
            let v = VertexId::from(v);
            self.tiles_at(v, &mut tiles);
            let limit = if self.conn.is_boundary_vertex(v) {
                2
            } else {
                3
            };
            if tiles.len() > limit && worst.is_none_or(|(n, _)| tiles.len() > n) {
                worst = Some((tiles.len(), v));
            }
        }
        worst.map(|(_, v)| v)
    }

    fn edge_is_border(&self, e: EdgeId) -> bool {
        let [a, b] = self.conn.edge_faces(e);
        b.is_valid() && self.tile[a.idx()] != self.tile[b.idx()]
    }

    /// The borders: cut ends and triple points, the cuts, the cuts at each
    /// triple point, the boundary arcs.
    fn borders(&self) -> FaceBorders {
        let (is_end, mut triples) = self.ends_and_triple_points();
        let cuts = self.cuts(&is_end);
        self.cuts_at_triple_points(&mut triples, &cuts);
        let (arcs, boundary_length) = self.boundary_arcs();
        FaceBorders {
            view_cuts: cuts.iter().map(|c| c.view).collect(),
            cut_edges: cuts.into_iter().map(|c| c.edges).collect(),
            triple_vertices: triples.iter().map(|t| t.vertex).collect(),
            triples: triples.into_iter().map(|t| t.point).collect(),
            arcs,
            boundary_length,
        }
    }

    /// Which vertices end cuts (three tiles meet there, or two on the
    /// boundary), and the triple points: interior vertices with three tiles,
    /// their cuts not yet known.
    fn ends_and_triple_points(&self) -> (Vec<bool>, Vec<FaceTriple>) {
        let conn = self.conn;
        let mut tiles = Vec::new();
        let mut is_end = vec![false; conn.vertex_count()];
        let mut triples = Vec::new();
        for (v, end) in is_end.iter_mut().enumerate() {
            let vid = VertexId::from(v);
            self.tiles_at(vid, &mut tiles);
            let boundary = conn.is_boundary_vertex(vid);
            *end = tiles.len() >= 3 || (boundary && tiles.len() >= 2);
            if tiles.len() == 3 && !boundary {
                // Orient like the faces: the ring order is counter-clockwise
                // when the first face runs v -> ring[0] -> ring[1].
                let f0 = conn.ring_faces(vid)[0];
                let k = conn
                    .corner_slot(f0, vid)
                    .expect("a vertex is a corner of its ring's faces");
                let ccw = conn.face(f0)[(k + 1) % 3] == conn.ring(vid)[0];
                let order = if ccw {
                    [tiles[0], tiles[1], tiles[2]]
                } else {
                    [tiles[0], tiles[2], tiles[1]]
                };
                triples.push(FaceTriple {
                    vertex: vid,
                    point: TriplePoint {
                        tiles: order,
                        cuts: [CutId::INVALID; 3],
                    },
                });
            }
        }
        (is_end, triples)
    }

    fn edge_length(&self, e: EdgeId) -> f64 {
        let [a, b] = self.conn.edge(e);
        (self.pos[a.idx()] - self.pos[b.idx()]).length()
    }

    /// The two tiles on either side of border edge `e`, smaller first.
    fn tile_pair(&self, e: EdgeId) -> [TileId; 2] {
        let [a, b] = self.conn.edge_faces(e);
        let (x, y) = (self.tile[a.idx()], self.tile[b.idx()]);
        [x.min(y), x.max(y)]
    }

    /// Walks the cut through border edge `e0` from vertex `start`, marking
    /// its edges visited: its edges in order and the cut end reached (`None`
    /// at a visited edge or a dead end: a closed cut). The ends on the
    /// boundary are left for the caller.
    fn walk(&self, is_end: &[bool], start: VertexId, e0: EdgeId, visited: &mut [bool]) -> FaceCut {
        let conn = self.conn;
        let p = self.tile_pair(e0);
        let mut edges = vec![e0];
        visited[e0.idx()] = true;
        let mut v = start;
        let mut e = e0;
        let end = loop {
            let [a, b] = conn.edge(e);
            v = if a == v { b } else { a };
            if is_end[v.idx()] {
                break Some(v);
            }
            // The border edge at `v` after `e` on the same cut.
            let next = conn
                .ring_edges(v)
                .find(|&x| x != e && self.edge_is_border(x) && self.tile_pair(x) == p);
            match next {
                Some(x) if !visited[x.idx()] => {
                    visited[x.idx()] = true;
                    edges.push(x);
                    e = x;
                }
                _ => break None,
            }
        };
        FaceCut {
            view: CutView {
                tiles: p,
                ends_on_boundary: None,
                length: edges.iter().map(|&x| self.edge_length(x)).sum(),
            },
            edges,
            ends: end.map(|end| [start, end]),
        }
    }

    /// Every cut: first those from each cut end (in vertex order), then the
    /// closed ones.
    fn cuts(&self, is_end: &[bool]) -> Vec<FaceCut> {
        let conn = self.conn;
        let mut visited = vec![false; conn.edge_count()];
        let mut cuts = Vec::new();
        for (v, _) in is_end.iter().enumerate().filter(|&(_, &end)| end) {
            let vid = VertexId::from(v);
            for e in conn.ring_edges(vid) {
                if visited[e.idx()] || !self.edge_is_border(e) {
                    continue;
                }
                let mut cut = self.walk(is_end, vid, e, &mut visited);
                // A walk from an end that comes back closes at its start.
                let [_, end] = *cut.ends.get_or_insert([vid, vid]);
                let b = |x: VertexId| conn.is_boundary_vertex(x);
                cut.view.ends_on_boundary = Some([b(vid), b(end)]);
                cuts.push(cut);
            }
        }
        for e in 0..conn.edge_count() {
            let e = EdgeId::from(e);
            if visited[e.idx()] || !self.edge_is_border(e) {
                continue;
            }
            let [a, _] = conn.edge(e);
            let mut cut = self.walk(is_end, a, e, &mut visited);
            cut.ends = None;
            cuts.push(cut);
        }
        cuts
    }

    /// The cuts ending at each triple point, opposite each of its tiles.
    fn cuts_at_triple_points(&self, triples: &mut [FaceTriple], cuts: &[FaceCut]) {
        for t in triples.iter_mut() {
            for (c, cut) in cuts.iter().enumerate() {
                if cut
                    .ends
                    .is_some_and(|[x, y]| x == t.vertex || y == t.vertex)
                {
                    let tiles = &t.point.tiles;
                    if let Some(k) = tiles.iter().position(|x| !cut.view.tiles.contains(x)) {
                        t.point.cuts[k] = CutId::from(c);
                    }
                }
            }
        }
    }

    /// Per tile: its boundary arcs (runs of boundary edges in one tile along
    /// each loop) and the length of its share of the boundary.
    fn boundary_arcs(&self) -> (Vec<Vec<ArcView<FaceId>>>, Vec<f64>) {
        let conn = self.conn;
        let ntiles = self.seeds.len();
        let mut arcs: Vec<Vec<ArcView<FaceId>>> = vec![Vec::new(); ntiles];
        let mut boundary_length = vec![0.0; ntiles];
        for lp in conn.boundary_loops().iter() {
            let n = lp.len();
            let face_of = |k: usize| {
                let e = conn.find_edge(lp[k], lp[(k + 1) % n]).expect("loop edge");
                (e, conn.edge_faces(e)[0])
            };
            let tile_of = |k: usize| self.tile[face_of(k).1.idx()];
            for k in 0..n {
                let (e, f) = face_of(k);
                boundary_length[self.tile[f.idx()].idx()] += self.edge_length(e);
            }
            for (start, len) in checks::cyclic_runs(n, tile_of) {
                let t = tile_of(start);
                let seed = self.seeds[t.idx()];
                let faces: Vec<FaceId> = (0..len).map(|k| face_of((start + k) % n).1).collect();
                let whole = len == n;
                let candidate = if faces.contains(&seed) && !whole {
                    None
                } else {
                    (0..len)
                        .map(|k| faces[(len / 2 + k) % len])
                        .find(|f| !self.is_seed[f.idx()])
                };
                arcs[t.idx()].push(ArcView {
                    len,
                    whole,
                    candidate,
                });
            }
        }
        (arcs, boundary_length)
    }
}

/// Seeds for the face-based method's checks: faces.
impl Seeder for FaceTiler<'_> {
    type Seed = FaceId;
    fn seed_on_cut(&self, c: CutId) -> Result<FaceId, Error> {
        let borders = self
            .checked
            .as_ref()
            .expect("seeds are asked for checked borders");
        let edges = &borders.cut_edges[c.idx()];
        let n = edges.len();
        for d in 0..n {
            for i in [n / 2 + d, n / 2 + n - d] {
                let [a, b] = self.conn.edge_faces(edges[i % n]);
                let cands = if self.dist[a.idx()] >= self.dist[b.idx()] {
                    [a, b]
                } else {
                    [b, a]
                };
                if let Some(&f) = cands
                    .iter()
                    .find(|f| f.is_valid() && !self.is_seed[f.idx()])
                {
                    return Ok(f);
                }
            }
        }
        self.seed_in_tiles(&borders.view_cuts[c.idx()].tiles)
    }
    fn seed_in_tiles(&self, tiles: &[TileId]) -> Result<FaceId, Error> {
        restart::seed_in_tiles(self, tiles)
            .map(FaceId::from)
            .ok_or_else(|| {
                Error::MethodFailed(format!(
                    "the face-based method cannot repair tiles {tiles:?}: every face of their component is a seed already"
                ))
            })
    }
}

/// The face-based method seeds faces.
impl restart::Elements for FaceTiler<'_> {
    fn count(&self) -> usize {
        self.conn.face_count()
    }
    fn is_seed(&self, f: usize) -> bool {
        self.is_seed[f]
    }
    fn dist(&self, f: usize) -> f64 {
        self.dist[f]
    }
    fn tile(&self, f: usize) -> TileId {
        self.tile[f]
    }
    fn component(&self, f: usize) -> ComponentId {
        self.conn.face_component(FaceId::from(f))
    }
    fn seed_component(&self, t: TileId) -> ComponentId {
        self.conn.face_component(self.seeds[t.idx()])
    }
}

/// Runs the face-based method.
pub fn tile_faces(
    conn: &Connectivity,
    pos: &[DVec3],
    options: &Options,
    stats: &mut RunStats,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<FaceTiling, Error> {
    let mut t = FaceTiler::new(conn, pos, options);
    t.seed_initially(stats);
    restart::run(&mut t, stats, progress)?;
    let b = t
        .checked
        .take()
        .expect("the restart loop ends on checked borders");
    Ok(FaceTiling {
        face_tile: t.tile,
        seeds: t.seeds,
        boundary_length: b.boundary_length,
        base_triangles: b
            .triples
            .iter()
            .zip(&b.triple_vertices)
            .map(|(t, &v)| (t.tiles, v))
            .collect(),
        cuts: b.view_cuts,
    })
}

impl<'a> FaceTiler<'a> {
    fn new(conn: &'a Connectivity, pos: &'a [DVec3], options: &'a Options) -> Self {
        let nf = conn.face_count();
        let centroid = (0..nf)
            .map(|f| super::borders::face_centroid(conn, pos, FaceId::from(f)))
            .collect();
        // "On the mesh boundary": a face with a corner there (so that no interior
        // tile reaches a boundary vertex, where at most two tiles may meet).
        let boundary_face = (0..nf)
            .map(|f| {
                conn.face(FaceId::from(f))
                    .iter()
                    .any(|&v| conn.is_boundary_vertex(v))
            })
            .collect();
        FaceTiler {
            conn,
            pos,
            centroid,
            boundary_face,
            seeds: Vec::new(),
            is_seed: vec![false; nf],
            tile: vec![TileId::INVALID; nf],
            dist: vec![f64::INFINITY; nf],
            options,
            checked: None,
            budget_5: None,
            tried: 0,
        }
    }

    /// Initial seeds, as for the vertex-based method: three faces on every
    /// boundary loop, one random face per closed component; then
    /// farthest-point seeds for `target_tiles`.
    fn seed_initially(&mut self, stats: &mut RunStats) {
        let conn = self.conn;
        let nf = conn.face_count();
        let mut rng = SplitMix64(self.options.seed);
        let mut has_boundary = vec![false; conn.component_count()];
        for lp in conn.boundary_loops().iter() {
            has_boundary[conn.vertex_component(lp[0]).idx()] = true;
            let n = lp.len();
            for k in super::loop_thirds(lp, self.pos, &mut rng) {
                let (a, b) = (lp[k], lp[(k + 1) % n]);
                let f = conn.edge_faces(conn.find_edge(a, b).expect("loop edge"))[0];
                if !self.is_seed[f.idx()] {
                    self.add_seed(f);
                }
            }
        }
        let mut faces_of: Vec<Vec<FaceId>> = vec![Vec::new(); conn.component_count()];
        for f in 0..nf {
            faces_of[conn.face_component(FaceId::from(f)).idx()].push(FaceId::from(f));
        }
        for (c, faces) in faces_of.iter().enumerate() {
            if !has_boundary[c] {
                let f = faces[rng.below(faces.len())];
                self.add_seed(f);
            }
        }
        stats.seeds_initial = self.seeds.len() as u32;
        while (self.seeds.len() as u32) < self.options.target_tiles {
            self.grow_plain();
            match restart::farthest((0..nf).filter(|&f| !self.is_seed[f]), |f| self.dist[f]) {
                Some(f) => {
                    self.add_seed(FaceId::from(f));
                    stats.seeds_target += 1;
                }
                None => break,
            }
        }
    }

    /// Condition (3) at vertex `v`: the non-seed face there farthest from
    /// its seed, or the method's failure when every face there is a seed.
    fn seed_at_meeting(&self, v: VertexId) -> Result<FaceId, Error> {
        let ring = self.conn.ring_faces(v);
        let free = restart::farthest(
            ring.iter()
                .filter(|f| f.is_valid() && !self.is_seed[f.idx()])
                .map(|f| f.idx()),
            |f| self.dist[f],
        );
        free.map(FaceId::from).ok_or_else(|| {
            let mut tiles = Vec::new();
            self.tiles_at(v, &mut tiles);
            Error::MethodFailed(format!(
                "the face-based method fails at vertex {v}: {} tiles meet there (condition (3)) and all its {} faces are seeds already, so no new seed can help; use the vertex-based method",
                tiles.len(),
                ring.iter().filter(|f| f.is_valid()).count()
            ))
        })
    }

    /// The checks' view of the borders `b`.
    fn view<'b>(&self, b: &'b FaceBorders) -> BorderView<'b, FaceId> {
        BorderView {
            cuts: &b.view_cuts,
            triples: &b.triples,
            arcs: &b.arcs,
            boundary_length: &b.boundary_length,
            tiles: self.seeds.len(),
        }
    }
}

impl Restarts for FaceTiler<'_> {
    type Seed = FaceId;
    const STAGE: &'static str = "growing tiles (face-based)";

    fn progress_due(&mut self) -> bool {
        self.tried += 1;
        self.tried % 16 == 0
    }

    fn violation(&mut self) -> Result<Option<(FaceId, Reason)>, Error> {
        // The last check's borders are stale: free them before new ones.
        self.checked = None;
        match self.grow() {
            Err(Stop::Disk(f)) => return Ok(Some((f, Reason::Disk))),
            Err(Stop::BoundarySeed(f)) => return Ok(Some((f, Reason::BoundarySeed))),
            Ok(()) => {}
        }
        // (3): at most three tiles at an interior vertex, two on the boundary.
        if let Some(v) = self.worst_meeting() {
            return self.seed_at_meeting(v).map(|f| Some((f, Reason::Meeting)));
        }
        self.checked = Some(self.borders());
        let b = self.checked.as_ref().expect("just set");
        let found = checks::worst_violation(&self.view(b), self)?;
        Ok(found.map(|(f, why)| (f, why.into())))
    }

    /// (5): a seed on a face of the tile at the vertex where its two short
    /// cuts meet, within a budget.
    fn cut_ratio_repair(&mut self, _: &mut RunStats) -> CutRatioStep<FaceId> {
        let b = self
            .checked
            .as_ref()
            .expect("violation() checked the borders");
        let ratio = self.options.cut_ratio;
        let failures = if ratio > 0.0 {
            checks::cut_ratio_failures(&self.view(b), ratio)
        } else {
            Vec::new()
        };
        let repair =
            failures.iter().find_map(|&(_, i, k)| {
                let tiles = b.triples[i].tiles;
                let v = b.triple_vertices[i];
                self.conn.ring_faces(v).iter().copied().find(|f| {
                    f.is_valid() && self.tile[f.idx()] == tiles[k] && !self.is_seed[f.idx()]
                })
            });
        let budget = self.budget_5.get_or_insert(self.seeds.len() / 4 + 2);
        if let (Some(f), true) = (repair, *budget > 0) {
            *budget -= 1;
            return CutRatioStep::Repair(f);
        }
        CutRatioStep::Done {
            failures: failures.len(),
        }
    }

    fn add_seed(&mut self, f: FaceId) {
        FaceTiler::add_seed(self, f);
    }
}

impl FaceTiler<'_> {
    /// Growth without checks, for farthest-point seeding: distances only.
    fn grow_plain(&mut self) {
        let mut heap = BinaryHeap::new();
        self.dist.iter_mut().for_each(|d| *d = f64::INFINITY);
        for &s in &self.seeds {
            self.dist[s.idx()] = 0.0;
            heap.push(Reverse((0f64.to_bits(), s.0)));
        }
        while let Some(Reverse((db, f))) = heap.pop() {
            let f = FaceId(f);
            if db != self.dist[f.idx()].to_bits() {
                continue;
            }
            let d = f64::from_bits(db);
            for e in self.conn.face_edges(f) {
                let Some(g) = self.conn.face_across(f, e) else {
                    continue;
                };
                let nd = relax(
                    d,
                    (self.centroid[f.idx()] - self.centroid[g.idx()]).length(),
                );
                if nd < self.dist[g.idx()] {
                    self.dist[g.idx()] = nd;
                    heap.push(Reverse((nd.to_bits(), g.0)));
                }
            }
        }
    }
}

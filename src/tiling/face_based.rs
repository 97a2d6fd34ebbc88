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
//! [`Error::MethodFailed`](super::Error::MethodFailed) instead of looping.

use super::checks::{self, ArcView, BorderView, CutView, Seeder};
use super::growth::relax;
use super::{Error, Options, Repair, RunStats};
use crate::connectivity::Connectivity;
use crate::ids::{EdgeId, FaceId, TileId, VertexId};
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
    /// Per triple point: the vertex, its tiles in ring order, the cuts opposite.
    triples: Vec<(VertexId, [TileId; 3], [usize; 3])>,
    arcs: Vec<Vec<ArcView<FaceId>>>,
    boundary_length: Vec<f64>,
}

impl<'a> FaceTiler<'a> {
    fn other_face(&self, f: FaceId, e: EdgeId) -> FaceId {
        let [a, b] = self.conn.edge_faces(e);
        if a == f {
            b
        } else {
            a
        }
    }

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
                let g = self.other_face(f, e);
                if !g.is_valid() || self.tile[g.idx()].is_valid() {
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
        let in_tile = |g: FaceId| g.is_valid() && self.tile[g.idx()] == t;
        let shared: Vec<usize> = (0..3)
            .filter(|&i| in_tile(self.other_face(f, fe[i])))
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

    fn borders(&self) -> FaceBorders {
        let conn = self.conn;
        let nv = conn.vertex_count();
        let ntiles = self.seeds.len();
        let mut tiles = Vec::new();
        // Ends of cuts: vertices where three tiles meet, or two on the boundary.
        let mut is_end = vec![false; nv];
        let mut triples = Vec::new();
        for v in 0..nv {
            let vid = VertexId::from(v);
            self.tiles_at(vid, &mut tiles);
            let boundary = conn.is_boundary_vertex(vid);
            is_end[v] = tiles.len() >= 3 || (boundary && tiles.len() >= 2);
            if tiles.len() == 3 && !boundary {
                // Orient like the faces: the ring order is counter-clockwise
                // when the first face runs v -> ring[0] -> ring[1].
                let f0 = conn.ring_faces(vid)[0];
                let t = conn.face(f0);
                let k = t.iter().position(|&x| x == vid).unwrap_or(0);
                let ccw = t[(k + 1) % 3] == conn.ring(vid)[0];
                let order = if ccw {
                    [tiles[0], tiles[1], tiles[2]]
                } else {
                    [tiles[0], tiles[2], tiles[1]]
                };
                triples.push((vid, order, [usize::MAX; 3]));
            }
        }
        let mut visited = vec![false; conn.edge_count()];
        let mut cut_edges: Vec<Vec<EdgeId>> = Vec::new();
        let mut view_cuts = Vec::new();
        let mut ends_of: Vec<Option<[VertexId; 2]>> = Vec::new();
        let elen = |e: EdgeId| {
            let [a, b] = conn.edge(e);
            (self.pos[a.idx()] - self.pos[b.idx()]).length()
        };
        let pair = |e: EdgeId| {
            let [a, b] = conn.edge_faces(e);
            let (x, y) = (self.tile[a.idx()], self.tile[b.idx()]);
            [x.min(y), x.max(y)]
        };
        // The border edge at `v` after `e` on the same cut (v not an end).
        let next_at = |v: VertexId, e: EdgeId, p: [TileId; 2]| {
            conn.ring_edges(v)
                .iter()
                .copied()
                .find(|&x| x != e && self.edge_is_border(x) && pair(x) == p)
        };
        let walk = |start: VertexId,
                    e0: EdgeId,
                    visited: &mut [bool]|
         -> (Vec<EdgeId>, Option<VertexId>) {
            let p = pair(e0);
            let mut edges = vec![e0];
            visited[e0.idx()] = true;
            let mut v = start;
            let mut e = e0;
            loop {
                let [a, b] = conn.edge(e);
                v = if a == v { b } else { a };
                if is_end[v.idx()] {
                    return (edges, Some(v));
                }
                match next_at(v, e, p) {
                    Some(x) if !visited[x.idx()] => {
                        visited[x.idx()] = true;
                        edges.push(x);
                        e = x;
                    }
                    _ => return (edges, None),
                }
            }
        };
        for v in 0..nv {
            let vid = VertexId::from(v);
            if !is_end[v] {
                continue;
            }
            for &e in conn.ring_edges(vid) {
                if visited[e.idx()] || !self.edge_is_border(e) {
                    continue;
                }
                let (edges, end) = walk(vid, e, &mut visited);
                let end = end.unwrap_or(vid);
                let length = edges.iter().map(|&x| elen(x)).sum();
                let b = |x: VertexId| conn.is_boundary_vertex(x);
                view_cuts.push(CutView {
                    tiles: pair(e),
                    ends_on_boundary: Some([b(vid), b(end)]),
                    length,
                });
                ends_of.push(Some([vid, end]));
                cut_edges.push(edges);
            }
        }
        for e in 0..conn.edge_count() {
            let e = EdgeId::from(e);
            if visited[e.idx()] || !self.edge_is_border(e) {
                continue;
            }
            let [a, _] = conn.edge(e);
            let (edges, _) = walk(a, e, &mut visited);
            let length = edges.iter().map(|&x| elen(x)).sum();
            view_cuts.push(CutView {
                tiles: pair(e),
                ends_on_boundary: None,
                length,
            });
            ends_of.push(None);
            cut_edges.push(edges);
        }
        // The cuts ending at each triple point, opposite each of its tiles.
        for (v, tiles3, cuts) in triples.iter_mut() {
            for (c, ends) in ends_of.iter().enumerate() {
                if ends.is_some_and(|[x, y]| x == *v || y == *v) {
                    if let Some(k) = tiles3.iter().position(|t| !view_cuts[c].tiles.contains(t)) {
                        cuts[k] = c;
                    }
                }
            }
        }
        // Boundary arcs: runs of boundary edges in one tile along each loop.
        let mut arcs: Vec<Vec<ArcView<FaceId>>> = vec![Vec::new(); ntiles];
        let mut boundary_length = vec![0.0; ntiles];
        for lp in conn.boundary_loops() {
            let n = lp.len();
            let face_of = |k: usize| {
                let e = conn.find_edge(lp[k], lp[(k + 1) % n]).expect("loop edge");
                (e, conn.edge_faces(e)[0])
            };
            let tile_of = |k: usize| self.tile[face_of(k).1.idx()];
            for k in 0..n {
                let (e, f) = face_of(k);
                boundary_length[self.tile[f.idx()].idx()] += elen(e);
            }
            let runs = checks::cyclic_runs(n, tile_of);
            for (start, len) in runs {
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
        FaceBorders {
            cut_edges,
            view_cuts,
            triples,
            arcs,
            boundary_length,
        }
    }

    /// The non-seed face of `tiles` farthest from its seed; failing that, of
    /// their components.
    fn seed_in_tiles_impl(&self, tiles: &[TileId]) -> Result<FaceId, Error> {
        let nf = self.conn.face_count();
        let best = |pred: &dyn Fn(usize) -> bool| {
            (0..nf)
                .filter(|&f| pred(f) && !self.is_seed[f])
                .max_by(|&a, &b| self.dist[a].total_cmp(&self.dist[b]).then(b.cmp(&a)))
                .map(FaceId::from)
        };
        if let Some(f) = best(&|f| tiles.contains(&self.tile[f])) {
            return Ok(f);
        }
        let comps: Vec<_> = tiles
            .iter()
            .map(|t| self.conn.face_component(self.seeds[t.idx()]))
            .collect();
        best(&|f| comps.contains(&self.conn.face_component(FaceId::from(f)))).ok_or_else(|| {
            Error::MethodFailed(format!(
                "the face-based method cannot repair tiles {tiles:?}: every face of their component is a seed already"
            ))
        })
    }
}

struct FaceSeeder<'t, 'a> {
    tiler: &'t FaceTiler<'a>,
    borders: &'t FaceBorders,
}

impl Seeder for FaceSeeder<'_, '_> {
    type Seed = FaceId;
    fn seed_on_cut(&self, c: usize) -> Result<FaceId, Error> {
        let edges = &self.borders.cut_edges[c];
        let n = edges.len();
        for d in 0..n {
            for i in [n / 2 + d, n / 2 + n - d] {
                let [a, b] = self.tiler.conn.edge_faces(edges[i % n]);
                let cands = if self.tiler.dist[a.idx()] >= self.tiler.dist[b.idx()] {
                    [a, b]
                } else {
                    [b, a]
                };
                if let Some(&f) = cands
                    .iter()
                    .find(|f| f.is_valid() && !self.tiler.is_seed[f.idx()])
                {
                    return Ok(f);
                }
            }
        }
        self.seed_in_tiles(&self.borders.view_cuts[c].tiles)
    }
    fn seed_in_tiles(&self, tiles: &[TileId]) -> Result<FaceId, Error> {
        self.tiler.seed_in_tiles_impl(tiles)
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
    let nf = conn.face_count();
    let centroid = (0..nf)
        .map(|f| {
            let [a, b, c] = conn.face(FaceId::from(f));
            (pos[a.idx()] + pos[b.idx()] + pos[c.idx()]) / 3.0
        })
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
    let mut t = FaceTiler {
        conn,
        pos,
        centroid,
        boundary_face,
        seeds: Vec::new(),
        is_seed: vec![false; nf],
        tile: vec![TileId::INVALID; nf],
        dist: vec![f64::INFINITY; nf],
    };
    // Initial seeds, as for the vertex-based method: three faces on every
    // boundary loop, one random face per closed component.
    let mut rng = SplitMix64(options.seed);
    let mut has_boundary = vec![false; conn.component_count()];
    for lp in conn.boundary_loops() {
        has_boundary[conn.vertex_component(lp[0]).idx()] = true;
        let n = lp.len();
        for k in super::loop_thirds(lp, pos, &mut rng) {
            let (a, b) = (lp[k], lp[(k + 1) % n]);
            let f = conn.edge_faces(conn.find_edge(a, b).expect("loop edge"))[0];
            if !t.is_seed[f.idx()] {
                t.add_seed(f);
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
            t.add_seed(f);
        }
    }
    stats.seeds_initial = t.seeds.len() as u32;
    // Farthest-point seeds for target_tiles.
    while (t.seeds.len() as u32) < options.target_tiles {
        let _ = t.grow_plain();
        match (0..nf)
            .filter(|&f| !t.is_seed[f])
            .max_by(|&a, &b| t.dist[a].total_cmp(&t.dist[b]).then(b.cmp(&a)))
        {
            Some(f) => {
                t.add_seed(FaceId::from(f));
                stats.seeds_target += 1;
            }
            None => break,
        }
    }
    let mut budget_5: Option<usize> = None;
    let mut tried = 0u32;
    loop {
        tried += 1;
        if tried % 16 == 0 {
            let r = stats.restarts as f32;
            progress(0.05 + 0.85 * r / (r + 100.0), "growing tiles (face-based)");
        }
        match t.grow() {
            Err(Stop::Disk(f)) => {
                stats.seeds_disk += 1;
                stats.restarts += 1;
                t.add_seed(f);
                continue;
            }
            Err(Stop::BoundarySeed(f)) => {
                stats.seeds_boundary_seed += 1;
                stats.restarts += 1;
                t.add_seed(f);
                continue;
            }
            Ok(()) => {}
        }
        // (3): at most three tiles at an interior vertex, two on the boundary.
        if let Some(v) = t.worst_meeting() {
            let free = conn
                .ring_faces(v)
                .iter()
                .copied()
                .filter(|f| f.is_valid() && !t.is_seed[f.idx()])
                .max_by(|a, b| t.dist[a.idx()].total_cmp(&t.dist[b.idx()]).then(b.cmp(a)));
            match free {
                Some(f) => {
                    stats.seeds_meeting += 1;
                    stats.restarts += 1;
                    t.add_seed(f);
                    continue;
                }
                None => {
                    let mut tiles = Vec::new();
                    t.tiles_at(v, &mut tiles);
                    return Err(Error::MethodFailed(format!(
                        "the face-based method fails at vertex {v}: {} tiles meet there (condition (3)) and all its {} faces are seeds already, so no new seed can help; use the vertex-based method",
                        tiles.len(),
                        conn.ring_faces(v).iter().filter(|f| f.is_valid()).count()
                    )));
                }
            }
        }
        let b = t.borders();
        let view_triples: Vec<([TileId; 3], [usize; 3])> =
            b.triples.iter().map(|x| (x.1, x.2)).collect();
        let view = BorderView {
            cuts: &b.view_cuts,
            triples: &view_triples,
            arcs: &b.arcs,
            boundary_length: &b.boundary_length,
            tiles: t.seeds.len(),
        };
        if let Some((f, why)) = checks::worst_violation(
            &view,
            &FaceSeeder {
                tiler: &t,
                borders: &b,
            },
        )? {
            match why {
                Repair::Cuts => stats.seeds_cuts += 1,
                Repair::Simplicial => stats.seeds_simplicial += 1,
            }
            stats.restarts += 1;
            t.add_seed(f);
            continue;
        }
        // (5): a seed on a face of the tile at the vertex where its two short
        // cuts meet, within a budget (Eck et al. give no bound).
        let failures = if options.cut_ratio > 0.0 {
            checks::cut_ratio_failures(&view, options.cut_ratio)
        } else {
            Vec::new()
        };
        let budget = budget_5.get_or_insert(t.seeds.len() / 4 + 2);
        let repair = failures.iter().find_map(|&(_, i, k)| {
            let (v, tiles, _) = b.triples[i];
            conn.ring_faces(v)
                .iter()
                .copied()
                .find(|f| f.is_valid() && t.tile[f.idx()] == tiles[k] && !t.is_seed[f.idx()])
        });
        if let (Some(f), true) = (repair, *budget > 0) {
            *budget -= 1;
            stats.seeds_cut_ratio += 1;
            stats.restarts += 1;
            t.add_seed(f);
            continue;
        }
        stats.cut_ratio_violations = failures.len() as u32;
        return Ok(FaceTiling {
            face_tile: t.tile,
            seeds: t.seeds,
            boundary_length: b.boundary_length,
            base_triangles: b.triples.iter().map(|(v, tiles, _)| (*tiles, *v)).collect(),
            cuts: b.view_cuts,
        });
    }
}

impl FaceTiler<'_> {
    /// Growth without checks, for farthest-point seeding: distances only.
    fn grow_plain(&mut self) -> Result<(), ()> {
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
                let g = self.other_face(f, e);
                if !g.is_valid() {
                    continue;
                }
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
        Ok(())
    }
}

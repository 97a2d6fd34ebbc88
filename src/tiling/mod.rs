//! The tiler: initial seeds, growth with restarts, and the post-growth repairs.
//!
//! # The loop
//!
//! 1. Seeds: three roughly equidistant on every boundary loop, one random
//!    vertex in every closed component, then (for `target_tiles`) the vertex
//!    farthest from all seeds, until there are enough.
//! 2. Growth ([`growth`]): vertices join their nearest tile in Dijkstra order;
//!    the first vertex that would break condition (1) (criterion (*)) or (2)
//!    becomes a seed, and growth restarts.
//! 3. When growth completes, the borders ([`borders`]) are checked: condition
//!    (4) (two tiles share at most one cut, a cut has two ends, a tile meets
//!    the mesh boundary along at most one arc) and that the base mesh is a
//!    simplicial surface (no two triple points on the same three tiles, no cut
//!    from boundary to boundary, every base vertex's link one cycle or path).
//!    The worst violation gets one new seed near its middle; growth restarts.
//! 4. Condition (5), a quality criterion, is repaired the same way where a
//!    new seed helps: each repair is tried, and kept only if the tiling, once
//!    valid again, has fewer (5) failures; otherwise it is undone. So it never
//!    costs tiles for nothing; the failures left are reported.
//!
//! The loop itself, and the count of restarts by reason, is [`restart::run`],
//! shared with the face-based method ([`face_based`]); each method says what
//! a violation is and how it repairs (5) ([`restart::Restarts`]).
//!
//! One seed is added per restart, as in the paper: batching seeds costs many
//! more tiles. Restarts are cheap instead: [`growth::Growth`] updates only the
//! region a new seed changes, and [`borders::BorderCache`] walks again only
//! the cuts through faces whose tiles changed since the last check (the same
//! cuts, in the same order and walked from the same starts as borders
//! computed from scratch, which `tests/tiling.rs` checks at every step), and
//! the checks are decided from indexes kept in step with those cuts
//! ([`kept_checks`]: the same decisions as [`checks`] on the listed borders,
//! compared at every check by the self-check). A condition (5) trial that is
//! undone is undone from logs of what it changed
//! ([`growth::Growth::checkpoint`], and the border face list's own), not by
//! copying the state. See `docs/performance.md`.
//!
//! # Termination
//!
//! Every repair makes a vertex a seed that was not one (near the violation if
//! possible, else any non-seed vertex of the offending tiles, else any non-seed
//! vertex of the component), so there are at most as many restarts as
//! vertices. When every vertex of a component is a seed, each tile is the
//! derived neighbourhood of one vertex: a disk; a boundary vertex's tile has a
//! boundary seed; two tiles share exactly the cut around their common edge; a
//! tile meets the boundary along the one arc through its vertex; and the base
//! mesh is the component itself, a simplicial surface. So no check can fail
//! then, and the loop ends. `tests/tiling.rs` checks this extreme case.

mod border_faces;
pub mod borders;
pub mod checks;
pub mod face_based;
pub mod growth;
mod kept_checks;
mod marks;
mod restart;
mod tile_lists;
mod types;
pub use types::*;

use crate::connectivity::Connectivity;
use crate::ids::{ComponentId, CutId, FaceId, TileId, VertexId};
use crate::mesh::TriMesh;
use crate::rng::SplitMix64;
use border_faces::Keeper;
#[cfg(test)]
use borders::Borders;
use borders::{BorderCache, Changed, NOT_CHANGED};
use checks::Seeder;
use glam::DVec3;
use growth::{Growth, Violation};
use kept_checks::KeptChecks;
use restart::{CutRatioStep, Reason, Restarts};
use std::time::Instant;
use vtile_prefetch::prefetch;

// Unit tests only: the tiler compares the borders it keeps up to date with
// borders computed from scratch at every check, panicking on any difference
// (slow: the from-scratch cost at every restart). Per thread, so that other
// tests running at the same time are not slowed down.
#[cfg(test)]
thread_local! {
    static SELF_CHECK: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

#[cfg(test)]
fn border_self_check() -> bool {
    SELF_CHECK.with(|c| c.get())
}

#[cfg(not(test))]
fn border_self_check() -> bool {
    false
}

/// Tiles `mesh` (see the crate documentation).
pub fn tile(mesh: &TriMesh, options: &Options) -> Result<Tiling, Error> {
    tile_with_progress(mesh, options, &mut |_, _| {})
}

/// Heap bytes the whole pipeline needs at least, per triangle and per vertex
/// (measured peaks are higher: `cargo run --release --example bench`).
const BYTES_PER_TRIANGLE: u64 = 400;
const BYTES_PER_VERTEX: u64 = 100;

/// Refuses a mesh whose tiling cannot fit in memory, before allocating for
/// it: the least it needs is reserved once (address space only, no page is
/// touched) and given back at once; if even that fails, the mesh is refused.
fn check_memory(mesh: &TriMesh) -> Result<(), Error> {
    let need = (mesh.triangles.len() as u64)
        .saturating_mul(BYTES_PER_TRIANGLE)
        .saturating_add((mesh.positions.len() as u64).saturating_mul(BYTES_PER_VERTEX));
    // In pages, so that the probe is told apart from real data (the
    // benchmark's allocation counter leaves page-aligned blocks out).
    #[repr(align(4096))]
    struct Page(#[allow(dead_code)] [u8; 4096]);
    let fits = usize::try_from(need.div_ceil(4096))
        .ok()
        .filter(|&n| n <= isize::MAX as usize / 4096)
        .is_some_and(|n| Vec::<Page>::new().try_reserve_exact(n).is_ok());
    if fits {
        Ok(())
    } else {
        Err(Error::TooLarge(format!(
            "mesh too large for memory: {} triangles and {} vertices need at least {} MB",
            mesh.triangles.len(),
            mesh.positions.len(),
            need / 1_000_000
        )))
    }
}

/// Edge length of every flat ring entry of `conn` (in vertex ranges, one
/// per thread where that pays: each entry is computed alone).
pub fn ring_weights(conn: &Connectivity, pos: &[DVec3]) -> Vec<f64> {
    let offs = conn.ring_offsets();
    let ring = conn.ring_vertices_flat();
    let mut w = vec![0.0; ring.len()];
    crate::parallel::for_each_rows(offs, &mut w, |vertices, base, part| {
        let end = vertices.end;
        for v in vertices {
            // The neighbours are anywhere among the vertices: their
            // positions are asked for a few vertices ahead.
            if v + 8 < end {
                for x in &ring[offs[v + 8] as usize..offs[v + 9] as usize] {
                    prefetch(pos, x.idx());
                }
            }
            for k in offs[v] as usize..offs[v + 1] as usize {
                part[k - base] = (pos[v] - pos[ring[k].idx()]).length();
            }
        }
    });
    w
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// [`tile`], reporting progress as (fraction in 0..=1, stage name).
pub fn tile_with_progress(
    mesh: &TriMesh,
    options: &Options,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<Tiling, Error> {
    let (conn, stats) = validated(mesh, options, progress)?;
    let (tiling, ()) = tile_beside(mesh, &conn, options, stats, progress, || ());
    progress(1.0, "done");
    tiling
}

/// [`tile_validated`] on the calling thread and, on a second one where that
/// pays, the input's edges numbered, then `beside`: the growth needs only
/// the rings until its first check. On one thread the tiling numbers the
/// edges when it first asks, and `beside` runs after it.
pub(crate) fn tile_beside<R: Send>(
    mesh: &TriMesh,
    conn: &Connectivity,
    options: &Options,
    stats: RunStats,
    progress: &mut dyn FnMut(f32, &str),
    beside: impl FnOnce() -> R + Send,
) -> (Result<Tiling, Error>, R) {
    let split = crate::parallel::parts(mesh.triangles.len()) > 1;
    // Made here, which frees them (see `EdgeRoom`), only for a second thread.
    let room = split.then(|| conn.edge_room());
    let (tiling, r) = crate::parallel::join(
        split,
        || tile_validated(mesh, conn, options, stats, progress),
        || {
            if let Some(room) = room {
                conn.number_edges_in(room);
            }
            beside()
        },
    );
    let tiling = tiling.map(|mut t| {
        t.stats.ms_edges = conn.edge_numbering_ms().unwrap_or(0.0);
        t
    });
    (tiling, r)
}

/// The first step of a run: the options and the memory checked, the input
/// validated; its connectivity and the run's statistics so far. The edges
/// are numbered when first asked for: [`tile_beside`] has a thread number
/// them while growth, which needs only the rings, starts on its own.
pub(crate) fn validated(
    mesh: &TriMesh,
    options: &Options,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<(Connectivity, RunStats), Error> {
    options.check()?;
    check_memory(mesh)?;
    progress(0.0, "validating");
    let t0 = Instant::now();
    let conn = crate::validate::validate_edges_on_demand(mesh)?;
    let stats = input_stats(&conn, t0);
    Ok((conn, stats))
}

/// The rest of a run, on the input's connectivity `conn` ([`validated`]).
fn tile_validated(
    mesh: &TriMesh,
    conn: &Connectivity,
    options: &Options,
    stats: RunStats,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<Tiling, Error> {
    progress(0.05, "growing tiles");
    match options.method {
        Method::VertexBased => tile_vertex_based(mesh, conn, options, stats, progress),
        Method::FaceBased => tile_face_based(mesh, conn, options, stats, progress),
    }
}

/// The run's statistics of the input, its connectivity built since `t0`.
fn input_stats(conn: &Connectivity, t0: Instant) -> RunStats {
    RunStats {
        components: conn.component_count() as u32,
        boundary_loops: conn.boundary_loops().len() as u32,
        unreferenced_vertices: (0..conn.vertex_count())
            .filter(|&v| conn.is_unreferenced(VertexId::from(v)))
            .count() as u32,
        ms_connectivity: ms(t0),
        ..Default::default()
    }
}

/// The vertex-based method: tiles of vertices, the base mesh a triangle per
/// triple-point face, the input retriangulated along the borders.
fn tile_vertex_based(
    mesh: &TriMesh,
    conn: &Connectivity,
    options: &Options,
    mut stats: RunStats,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<Tiling, Error> {
    let t1 = Instant::now();
    let weights = ring_weights(conn, &mesh.positions);
    // The border face list on a thread of its own during the first growth,
    // where its batches are worth one.
    let beside = crate::parallel::parts(3 * conn.face_count()) > 1;
    let (labels, seeds, borders) = std::thread::scope(|scope| {
        let border = Keeper::new(conn, scope, beside);
        let mut tiler = Tiler::new(conn, &mesh.positions, &weights, options, border);
        tiler.seed_initially(&mut stats);
        restart::run(&mut tiler, &mut stats, progress)?;
        stats.ms_tiling = ms(t1);
        if let Some((first, restarts)) = tiler.first_check {
            // From the tiling stage's start, as `ms_tiling`.
            stats.ms_first_check = first + stats.ms_tiling - ms(tiler.started);
            stats.restarts_first_check = restarts;
        }
        let borders = tiler
            .final_borders
            .take()
            .expect("the restart loop ends with the final borders");
        Ok::<_, Error>((
            tiler.growth.labels().to_vec(),
            tiler.growth.seeds().to_vec(),
            borders,
        ))
    })?;

    progress(0.9, "building the base mesh");
    let t2 = Instant::now();
    let (base, base_face_source) = crate::base_mesh::build(conn, &mesh.positions, &labels, &seeds);
    stats.ms_base_mesh = ms(t2);
    progress(0.95, "retriangulating");
    let t3 = Instant::now();
    let retri = crate::retriangulate::build(conn, &mesh.positions, &labels);
    stats.ms_retriangulate = ms(t3);

    let mut tile_stats = tile_statistics(
        seeds.len(),
        &borders.cuts,
        &borders.boundary_length,
        &retri.face_tile,
    );
    for l in labels.iter().filter(|l| l.is_valid()) {
        tile_stats[l.idx()].vertices += 1;
    }
    stats.tiles = seeds.len() as u32;
    Ok(Tiling {
        options: options.clone(),
        method: Method::VertexBased,
        face_tile: whole_face_tiles(mesh, &labels),
        vertex_tile: labels,
        seeds: Seeds::Vertices(seeds),
        base,
        triple_points: TriplePoints::InFaces(base_face_source),
        retriangulated: retri.mesh,
        retriangulated_face_tile: retri.face_tile,
        retriangulated_face_source: retri.face_source,
        new_vertex_source: retri.new_vertex_source,
        tile_stats,
        stats,
    })
}

/// The tile of every input face whose three corners share it; `INVALID`
/// for the faces the borders cross.
fn whole_face_tiles(mesh: &TriMesh, labels: &[TileId]) -> Vec<TileId> {
    mesh.triangles
        .iter()
        .map(|t| {
            let l = t.map(|v| labels[v as usize]);
            if l[0] == l[1] && l[1] == l[2] {
                l[0]
            } else {
                TileId::INVALID
            }
        })
        .collect()
}

/// The face-based method: tiles are sets of faces, the retriangulated mesh is
/// the input, the base mesh is the dual (a triangle per vertex with three tiles).
fn tile_face_based(
    mesh: &TriMesh,
    conn: &Connectivity,
    options: &Options,
    mut stats: RunStats,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<Tiling, Error> {
    let t1 = Instant::now();
    let ft = face_based::tile_faces(conn, &mesh.positions, options, &mut stats, progress)?;
    stats.ms_tiling = ms(t1);
    let t2 = Instant::now();
    let base = TriMesh {
        positions: ft.seeds.iter().map(|&f| mesh.face_centroid(f)).collect(),
        triangles: ft
            .base_triangles
            .iter()
            .map(|(t, _)| t.map(|x| x.0))
            .collect(),
    };
    let base_vertex_source = ft.base_triangles.iter().map(|(_, v)| *v).collect();
    stats.ms_base_mesh = ms(t2);
    let cuts: Vec<([TileId; 2], f64)> = ft.cuts.iter().map(|c| (c.tiles, c.length)).collect();
    let mut tile_stats = tile_statistics(ft.seeds.len(), &cuts, &ft.boundary_length, &ft.face_tile);
    // A tile's vertices: the corners of its faces, each once.
    let mut pairs: Vec<(TileId, u32)> = Vec::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        for &v in t {
            pairs.push((ft.face_tile[f], v));
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    for (t, _) in pairs {
        tile_stats[t.idx()].vertices += 1;
    }
    stats.tiles = ft.seeds.len() as u32;
    Ok(Tiling {
        options: options.clone(),
        method: Method::FaceBased,
        vertex_tile: vec![TileId::INVALID; mesh.positions.len()],
        face_tile: ft.face_tile.clone(),
        seeds: Seeds::Faces(ft.seeds),
        base,
        triple_points: TriplePoints::AtVertices(base_vertex_source),
        retriangulated: mesh.clone(),
        retriangulated_face_tile: ft.face_tile,
        retriangulated_face_source: (0..mesh.triangles.len()).map(FaceId::from).collect(),
        new_vertex_source: Vec::new(),
        tile_stats,
        stats,
    })
}

fn tile_statistics(
    tiles: usize,
    cuts: &[([TileId; 2], f64)],
    boundary_length: &[f64],
    face_tile: &[TileId],
) -> Vec<TileStats> {
    let mut st = vec![TileStats::default(); tiles];
    for t in face_tile {
        st[t.idx()].triangles += 1;
    }
    // Each cut's tiles both ways, sorted: a tile's distinct neighbours are
    // its run's distinct entries (one list, not one per tile: a triangle
    // soup has three tiles per triangle).
    let mut pairs: Vec<(TileId, TileId)> = Vec::with_capacity(2 * cuts.len());
    for (pair, length) in cuts {
        for (i, &t) in pair.iter().enumerate() {
            st[t.idx()].cuts += 1;
            st[t.idx()].perimeter += length;
            pairs.push((t, pair[1 - i]));
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    for &(t, _) in &pairs {
        st[t.idx()].neighbours += 1;
    }
    for (t, s) in st.iter_mut().enumerate() {
        s.perimeter += boundary_length[t];
    }
    st
}

/// Three roughly equidistant positions on a boundary loop (by length), the
/// first at a random vertex: where both methods put their boundary seeds.
fn loop_thirds(lp: &[VertexId], pos: &[DVec3], rng: &mut SplitMix64) -> [usize; 3] {
    let n = lp.len();
    let s0 = rng.below(n);
    let at = |k: usize| lp[(s0 + k) % n];
    let side = |k: usize| (pos[at(k).idx()] - pos[at(k + 1).idx()]).length();
    // The lengths are summed again for each position rather than kept (no
    // array per loop: a triangle soup has a loop per triangle), in the
    // same order, so to the same values.
    let total = (0..n).fold(0.0, |acc, k| acc + side(k));
    // The first position whose length from the start reaches `x`.
    let index_at = |x: f64| {
        let mut acc = 0.0;
        for k in 0..n {
            if acc >= x {
                return k;
            }
            acc += side(k);
        }
        n - 1
    };
    let i1 = index_at(total / 3.0).clamp(1, n - 2);
    let i2 = index_at(2.0 * total / 3.0).clamp(i1 + 1, n - 1);
    [s0, (s0 + i1) % n, (s0 + i2) % n]
}

/// Why a seed is added after growth completed.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Repair {
    /// Condition (4).
    Cuts,
    /// The base mesh must be a simplicial surface.
    Simplicial,
}

/// Owned data behind a [`checks::BorderView`] (the self-check's reference).
#[cfg(test)]
struct View<S> {
    cuts: Vec<checks::CutView>,
    triples: Vec<checks::TriplePoint>,
    arcs: Vec<Vec<checks::ArcView<S>>>,
    boundary_length: Vec<f64>,
    tiles: usize,
}

#[cfg(test)]
impl<S> View<S> {
    fn as_view(&self) -> checks::BorderView<'_, S> {
        checks::BorderView {
            cuts: &self.cuts,
            triples: &self.triples,
            arcs: &self.arcs,
            boundary_length: &self.boundary_length,
            tiles: self.tiles,
        }
    }
}

/// The final borders as the tile statistics take them: every cut's tiles and
/// length in the listing's order, every tile's share of the boundary.
struct FinalBorders {
    cuts: Vec<([TileId; 2], f64)>,
    boundary_length: Vec<f64>,
}

/// A condition (5) repair on trial: what to go back to (the growth state
/// and the border face list keep logs of their changes since).
struct Trial {
    stats: RunStats,
    violations_before: usize,
    vertex: VertexId,
}

struct Tiler<'a> {
    conn: &'a Connectivity,
    pos: &'a [DVec3],
    growth: Growth<'a>,
    options: &'a Options,
    /// Faces with corners in more than one tile, in the order growth's
    /// batches make them ([`border_faces`]).
    border: Keeper<'a>,
    /// Scratch for borders from scratch (the self-check only).
    #[cfg(test)]
    visited: Vec<u8>,
    relabelled: Vec<VertexId>,
    /// Scratch: the faces that moved in the border face list since the
    /// last update of the cut cache.
    moved: Vec<FaceId>,
    cache: BorderCache,
    /// The checks' indexes, kept in step with `cache`.
    kept: KeptChecks,
    /// Vertices whose tile changed since the cut cache's last update.
    pending: Vec<VertexId>,
    /// Per vertex, its index in `pending` (`NOT_CHANGED` if not there).
    pending_at: Vec<u32>,
    /// Condition (5): the repair on trial, the repairs left, and the vertices
    /// whose repair did not help.
    trial: Option<Trial>,
    budget_5: Option<usize>,
    hopeless: std::collections::HashSet<VertexId>,
    last_report: Instant,
    final_borders: Option<FinalBorders>,
    /// When the tiler started, the seeds added since, and when (and after
    /// how many) growth was first complete and checked.
    started: Instant,
    seeds_added: u32,
    first_check: Option<(f64, u32)>,
}

impl<'a> Tiler<'a> {
    fn new(
        conn: &'a Connectivity,
        pos: &'a [DVec3],
        weights: &'a [f64],
        options: &'a Options,
        border: Keeper<'a>,
    ) -> Self {
        Tiler {
            conn,
            pos,
            growth: Growth::new(conn, weights),
            options,
            border,
            #[cfg(test)]
            visited: Vec::new(),
            relabelled: Vec::new(),
            moved: Vec::new(),
            cache: BorderCache::new(conn),
            kept: KeptChecks::new(conn),
            pending: Vec::new(),
            pending_at: vec![NOT_CHANGED; conn.vertex_count()],
            trial: None,
            budget_5: None,
            hopeless: Default::default(),
            last_report: Instant::now(),
            final_borders: None,
            started: Instant::now(),
            seeds_added: 0,
            first_check: None,
        }
    }

    fn add_seeds(&mut self, seeds: &[VertexId]) {
        self.growth.add_seeds(seeds);
        self.update_border_faces();
    }

    /// The first violation of (1) or (2), settling vertices as needed.
    fn first_violation(&mut self) -> Option<(VertexId, Violation)> {
        let v = self.growth.first_violation();
        if v.is_none() {
            // Growth is complete and the borders are needed next: the last
            // batch is kept here, in parts on threads (its thread would
            // keep it alone while this one waits).
            self.border.get();
        }
        self.update_border_faces();
        v
    }

    /// Keeps the border face list in step with the vertices whose tile
    /// changed, and notes them for the cut cache.
    fn update_border_faces(&mut self) {
        let mut relabelled = std::mem::take(&mut self.relabelled);
        self.growth.take_relabelled(&mut relabelled);
        // The border face list stays as it always was (its order decides
        // where closed cuts start); the cuts also hear of early labels.
        let n = relabelled.len();
        self.growth.take_labelled_early(&mut relabelled);
        let (moved, early) = relabelled.split_at(n);
        self.border
            .batch(self.conn, self.growth.labels(), moved, early);
        self.mark_pending(&relabelled);
        relabelled.truncate(n);
        self.relabelled = relabelled;
    }

    /// Notes vertices whose tile changed, for the cut cache's next update
    /// (done when the borders are needed: growth complete, every label set).
    fn mark_pending(&mut self, vs: &[VertexId]) {
        for &v in vs {
            if self.pending_at[v.idx()] == NOT_CHANGED {
                self.pending_at[v.idx()] = self.pending.len() as u32;
                self.pending.push(v);
            }
        }
    }

    /// Opens a trial (see [`Growth::checkpoint`]).
    fn checkpoint(&mut self) {
        self.growth.checkpoint();
        self.border.get().checkpoint();
    }

    /// Keeps the open trial's changes.
    fn commit(&mut self) {
        self.growth.commit();
        self.border.get().commit();
    }

    /// Goes back to the open trial's start: the growth state from its log,
    /// the border face list (in the same order) from its own, the cuts
    /// through the faces whose tiles changed back walked again.
    fn undo(&mut self) {
        let mut relabelled = std::mem::take(&mut self.relabelled);
        self.growth.undo(&mut relabelled);
        self.border.get().undo();
        self.mark_pending(&relabelled);
        self.relabelled = relabelled;
    }

    fn initial_seeds(&self) -> Vec<VertexId> {
        let conn = self.conn;
        let mut rng = SplitMix64(self.options.seed);
        let nc = conn.component_count();
        let mut has_boundary = vec![false; nc];
        let mut seeds = Vec::new();
        for lp in conn.boundary_loops().iter() {
            has_boundary[conn.vertex_component(lp[0]).idx()] = true;
            seeds.extend(loop_thirds(lp, self.pos, &mut rng).map(|k| lp[k]));
        }
        let mut comp_size = vec![0usize; nc];
        for v in 0..conn.vertex_count() {
            let c = conn.vertex_component(VertexId::from(v));
            if c.is_valid() {
                comp_size[c.idx()] += 1;
            }
        }
        let mut pick: Vec<usize> = (0..nc)
            .map(|c| {
                if has_boundary[c] {
                    usize::MAX
                } else {
                    rng.below(comp_size[c])
                }
            })
            .collect();
        for v in 0..conn.vertex_count() {
            let c = conn.vertex_component(VertexId::from(v));
            if !c.is_valid() || pick[c.idx()] == usize::MAX {
                continue;
            }
            if pick[c.idx()] == 0 {
                seeds.push(VertexId::from(v));
                pick[c.idx()] = usize::MAX;
            } else {
                pick[c.idx()] -= 1;
            }
        }
        seeds
    }

    /// The initial seeds and the farthest-point seeds for `target_tiles`.
    fn seed_initially(&mut self, stats: &mut RunStats) {
        let mut initial = self.initial_seeds();
        stats.seeds_initial = initial.len() as u32;
        let target = self.options.target_tiles as usize;
        if target > initial.len() {
            let extra = growth::farthest_points(self.conn, self.growth.weights(), &initial, target);
            stats.seeds_target = extra.len() as u32;
            initial.extend(extra);
        }
        self.add_seeds(&initial);
    }

    /// Brings the kept borders and the checks' indexes up to date with the
    /// vertices whose tile changed (growth complete).
    fn refresh(&mut self) {
        let labels = self.growth.labels();
        let changed = Changed {
            list: &self.pending,
            position: &self.pending_at,
        };
        let border = self.border.get();
        self.cache
            .update(self.conn, self.pos, labels, &changed, &border.is_border);
        border.take_moved(&mut self.moved);
        self.cache.faces_moved(&self.moved, &border.slot);
        self.kept.update(
            self.conn,
            &mut self.cache,
            labels,
            &self.pending,
            self.growth.seeds(),
        );
        for v in self.pending.drain(..) {
            self.pending_at[v.idx()] = NOT_CHANGED;
        }
        if border_self_check() {
            self.cache.debug_check(self.conn, labels, "update");
            #[cfg(test)]
            self.cache
                .check_closed_index(self.conn, self.pos, labels, &self.border.get().slot);
        }
    }

    /// What the tile statistics need of the final borders, from the kept
    /// ones: no listing of every cut and arc, which costs a list per tile.
    fn final_borders(&mut self) -> FinalBorders {
        self.refresh();
        let tiles = self.growth.seeds().len();
        let f = FinalBorders {
            cuts: self
                .cache
                .cuts_in_order()
                .map(|c| (c.tiles, c.length))
                .collect(),
            boundary_length: self.kept.boundary_lengths(self.pos, tiles),
        };
        #[cfg(test)]
        if border_self_check() {
            let b = self.borders();
            let listed: Vec<_> = b
                .cuts
                .iter()
                .map(|c| (c.tiles, c.length.to_bits()))
                .collect();
            let kept: Vec<_> = f.cuts.iter().map(|&(t, l)| (t, l.to_bits())).collect();
            assert_eq!(kept, listed, "final cuts differ from the listed ones");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&f.boundary_length),
                bits(&b.boundary_length),
                "final boundary lengths differ from the listed ones"
            );
        }
        f
    }

    /// The borders listed as `Borders::compute` lists them (at every
    /// check in the self-check).
    #[cfg(test)]
    fn borders(&mut self) -> Borders {
        self.refresh();
        let b = self.cache.borders(
            self.conn,
            self.pos,
            self.growth.labels(),
            self.growth.seeds().len(),
            &self.border.get().slot,
        );
        if border_self_check() {
            self.check_borders(&b);
        }
        b
    }

    /// Compares the kept borders with borders computed from scratch.
    #[cfg(test)]
    fn check_borders(&mut self, b: &Borders) {
        if self.visited.is_empty() {
            self.visited = vec![0; self.conn.face_count()];
        }
        let full = Borders::compute(
            self.conn,
            self.pos,
            self.growth.labels(),
            self.growth.seeds().len(),
            &self.border.get().faces,
            &mut self.visited,
        );
        let same_cuts = b.cuts.len() == full.cuts.len()
            && b.cuts
                .iter()
                .zip(&full.cuts)
                .enumerate()
                .all(|(i, (x, y))| {
                    x.tiles == y.tiles
                        && x.ends == y.ends
                        && x.length.to_bits() == y.length.to_bits()
                        && self.cache.segments(b.ids[i]) == &full.segments[y.segments.clone()]
                });
        let same_rest = b.triples == full.triples
            && b.boundary_arcs == full.boundary_arcs
            && b.boundary_length
                .iter()
                .map(|x| x.to_bits())
                .eq(full.boundary_length.iter().map(|x| x.to_bits()));
        if !(same_cuts && same_rest) {
            let first = (0..b.cuts.len().min(full.cuts.len())).find(|&i| {
                let (x, y) = (&b.cuts[i], &full.cuts[i]);
                !(x.tiles == y.tiles
                    && x.ends == y.ends
                    && x.length.to_bits() == y.length.to_bits()
                    && self.cache.segments(b.ids[i]) == &full.segments[y.segments.clone()])
            });
            panic!(
                "kept borders differ from borders computed from scratch: {} and {} cuts, first differing {:?}: {:?} {:?} / {:?} {:?}; triples equal {}, arcs equal {}",
                b.cuts.len(),
                full.cuts.len(),
                first,
                first.map(|i| &b.cuts[i]),
                first.map(|i| self.cache.segments(b.ids[i])),
                first.map(|i| &full.cuts[i]),
                first.map(|i| &full.segments[full.cuts[i].segments.clone()]),
                b.triples == full.triples,
                b.boundary_arcs == full.boundary_arcs,
            );
        }
    }

    /// The self-check: the kept checks' verdict is the one [`checks`] gives
    /// on the borders listed from scratch.
    #[cfg(test)]
    fn check_verdict(&mut self, found: Option<(VertexId, Repair)>) {
        let b = self.borders();
        let view = self.view(&b);
        let listed = ListedSeeder {
            tiler: self,
            ids: &b.ids,
        };
        let reference = checks::worst_violation(&view.as_view(), &listed)
            .unwrap_or_else(|e| panic!("the listed checks failed: {e}"));
        assert_eq!(
            found,
            reference,
            "kept checks and listed checks disagree ({} tiles)",
            b.boundary_length.len()
        );
    }

    /// The self-check of condition (5): the kept failures are the listed ones.
    #[cfg(test)]
    fn check_cut_ratio(&mut self, failures: &[(FaceId, usize)], ratio: f64) {
        let b = self.borders();
        let view = self.view(&b);
        let reference: Vec<(FaceId, usize)> =
            checks::cut_ratio_failures::<VertexId>(&view.as_view(), ratio)
                .into_iter()
                .map(|(_, i, k)| (b.triples[i].face, k))
                .collect();
        assert_eq!(
            failures,
            &reference[..],
            "kept and listed (5) failures disagree"
        );
    }

    /// The method-neutral view of `b` for [`checks`].
    #[cfg(test)]
    fn view(&self, b: &Borders) -> View<VertexId> {
        let labels = self.growth.labels();
        let cuts = b
            .cuts
            .iter()
            .map(|c| checks::CutView {
                tiles: c.tiles,
                ends_on_boundary: c
                    .ends
                    .map(|e| e.map(|x| matches!(x, borders::CutEnd::Boundary(_)))),
                length: c.length,
            })
            .collect();
        let triples = b
            .triples
            .iter()
            .map(|t| checks::TriplePoint {
                tiles: self.conn.face(t.face).map(|v| labels[v.idx()]),
                cuts: t.cuts,
            })
            .collect();
        let arcs = b
            .boundary_arcs
            .iter()
            .enumerate()
            .map(|(t, arcs)| self.arc_views(self.growth.seeds()[t], arcs))
            .collect();
        View {
            cuts,
            triples,
            arcs,
            boundary_length: b.boundary_length.clone(),
            tiles: self.growth.seeds().len(),
        }
    }

    /// The checks' view of the boundary arcs of the tile seeded at `seed`.
    #[cfg(test)]
    fn arc_views(
        &self,
        seed: VertexId,
        arcs: &[borders::BoundaryArc],
    ) -> Vec<checks::ArcView<VertexId>> {
        let loops = self.conn.boundary_loops();
        // The checks look at a tile's arcs only when it has several or a
        // whole loop: a single arc needs no seed candidate.
        let single = arcs.len() == 1 && arcs[0].len < loops[arcs[0].boundary_loop.idx()].len();
        arcs.iter()
            .map(|arc| {
                let lp = &loops[arc.boundary_loop.idx()];
                let len = arc.len;
                let at = |k: usize| lp[(arc.start + k) % lp.len()];
                let whole = len == lp.len();
                let candidate = if single || ((0..len).any(|k| at(k) == seed) && !whole) {
                    None
                } else {
                    (0..len)
                        .map(|k| at((len / 2 + k) % len))
                        .find(|&v| !self.growth.is_seed(v))
                };
                checks::ArcView {
                    len,
                    whole,
                    candidate,
                }
            })
            .collect()
    }

    /// Condition (5) failures, worst first, each as the vertex to seed for
    /// it (`INVALID` where no new seed can help).
    fn cut_ratio_violations(&mut self) -> Vec<VertexId> {
        let ratio = self.options.cut_ratio;
        if ratio <= 0.0 {
            return Vec::new();
        }
        let failures = self.kept.cut_ratio_failures(self.pos, &self.cache, ratio);
        #[cfg(test)]
        if border_self_check() {
            self.check_cut_ratio(&failures, ratio);
        }
        failures
            .into_iter()
            .map(|(f, k)| {
                let v = self.conn.face(f)[k];
                if self.growth.is_seed(v) {
                    VertexId::INVALID
                } else {
                    v
                }
            })
            .collect()
    }

    /// A non-seed vertex near the middle of the kept cut `id`.
    fn seed_on_cut(&self, id: u32) -> Result<VertexId, Error> {
        let cut = self.cache.cut(id);
        let segs = self.cache.segments(id);
        let n = segs.len();
        // The segment where half the length is reached.
        let mut acc = 0.0;
        let mut mid = 0;
        for (i, &(f, e)) in segs.iter().enumerate() {
            acc += borders::segment_length(self.conn, self.pos, f, e);
            if acc >= 0.5 * cut.length {
                mid = i;
                break;
            }
        }
        for d in 0..n {
            for i in [mid + d, mid + n - d] {
                let (_, e) = segs[i % n];
                let [x, y] = self.conn.edge(e);
                let cands = if self.growth.dist(x) >= self.growth.dist(y) {
                    [x, y]
                } else {
                    [y, x]
                };
                if let Some(&v) = cands.iter().find(|&&v| !self.growth.is_seed(v)) {
                    return Ok(v);
                }
            }
        }
        Seeder::seed_in_tiles(self, &cut.tiles)
    }
}

/// The vertex-based method in the restart loop. Condition (5): the worst
/// failure a new seed might help is tried; the try is kept only if, once the
/// tiling is valid again, fewer failures are left; otherwise it is undone and
/// that vertex never tried again. So (5) never costs tiles for nothing.
impl Restarts for Tiler<'_> {
    type Seed = VertexId;
    const STAGE: &'static str = "growing tiles";

    fn progress_due(&mut self) -> bool {
        let due = self.last_report.elapsed().as_millis() > 100;
        if due {
            self.last_report = Instant::now();
        }
        due
    }

    fn violation(&mut self) -> Result<Option<(VertexId, Reason)>, Error> {
        if let Some((v, why)) = self.first_violation() {
            return Ok(Some((v, why.into())));
        }
        self.refresh();
        // (At one check in eight: each looks at every vertex.)
        #[cfg(test)]
        if border_self_check() && self.seeds_added % 8 == 0 {
            self.check_searches();
        }
        let labels = self.growth.labels();
        let closed =
            self.cache
                .longest_closed_cut(self.conn, self.pos, labels, &self.border.get().slot);
        // Out of `self` while it answers where to seed.
        let mut kept = std::mem::take(&mut self.kept);
        let found = kept.worst_violation(
            &self.cache,
            closed,
            self.growth.seeds(),
            |v| self.growth.is_seed(v),
            &*self,
        );
        self.kept = kept;
        let found = found?;
        if self.first_check.is_none() {
            self.first_check = Some((ms(self.started), self.seeds_added));
        }
        #[cfg(test)]
        if border_self_check() {
            self.check_verdict(found);
        }
        Ok(found.map(|(v, why)| (v, why.into())))
    }

    fn cut_ratio_repair(&mut self, stats: &mut RunStats) -> CutRatioStep<VertexId> {
        let mut violations = self.cut_ratio_violations();
        if let Some(t) = self.trial.take() {
            if violations.len() >= t.violations_before {
                self.undo();
                *stats = t.stats;
                self.hopeless.insert(t.vertex);
                self.refresh();
                violations = self.cut_ratio_violations();
            } else {
                self.commit();
            }
        }
        let seeds = self.growth.seeds().len();
        let budget = self.budget_5.get_or_insert(seeds + 4);
        let next = violations
            .iter()
            .copied()
            .find(|v| v.is_valid() && !self.hopeless.contains(v));
        if let (Some(v), true) = (next, *budget > 0) {
            *budget -= 1;
            self.checkpoint();
            self.trial = Some(Trial {
                stats: stats.clone(),
                violations_before: violations.len(),
                vertex: v,
            });
            return CutRatioStep::Repair(v);
        }
        self.final_borders = Some(self.final_borders());
        CutRatioStep::Done {
            failures: violations.len(),
        }
    }

    fn add_seed(&mut self, v: VertexId) {
        self.seeds_added += 1;
        self.add_seeds(&[v]);
    }
}

/// Seeds for the vertex-based method's checks: vertices.
impl Seeder for Tiler<'_> {
    type Seed = VertexId;
    /// `c` is a kept cut's id ([`BorderCache::cut`]).
    fn seed_on_cut(&self, c: CutId) -> Result<VertexId, Error> {
        self.seed_on_cut(c.0)
    }
    fn seed_in_tiles(&self, tiles: &[TileId]) -> Result<VertexId, Error> {
        restart::seed_in_tiles(self, tiles)
            .map(VertexId::from)
            .ok_or_else(|| {
                Error::Internal(format!(
                    "a check failed at tiles {tiles:?} although every vertex of their component is a seed"
                ))
            })
    }
}

/// The self-check's seeder for the listed checks: cuts by listing index.
#[cfg(test)]
struct ListedSeeder<'t, 'a> {
    tiler: &'t Tiler<'a>,
    ids: &'t [u32],
}

#[cfg(test)]
impl Seeder for ListedSeeder<'_, '_> {
    type Seed = VertexId;
    fn seed_on_cut(&self, c: CutId) -> Result<VertexId, Error> {
        self.tiler.seed_on_cut(self.ids[c.idx()])
    }
    fn seed_in_tiles(&self, tiles: &[TileId]) -> Result<VertexId, Error> {
        Seeder::seed_in_tiles(self.tiler, tiles)
    }
}

/// The vertex-based method seeds vertices.
impl restart::Elements for Tiler<'_> {
    fn count(&self) -> usize {
        self.conn.vertex_count()
    }
    fn is_seed(&self, v: usize) -> bool {
        self.growth.is_seed(VertexId::from(v))
    }
    fn dist(&self, v: usize) -> f64 {
        self.growth.dist(VertexId::from(v))
    }
    fn tile(&self, v: usize) -> TileId {
        self.growth.labels()[v]
    }
    fn component(&self, v: usize) -> ComponentId {
        self.conn.vertex_component(VertexId::from(v))
    }
    fn seed_component(&self, t: TileId) -> ComponentId {
        self.conn.vertex_component(self.growth.seeds()[t.idx()])
    }
    /// A search from the tiles' seeds over ring neighbours in them: growth
    /// is complete when a check seeds, and every vertex then has its
    /// parent's tile, a ring neighbour's, so each tile's vertices hang from
    /// its seed. Costs the tiles, not the mesh.
    fn of_tiles(&self, tiles: &[TileId]) -> Vec<usize> {
        let labels = self.growth.labels();
        let starts = tiles.iter().map(|t| self.growth.seeds()[t.idx()]);
        self.search_from(starts, |x| tiles.contains(&labels[x.idx()]))
    }
    /// A search from the seeds over each component (connected through its
    /// rings): costs the components, not the mesh.
    fn of_seed_components(&self, tiles: &[TileId]) -> Vec<usize> {
        let starts = tiles.iter().map(|t| self.growth.seeds()[t.idx()]);
        self.search_from(starts, |_| true)
    }
}

impl Tiler<'_> {
    /// The self-check of the searches `seed_in_tiles` makes (growth
    /// complete): they find what looking at every vertex finds, for the
    /// first, a middle and the last tile.
    #[cfg(test)]
    fn check_searches(&self) {
        use restart::Elements;
        let n = self.growth.seeds().len();
        for tiles in [
            vec![TileId(0)],
            vec![TileId::from(n / 2), TileId::from(n - 1)],
        ] {
            let mut found = self.of_tiles(&tiles);
            found.sort_unstable();
            let every = restart::every_of_tiles(self, &tiles);
            assert_eq!(found, every, "the vertices of tiles {tiles:?}");
            let mut found = self.of_seed_components(&tiles);
            found.sort_unstable();
            let every = restart::every_of_seed_components(self, &tiles);
            assert_eq!(found, every, "the vertices of tiles {tiles:?}' components");
        }
    }

    /// The vertices reached from `starts` through ring neighbours for which
    /// `within` holds (the starts always), each once, in no set order.
    fn search_from(
        &self,
        starts: impl Iterator<Item = VertexId>,
        within: impl Fn(VertexId) -> bool,
    ) -> Vec<usize> {
        let mut seen: std::collections::HashSet<u32> = std::collections::HashSet::new();
        let mut stack: Vec<VertexId> = starts.filter(|s| seen.insert(s.0)).collect();
        let mut found: Vec<usize> = stack.iter().map(|s| s.idx()).collect();
        while let Some(v) = stack.pop() {
            for &x in self.conn.ring(v) {
                if within(x) && seen.insert(x.0) {
                    stack.push(x);
                    found.push(x.idx());
                }
            }
        }
        found
    }
}

#[cfg(test)]
#[path = "border_tests.rs"]
mod border_tests;

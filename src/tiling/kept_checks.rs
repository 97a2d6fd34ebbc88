//! The vertex-based method's post-growth checks, kept up to date across
//! restarts: what [`super::checks`] decides from a listing of every cut,
//! triple point and boundary arc, decided here from indexes that the kept
//! borders' changes ([`CacheEvent`]) and the changed vertices update. A
//! check then costs what the restart changed, not the number of tiles.
//!
//! The decisions are exactly those of [`super::checks`] on the listed
//! borders, ties included (the tiler's self-check compares both at every
//! check, `border_tests.rs`): "the longest cut, ties to the first listed" is
//! the longest, ties to the smallest [`CutStart`], because the cache lists
//! cuts by start; closed cuts, listed last, are only ever compared among
//! themselves (a closed cut is the first check). Condition (5)'s perimeters
//! and boundary lengths are summed per tile in the listing's order, so they
//! are the same to the bit.

use super::borders::{longer_first, BorderCache, CacheEvent, CutEnd, CutStart, CutSummary};
use super::checks::Seeder;
use super::marks::Bits;
use super::tile_lists::TileLists;
use super::{Error, Repair};
use crate::connectivity::Connectivity;
use crate::ids::{CutId, FaceId, TileId, VertexId};
use glam::DVec3;
use std::collections::{BTreeSet, HashMap};

const NONE: u32 = u32::MAX;

/// A triangle of the base mesh at a tile: the other two tiles, and the
/// triple point face it stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct LinkEdge {
    a: TileId,
    b: TileId,
    face: u32,
}

/// The checks' indexes, see the module documentation.
#[derive(Default)]
pub struct KeptChecks {
    /// The tile pairs with several cuts.
    shared: BTreeSet<[TileId; 2]>,
    /// The longest cut of each pair in `shared`, in the order the check
    /// picks them (longest, then by start), each pair's once; the pairs
    /// whose cuts changed since, to look at again before it picks.
    shared_best: Best<[TileId; 2]>,
    /// Per tile, its cuts, each with the tile on its other side (events are
    /// taken in order while the cache is already past them: what is filed
    /// here must not need the cache).
    tile_cuts: TileLists<(u32, TileId)>,
    /// Cuts from boundary to boundary, longest first, ties by start.
    between_boundaries: BTreeSet<(u64, CutStart, u32)>,
    /// Per triple point (by its cache entry), its face and its corners'
    /// tiles in corner order (`INVALID` tiles: a free entry).
    triple_tiles: Vec<(u32, [TileId; 3])>,
    /// The sorted tile triples with several triple points.
    doubled: BTreeSet<[TileId; 3]>,
    /// The longest cut at the triple points of each triple in `doubled`, as
    /// `shared_best`; `doubled_faces`: triple point faces whose cuts changed
    /// (their triples are looked at again).
    doubled_best: Best<[TileId; 3]>,
    doubled_faces: Vec<u32>,
    /// Per tile, its base triangles; the tiles with none.
    links: TileLists<LinkEdge>,
    /// Tiles the per-tile state has room for (new ones start in `unused`).
    tiles: usize,
    unused: BTreeSet<TileId>,
    /// The base edges (tile pairs) in more than two base triangles.
    crowded: BTreeSet<[TileId; 2]>,
    /// Tiles whose link changed since their bow-tie verdict; the bow ties.
    link_dirty: Vec<TileId>,
    link_dirty_mark: Vec<bool>,
    bow_ties: BTreeSet<TileId>,
    boundary: KeptBoundary,
    ratio: KeptCutRatio,
    events: Vec<CacheEvent>,
    removed: Vec<(u32, CutSummary)>,
}

impl KeptChecks {
    /// Indexes for a mesh without borders yet (every label unset).
    pub fn new(conn: &Connectivity) -> Self {
        KeptChecks {
            boundary: KeptBoundary::new(conn),
            ..Default::default()
        }
    }

    /// Brings the indexes up to date: the cache's changes since the last
    /// call, and the vertices whose tile changed (`changed`, the same the
    /// cache was updated with) under labels `label`; `seeds`: every tile's.
    pub fn update(
        &mut self,
        conn: &Connectivity,
        cache: &mut BorderCache,
        label: &[TileId],
        changed: &[VertexId],
        seeds: &[VertexId],
    ) {
        self.grow_tiles(seeds.len());
        let mut events = std::mem::take(&mut self.events);
        let mut removed = std::mem::take(&mut self.removed);
        cache.take_events(&mut events, &mut removed);
        for &ev in &events {
            match ev {
                CacheEvent::CutAdded(id) => self.add_cut(id, cache.cut(id)),
                CacheEvent::CutRemoved(i) => {
                    let (id, s) = removed[i as usize];
                    self.remove_cut(id, s);
                }
                CacheEvent::TripleAdded(f, e) => {
                    let tiles = conn.face(f).map(|v| label[v.idx()]);
                    self.add_triple(f.0, e, tiles);
                }
                CacheEvent::TripleRemoved(f, e) => self.remove_triple(f.0, e),
            }
        }
        self.events = events;
        self.removed = removed;
        let ratio = &mut self.ratio;
        self.boundary
            .update(label, changed, seeds, |t| ratio.tile_changed(t));
    }

    fn grow_tiles(&mut self, tiles: usize) {
        for t in self.tiles..tiles {
            self.unused.insert(TileId::from(t));
        }
        let n = tiles.max(self.tiles);
        self.tiles = n;
        self.links.grow(n);
        self.tile_cuts.grow(n);
        self.link_dirty_mark.resize(n, false);
        self.boundary.grow_tiles(n);
        self.ratio.grow_tiles(n);
    }

    /// The cuts between the tiles of `pair`.
    fn cuts_between(&self, [a, b]: [TileId; 2]) -> impl Iterator<Item = u32> + '_ {
        self.tile_cuts
            .iter(a.idx())
            .filter(move |&(_, o)| o == b)
            .map(|(c, _)| c)
    }

    /// The cuts of tile `t`.
    fn cuts_of(&self, t: TileId) -> impl Iterator<Item = u32> + '_ {
        self.tile_cuts.iter(t.idx()).map(|(c, _)| c)
    }

    fn add_cut(&mut self, id: u32, s: CutSummary) {
        self.cut_changed(&s);
        let [a, b] = s.tiles;
        self.tile_cuts.push(a.idx(), (id, b));
        self.tile_cuts.push(b.idx(), (id, a));
        if self.cuts_between(s.tiles).count() == 2 {
            self.shared.insert(s.tiles);
        }
        if let (Some(start), Some([CutEnd::Boundary(_), CutEnd::Boundary(_)])) = (s.start, s.ends) {
            self.between_boundaries
                .insert((longer_first(s.length), start, id));
        }
        self.ratio.cut_changed(&s);
    }

    fn remove_cut(&mut self, id: u32, s: CutSummary) {
        self.cut_changed(&s);
        let [a, b] = s.tiles;
        self.tile_cuts.remove(a.idx(), &(id, b));
        self.tile_cuts.remove(b.idx(), &(id, a));
        if self.cuts_between(s.tiles).count() == 1 {
            self.shared.remove(&s.tiles);
        }
        if let Some(start) = s.start {
            self.between_boundaries
                .remove(&(longer_first(s.length), start, id));
        }
        self.ratio.cut_changed(&s);
    }

    /// Notes a cut added or removed for the longest cuts of its pair and of
    /// the triples at its ends.
    fn cut_changed(&mut self, s: &CutSummary) {
        self.shared_best.dirty.push(s.tiles);
        for end in s.ends.iter().flatten() {
            if let CutEnd::Triple(f) = *end {
                self.doubled_faces.push(f.0);
            }
        }
    }

    /// The longest cut between a pair of tiles sharing several, ties by
    /// start: the first of [`longest_open`] over all their cuts.
    fn longest_shared(&mut self, cache: &BorderCache) -> Option<u32> {
        for pair in std::mem::take(&mut self.shared_best.dirty) {
            let best = if self.shared.contains(&pair) {
                longest_open_key(cache, self.cuts_between(pair))
            } else {
                None
            };
            self.shared_best.set(pair, best);
        }
        if super::border_self_check() {
            for &pair in &self.shared {
                let fresh = longest_open_key(cache, self.cuts_between(pair));
                assert_eq!(self.shared_best.of.get(&pair).copied(), fresh, "{pair:?}");
            }
            assert_eq!(self.shared_best.of.len(), self.shared.len());
        }
        self.shared_best.first()
    }

    /// The longest cut at the triple points of a tile triple with several,
    /// ties by start: the first of [`longest_open`] over all their cuts.
    fn longest_doubled(&mut self, cache: &BorderCache) -> Option<u32> {
        for f in std::mem::take(&mut self.doubled_faces) {
            if let Some(e) = cache.triple_entry(FaceId(f)) {
                let key = sorted(self.triple_tiles[e].1);
                self.doubled_best.dirty.push(key);
            }
        }
        for key in std::mem::take(&mut self.doubled_best.dirty) {
            let best = if self.doubled.contains(&key) {
                longest_open_key(cache, self.cuts_at_triples_on(cache, key))
            } else {
                None
            };
            self.doubled_best.set(key, best);
        }
        if super::border_self_check() {
            for &key in &self.doubled {
                let fresh = longest_open_key(cache, self.cuts_at_triples_on(cache, key));
                assert_eq!(self.doubled_best.of.get(&key).copied(), fresh, "{key:?}");
            }
            assert_eq!(self.doubled_best.of.len(), self.doubled.len());
        }
        self.doubled_best.first()
    }

    /// The cuts at the triple points on the (sorted) tiles `key`.
    fn cuts_at_triples_on<'s>(
        &'s self,
        cache: &'s BorderCache,
        key: [TileId; 3],
    ) -> impl Iterator<Item = u32> + 's {
        self.triples_on(key)
            .flat_map(|f| cache.triple_slots(FaceId(f)).expect("a kept triple point"))
            .filter(|&c| c != NONE)
    }

    /// The triple points on the (sorted) tiles `key`.
    fn triples_on(&self, [a, b, c]: [TileId; 3]) -> impl Iterator<Item = u32> + '_ {
        self.links
            .iter(a.idx())
            .filter(move |e| [e.a, e.b] == [b, c])
            .map(|e| e.face)
    }

    fn add_triple(&mut self, f: u32, entry: u32, tiles: [TileId; 3]) {
        let e = entry as usize;
        if e >= self.triple_tiles.len() {
            self.triple_tiles
                .resize(e + 1, (NONE, [TileId::INVALID; 3]));
        }
        self.triple_tiles[e] = (f, tiles);
        let key = sorted(tiles);
        let [a, b, c] = key;
        for (t, x, y) in [(a, b, c), (b, a, c), (c, a, b)] {
            if self.links.is_empty(t.idx()) {
                self.unused.remove(&t);
            }
            self.links.push(
                t.idx(),
                LinkEdge {
                    a: x,
                    b: y,
                    face: f,
                },
            );
            self.link_changed(t);
        }
        for pair in [[a, b], [a, c], [b, c]] {
            if self.triangles_on(pair) == 3 {
                self.crowded.insert(pair);
            }
        }
        if self.triples_on(key).count() == 2 {
            self.doubled.insert(key);
        }
        self.doubled_best.dirty.push(key);
        self.ratio.triple_changed(f);
    }

    fn remove_triple(&mut self, f: u32, entry: u32) {
        let (_, tiles) = std::mem::replace(
            &mut self.triple_tiles[entry as usize],
            (NONE, [TileId::INVALID; 3]),
        );
        let key = sorted(tiles);
        let [a, b, c] = key;
        for (t, x, y) in [(a, b, c), (b, a, c), (c, a, b)] {
            self.links.remove(
                t.idx(),
                &LinkEdge {
                    a: x,
                    b: y,
                    face: f,
                },
            );
            if self.links.is_empty(t.idx()) {
                self.unused.insert(t);
            }
            self.link_changed(t);
        }
        for pair in [[a, b], [a, c], [b, c]] {
            if self.triangles_on(pair) == 2 {
                self.crowded.remove(&pair);
            }
        }
        if self.triples_on(key).count() == 1 {
            self.doubled.remove(&key);
        }
        self.doubled_best.dirty.push(key);
        self.ratio.triple_changed(f);
    }

    /// The base triangles on base edge `pair` (from its first tile's link).
    fn triangles_on(&self, [a, b]: [TileId; 2]) -> usize {
        self.links
            .iter(a.idx())
            .filter(|e| e.a == b || e.b == b)
            .count()
    }

    fn link_changed(&mut self, t: TileId) {
        if !self.link_dirty_mark[t.idx()] {
            self.link_dirty_mark[t.idx()] = true;
            self.link_dirty.push(t);
        }
    }

    /// The worst violation of (4) or of the base mesh being a simplicial
    /// surface, as [`super::checks::worst_violation`] finds it on the listed
    /// borders. `longest_closed`: the closed cut the listed check would pick
    /// first ([`BorderCache::longest_closed_cut`]); `seeder` takes kept cuts'
    /// ids as [`CutId`]s.
    pub fn worst_violation<S: Seeder<Seed = VertexId>>(
        &mut self,
        cache: &BorderCache,
        longest_closed: Option<u32>,
        seeds: &[VertexId],
        is_seed: impl Fn(VertexId) -> bool,
        seeder: &S,
    ) -> Result<Option<(VertexId, Repair)>, Error> {
        let on_cut = |c: u32, why: Repair| seeder.seed_on_cut(CutId(c)).map(|s| Some((s, why)));
        if let Some(c) = longest_closed {
            return on_cut(c, Repair::Cuts);
        }
        if let Some(c) = self.longest_shared(cache) {
            return on_cut(c, Repair::Cuts);
        }
        if let Some(v) = self.boundary.arc_to_split_off(&is_seed) {
            return Ok(Some((v, Repair::Cuts)));
        }
        if let Some(&(_, _, c)) = self.between_boundaries.first() {
            return on_cut(c, Repair::Simplicial);
        }
        if let Some(c) = self.longest_doubled(cache) {
            return on_cut(c, Repair::Simplicial);
        }
        self.base_mesh_violation(cache, seeds.len(), seeder)
    }

    /// Every tile in a base triangle, and the base mesh manifold: no base
    /// edge in more than two triangles (the smallest such pair decides),
    /// else every link one path or cycle (the smallest tile decides), as
    /// [`Connectivity::build`] reports them.
    fn base_mesh_violation<S: Seeder<Seed = VertexId>>(
        &mut self,
        cache: &BorderCache,
        tiles: usize,
        seeder: &S,
    ) -> Result<Option<(VertexId, Repair)>, Error> {
        if let Some(&t) = self.unused.first().filter(|t| t.idx() < tiles) {
            return seeder
                .seed_in_tiles(&[t])
                .map(|s| Some((s, Repair::Simplicial)));
        }
        let bad: Vec<TileId> = if let Some(&[a, b]) = self.crowded.first() {
            vec![a, b]
        } else {
            for t in std::mem::take(&mut self.link_dirty) {
                self.link_dirty_mark[t.idx()] = false;
                if several_fans(&self.links, t) {
                    self.bow_ties.insert(t);
                } else {
                    self.bow_ties.remove(&t);
                }
            }
            match self.bow_ties.first() {
                Some(&t) => vec![t],
                None => return Ok(None),
            }
        };
        let of_bad = bad.iter().flat_map(|&t| self.cuts_of(t));
        match longest_open(cache, of_bad) {
            Some(c) => seeder
                .seed_on_cut(CutId(c))
                .map(|s| Some((s, Repair::Simplicial))),
            None => seeder
                .seed_in_tiles(&bad)
                .map(|s| Some((s, Repair::Simplicial))),
        }
    }

    /// Every tile's share of the boundary, summed as the listing sums it.
    pub fn boundary_lengths(&self, pos: &[DVec3], tiles: usize) -> Vec<f64> {
        let mut parts = Vec::new();
        (0..tiles)
            .map(|t| self.boundary.length(pos, TileId::from(t), &mut parts))
            .collect()
    }

    /// Condition (5) failures, worst first, as
    /// [`super::checks::cut_ratio_failures`] lists them: (triple point face,
    /// position of the tile in it). For a valid tiling (no closed cut).
    pub fn cut_ratio_failures(
        &mut self,
        pos: &[DVec3],
        cache: &BorderCache,
        ratio: f64,
    ) -> Vec<(FaceId, usize)> {
        self.ratio.refresh(
            pos,
            cache,
            ratio,
            &self.boundary,
            &self.tile_cuts,
            &self.links,
            &self.triple_tiles,
        );
        self.ratio
            .failures
            .iter()
            .map(|&(_, f, k)| (FaceId(f), k as usize))
            .collect()
    }
}

/// The longest of the open cuts `ids`; ties go to the smallest start.
fn longest_open(cache: &BorderCache, ids: impl Iterator<Item = u32>) -> Option<u32> {
    longest_open_key(cache, ids).map(|(_, _, c)| c)
}

/// [`longest_open`], with the order it decides by.
fn longest_open_key(
    cache: &BorderCache,
    ids: impl Iterator<Item = u32>,
) -> Option<(u64, CutStart, u32)> {
    ids.map(|c| {
        let s = cache.cut(c);
        (longer_first(s.length), s.start.expect("an open cut"), c)
    })
    .min()
}

/// One candidate per group (a tile pair, a tile triple): its longest open
/// cut, all groups' in [`longest_open`]'s order (a cut may be two groups'),
/// so the first of them is the first of all their cuts; and the groups
/// whose cuts changed since.
struct Best<K> {
    order: BTreeSet<((u64, CutStart, u32), K)>,
    of: std::collections::BTreeMap<K, (u64, CutStart, u32)>,
    dirty: Vec<K>,
}

impl<K> Default for Best<K> {
    fn default() -> Self {
        Best {
            order: BTreeSet::new(),
            of: std::collections::BTreeMap::new(),
            dirty: Vec::new(),
        }
    }
}

impl<K: Ord + Copy> Best<K> {
    /// Group `k`'s candidate is now `best` (`None`: not a group).
    fn set(&mut self, k: K, best: Option<(u64, CutStart, u32)>) {
        if let Some(old) = self.of.remove(&k) {
            self.order.remove(&(old, k));
        }
        if let Some(b) = best {
            self.order.insert((b, k));
            self.of.insert(k, b);
        }
    }

    fn first(&self) -> Option<u32> {
        self.order.first().map(|&((_, _, c), _)| c)
    }
}

fn sorted(mut t: [TileId; 3]) -> [TileId; 3] {
    t.sort_unstable();
    t
}

/// Whether the link of a tile (one edge per base triangle at it) is not
/// connected: several fans. (Only asked when no link vertex has more than
/// two edges.)
fn several_fans(links: &TileLists<LinkEdge>, t: TileId) -> bool {
    let link: Vec<LinkEdge> = links.iter(t.idx()).collect();
    if link.is_empty() {
        return false;
    }
    // Union-find over the link's vertices.
    let mut vs: Vec<TileId> = link.iter().flat_map(|e| [e.a, e.b]).collect();
    vs.sort_unstable();
    vs.dedup();
    let at = |t: TileId| vs.binary_search(&t).expect("a link vertex");
    let mut parent: Vec<usize> = (0..vs.len()).collect();
    fn root(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    let mut parts = vs.len();
    for e in &link {
        let (x, y) = (root(&mut parent, at(e.a)), root(&mut parent, at(e.b)));
        if x != y {
            parent[x] = y;
            parts -= 1;
        }
    }
    parts > 1
}

/// The boundary loops' runs of equal tiles, kept as the labels of boundary
/// vertices change: where runs start, per tile its runs, the tiles with
/// several runs or a whole loop (what condition (4) asks about).
#[derive(Default)]
struct KeptBoundary {
    /// Per vertex, its position in the loops laid end to end (`NONE`: inside).
    slot: Vec<u32>,
    /// Per position, the vertex; per loop, its first position (and the end).
    vertex: Vec<VertexId>,
    loop_start: Vec<u32>,
    loop_of: Vec<u32>,
    /// The labels as last seen, per position.
    label: Vec<TileId>,
    /// Positions whose label differs from the one before in their loop (a
    /// bit each: the next one is found a word at a time).
    changes: Bits,
    changes_per_loop: Vec<u32>,
    /// Run starts per tile, as positions, unordered; a whole loop's run
    /// starts at its first position.
    runs: TileLists<u32>,
    /// Per tile: its runs, and of them whole loops.
    run_count: Vec<u32>,
    whole_count: Vec<u32>,
    /// Tiles with several runs or a whole loop.
    bad: BTreeSet<TileId>,
    /// The arcs (4) would split off, longest first, then by tile and
    /// position: every run of a bad tile but the one holding its seed (unless
    /// that is a whole loop); per tile, its entries there.
    to_split: BTreeSet<(u64, TileId, u32)>,
    to_split_of: TileLists<(u64, u32)>,
    /// Tiles whose runs changed since `to_split` was brought up to date.
    dirty: Vec<TileId>,
    dirty_mark: Vec<bool>,
}

impl KeptBoundary {
    fn new(conn: &Connectivity) -> Self {
        let mut b = KeptBoundary {
            slot: vec![NONE; conn.vertex_count()],
            ..Default::default()
        };
        for (l, lp) in conn.boundary_loops().iter().enumerate() {
            b.loop_start.push(b.vertex.len() as u32);
            for &v in lp {
                b.slot[v.idx()] = b.vertex.len() as u32;
                b.vertex.push(v);
                b.loop_of.push(l as u32);
            }
        }
        b.loop_start.push(b.vertex.len() as u32);
        b.label = vec![TileId::INVALID; b.vertex.len()];
        b.changes_per_loop = vec![0; conn.boundary_loops().len()];
        b.changes = Bits::new(b.vertex.len());
        b
    }

    /// The first change point in positions `from..to`.
    fn next_change(&self, from: u32, to: u32) -> Option<u32> {
        self.changes
            .next(from as usize, to as usize)
            .map(|q| q as u32)
    }

    fn grow_tiles(&mut self, n: usize) {
        self.run_count.resize(n, 0);
        self.whole_count.resize(n, 0);
        self.to_split_of.grow(n);
        self.runs.grow(n);
        self.dirty_mark.resize(n, false);
    }

    fn touch(&mut self, t: TileId) {
        if t.is_valid() && !self.dirty_mark[t.idx()] {
            self.dirty_mark[t.idx()] = true;
            self.dirty.push(t);
        }
    }

    /// The loop of position `p`: its first position and its size.
    fn loop_span(&self, p: u32) -> (u32, u32) {
        let l = self.loop_of[p as usize] as usize;
        let s = self.loop_start[l];
        (s, self.loop_start[l + 1] - s)
    }

    /// The position before / after `p` in its loop.
    fn step(&self, p: u32, forward: bool) -> u32 {
        let (s, n) = self.loop_span(p);
        let k = p - s;
        s + if forward {
            (k + 1) % n
        } else {
            (k + n - 1) % n
        }
    }

    fn is_change(&self, p: u32) -> bool {
        self.label[p as usize] != self.label[self.step(p, false) as usize]
    }

    /// Files (`on`) or unfiles what position `p` contributes: a change point
    /// and a run start there.
    fn file_position(&mut self, p: u32, on: bool) {
        if !self.is_change(p) {
            return;
        }
        let l = self.loop_of[p as usize] as usize;
        self.changes.set(p as usize, on);
        if on {
            self.changes_per_loop[l] += 1;
        } else {
            self.changes_per_loop[l] -= 1;
        }
        self.file_run(self.label[p as usize], p, on, false);
    }

    /// Files or unfiles the whole-loop run of `p`'s loop, if it has no change.
    fn file_whole(&mut self, p: u32, on: bool) {
        let l = self.loop_of[p as usize] as usize;
        if self.changes_per_loop[l] == 0 {
            let s = self.loop_start[l];
            self.file_run(self.label[s as usize], s, on, true);
        }
    }

    fn file_run(&mut self, t: TileId, p: u32, on: bool, whole: bool) {
        if !t.is_valid() {
            return;
        }
        let i = t.idx();
        if on {
            self.runs.push(i, p);
            self.run_count[i] += 1;
            self.whole_count[i] += whole as u32;
        } else {
            self.runs.remove(i, &p);
            self.run_count[i] -= 1;
            self.whole_count[i] -= whole as u32;
        }
        if self.run_count[i] >= 2 || self.whole_count[i] > 0 {
            self.bad.insert(t);
        } else {
            self.bad.remove(&t);
        }
        self.touch(t);
    }

    /// Files again the arcs of the tiles whose runs changed (`seeds`: the
    /// seed of every tile).
    fn rank_arcs(&mut self, seeds: &[VertexId]) {
        for t in std::mem::take(&mut self.dirty) {
            self.dirty_mark[t.idx()] = false;
            for (len, p) in self.to_split_of.iter(t.idx()) {
                self.to_split.remove(&(len, t, p));
            }
            self.to_split_of.clear(t.idx());
            if !self.bad.contains(&t) || t.idx() >= seeds.len() {
                continue;
            }
            let seed_slot = self.slot[seeds[t.idx()].idx()];
            for p in self.runs.iter(t.idx()).collect::<Vec<_>>() {
                let (len, whole) = self.run_len(p);
                let (_, n) = self.loop_span(p);
                let holds_seed = seed_slot != NONE
                    && self.loop_of[seed_slot as usize] == self.loop_of[p as usize]
                    && (seed_slot + n - p) % n < len;
                // Two seeds are never in one tile: any other arc has a
                // vertex that is no seed.
                if !holds_seed || whole {
                    let len = u64::from(!len);
                    self.to_split.insert((len, t, p));
                    self.to_split_of.push(t.idx(), (len, p));
                }
            }
        }
    }

    /// Takes in the new labels of `changed` vertices; `touched` hears of
    /// every tile whose share of the boundary may have changed.
    fn update(
        &mut self,
        label: &[TileId],
        changed: &[VertexId],
        seeds: &[VertexId],
        mut touched: impl FnMut(TileId),
    ) {
        for &v in changed {
            let p = self.slot[v.idx()];
            if p == NONE || self.label[p as usize] == label[v.idx()] {
                continue;
            }
            let (before, after) = (self.step(p, false), self.step(p, true));
            for q in [before, p, after] {
                let t = self.label[q as usize];
                touched(t);
                // The run through `before` may end elsewhere now.
                self.touch(t);
            }
            self.file_whole(p, false);
            self.file_position(p, false);
            if after != p {
                self.file_position(after, false);
            }
            self.label[p as usize] = label[v.idx()];
            self.file_position(p, true);
            if after != p {
                self.file_position(after, true);
            }
            self.file_whole(p, true);
            touched(self.label[p as usize]);
        }
        self.rank_arcs(seeds);
    }

    /// The run starting at position `p`: its size, and whether it is a
    /// whole loop.
    fn run_len(&self, p: u32) -> (u32, bool) {
        let (s, n) = self.loop_span(p);
        let l = self.loop_of[p as usize] as usize;
        if self.changes_per_loop[l] == 0 {
            return (n, true);
        }
        let next = self
            .next_change(p + 1, s + n)
            .or_else(|| self.next_change(s, p + 1))
            .expect("a loop with a change has two");
        ((next + n - p) % n, false)
    }

    /// (4) A tile meeting the boundary along several arcs, or a whole loop:
    /// a non-seed vertex near the middle of the longest arc without the
    /// tile's seed (the first such arc on ties, tiles in order).
    fn arc_to_split_off(&self, is_seed: &impl Fn(VertexId) -> bool) -> Option<VertexId> {
        let &(len, _, p) = self.to_split.first()?;
        let len = !(len as u32);
        let (s, n) = self.loop_span(p);
        let at = |k: u32| self.vertex[(s + (p - s + k) % n) as usize];
        (0..len)
            .map(|k| at((len / 2 + k) % len))
            .find(|&v| !is_seed(v))
    }

    /// The length of tile `t`'s share of the boundary, summed as
    /// `borders::boundary_arcs` sums it: edge by edge in loop order, half an
    /// edge whose ends are in two tiles.
    fn length(&self, pos: &[DVec3], t: TileId, parts: &mut Vec<(u32, f64)>) -> f64 {
        parts.clear();
        let edge = |k: u32| {
            let (v, w) = (
                self.vertex[k as usize],
                self.vertex[self.step(k, true) as usize],
            );
            (pos[v.idx()] - pos[w.idx()]).length()
        };
        // The runs in any order: the parts are sorted by position.
        for p in self.runs.iter(t.idx()) {
            let (len, whole) = self.run_len(p);
            let (s, n) = self.loop_span(p);
            let at = |k: u32| s + (p - s + k) % n;
            if whole {
                parts.extend((0..n).map(|k| (at(k), edge(at(k)))));
                continue;
            }
            let before = self.step(p, false);
            parts.push((before, 0.5 * edge(before)));
            parts.extend((0..len - 1).map(|k| (at(k), edge(at(k)))));
            parts.push((at(len - 1), 0.5 * edge(at(len - 1))));
        }
        parts.sort_unstable_by_key(|&(k, _)| k);
        parts.iter().fold(0.0, |acc, &(_, x)| acc + x)
    }
}

/// Condition (5) kept: per tile its perimeter, the failures in order, each
/// refreshed only where a cut, a triple point or a boundary share changed.
#[derive(Default)]
struct KeptCutRatio {
    tile_dirty: Vec<bool>,
    dirty_tiles: Vec<TileId>,
    /// Faces whose failures may have changed (repeats removed when read).
    dirty_faces: Vec<u32>,
    perimeter: Vec<f64>,
    /// The failures: (ratio, in increasing order; face; position in it).
    failures: BTreeSet<(u64, u32, u8)>,
    face_failures: HashMap<u32, [Option<(u64, u8)>; 3]>,
    /// The ratio the failures are for, as bits (`None`: none computed yet).
    ratio: Option<u64>,
}

impl KeptCutRatio {
    fn grow_tiles(&mut self, n: usize) {
        self.tile_dirty.resize(n, false);
        self.perimeter.resize(n, 0.0);
    }

    fn tile_changed(&mut self, t: TileId) {
        if t.is_valid() && t.idx() < self.tile_dirty.len() && !self.tile_dirty[t.idx()] {
            self.tile_dirty[t.idx()] = true;
            self.dirty_tiles.push(t);
        }
    }

    fn cut_changed(&mut self, s: &CutSummary) {
        for t in s.tiles {
            self.tile_changed(t);
        }
        for end in s.ends.iter().flatten() {
            if let CutEnd::Triple(f) = end {
                self.dirty_faces.push(f.0);
            }
        }
    }

    fn triple_changed(&mut self, f: u32) {
        self.dirty_faces.push(f);
    }

    #[allow(clippy::too_many_arguments)]
    fn refresh(
        &mut self,
        pos: &[DVec3],
        cache: &BorderCache,
        ratio: f64,
        boundary: &KeptBoundary,
        tile_cuts: &TileLists<(u32, TileId)>,
        links: &TileLists<LinkEdge>,
        triple_tiles: &[(u32, [TileId; 3])],
    ) {
        if self.ratio != Some(ratio.to_bits()) {
            // First use (or another ratio): everything is dirty.
            self.ratio = Some(ratio.to_bits());
            self.failures.clear();
            self.face_failures.clear();
            for t in 0..self.tile_dirty.len() {
                self.tile_changed(TileId::from(t));
            }
            self.dirty_faces
                .extend(triple_tiles.iter().map(|&(f, _)| f).filter(|&f| f != NONE));
        }
        let mut order: Vec<(CutStart, f64)> = Vec::new();
        let mut parts = Vec::new();
        for t in std::mem::take(&mut self.dirty_tiles) {
            self.tile_dirty[t.idx()] = false;
            order.clear();
            order.extend(tile_cuts.iter(t.idx()).map(|(c, _)| {
                let s = cache.cut(c);
                (s.start.expect("no closed cut in a valid tiling"), s.length)
            }));
            order.sort_unstable_by_key(|&(start, _)| start);
            let mut p = boundary.length(pos, t, &mut parts);
            for &(_, len) in &order {
                p += len;
            }
            self.perimeter[t.idx()] = p;
            self.dirty_faces.extend(links.iter(t.idx()).map(|e| e.face));
        }
        let mut dirty = std::mem::take(&mut self.dirty_faces);
        dirty.sort_unstable();
        dirty.dedup();
        for f in dirty {
            for (r, k) in self
                .face_failures
                .remove(&f)
                .into_iter()
                .flatten()
                .flatten()
            {
                self.failures.remove(&(r, f, k));
            }
            let Some(e) = cache.triple_entry(FaceId(f)) else {
                continue;
            };
            let (_, tiles) = triple_tiles[e];
            let found = self.face_failures_now(cache, ratio, FaceId(f), tiles);
            for &(r, k) in found.iter().flatten() {
                self.failures.insert((r, f, k));
            }
            if found.iter().any(Option::is_some) {
                self.face_failures.insert(f, found);
            }
        }
    }

    /// The failures at triple point `f` (tiles `tiles` by corner), as
    /// [`super::checks::cut_ratio_failures`] finds them.
    fn face_failures_now(
        &self,
        cache: &BorderCache,
        ratio: f64,
        f: FaceId,
        tiles: [TileId; 3],
    ) -> [Option<(u64, u8)>; 3] {
        let slots = cache.triple_slots(f).expect("a kept triple point");
        // The cut opposite each corner's tile.
        let mut opposite = [NONE; 3];
        for c in slots.into_iter().filter(|&c| c != NONE) {
            let pair = cache.cut(c).tiles;
            let k = (0..3)
                .find(|&k| !pair.contains(&tiles[k]))
                .expect("a triple point has a tile on neither side of each of its cuts");
            opposite[k] = c;
        }
        let mut out = [None; 3];
        for k in 0..3 {
            let (c1, c2) = (opposite[(k + 1) % 3], opposite[(k + 2) % 3]);
            if c1 == NONE || c2 == NONE {
                continue;
            }
            let sum = cache.cut(c1).length + cache.cut(c2).length;
            let p = self.perimeter[tiles[k].idx()];
            if p > 0.0 && sum <= ratio * p {
                out[k] = Some(((sum / p).to_bits(), k as u8));
            }
        }
        out
    }
}

//! Tile growth: the multi-source Dijkstra of the paper's §3, kept incrementally.
//!
//! A growth pass of the paper, with seed set `S`, pops vertices in order of
//! their distance to the nearest seed and adds each to the tile it is nearest
//! to; it stops at the first vertex that would break condition (1) (criterion
//! (*)) or (2). Until that vertex, the pass is exactly the plain multi-source
//! Dijkstra labelling of `S`. So instead of regrowing from scratch after each
//! new seed, this module keeps that labelling up to date and, for every vertex,
//! whether it would violate (*) or (2) at the moment it is popped. The pass's
//! first violation is then the violating vertex that is popped first.
//!
//! Both are lazy, as the paper's pass is: one heap of events, in key order,
//! is processed only as far as needed to find the first violation. An event
//! is a vertex at its key: one with a new distance settles (its tile from its
//! parent, its neighbours relaxed); one already settled is looked at again,
//! because its parent's tile or a neighbour before it changed. A new seed is
//! one more event, at distance 0: a restart does not first retake the whole
//! of the new seed's cell (the old labelling stands until events reach it),
//! so where the next violation comes before the cell is done, the rest is
//! done once, for the seeds after it, not once for each. A vertex is final,
//! with its violation, once every event before its key is processed: its
//! check looks only at neighbours before it, and every change to one of
//! those queues it again. A restart costs what it changes, never the mesh.
//!
//! Determinism: the pop order is the order of keys `(distance, vertex index)`;
//! distances are strictly increasing along a shortest path (see [`relax`]), so
//! a vertex's parent always precedes it. Among neighbours giving the same
//! distance the earliest popped is the parent, as in a full Dijkstra with a
//! strict-less relaxation. The result depends on the seed set only.

use crate::connectivity::Connectivity;
use crate::ids::{TileId, VertexId};
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};
use vtile_prefetch::prefetch;

/// `d + w`, but always strictly greater than `d`, so that zero-length edges
/// and rounding never give a child the same key as its parent. Monotone in `d`.
#[inline]
pub fn relax(d: f64, w: f64) -> f64 {
    let s = d + w;
    if s > d {
        s
    } else {
        d.next_up()
    }
}

/// Pop-order key of a vertex: distance bits (distances are non-negative, so
/// their bit patterns order like the values), then the vertex index.
#[inline]
fn key(dist: f64, v: u32) -> (u64, u32) {
    (dist.to_bits(), v)
}

/// Asks for what the next pops of `heap` will read first (a hint: they are
/// known before they are popped), as far ahead as each is likely next: the
/// next one's neighbours' nodes and its edge lengths (its ring was asked for
/// a pop earlier), the node, ring and edge lengths of the two that may follow
/// it, and the ring offsets of the four after them. A ring and its lengths
/// often end on the cache line after the one they start on: both are asked
/// for. Growth waits mostly on memory anywhere in the mesh.
#[inline(always)]
fn prefetch_next<N>(
    heap: &BinaryHeap<Reverse<(u64, u32)>>,
    node: &[N],
    offs: &[u32],
    ring: &[VertexId],
    weights: &[f64],
) {
    let next = heap.as_slice();
    if let Some(&Reverse((_, v))) = next.first() {
        let v = v as usize;
        prefetch(node, v);
        if let (Some(&o), Some(&e)) = (offs.get(v), offs.get(v + 1)) {
            prefetch(weights, o as usize);
            prefetch(weights, (e as usize).saturating_sub(1));
            for x in ring.get(o as usize..e as usize).unwrap_or(&[]) {
                prefetch(node, x.idx());
            }
        }
    }
    for &Reverse((_, v)) in next.iter().skip(1).take(2) {
        prefetch(node, v as usize);
        if let (Some(&o), Some(&e)) = (offs.get(v as usize), offs.get(v as usize + 1)) {
            prefetch(ring, o as usize);
            prefetch(ring, (e as usize).saturating_sub(1));
            prefetch(weights, o as usize);
        }
    }
    for &Reverse((_, v)) in next.iter().skip(3).take(4) {
        prefetch(offs, v as usize);
    }
}

/// Rings up to this long are looked at again at once when a neighbour
/// before them changes, longer ones once at their key (a heap entry).
const LOOK_AT_ONCE: u32 = 16;

/// Why a vertex cannot join its nearest tile.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Violation {
    /// Condition (1), criterion (*): its one-ring meets the tile in more than
    /// one arc, or in the whole closed ring.
    Ring,
    /// Condition (2): a boundary vertex nearest to a tile whose seed is interior.
    Boundary,
}

/// Dijkstra from `sources` (set to distance 0) over the vertices they bring
/// closer; `improved(vertex, distance)` hears of every improvement.
fn dijkstra_from(
    conn: &Connectivity,
    weights: &[f64],
    dist: &mut [f64],
    sources: &[VertexId],
    heap: &mut BinaryHeap<Reverse<(u64, u32)>>,
    mut improved: impl FnMut(u32, f64),
) {
    let offs = conn.ring_offsets();
    let ring = conn.ring_vertices_flat();
    for &s in sources {
        dist[s.idx()] = 0.0;
        heap.push(Reverse(key(0.0, s.0)));
    }
    while let Some(Reverse((db, u))) = heap.pop() {
        prefetch_next(heap, dist, offs, ring, weights);
        let d = f64::from_bits(db);
        if d > dist[u as usize] {
            continue;
        }
        for k in offs[u as usize] as usize..offs[u as usize + 1] as usize {
            let x = ring[k].idx();
            let nd = relax(d, weights[k]);
            if nd < dist[x] {
                dist[x] = nd;
                heap.push(Reverse(key(nd, x as u32)));
                improved(x as u32, nd);
            }
        }
    }
}

/// Farthest-point seeding for `target_tiles`: distances only, kept up to date
/// as seeds are added. The farthest vertex is the largest `(distance,
/// vertex)` among reached non-seed vertices, kept in a tournament tree over
/// the vertices: each vertex a batch improves is updated once, in time
/// logarithmic in the mesh, and no stale entry is ever popped.
pub fn farthest_points(
    conn: &Connectivity,
    weights: &[f64],
    seeds: &[VertexId],
    target: usize,
) -> Vec<VertexId> {
    let n = conn.vertex_count();
    let mut dist = vec![f64::INFINITY; n];
    let size = n.next_power_of_two();
    // Leaves `size + v`: (distance bits, v), or (0, 0) for none (seeds and
    // unreached vertices); every inner node the larger of its children.
    let mut tree: Vec<(u64, u32)> = vec![(0, 0); 2 * size];
    let mut heap = BinaryHeap::new();
    let mut added = Vec::new();
    let mut count = seeds.len();
    let mut batch: Vec<VertexId> = seeds.to_vec();
    let mut improved: Vec<u32> = Vec::new();
    let mut marked = vec![false; n];
    loop {
        dijkstra_from(conn, weights, &mut dist, &batch, &mut heap, |x, _| {
            if !marked[x as usize] {
                marked[x as usize] = true;
                improved.push(x);
            }
        });
        for (i, &x) in batch
            .iter()
            .map(|s| &s.0)
            .chain(improved.iter())
            .enumerate()
        {
            // Leaves all over the tree: asked for a few updates ahead (of
            // the improved vertices, which follow the batch's seeds).
            let ahead = (i + 8).checked_sub(batch.len());
            if let Some(&w) = ahead.and_then(|j| improved.get(j)) {
                prefetch(&tree, size + w as usize);
                prefetch(&dist, w as usize);
            }
            marked[x as usize] = false;
            let d = dist[x as usize];
            let mut i = size + x as usize;
            tree[i] = if d > 0.0 && d.is_finite() {
                (d.to_bits(), x)
            } else {
                (0, 0)
            };
            while i > 1 {
                i /= 2;
                let m = tree[2 * i].max(tree[2 * i + 1]);
                if tree[i] == m {
                    break;
                }
                tree[i] = m;
            }
        }
        improved.clear();
        if count >= target {
            return added;
        }
        let (db, v) = tree[1];
        if db == 0 {
            return added;
        }
        let v = VertexId(v);
        added.push(v);
        count += 1;
        batch.clear();
        batch.push(v);
    }
}

/// A vertex's growth state.
#[derive(Clone, Copy)]
struct Node {
    /// Exact for settled vertices, tentative for the others.
    dist: f64,
    parent: VertexId,
    settled: bool,
    is_seed: bool,
    /// Settled, and queued to be looked at again at its key: queued once,
    /// however many neighbours before it change (a pole of valence 100 k
    /// would otherwise be looked at, around its whole ring, once for each).
    queued: bool,
}

/// The incrementally maintained growth state.
#[derive(Clone)]
pub struct Growth<'a> {
    conn: &'a Connectivity,
    /// Edge length per flat ring entry.
    weights: &'a [f64],
    /// What growth reads of each vertex, side by side: one cache line for
    /// a neighbour's distance, parent and state.
    node: Vec<Node>,
    /// Tile of settled vertices (`INVALID` for those never settled).
    label: Vec<TileId>,
    /// Events: vertices at their keys, to settle (tentative distances) or
    /// to look at again (lazy: stale entries skipped).
    frontier: BinaryHeap<Reverse<(u64, u32)>>,
    seeds: Vec<VertexId>,
    /// Per tile: whether its seed lies on the mesh boundary.
    tile_on_boundary: Vec<bool>,
    violation: Vec<Option<Violation>>,
    violators: BTreeSet<(u64, u32)>,
    /// Distance bits under which each violator is filed.
    violation_key: Vec<u64>,
    /// Vertices whose tile changed (or that settled) since the caller last
    /// took them with [`Growth::take_relabelled`].
    relabelled: Vec<VertexId>,
    /// Seeds whose tile was set before they settled, since the caller last
    /// took them with [`Growth::take_labelled_early`].
    labelled_early: Vec<VertexId>,
    /// The undo log of a trial, while one is open ([`Growth::checkpoint`]).
    log: Option<Box<Log>>,
}

/// What changed since a checkpoint: old values, in the order written.
#[derive(Clone, Default)]
struct Log {
    seeds: usize,
    dist: Vec<(u32, f64)>,
    parent: Vec<(u32, VertexId)>,
    label: Vec<(u32, TileId)>,
    settled: Vec<(u32, bool)>,
    violation: Vec<(u32, Option<Violation>, u64)>,
    /// Frontier entries popped since: pushed back on undo (stale ones are
    /// skipped as always; entries pushed since are stale once undone, as
    /// distances only decrease, or look again at a vertex that is up to
    /// date, which changes nothing).
    popped: Vec<(u64, u32)>,
}

impl<'a> Growth<'a> {
    /// A state with no seeds: every vertex unreached.
    pub fn new(conn: &'a Connectivity, weights: &'a [f64]) -> Self {
        let n = conn.vertex_count();
        Growth {
            conn,
            weights,
            node: vec![
                Node {
                    dist: f64::INFINITY,
                    parent: VertexId::INVALID,
                    settled: false,
                    is_seed: false,
                    queued: false,
                };
                n
            ],
            label: vec![TileId::INVALID; n],
            frontier: BinaryHeap::new(),
            seeds: Vec::new(),
            tile_on_boundary: Vec::new(),
            violation: vec![None; n],
            violators: BTreeSet::new(),
            violation_key: vec![0; n],
            relabelled: Vec::new(),
            labelled_early: Vec::new(),
            log: None,
        }
    }

    #[inline]
    fn set_dist(&mut self, v: usize, d: f64) {
        if let Some(log) = &mut self.log {
            log.dist.push((v as u32, self.node[v].dist));
        }
        self.node[v].dist = d;
    }
    #[inline]
    fn set_parent(&mut self, v: usize, p: VertexId) {
        if let Some(log) = &mut self.log {
            log.parent.push((v as u32, self.node[v].parent));
        }
        self.node[v].parent = p;
    }
    /// Every tile change reaches the caller, through [`Self::take_relabelled`]
    /// (a settle), [`Self::take_labelled_early`] (a new seed) or
    /// [`Self::undo`]'s list: the border face list's thread keeps its copy
    /// of the tiles from them alone.
    #[inline]
    fn set_label(&mut self, v: usize, t: TileId) {
        if let Some(log) = &mut self.log {
            log.label.push((v as u32, self.label[v]));
        }
        self.label[v] = t;
    }
    #[inline]
    fn set_settled(&mut self, v: usize, b: bool) {
        if let Some(log) = &mut self.log {
            log.settled.push((v as u32, self.node[v].settled));
        }
        self.node[v].settled = b;
    }

    /// Opens a trial: from now on every change is logged, so that
    /// [`Self::undo`] can go back here in time proportional to the changes.
    /// Replaces an open trial (its changes are kept).
    pub fn checkpoint(&mut self) {
        self.log = Some(Box::new(Log {
            seeds: self.seeds.len(),
            ..Default::default()
        }));
    }

    /// Closes the open trial, keeping its changes.
    pub fn commit(&mut self) {
        self.log = None;
    }

    /// Goes back to the last checkpoint and closes the trial. The vertices
    /// whose tile changed back are listed in `relabelled` (to update what
    /// depends on tiles), as after [`Self::add_seeds`]. Without an open
    /// trial, nothing happens.
    pub fn undo(&mut self, relabelled: &mut Vec<VertexId>) {
        relabelled.clear();
        let Some(log) = self.log.take() else { return };
        for &(v, d) in log.dist.iter().rev() {
            self.node[v as usize].dist = d;
        }
        for &(v, p) in log.parent.iter().rev() {
            self.node[v as usize].parent = p;
        }
        for &(v, t) in log.label.iter().rev() {
            self.label[v as usize] = t;
            relabelled.push(VertexId(v));
        }
        for &(v, b) in log.settled.iter().rev() {
            self.node[v as usize].settled = b;
        }
        for &(v, old, old_key) in log.violation.iter().rev() {
            let v = v as usize;
            if self.violation[v].is_some() {
                self.violators.remove(&(self.violation_key[v], v as u32));
            }
            self.violation[v] = old;
            self.violation_key[v] = old_key;
            if old.is_some() {
                self.violators.insert((old_key, v as u32));
            }
        }
        for &s in &self.seeds[log.seeds..] {
            self.node[s.idx()].is_seed = false;
        }
        // A vertex that settled or unsettled since changed whatever depends
        // on tiles too (labels of unsettled vertices are not read).
        relabelled.extend(log.settled.iter().map(|&(v, _)| VertexId(v)));
        relabelled.extend_from_slice(&self.seeds[log.seeds..]);
        self.seeds.truncate(log.seeds);
        self.tile_on_boundary.truncate(log.seeds);
        // A queued flag stands for an entry at the vertex's key: with keys
        // put back, none is sure to, and a duplicate entry costs only a look.
        for &Reverse((_, v)) in self.frontier.iter() {
            self.node[v as usize].queued = false;
        }
        for &k in &log.popped {
            self.frontier.push(Reverse(k));
        }
        self.relabelled.clear();
        self.labelled_early.clear();
        relabelled.sort_unstable();
        relabelled.dedup();
    }

    /// Edge length per flat ring entry.
    pub fn weights(&self) -> &'a [f64] {
        self.weights
    }
    /// Tile of every vertex (`INVALID` where not settled yet). Complete once
    /// [`Self::first_violation`] has returned `None`.
    pub fn labels(&self) -> &[TileId] {
        &self.label
    }
    /// Seed vertex of every tile, by tile id.
    pub fn seeds(&self) -> &[VertexId] {
        &self.seeds
    }
    /// Whether `v` is a seed.
    pub fn is_seed(&self, v: VertexId) -> bool {
        self.node[v.idx()].is_seed
    }
    /// Distance of `v` to its tile's seed along mesh edges.
    pub fn dist(&self, v: VertexId) -> f64 {
        self.node[v.idx()].dist
    }
    /// The vertices whose tile changed since the last call (to update
    /// whatever depends on tiles); clears the list.
    pub fn take_relabelled(&mut self, into: &mut Vec<VertexId>) {
        into.clear();
        into.append(&mut self.relabelled);
    }

    /// Appends to `into` the seeds whose tile was set before they settled
    /// (they are in [`Self::take_relabelled`] only once they settle); clears
    /// the list.
    pub fn take_labelled_early(&mut self, into: &mut Vec<VertexId>) {
        into.append(&mut self.labelled_early);
    }

    /// The first vertex, in pop order, that violates (1) or (2): where the
    /// paper's growth pass stops. Processes events as far as needed: a
    /// filed violation is final once every event before it is processed;
    /// `None` when the pass completes (every reachable vertex settled).
    pub fn first_violation(&mut self) -> Option<(VertexId, Violation)> {
        loop {
            if let Some(&(k, v)) = self.violators.first() {
                if self.next_event().is_none_or(|e| (k, v) < e) {
                    let v = VertexId(v);
                    return Some((
                        v,
                        self.violation[v.idx()].expect("violator without violation"),
                    ));
                }
            }
            if !self.settle_next() {
                return None;
            }
        }
    }

    /// The key of the next valid event, stale entries dropped on the way.
    fn next_event(&mut self) -> Option<(u64, u32)> {
        while let Some(&Reverse((db, u))) = self.frontier.peek() {
            if self.node[u as usize].dist.to_bits() == db {
                return Some((db, u));
            }
            self.frontier.pop();
            if let Some(log) = &mut self.log {
                log.popped.push((db, u));
            }
        }
        None
    }

    /// Processes the next valid event of the frontier; false when there is
    /// none. An event is a vertex at its current key: one whose distance is
    /// new settles (its tile from its parent, its neighbours relaxed), one
    /// already settled is brought up to date (its tile, if its parent's
    /// changed; its violation, if a neighbour before it changed). Either
    /// way every change it makes to a later settled neighbour queues that
    /// neighbour at its own key, so a vertex is final when its key is
    /// reached, and a restart costs what it changes up to the next
    /// violation, not the whole of the new cell first.
    fn settle_next(&mut self) -> bool {
        let offs = self.conn.ring_offsets();
        let ring = self.conn.ring_vertices_flat();
        loop {
            let Some(Reverse((db, u))) = self.frontier.pop() else {
                return false;
            };
            prefetch_next(&self.frontier, &self.node, offs, ring, self.weights);
            if let Some(&Reverse((_, w))) = self.frontier.as_slice().first() {
                // The next one's tile and its parent's (its node was asked
                // for a pop earlier).
                prefetch(&self.label, w as usize);
                if let Some(n) = self.node.get(w as usize) {
                    prefetch(&self.label, n.parent.idx());
                }
            }
            if let Some(log) = &mut self.log {
                log.popped.push((db, u));
            }
            let ui = u as usize;
            if self.node[ui].dist.to_bits() != db {
                continue;
            }
            self.node[ui].queued = false;
            let fresh = !self.node[ui].settled;
            let t = if self.node[ui].is_seed {
                self.label[ui]
            } else {
                self.label[self.node[ui].parent.idx()]
            };
            if !fresh && t == self.label[ui] {
                // Only a neighbour before it changed.
                self.update_violation(ui);
                return true;
            }
            if fresh {
                self.set_settled(ui, true);
            }
            if t != self.label[ui] {
                self.set_label(ui, t);
            }
            self.relabelled.push(VertexId(u));
            let d = f64::from_bits(db);
            let ku = (db, u);
            for k in offs[ui] as usize..offs[ui + 1] as usize {
                let x = ring[k].idx();
                let kx = key(self.node[x].dist, x as u32);
                if kx < ku {
                    continue; // before u: final, and not depending on u
                }
                if fresh {
                    let nd = relax(d, self.weights[k]);
                    if nd < self.node[x].dist {
                        if self.node[x].settled {
                            self.unsettle(x);
                        }
                        self.set_dist(x, nd);
                        self.set_parent(x, VertexId(u));
                        self.frontier.push(Reverse(key(nd, x as u32)));
                        continue;
                    }
                    if nd == self.node[x].dist {
                        let p = self.node[x].parent;
                        if p.0 != u && ku < key(self.node[p.idx()].dist, p.0) {
                            self.set_parent(x, VertexId(u));
                        }
                    }
                }
                // Its tile (if u is its parent) or its violation (u is
                // before it) may change: it is looked at again at its key,
                // or at once where its ring is short and its tile stays
                // (a look is its ring; any later change before it looks
                // again).
                if self.node[x].settled && !self.node[x].queued {
                    let short = offs[x + 1] - offs[x] <= LOOK_AT_ONCE;
                    let p = self.node[x].parent;
                    let stays = self.node[x].is_seed || self.label[p.idx()] == self.label[x];
                    if short && stays {
                        self.update_violation(x);
                    } else {
                        self.node[x].queued = true;
                        self.frontier.push(Reverse(kx));
                    }
                }
            }
            self.update_violation(ui);
            return true;
        }
    }

    /// `x`'s distance is about to drop: it settles again at its new key,
    /// and violates nothing until then.
    fn unsettle(&mut self, x: usize) {
        self.set_settled(x, false);
        self.node[x].queued = false;
        if self.violation[x].is_some() {
            self.file_violation(x, None);
        }
    }

    /// Adds `new_seeds` (each becomes a tile, ids in order): each is queued
    /// at distance 0, and [`Self::first_violation`] brings the labelling and
    /// the violations up to date as far as it needs.
    pub fn add_seeds(&mut self, new_seeds: &[VertexId]) {
        for &s in new_seeds {
            debug_assert!(!self.node[s.idx()].is_seed);
            let t = TileId::from(self.seeds.len());
            self.seeds.push(s);
            self.tile_on_boundary.push(self.conn.is_boundary_vertex(s));
            self.node[s.idx()].is_seed = true;
            if self.node[s.idx()].settled {
                self.unsettle(s.idx());
            }
            self.set_dist(s.idx(), 0.0);
            self.set_parent(s.idx(), VertexId::INVALID);
            self.set_label(s.idx(), t);
            // Its tile changed even if it settles only later.
            self.labelled_early.push(s);
            self.frontier.push(Reverse(key(0.0, s.0)));
        }
    }

    /// Recomputes whether `v` violates (1) or (2) when popped, and files it
    /// under its current key (its distance may have just changed).
    fn update_violation(&mut self, v: usize) {
        let new = self.compute_violation(v);
        self.file_violation(v, new);
    }

    /// Files `new` as `v`'s violation, under its current key.
    fn file_violation(&mut self, v: usize, new: Option<Violation>) {
        if let Some(log) = &mut self.log {
            log.violation
                .push((v as u32, self.violation[v], self.violation_key[v]));
        }
        if self.violation[v].is_some() {
            self.violators.remove(&(self.violation_key[v], v as u32));
        }
        self.violation[v] = new;
        if new.is_some() {
            let k = self.node[v].dist.to_bits();
            self.violation_key[v] = k;
            self.violators.insert((k, v as u32));
        }
    }

    fn compute_violation(&self, v: usize) -> Option<Violation> {
        if self.node[v].is_seed || !self.node[v].settled {
            return None;
        }
        let vid = VertexId(v as u32);
        let t = self.label[v];
        if self.conn.is_boundary_vertex(vid) && !self.tile_on_boundary[t.idx()] {
            return Some(Violation::Boundary);
        }
        let kv = key(self.node[v].dist, v as u32);
        let ring = self.conn.ring(vid);
        let n = ring.len();
        let inside = |u: VertexId| {
            self.node[u.idx()].settled
                && self.label[u.idx()] == t
                && key(self.node[u.idx()].dist, u.0) < kv
        };
        // Count runs of "inside" neighbours.
        let mut runs = 0usize;
        let mut all = true;
        let mut prev = if self.conn.is_boundary_vertex(vid) {
            false
        } else {
            inside(ring[n - 1])
        };
        for &u in ring {
            let i = inside(u);
            all &= i;
            if i && !prev {
                runs += 1;
            }
            prev = i;
        }
        ring_violation(runs, all, !self.conn.is_boundary_vertex(vid))
    }
}

/// Criterion (*) from the runs of inside neighbours around a one-ring: more
/// than one arc, the whole closed ring, or none at all.
#[inline]
fn ring_violation(runs: usize, all: bool, closed: bool) -> Option<Violation> {
    if runs > 1 || (closed && all) || runs == 0 && !all {
        Some(Violation::Ring)
    } else {
        None
    }
}

#[cfg(test)]
#[path = "growth_tests.rs"]
mod tests;

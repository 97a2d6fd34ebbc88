//! The post-growth checks both methods share: condition (4), the base mesh
//! being a simplicial surface, and condition (5), decided on a method-neutral
//! view of the tile borders. Each method builds the view from its own tiles
//! and turns the chosen violation into a seed of its own kind.

use super::{Error, Repair};
use crate::connectivity::Connectivity;
use crate::ids::{CutId, TileId};

/// A cut as the checks see it.
#[derive(Clone, Copy, Debug)]
pub struct CutView {
    /// The two tiles, smaller first.
    pub tiles: [TileId; 2],
    /// For each end, whether it lies on the mesh boundary (else at a triple
    /// point); `None` for a cut that closes into a loop.
    pub ends_on_boundary: Option<[bool; 2]>,
    /// Length along the border.
    pub length: f64,
}

/// A triple point as the checks see it: where three tiles meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriplePoint {
    /// Its three tiles.
    pub tiles: [TileId; 3],
    /// The cut opposite each tile (between the other two); `CutId::INVALID`
    /// where none ends here.
    pub cuts: [CutId; 3],
}

/// A run of the mesh boundary inside one tile.
#[derive(Clone, Copy, Debug)]
pub struct ArcView<S> {
    /// Its size (elements along the boundary), to pick the longest.
    pub len: usize,
    /// Whether it is a whole boundary loop.
    pub whole: bool,
    /// Where to seed to split it off: a non-seed element near its middle;
    /// `None` for the arc that holds the tile's seed (or when none is free).
    /// The checks read it only for tiles with several arcs or a whole loop,
    /// so a method may leave it `None` for a tile's only, partial arc.
    pub candidate: Option<S>,
}

/// The tile borders of one tiling, method-neutral.
pub struct BorderView<'a, S> {
    /// Every cut.
    pub cuts: &'a [CutView],
    /// Every triple point: its three tiles, and the cut opposite each.
    pub triples: &'a [TriplePoint],
    /// Per tile, its boundary arcs.
    pub arcs: &'a [Vec<ArcView<S>>],
    /// Per tile, the length of its share of the mesh boundary.
    pub boundary_length: &'a [f64],
    /// Number of tiles.
    pub tiles: usize,
}

/// How a method places a seed for a violation.
pub trait Seeder {
    /// The kind of seed: a vertex or a face.
    type Seed: Copy;
    /// A non-seed element near the middle of cut `c`.
    fn seed_on_cut(&self, c: CutId) -> Result<Self::Seed, Error>;
    /// A non-seed element of these tiles (or of their components).
    fn seed_in_tiles(&self, tiles: &[TileId]) -> Result<Self::Seed, Error>;
}

/// The worst violation of (4) or of the base mesh being a simplicial surface,
/// and where to seed for it; `None` when the tiling passes. The checks run in
/// this order; the first that fails decides.
pub fn worst_violation<S: Seeder>(
    b: &BorderView<S::Seed>,
    seeder: &S,
) -> Result<Option<(S::Seed, Repair)>, Error> {
    let on_cut = |c: CutId, why: Repair| seeder.seed_on_cut(c).map(|s| Some((s, why)));
    if let Some(c) = closed_cut(b) {
        return on_cut(c, Repair::Cuts);
    }
    if let Some(c) = cut_of_a_pair_sharing_several(b) {
        return on_cut(c, Repair::Cuts);
    }
    if let Some(s) = arc_to_split_off(b) {
        return Ok(Some((s, Repair::Cuts)));
    }
    if let Some(c) = cut_from_boundary_to_boundary(b) {
        return on_cut(c, Repair::Simplicial);
    }
    let keyed = triple_points_by_tiles(b);
    if let Some(c) = cut_of_a_doubled_base_triangle(b, &keyed) {
        return on_cut(c, Repair::Simplicial);
    }
    base_mesh_violation(b, &keyed, seeder)
}

/// The longest of the cuts `it`; ties go to the smaller index.
fn longest(cuts: &[CutView], it: impl Iterator<Item = usize>) -> Option<CutId> {
    it.max_by(|&x, &y| cuts[x].length.total_cmp(&cuts[y].length).then(y.cmp(&x)))
        .map(CutId::from)
}

/// (4) The longest cut that closes into a loop.
fn closed_cut<S>(b: &BorderView<S>) -> Option<CutId> {
    let cuts = b.cuts;
    longest(
        cuts,
        (0..cuts.len()).filter(|&c| cuts[c].ends_on_boundary.is_none()),
    )
}

/// (4) Two tiles sharing more than one cut: the longest of all such cuts.
fn cut_of_a_pair_sharing_several<S>(b: &BorderView<S>) -> Option<CutId> {
    let cuts = b.cuts;
    let mut by_pair: Vec<usize> = (0..cuts.len()).collect();
    by_pair.sort_unstable_by_key(|&c| (cuts[c].tiles, c));
    let mut offending = Vec::new();
    for w in by_pair.chunk_by(|&x, &y| cuts[x].tiles == cuts[y].tiles) {
        if w.len() > 1 {
            offending.extend_from_slice(w);
        }
    }
    longest(cuts, offending.into_iter())
}

/// (4) A tile meeting the boundary along several arcs, or a whole loop: the
/// seed candidate of the longest arc without the tile's seed.
fn arc_to_split_off<S: Copy>(b: &BorderView<S>) -> Option<S> {
    let mut worst: Option<(usize, S)> = None;
    for arcs in b.arcs {
        if arcs.len() < 2 && !arcs.iter().any(|a| a.whole) {
            continue;
        }
        for a in arcs {
            if let Some(s) = a.candidate {
                if worst.as_ref().is_none_or(|(l, _)| a.len > *l) {
                    worst = Some((a.len, s));
                }
            }
        }
    }
    worst.map(|(_, s)| s)
}

/// The longest cut from boundary to boundary: an edge of the base mesh in
/// no triangle.
fn cut_from_boundary_to_boundary<S>(b: &BorderView<S>) -> Option<CutId> {
    let cuts = b.cuts;
    longest(
        cuts,
        (0..cuts.len()).filter(|&c| cuts[c].ends_on_boundary == Some([true, true])),
    )
}

/// Every triple point's tiles, sorted, with its index; in that order.
fn triple_points_by_tiles<S>(b: &BorderView<S>) -> Vec<([TileId; 3], usize)> {
    let mut keyed: Vec<([TileId; 3], usize)> = b
        .triples
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut k = t.tiles;
            k.sort_unstable();
            (k, i)
        })
        .collect();
    keyed.sort_unstable();
    keyed
}

/// Two triple points on the same three tiles (a doubled base triangle): the
/// longest of their cuts.
fn cut_of_a_doubled_base_triangle<S>(
    b: &BorderView<S>,
    keyed: &[([TileId; 3], usize)],
) -> Option<CutId> {
    let mut dup_cuts = Vec::new();
    for w in keyed.chunk_by(|x, y| x.0 == y.0) {
        if w.len() > 1 {
            for &(_, i) in w {
                dup_cuts.extend(
                    b.triples[i]
                        .cuts
                        .iter()
                        .copied()
                        .filter(|c| c.is_valid())
                        .map(|c| c.idx()),
                );
            }
        }
    }
    longest(b.cuts, dup_cuts.into_iter())
}

/// The base mesh itself: every tile in a triangle, every link one cycle or
/// path; else a seed on the longest cut of an offending tile, or in it.
fn base_mesh_violation<S: Seeder>(
    b: &BorderView<S::Seed>,
    keyed: &[([TileId; 3], usize)],
    seeder: &S,
) -> Result<Option<(S::Seed, Repair)>, Error> {
    let cuts = b.cuts;
    let tris: Vec<[u32; 3]> = keyed
        .iter()
        .map(|(k, _)| [k[0].0, k[1].0, k[2].0])
        .collect();
    let mut used = vec![false; b.tiles];
    for t in &tris {
        for &x in t {
            used[x as usize] = true;
        }
    }
    if let Some(t) = (0..b.tiles).find(|&t| !used[t]) {
        return seeder
            .seed_in_tiles(&[TileId::from(t)])
            .map(|s| Some((s, Repair::Simplicial)));
    }
    let bad_tiles: Vec<TileId> = match Connectivity::build(b.tiles, &tris) {
        Ok(_) => return Ok(None),
        Err(crate::mesh::MeshError::NonManifoldVertex { vertex, .. }) => vec![TileId(vertex.0)],
        Err(crate::mesh::MeshError::NonManifoldEdge { edge, .. }) => {
            vec![TileId(edge.0 .0), TileId(edge.1 .0)]
        }
        Err(e) => return Err(Error::Internal(format!("base mesh check: {e}"))),
    };
    let of_bad = (0..cuts.len()).filter(|&c| cuts[c].tiles.iter().any(|t| bad_tiles.contains(t)));
    match longest(cuts, of_bad) {
        Some(c) => seeder.seed_on_cut(c).map(|s| Some((s, Repair::Simplicial))),
        None => seeder
            .seed_in_tiles(&bad_tiles)
            .map(|s| Some((s, Repair::Simplicial))),
    }
}

/// Condition (5) failures, worst first: (sum of the two cuts / perimeter,
/// triple point, position of the tile in it). At every triple point, each of
/// its tiles has two adjacent cuts there.
pub fn cut_ratio_failures<S>(b: &BorderView<S>, ratio: f64) -> Vec<(f64, usize, usize)> {
    let mut perimeter = b.boundary_length.to_vec();
    perimeter.resize(b.tiles, 0.0);
    for c in b.cuts {
        perimeter[c.tiles[0].idx()] += c.length;
        perimeter[c.tiles[1].idx()] += c.length;
    }
    let mut out = Vec::new();
    for (i, TriplePoint { tiles, cuts }) in b.triples.iter().enumerate() {
        for k in 0..3 {
            let (c1, c2) = (cuts[(k + 1) % 3], cuts[(k + 2) % 3]);
            if !c1.is_valid() || !c2.is_valid() {
                continue;
            }
            let sum = b.cuts[c1.idx()].length + b.cuts[c2.idx()].length;
            let p = perimeter[tiles[k].idx()];
            // Zero-length borders (all vertices at one point) cannot be judged.
            if p > 0.0 && sum <= ratio * p {
                out.push((sum / p, i, k));
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
    out
}

/// The runs of equal values around a cycle of `n` elements, as (start, length);
/// one run of length `n` when all are equal.
pub fn cyclic_runs<T: PartialEq>(n: usize, value: impl Fn(usize) -> T) -> Vec<(usize, usize)> {
    let Some(s) = (0..n).find(|&k| value(k) != value((k + n - 1) % n)) else {
        return vec![(0, n)];
    };
    let mut runs = Vec::new();
    let mut k = 0;
    while k < n {
        let v = value((s + k) % n);
        let mut len = 1;
        while k + len < n && value((s + k + len) % n) == v {
            len += 1;
        }
        runs.push(((s + k) % n, len));
        k += len;
    }
    runs
}

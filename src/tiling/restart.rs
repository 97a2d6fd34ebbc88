//! The restart loop both methods share: grow, check, and on the first
//! violation add one seed and start again, counting every restart once, by
//! its reason. Each method says what a violation is, how it repairs
//! condition (5) and how a seed joins ([`Restarts`]); the loop and the
//! statistics are written here only.

use super::growth::Violation;
use super::{Error, Repair, RunStats};
use crate::ids::{ComponentId, TileId};

/// Why a seed is added: one counter of [`RunStats`] each.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Reason {
    /// Condition (1): the tile would stop being a disk.
    Disk,
    /// Condition (2): a boundary element would join a tile seeded inside.
    BoundarySeed,
    /// Condition (3) (face-based method): too many tiles at a vertex.
    Meeting,
    /// Condition (4).
    Cuts,
    /// The base mesh must be a simplicial surface.
    Simplicial,
    /// Condition (5).
    CutRatio,
}

impl From<Violation> for Reason {
    fn from(v: Violation) -> Self {
        match v {
            Violation::Ring => Reason::Disk,
            Violation::Boundary => Reason::BoundarySeed,
        }
    }
}

impl From<Repair> for Reason {
    fn from(r: Repair) -> Self {
        match r {
            Repair::Cuts => Reason::Cuts,
            Repair::Simplicial => Reason::Simplicial,
        }
    }
}

impl Reason {
    /// Counts one restart for this reason.
    fn count(self, stats: &mut RunStats) {
        let counter = match self {
            Reason::Disk => &mut stats.seeds_disk,
            Reason::BoundarySeed => &mut stats.seeds_boundary_seed,
            Reason::Meeting => &mut stats.seeds_meeting,
            Reason::Cuts => &mut stats.seeds_cuts,
            Reason::Simplicial => &mut stats.seeds_simplicial,
            Reason::CutRatio => &mut stats.seeds_cut_ratio,
        };
        *counter += 1;
        stats.restarts += 1;
    }
}

/// What a method does after a valid tiling about condition (5).
pub enum CutRatioStep<S> {
    /// Try this seed.
    Repair(S),
    /// Stop: the tiling is final, with this many (5) failures left.
    Done { failures: usize },
}

/// One tiling method as the restart loop drives it.
pub trait Restarts {
    /// The kind of seed: a vertex or a face.
    type Seed: Copy;
    /// The progress stage reported while growing.
    const STAGE: &'static str;
    /// Whether progress is to be reported now.
    fn progress_due(&mut self) -> bool;
    /// Grows to completion and checks the tiling: the first violation and
    /// where to seed for it; `None` for a valid tiling (conditions (1) to (4)
    /// and a simplicial base mesh).
    fn violation(&mut self) -> Result<Option<(Self::Seed, Reason)>, Error>;
    /// After a valid tiling: the (5) repair to try next, or the end. `stats`
    /// are those of the run so far (a method may go back to earlier ones).
    fn cut_ratio_repair(&mut self, stats: &mut RunStats) -> CutRatioStep<Self::Seed>;
    /// Makes `seed` a seed; growth restarts from the changed state.
    fn add_seed(&mut self, seed: Self::Seed);
}

/// Restarts until the tiling is valid and (5) repaired as far as the method
/// goes, one seed per restart.
pub fn run<R: Restarts>(
    method: &mut R,
    stats: &mut RunStats,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<(), Error> {
    loop {
        if method.progress_due() {
            let r = stats.restarts as f32;
            progress(0.05 + 0.85 * r / (r + 100.0), R::STAGE);
        }
        let (seed, why) = match method.violation()? {
            Some(found) => found,
            None => match method.cut_ratio_repair(stats) {
                CutRatioStep::Repair(seed) => (seed, Reason::CutRatio),
                CutRatioStep::Done { failures } => {
                    stats.cut_ratio_violations = failures as u32;
                    return Ok(());
                }
            },
        };
        why.count(stats);
        method.add_seed(seed);
    }
}

/// Of `candidates` (vertex or face indices), the one farthest from its
/// tile's seed by `dist`; ties go to the smaller index.
pub fn farthest(
    candidates: impl Iterator<Item = usize>,
    dist: impl Fn(usize) -> f64,
) -> Option<usize> {
    candidates.max_by(|&a, &b| dist(a).total_cmp(&dist(b)).then(b.cmp(&a)))
}

/// The elements a method seeds (vertices or faces, by index), as
/// [`seed_in_tiles`] sees them.
pub trait Elements {
    /// Number of elements.
    fn count(&self) -> usize;
    /// Whether element `x` is a seed.
    fn is_seed(&self, x: usize) -> bool;
    /// Distance of `x` from its tile's seed.
    fn dist(&self, x: usize) -> f64;
    /// The tile of `x`.
    fn tile(&self, x: usize) -> TileId;
    /// The component of `x`.
    fn component(&self, x: usize) -> ComponentId;
    /// The component of tile `t`'s seed.
    fn seed_component(&self, t: TileId) -> ComponentId;
    /// The elements of `tiles`, in any order; by default found by looking at
    /// every element (a method that can find them from their seeds, in time
    /// proportional to the tiles, says so).
    fn of_tiles(&self, tiles: &[TileId]) -> Vec<usize>
    where
        Self: Sized,
    {
        every_of_tiles(self, tiles)
    }
    /// The elements of the components of `tiles`' seeds, in any order; by
    /// default found by looking at every element.
    fn of_seed_components(&self, tiles: &[TileId]) -> Vec<usize>
    where
        Self: Sized,
    {
        every_of_seed_components(self, tiles)
    }
}

/// [`Elements::of_tiles`] by a look at every element, in index order.
pub fn every_of_tiles(e: &impl Elements, tiles: &[TileId]) -> Vec<usize> {
    (0..e.count())
        .filter(|&x| tiles.contains(&e.tile(x)))
        .collect()
}

/// [`Elements::of_seed_components`] by a look at every element, in index
/// order.
pub fn every_of_seed_components(e: &impl Elements, tiles: &[TileId]) -> Vec<usize> {
    let comps: Vec<ComponentId> = tiles.iter().map(|&t| e.seed_component(t)).collect();
    (0..e.count())
        .filter(|&x| comps.contains(&e.component(x)))
        .collect()
}

/// The non-seed element of `tiles` farthest from its seed; failing that, of
/// their components; `None` when every element there is a seed.
pub fn seed_in_tiles(e: &impl Elements, tiles: &[TileId]) -> Option<usize> {
    let dist = |x: usize| e.dist(x);
    // The order of the candidates does not matter: `farthest` breaks ties.
    farthest(
        e.of_tiles(tiles).into_iter().filter(|&x| !e.is_seed(x)),
        dist,
    )
    .or_else(|| {
        farthest(
            e.of_seed_components(tiles)
                .into_iter()
                .filter(|&x| !e.is_seed(x)),
            dist,
        )
    })
}

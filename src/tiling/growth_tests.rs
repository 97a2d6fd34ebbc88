//! The growth's restarts against the paper's literal restart: regrowing from
//! scratch after every new seed.

use super::Growth;
use crate::connectivity::Connectivity;
use crate::ids::VertexId;
use crate::mesh::TriMesh;
use crate::shapes;
use crate::tiling::{ring_weights, tile, Options};
use crate::validate::validate;

fn meshes() -> Vec<(&'static str, TriMesh)> {
    vec![
        ("torus(40,16)", shapes::torus(40, 16, 1.0, 0.35)),
        ("genus(3,2)", shapes::genus(3, 2)),
        ("klein(30,16)", shapes::klein_bottle(30, 16)),
        (
            "jittered icosphere(3)",
            shapes::jitter(&shapes::icosphere(3), 0.3, 4),
        ),
        ("disc_with_holes(5)", shapes::disc_with_holes(5)),
        ("moebius(40,3)", shapes::moebius(40, 3)),
        ("cylinder(24,10)", shapes::cylinder(24, 10)),
        ("eck_failure", shapes::eck_failure()),
        // Every vertex on the boundary; two poles of high valence; holes
        // and floating parts; separate triangles.
        ("strip(60,1)", shapes::strip(60, 1)),
        ("double_cone(300)", shapes::double_cone(300)),
        ("scan_like(40,8,4)", shapes::scan_like(40, 8, 4, 1)),
        ("triangle_soup(30)", shapes::triangle_soup(30, 1)),
    ]
}

/// Each mesh's connectivity and edge lengths, what a growth runs on.
fn growth_inputs() -> Vec<(&'static str, Connectivity, Vec<f64>)> {
    meshes()
        .into_iter()
        .map(|(name, m)| {
            let conn = validate(&m).unwrap();
            let w = ring_weights(&conn, &m.positions);
            (name, conn, w)
        })
        .collect()
}

/// The incremental, lazy growth chooses the very same seeds in the same
/// order as regrowing from scratch after every new seed and stopping at the
/// first violation, so its tile counts are the paper's: from three first
/// seeds on every mesh.
#[test]
fn restarts_choose_the_same_seeds_as_regrowing_from_scratch() {
    for (name, conn, w) in growth_inputs() {
        let n = conn.vertex_count();
        for first in [0, n / 3, 2 * n / 3] {
            let first = vec![VertexId::from(first)];
            let mut inc = Growth::new(&conn, &w);
            inc.add_seeds(&first);
            grow_valid(&mut inc);
            let mut seeds = first.clone();
            loop {
                let mut g = Growth::new(&conn, &w);
                g.add_seeds(&seeds);
                match g.first_violation() {
                    Some((v, _)) => seeds.push(v),
                    None => {
                        assert_eq!(g.labels(), inc.labels(), "{name}");
                        break;
                    }
                }
            }
            assert_eq!(
                inc.seeds(),
                &seeds[..],
                "{name}: the restarts chose other seeds"
            );
        }
    }
}

/// Where growth stops, the violations filed are those recomputed from the
/// state for every vertex the events have reached (its key before the next
/// event's), the violators' set is the filed violations, and the violation
/// found is the first of them in pop order.
#[test]
fn filed_violations_are_those_recomputed() {
    for (name, conn, w) in growth_inputs() {
        let n = conn.vertex_count();
        for first in [0, n / 3, 2 * n / 3] {
            let mut g = Growth::new(&conn, &w);
            g.add_seeds(&[VertexId::from(first)]);
            let mut restarts = 0;
            loop {
                let found = g.first_violation();
                let next = g.next_event();
                let reached = |g: &Growth, u: usize| {
                    next.is_none_or(|e| super::key(g.node[u].dist, u as u32) < e)
                };
                for u in (0..n).filter(|&u| reached(&g, u)) {
                    assert_eq!(
                        g.violation[u],
                        g.compute_violation(u),
                        "{name} from {first}: vertex {u} after restart {restarts}"
                    );
                }
                let first_found = (0..n)
                    .filter(|&u| reached(&g, u) && g.violation[u].is_some())
                    .min_by_key(|&u| super::key(g.node[u].dist, u as u32));
                assert_eq!(
                    found.map(|(v, _)| v.idx()),
                    first_found,
                    "{name} from {first}: the violation found after restart {restarts}"
                );
                let mut got: Vec<u32> = g.violators.iter().map(|&(_, u)| u).collect();
                let mut want: Vec<u32> = (0..n as u32)
                    .filter(|&u| g.violation[u as usize].is_some())
                    .collect();
                got.sort_unstable();
                want.sort_unstable();
                assert_eq!(
                    got, want,
                    "{name} from {first}: violators after restart {restarts}"
                );
                match found {
                    Some((v, _)) => g.add_seeds(&[v]),
                    None => break,
                }
                restarts += 1;
            }
        }
    }
}

/// Restarts from every violation until there is none.
fn grow_valid(g: &mut Growth) {
    while let Some((v, _)) = g.first_violation() {
        g.add_seeds(&[v]);
    }
}

/// Opens a trial, adds `count` seeds where `pick` says (each followed by
/// its restarts) and undoes it.
fn undone_trial(g: &mut Growth, count: usize, pick: &mut impl FnMut(&Growth) -> VertexId) {
    g.checkpoint();
    for _ in 0..count {
        let v = pick(g);
        g.add_seeds(&[v]);
        grow_valid(g);
    }
    let mut relabelled = Vec::new();
    g.undo(&mut relabelled);
}

/// What a growth state is: tiles, distances (bits), parents, settled
/// flags, violations and seeds.
type Snapshot = (
    Vec<crate::ids::TileId>,
    Vec<u64>,
    Vec<VertexId>,
    Vec<bool>,
    Vec<Option<super::Violation>>,
    Vec<VertexId>,
);

fn snapshot(g: &Growth) -> Snapshot {
    (
        g.label.clone(),
        g.node.iter().map(|n| n.dist.to_bits()).collect(),
        g.node.iter().map(|n| n.parent).collect(),
        g.node.iter().map(|n| n.settled).collect(),
        g.violation.clone(),
        g.seeds.clone(),
    )
}

/// A trial undone from its log (seeds added anywhere, each followed by its
/// restarts) leaves exactly the state of its checkpoint, and growth goes on
/// from there as from scratch: three trials on every mesh from a complete
/// growth, three from the middle of one.
#[test]
fn undo_returns_to_the_checkpoint() {
    for (name, conn, w) in growth_inputs() {
        let n = conn.vertex_count();
        let mut rng = crate::rng::SplitMix64(7);
        let mut pick = |g: &Growth| loop {
            let v = VertexId::from(rng.below(n));
            if !g.is_seed(v) {
                return v;
            }
        };
        let mut g = Growth::new(&conn, &w);
        g.add_seeds(&[VertexId(0)]);
        grow_valid(&mut g);
        for trial in 0..3 {
            let before = snapshot(&g);
            undone_trial(&mut g, 3, &mut pick);
            assert!(g.first_violation().is_none(), "{name}: trial {trial}");
            assert!(snapshot(&g) == before, "{name}: trial {trial} not undone");
            let v = pick(&g);
            g.add_seeds(&[v]);
            grow_valid(&mut g);
            let mut scratch = Growth::new(&conn, &w);
            scratch.add_seeds(g.seeds());
            assert!(scratch.first_violation().is_none(), "{name}: trial {trial}");
            assert_eq!(scratch.labels(), g.labels(), "{name}: after trial {trial}");
        }
        // A checkpoint in the middle of growth, with events pending (a new
        // seed's, vertices queued to be looked at again): undone, growth
        // finishes as from scratch with the seeds of then.
        for trial in 0..3 {
            let v = pick(&g);
            g.add_seeds(&[v]);
            let _ = g.first_violation();
            let seeds = g.seeds().to_vec();
            undone_trial(&mut g, 2, &mut pick);
            assert_eq!(g.seeds(), &seeds[..], "{name}: mid-growth trial {trial}");
            let mut scratch = Growth::new(&conn, &w);
            scratch.add_seeds(&seeds);
            let (a, b) = (g.first_violation(), scratch.first_violation());
            assert_eq!(a, b, "{name}: mid-growth trial {trial}: first violation");
            grow_valid(&mut g);
            grow_valid(&mut scratch);
            assert_eq!(
                g.seeds(),
                scratch.seeds(),
                "{name}: mid-growth trial {trial}"
            );
            assert_eq!(
                g.labels(),
                scratch.labels(),
                "{name}: mid-growth trial {trial}"
            );
        }
    }
}

/// The whole tiler's incremental restarts (with the repairs and the
/// farthest-point seeds) leave exactly the labelling that one growth from
/// scratch with the final seeds gives.
#[test]
fn incremental_growth_equals_growth_from_scratch() {
    for (name, m) in meshes() {
        for (seed, target_tiles) in [(0, 0), (7, 5), (123, 17)] {
            let opts = Options::default()
                .with_seed(seed)
                .with_target_tiles(target_tiles);
            let t = tile(&m, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
            let conn = validate(&m).unwrap();
            let w = ring_weights(&conn, &m.positions);
            let mut g = Growth::new(&conn, &w);
            g.add_seeds(&t.seeds.vertices());
            assert!(
                g.first_violation().is_none(),
                "{name} {opts:?}: from scratch a vertex violates (1) or (2)"
            );
            assert_eq!(
                g.labels(),
                &t.vertex_tile[..],
                "{name} {opts:?}: labels differ"
            );
        }
    }
}

/// The edge lengths computed in parts (one per thread) are those of one
/// pass, to the bit.
#[test]
fn ring_weights_in_parts_are_those_of_one_pass() {
    for (name, m) in meshes() {
        let conn = validate(&m).unwrap();
        let bits = |w: Vec<f64>| w.into_iter().map(f64::to_bits).collect::<Vec<_>>();
        let one = bits(crate::parallel::with_parts(1, || {
            ring_weights(&conn, &m.positions)
        }));
        for parts in 2..5 {
            let split = crate::parallel::with_parts(parts, || ring_weights(&conn, &m.positions));
            assert_eq!(bits(split), one, "{name} in {parts} parts");
        }
    }
}

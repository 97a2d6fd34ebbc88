//! The Voronoi property itself, against an oracle: every vertex lies in the
//! tile of a nearest seed (ties aside), by a plain Dijkstra written apart from
//! the tiler's growth (`vtile_shapes::dijkstra`).
//!
//! The check: the distance from a vertex to the seed of its own tile, walking
//! only vertices of that tile, equals its distance to the nearest seed of all.
//! A shortest path from the nearest seed stays inside a Voronoi cell, so equal
//! distances mean the tile is a Voronoi cell; a tie is allowed to go either way.
mod common;
use common::{random_mesh, Rng};
use vtile::{tile, Options, TileId, TriMesh};
use vtile_shapes::dijkstra::Graph;

/// The vertices that are not in the tile of a nearest seed, with both distances.
fn voronoi_violations(mesh: &TriMesh, vertex_tile: &[TileId], seeds: &[u32]) -> Vec<String> {
    let graph = Graph::new(mesh);
    let nearest = graph.distances(seeds, |_| true);
    let mut own = vec![f64::INFINITY; mesh.positions.len()];
    for (t, &s) in seeds.iter().enumerate() {
        let d = graph.distances(&[s], |w| vertex_tile[w as usize].0 == t as u32);
        for (v, &dv) in d.iter().enumerate() {
            if vertex_tile[v].0 == t as u32 {
                own[v] = dv;
            }
        }
    }
    let scale = mesh
        .positions
        .iter()
        .fold(0.0f64, |m, p| m.max(p.abs().max_element()))
        .max(f64::MIN_POSITIVE);
    let referenced: Vec<bool> = {
        let mut r = vec![false; mesh.positions.len()];
        mesh.triangles
            .iter()
            .flatten()
            .for_each(|&v| r[v as usize] = true);
        r
    };
    (0..mesh.positions.len())
        .filter(|&v| referenced[v])
        .filter(|&v| !(own[v] <= nearest[v] * (1.0 + 1e-9) + 1e-12 * scale))
        .map(|v| {
            format!(
                "vertex {v}: {} in its tile, {} to the nearest seed",
                own[v], nearest[v]
            )
        })
        .collect()
}

fn check(name: &str, mesh: &TriMesh, options: &Options) {
    let t = tile(mesh, options).unwrap_or_else(|e| panic!("{name}: {e}"));
    let seeds: Vec<u32> = t.seeds.vertices().iter().map(|s| s.0).collect();
    let bad = voronoi_violations(mesh, &t.vertex_tile, &seeds);
    assert!(
        bad.is_empty(),
        "{name} {options:?}: {} vertices outside the tile of a nearest seed, first: {}",
        bad.len(),
        bad[0]
    );
}

#[test]
fn every_vertex_is_in_the_tile_of_a_nearest_seed() {
    let cases = common::env_u64("VTILE_CASES", 200);
    let mut rng = Rng::new(2024);
    for _ in 0..cases {
        let (name, m) = random_mesh(&mut rng);
        let opts = Options::default()
            .with_seed(rng.next())
            .with_target_tiles(rng.range(0, 30))
            .with_cut_ratio([0.0, 0.1, 0.2][rng.below(3) as usize]);
        check(&name, &m, &opts);
    }
}

/// The oracle itself is not blind: moving one vertex into a neighbouring
/// tile is seen.
#[test]
fn the_oracle_sees_a_vertex_in_the_wrong_tile() {
    let m = vtile_shapes::torus(40, 16, 1.0, 0.35);
    let t = tile(&m, &Options::default().with_target_tiles(8)).unwrap();
    let seeds: Vec<u32> = t.seeds.vertices().iter().map(|s| s.0).collect();
    assert!(voronoi_violations(&m, &t.vertex_tile, &seeds).is_empty());
    // A seed's ring neighbour moved to another tile: it cannot be nearer to
    // that tile's seed, and the tile it left lost a shortest path.
    let s = seeds[0] as usize;
    let w = m
        .triangles
        .iter()
        .find(|tr| tr.contains(&(s as u32)))
        .map(|tr| *tr.iter().find(|&&x| x as usize != s).unwrap())
        .unwrap() as usize;
    let mut labels = t.vertex_tile.clone();
    labels[w] = TileId(1);
    assert!(!voronoi_violations(&m, &labels, &seeds).is_empty());
}

//! Benchmark: the whole pipeline against its yardstick, one bare multi-source
//! Dijkstra pass over the same mesh, measured in one run.
//!
//! `cargo run --release --example bench [-- MESH_SCALE]` prints, per mesh,
//! the time of each and their ratio.
use vtile_cli::meshio;

use std::time::Instant;
use vtile::{tile, Options, TriMesh};
use vtile_shapes::{self as shapes, dijkstra::Graph};

fn bench(name: &str, m: &TriMesh, opts: &Options) {
    let graph = Graph::new(m);
    // The yardstick: the best of three bare passes from one source.
    let mut bare = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        let d = graph.distances(&[0], |_| true);
        std::hint::black_box(d);
        bare = bare.min(t.elapsed().as_secs_f64());
    }
    let t = Instant::now();
    let r = tile(m, opts).unwrap();
    let total = t.elapsed().as_secs_f64();
    let s = &r.stats;
    println!(
        "{name}: {} triangles, {} tiles, {} restarts | bare Dijkstra {:.0} ms | pipeline {:.0} ms = {:.1}x (connectivity {:.1}x, tiling {:.1}x, base {:.2}x, retriangulation {:.1}x)",
        m.triangles.len(),
        s.tiles,
        s.restarts,
        bare * 1e3,
        total * 1e3,
        total / bare,
        s.ms_connectivity / 1e3 / bare,
        s.ms_tiling / 1e3 / bare,
        s.ms_base_mesh / 1e3 / bare,
        s.ms_retriangulate / 1e3 / bare,
    );
}

fn main() {
    let scale: u32 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let torus = shapes::torus(1000 * scale, 500 * scale, 1.0, 0.35);
    bench("torus", &torus, &Options::default());
    bench(
        "torus, 500 tiles",
        &torus,
        &Options::default().with_target_tiles(500),
    );
    let g = shapes::jitter(&shapes::genus(4, 60 * scale), 0.2, 1);
    bench("genus 4 (jittered)", &g, &Options::default());
    // A real mesh made large: the horse of ../shared/meshes, subdivided 4-to-1 twice.
    let horse = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/meshes/cyberware_horse.ply");
    match meshio::read_mesh(&horse) {
        Ok(l) => {
            let big = shapes::subdivide_midpoint(&shapes::subdivide_midpoint(&l.mesh));
            bench("horse, subdivided twice", &big, &Options::default());
            bench(
                "horse, subdivided twice, 200 tiles",
                &big,
                &Options::default().with_target_tiles(200),
            );
        }
        Err(e) => println!("horse skipped: {e}"),
    }
    let mut s = shapes::icosphere(9);
    s = shapes::jitter(&s, 0.1, 2);
    bench("icosphere(9) jittered", &s, &Options::default());
}

//! Benchmark: the whole pipeline (tiling and verification, as the command
//! line runs it without file I/O) against its yardstick, one bare
//! multi-source Dijkstra pass over the same mesh, measured in one run.
//!
//! `cargo run --release --example bench [-- CASE...]` runs the named cases
//! (all when none is named; `--list` lists them) and prints one table row
//! per case: times per stage, their ratio to the bare pass, restarts, the
//! time to the first complete growth and check and the microseconds per
//! restart after it, and peak heap bytes per triangle of both.
//!
//! The bare pass is what any tiler must at least do: build a plain CSR
//! adjacency from the triangles (sort and deduplicate each vertex's
//! neighbours), weigh its edges, and run one multi-source Dijkstra from the
//! tiling's seeds. Its memory is the positions, triangles, CSR graph,
//! weights and distances. Memory is counted by a global allocator wrapper:
//! the peak of live heap bytes during each part, plus the input mesh
//! (leaving out the tiler's memory probe, a page-aligned reservation that is
//! never touched).
use vtile_cli::meshio;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::Instant;
use vtile::{tile, tile_verified, Options, TriMesh};
use vtile_shapes::{self as shapes, dijkstra::Graph};

/// Counts live heap bytes and their peak.
struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        // SAFETY: forwarded to the system allocator with the same layout.
        let p = unsafe { System.alloc(l) };
        // Page-aligned blocks are the tiler's memory probe, never touched.
        if !p.is_null() && l.align() < 4096 {
            let now = LIVE.fetch_add(l.size(), Relaxed) + l.size();
            PEAK.fetch_max(now, Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: `p` came from `alloc` with this layout.
        unsafe { System.dealloc(p, l) };
        if l.align() < 4096 {
            LIVE.fetch_sub(l.size(), Relaxed);
        }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        // SAFETY: as for `alloc` and `dealloc`.
        let q = unsafe { System.realloc(p, l, new) };
        if !q.is_null() && l.align() < 4096 {
            if new >= l.size() {
                let now = LIVE.fetch_add(new - l.size(), Relaxed) + new - l.size();
                PEAK.fetch_max(now, Relaxed);
            } else {
                LIVE.fetch_sub(l.size() - new, Relaxed);
            }
        }
        q
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A result of [`measure`] and what it took.
struct Measured<T> {
    value: T,
    seconds: f64,
    /// Peak heap bytes above the bytes live before.
    peak_bytes: usize,
}

/// Runs `f`, measuring its time and peak heap bytes.
fn measure<T>(f: impl FnOnce() -> T) -> Measured<T> {
    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
    let t = Instant::now();
    let value = f();
    let seconds = t.elapsed().as_secs_f64();
    Measured {
        value,
        seconds,
        peak_bytes: PEAK.load(Relaxed) - base,
    }
}

/// The yardstick: plain CSR adjacency, edge lengths, one multi-source
/// Dijkstra (`vtile_shapes::dijkstra`, written apart from the tiler).
/// Returns (seconds for the CSR build, seconds for the pass).
fn bare_pass(m: &TriMesh, sources: &[u32]) -> (f64, f64) {
    let t = Instant::now();
    let graph = Graph::new(m);
    let csr = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let dist = graph.distances(sources, |_| true);
    std::hint::black_box(&dist);
    (csr, t.elapsed().as_secs_f64())
}

struct Row {
    name: String,
    triangles: usize,
    tiles: u32,
    restarts: u32,
    bare_ms: f64,
    csr_ms: f64,
    conn_ms: f64,
    edges_ms: f64,
    tiling_ms: f64,
    first_check_ms: f64,
    later_restarts: u32,
    rest_ms: f64,
    verify_ms: f64,
    total_ms: f64,
    bare_bytes: usize,
    bytes: usize,
    tile_bytes: usize,
    verified: bool,
}

fn bench(name: &str, m: &TriMesh, opts: &Options) -> Row {
    let mesh_bytes = m.positions.len() * 24 + m.triangles.len() * 12;
    // Best of three, as the bare pass below (a process's first run also
    // pays for first touching fresh memory, the yardstick's too): each
    // stage's time and the total are their best over the runs, the peak
    // memory the largest.
    let mut runs = Vec::new();
    let mut bytes = 0;
    for _ in 0..3 {
        let Measured {
            value: (tiling, report),
            seconds,
            peak_bytes,
        } = measure(|| tile_verified(m, opts, &mut |_, _| {}).expect("tiling failed"));
        bytes = bytes.max(peak_bytes);
        runs.push((seconds, tiling.stats.clone(), report));
    }
    let best = |f: &dyn Fn(&(f64, vtile::RunStats, vtile::Report)) -> f64| {
        runs.iter().map(f).fold(f64::INFINITY, f64::min)
    };
    let total = best(&|r| r.0);
    let verify_s = best(&|r| r.2.ms) / 1e3;
    let mut s = runs[0].1.clone();
    s.ms_connectivity = best(&|r| r.1.ms_connectivity);
    s.ms_edges = best(&|r| r.1.ms_edges);
    s.ms_tiling = best(&|r| r.1.ms_tiling);
    s.ms_first_check = best(&|r| r.1.ms_first_check);
    let rest_ms = best(&|r| r.1.ms_base_mesh + r.1.ms_retriangulate);
    let report = runs.swap_remove(0).2;
    // Again, apart: the tiler's own peak.
    let Measured {
        value: tiling,
        peak_bytes: tile_bytes,
        ..
    } = measure(|| tile(m, opts).expect("tiling failed"));
    let seeds: Vec<u32> = tiling.seeds.vertices().iter().map(|v| v.0).collect();
    drop(tiling);
    // The yardstick, best of three.
    let mut bare = f64::INFINITY;
    let mut csr_best = f64::INFINITY;
    let mut bare_bytes = 0;
    for _ in 0..3 {
        let run = measure(|| bare_pass(m, &seeds));
        let (csr, pass) = run.value;
        bare = bare.min(csr + pass);
        csr_best = csr_best.min(csr);
        bare_bytes = run.peak_bytes;
    }
    Row {
        name: name.into(),
        triangles: m.triangles.len(),
        tiles: s.tiles,
        restarts: s.restarts,
        bare_ms: bare * 1e3,
        csr_ms: csr_best * 1e3,
        conn_ms: s.ms_connectivity,
        edges_ms: s.ms_edges,
        tiling_ms: s.ms_tiling,
        first_check_ms: s.ms_first_check,
        later_restarts: s.restarts - s.restarts_first_check,
        rest_ms,
        verify_ms: verify_s * 1e3,
        total_ms: total * 1e3,
        bare_bytes: bare_bytes + mesh_bytes,
        bytes: bytes + mesh_bytes,
        tile_bytes: tile_bytes + mesh_bytes,
        verified: report.is_ok(),
    }
}

fn print_header() {
    println!(
        "| case | triangles | tiles | restarts | bare pass ms | CSR ms | connectivity ms (×) | edges beside ms | connectivity / CSR | tiling ms (×) | base+retri ms (×) | verify ms (×) | total ms (×) | first check ms | µs per later restart | bare B/tri | tiler B/tri | B/tri (×) | verified |"
    );
    println!(
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
}

fn print_row(r: &Row) {
    let x = |ms: f64| format!("{:.0} ({:.1}×)", ms, ms / r.bare_ms);
    let per_tri = |b: usize| b as f64 / r.triangles as f64;
    println!(
        "| {} | {} | {} | {} | {:.0} | {:.0} | {} | {:.0} | {:.1} | {} | {} | {} | {} | {:.0} | {} | {:.0} | {:.0} | {:.0} ({:.1}×) | {} |",
        r.name,
        r.triangles,
        r.tiles,
        r.restarts,
        r.bare_ms,
        r.csr_ms,
        x(r.conn_ms),
        r.edges_ms,
        r.conn_ms / r.csr_ms,
        x(r.tiling_ms),
        x(r.rest_ms),
        x(r.verify_ms),
        x(r.total_ms),
        r.first_check_ms,
        if r.later_restarts > 0 {
            format!(
                "{:.0}",
                (r.tiling_ms - r.first_check_ms) * 1e3 / r.later_restarts as f64
            )
        } else {
            "-".into()
        },
        per_tri(r.bare_bytes),
        per_tri(r.tile_bytes),
        per_tri(r.bytes),
        r.bytes as f64 / r.bare_bytes as f64,
        if r.verified { "yes" } else { "NO" },
    );
}

const CASES: &[(&str, &str)] = &[
    ("horse", "the horse of ../shared/meshes (97 k triangles)"),
    ("horse-1.5m", "the horse subdivided 4-to-1 twice"),
    ("horse-1.5m-2000", "the same with --tiles 2000"),
    ("horse-6m", "the horse subdivided three times"),
    (
        "scan",
        "shapes::scan_like(708, 400, 150, 1): 1 M triangles, 400 holes, 150 floating parts",
    ),
    (
        "strip-10k",
        "shapes::strip(4999, 1): 10 k vertices, all on the boundary",
    ),
    (
        "strip",
        "shapes::strip(49999, 1): 100 k vertices, all on the boundary",
    ),
    (
        "cone",
        "shapes::double_cone(100000): two poles of valence 100 k",
    ),
    (
        "soup",
        "shapes::triangle_soup(400000, 1): 400 k separate triangles",
    ),
    (
        "parts",
        "16000 separate shapes::icosphere(1), all alike: 1.28 M triangles, a closed part each",
    ),
];

/// `n` copies of `part`, side by side: separate closed parts, all alike
/// (their closed cuts, until repaired, of one length).
fn parts(part: &TriMesh, n: usize) -> TriMesh {
    let mut m = TriMesh {
        positions: Vec::new(),
        triangles: Vec::new(),
    };
    for i in 0..n {
        let mut p = part.clone();
        for q in &mut p.positions {
            q.x += 3.0 * (i % 128) as f64;
            q.y += 3.0 * (i / 128) as f64;
        }
        m.append(&p);
    }
    m
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--list") {
        for (n, d) in CASES {
            println!("{n}: {d}");
        }
        return;
    }
    let unknown: Vec<&String> = args
        .iter()
        .filter(|a| !CASES.iter().any(|(n, _)| n == a))
        .collect();
    if !unknown.is_empty() {
        eprintln!("unknown cases {unknown:?}; --list lists them");
        std::process::exit(2);
    }
    let want = |n: &str| args.is_empty() || args.iter().any(|a| a == n);
    let horse_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/meshes/cyberware_horse.ply");
    let horse = if ["horse", "horse-1.5m", "horse-1.5m-2000", "horse-6m"]
        .iter()
        .any(|n| want(n))
    {
        match meshio::read_mesh(&horse_path) {
            Ok(l) => Some(l.mesh),
            Err(e) => {
                println!("horse cases skipped: {} ({e})", horse_path.display());
                None
            }
        }
    } else {
        None
    };
    print_header();
    let default = Options::default();
    let run = |name: &str, m: &TriMesh, o: &Options| {
        let r = bench(name, m, o);
        print_row(&r);
    };
    if let Some(h) = &horse {
        if want("horse") {
            run("horse", h, &default);
        }
        if want("horse-1.5m") || want("horse-1.5m-2000") || want("horse-6m") {
            let big = shapes::subdivide_midpoint(&shapes::subdivide_midpoint(h));
            if want("horse-1.5m") {
                run("horse-1.5m", &big, &default);
            }
            if want("horse-1.5m-2000") {
                let o = Options::default().with_target_tiles(2000);
                run("horse-1.5m-2000", &big, &o);
            }
            if want("horse-6m") {
                let huge = shapes::subdivide_midpoint(&big);
                drop(big);
                run("horse-6m", &huge, &default);
            }
        }
    }
    if want("scan") {
        run("scan", &shapes::scan_like(708, 400, 150, 1), &default);
    }
    if want("strip-10k") {
        run("strip-10k", &shapes::strip(4999, 1), &default);
    }
    if want("strip") {
        run("strip", &shapes::strip(49999, 1), &default);
    }
    if want("cone") {
        run("cone", &shapes::double_cone(100_000), &default);
    }
    if want("soup") {
        run("soup", &shapes::triangle_soup(400_000, 1), &default);
    }
    if want("parts") {
        run("parts", &parts(&shapes::icosphere(1), 16_000), &default);
    }
}

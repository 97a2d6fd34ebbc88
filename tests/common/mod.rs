//! Shared by the integration tests: tile, then verify from the outputs alone.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use vtile::{tile, verify, Options, SplitMix64, Tiling, TriMesh};
use vtile_shapes as shapes;

/// Tiles `mesh` with `options` and asserts that the verifier accepts the result.
pub fn check(name: &str, mesh: &TriMesh, options: &Options) -> Tiling {
    let t = tile(mesh, options).unwrap_or_else(|e| panic!("{name}: tiling failed: {e}"));
    let report = verify(mesh, &t);
    assert!(report.is_ok(), "{name} ({options:?}): {report}");
    assert_eq!(t.stats.tiles as usize, t.tile_count());
    let s = &t.stats;
    assert!(
        s.restarts_first_check <= s.restarts && s.ms_first_check <= s.ms_tiling,
        "{name}: the first check's share exceeds the run: {s:?}"
    );
    t
}

/// Everything of a result but the timings.
pub fn same_output(a: &Tiling, b: &Tiling) -> bool {
    a.vertex_tile == b.vertex_tile
        && a.seeds == b.seeds
        && a.base == b.base
        && a.retriangulated == b.retriangulated
        && a.retriangulated_face_tile == b.retriangulated_face_tile
        && a.new_vertex_source == b.new_vertex_source
        && a.tile_stats == b.tile_stats
        && a.stats.restarts == b.stats.restarts
        && a.stats.restarts_first_check == b.stats.restarts_first_check
}

/// Seeded random test cases, from vtile's own generator.
pub struct Rng(SplitMix64);
impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(SplitMix64(seed))
    }
    pub fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.0.below(n as usize) as u64
    }
    pub fn range(&mut self, lo: u32, hi: u32) -> u32 {
        lo + self.below((hi - lo + 1) as u64) as u32
    }
}

/// Runs the `vtile` command line: (exit code, stdout, stderr).
pub fn vtile_cli(args: &[&str]) -> (i32, String, String) {
    // Set only for the tests of the crate that builds the executable
    // (vtile-cli); the other test crates, which compile this too, never call it.
    let Some(exe) = option_env!("CARGO_BIN_EXE_vtile") else {
        panic!("only vtile-cli's tests run the command line")
    };
    let out = std::process::Command::new(exe)
        .args(args)
        .output()
        .expect("run vtile");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A random small mesh from every generated family, and its name.
pub fn random_mesh(rng: &mut Rng) -> (String, TriMesh) {
    let k = rng.below(16);
    let (name, m) = match k {
        0 => ("icosphere".to_string(), shapes::icosphere(rng.range(0, 3))),
        1 => {
            let (r, s) = (rng.range(3, 14), rng.range(3, 24));
            (format!("uv_sphere({r},{s})"), shapes::uv_sphere(r, s))
        }
        2 => {
            let (a, b) = (rng.range(6, 40), rng.range(3, 16));
            (
                format!("torus({a},{b})"),
                shapes::torus(a, b, 1.0, 0.2 + 0.5 * rng.below(100) as f64 / 100.0),
            )
        }
        3 => {
            let (g, r) = (rng.range(2, 5), rng.range(1, 3));
            (format!("genus({g},{r})"), shapes::genus(g, r))
        }
        4 => {
            let (r, s) = (rng.range(1, 10), rng.range(3, 30));
            (format!("disc({r},{s})"), shapes::disc(r, s))
        }
        5 => {
            let (r, s) = (rng.range(1, 8), rng.range(3, 30));
            (format!("annulus({r},{s})"), shapes::annulus(r, s, 0.3, 1.0))
        }
        6 => {
            let h = rng.range(1, 9);
            (format!("disc_with_holes({h})"), shapes::disc_with_holes(h))
        }
        7 => {
            let (s, r) = (rng.range(3, 30), rng.range(1, 12));
            (format!("cylinder({s},{r})"), shapes::cylinder(s, r))
        }
        8 => {
            let (l, w) = (rng.range(1, 80), rng.range(1, 3));
            (format!("strip({l},{w})"), shapes::strip(l, w))
        }
        9 => {
            let (s, w) = (rng.range(6, 60), rng.range(1, 5));
            (format!("moebius({s},{w})"), shapes::moebius(s, w))
        }
        10 => {
            let (u, v) = (rng.range(6, 40), rng.range(6, 24));
            (format!("klein_bottle({u},{v})"), shapes::klein_bottle(u, v))
        }
        11 => ("tetrahedron".to_string(), shapes::tetrahedron()),
        12 => ("single_triangle".to_string(), shapes::single_triangle()),
        13 => ("eck_failure".to_string(), shapes::eck_failure()),
        14 => {
            let mut m = shapes::torus(rng.range(6, 20), rng.range(3, 8), 1.0, 0.3);
            m.append(&shapes::disc(rng.range(1, 5), rng.range(3, 12)));
            m.append(&shapes::icosphere(rng.range(0, 2)));
            ("torus+disc+icosphere".to_string(), m)
        }
        _ => {
            let (nx, ny) = (rng.range(2, 20), rng.range(2, 20));
            (
                format!("grid({nx},{ny})"),
                shapes::grid_with_holes(nx, ny, &[]),
            )
        }
    };
    if rng.below(2) == 0 {
        let amount = rng.below(40) as f64 / 100.0;
        let s = rng.next();
        (
            format!("jitter({name}, {amount})"),
            shapes::jitter(&m, amount, s),
        )
    } else {
        (name, m)
    }
}

/// Whether each vertex is on the boundary (on an edge of one triangle only),
/// from the triangles alone.
pub fn boundary_vertices(mesh: &TriMesh) -> Vec<bool> {
    let mut edges: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    edges.sort_unstable();
    let mut boundary = vec![false; mesh.positions.len()];
    for (i, e) in edges.iter().enumerate() {
        let twin = (i > 0 && edges[i - 1] == *e) || edges.get(i + 1) == Some(e);
        if !twin {
            boundary[e.0 as usize] = true;
            boundary[e.1 as usize] = true;
        }
    }
    boundary
}

/// Every generated family, once, with its name.
pub fn families() -> Vec<(&'static str, TriMesh)> {
    let mut several = shapes::torus(24, 10, 1.0, 0.3);
    several.append(&shapes::disc(4, 16));
    several.append(&shapes::moebius(30, 3));
    several.append(&shapes::tetrahedron());
    vec![
        ("icosphere(3)", shapes::icosphere(3)),
        ("uv_sphere(12,40)", shapes::uv_sphere(12, 40)),
        ("torus(48,24)", shapes::torus(48, 24, 1.0, 0.4)),
        ("thin torus(80,6)", shapes::torus(80, 6, 1.0, 0.05)),
        ("genus(2,3)", shapes::genus(2, 3)),
        ("genus(3,2)", shapes::genus(3, 2)),
        ("genus(4,2)", shapes::genus(4, 2)),
        ("genus(5,2)", shapes::genus(5, 2)),
        ("disc(10,32)", shapes::disc(10, 32)),
        ("annulus(6,40)", shapes::annulus(6, 40, 0.3, 1.0)),
        ("disc_with_holes(12)", shapes::disc_with_holes(12)),
        ("cylinder(30,20)", shapes::cylinder(30, 20)),
        ("strip(200,1)", shapes::strip(200, 1)),
        ("strip(60,3)", shapes::strip(60, 3)),
        ("moebius(80,4)", shapes::moebius(80, 4)),
        ("klein_bottle(40,20)", shapes::klein_bottle(40, 20)),
        ("several components", several),
        ("single_triangle", shapes::single_triangle()),
        ("tetrahedron", shapes::tetrahedron()),
        ("eck_failure", shapes::eck_failure()),
        ("demo", shapes::demo()),
    ]
}

/// The valid meshes of `../shared/meshes` (see its MANIFEST.md).
pub const VALID_SHARED_MESHES: &[&str] = &[
    "hoppe_mechpart_coarse.ply",
    "gc_cat_head.obj",
    "gc_moebius_tri.off",
    "libigl_3holes.off",
    "hoppe_mechpart.ply",
    "libigl_fertility.off",
    "ajc_rocker_arm.obj",
    "libigl_beetle.off",
    "stanford_bun_zipper.ply",
    "hoppe_bunny_holefilled.ply",
    "cyberware_horse.ply",
];

/// `../shared/meshes` beside the repository, or `None` with a message saying
/// the tests that need it are skipped (a user's clone has no `../shared`).
pub fn shared_meshes() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|d| d.join("Cargo.lock").is_file())
        .expect("the workspace root holds Cargo.lock");
    let d = root.join("../shared/meshes");
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!(
            "skipped: {} not found (it is only present in vtile's own workspace)",
            d.display()
        );
        None
    }
}

/// The number in environment variable `name` (`VTILE_CASES` for longer
/// random runs, `VTILE_RNG` for other cases), or `default`.
pub fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Random tiling options: a seed, no target or 1 to 40 tiles, cut ratio 0,
/// 0.1 or 0.2.
pub fn random_options(rng: &mut Rng) -> Options {
    Options::default()
        .with_seed(rng.next())
        .with_target_tiles(if rng.below(2) == 0 {
            0
        } else {
            rng.range(1, 40)
        })
        .with_cut_ratio([0.0, 0.1, 0.2][rng.below(3) as usize])
}

/// FNV-1a over 64-bit words: the fingerprints of tests/tiling.rs,
/// tests/face_based.rs and tests/param.rs (outputs that must stay
/// bit-identical through refactors).
pub struct Fnv(pub u64);
impl Fnv {
    pub fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    pub fn eat(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    pub fn f(&mut self, x: f64) {
        self.eat(x.to_bits());
    }
}

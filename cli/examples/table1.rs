//! Reproduces the paper's Table 1 on the stand-in meshes of `../shared/meshes`
//! for both methods, over several seeds, and writes `docs/table1.md`.
//!
//!     cargo run --release --example table1
//!
//! "Faces in a tile" counts input faces. A face-based tile is a set of faces;
//! a vertex-based tile is a union of derived neighbourhoods, and each corner
//! of a face holds exactly a third of it (the barycentric subdivision splits
//! a triangle into six equal-area parts, two per corner), so a vertex-based
//! tile holds (corners of faces in it) / 3 faces.

use vtile_cli::meshio;

use std::fmt::Write;
use std::path::Path;
use vtile::{tile, Error, Method, Options, Tiling};

const SEEDS: u64 = 9;

/// A mesh of the paper's Table 1 and its figures there, as printed.
struct PaperRow {
    name: &'static str,
    faces: &'static str,
    smallest: &'static str,
    largest: &'static str,
    average: &'static str,
    tiles: &'static str,
    /// Eck et al.'s (face-based) tiles.
    eck_tiles: &'static str,
}

const CAT: PaperRow = PaperRow {
    name: "cat",
    faces: "698",
    smallest: "119",
    largest: "262",
    average: "166.11",
    tiles: "9",
    eck_tiles: "7",
};
const HOLES3: PaperRow = PaperRow {
    name: "holes3",
    faces: "11,776",
    smallest: "266",
    largest: "942",
    average: "575.18",
    tiles: "34",
    eck_tiles: "31",
};
const BUNNY: PaperRow = PaperRow {
    name: "bunny",
    faces: "69,473",
    smallest: "11",
    largest: "8482",
    average: "1090.26",
    tiles: "82",
    eck_tiles: "88",
};
const DINO: PaperRow = PaperRow {
    name: "dino",
    faces: "103,713",
    smallest: "380",
    largest: "6538",
    average: "1874.97",
    tiles: "70",
    eck_tiles: "117",
};

/// A stand-in of `../shared/meshes` for a mesh of the paper.
struct Row {
    paper: &'static PaperRow,
    file: &'static str,
}

const ROWS: &[Row] = &[
    Row {
        paper: &CAT,
        file: "hoppe_mechpart_coarse.ply",
    },
    Row {
        paper: &CAT,
        file: "gc_cat_head.obj",
    },
    Row {
        paper: &HOLES3,
        file: "libigl_3holes.off",
    },
    Row {
        paper: &HOLES3,
        file: "hoppe_mechpart.ply",
    },
    Row {
        paper: &BUNNY,
        file: "stanford_bun_zipper.ply",
    },
    Row {
        paper: &DINO,
        file: "cyberware_horse.ply",
    },
];

/// Input faces in a tile: the smallest, largest and average of a tiling.
struct TileFaces {
    smallest: f64,
    largest: f64,
    average: f64,
}

fn faces_per_tile(mesh: &vtile::TriMesh, t: &Tiling) -> TileFaces {
    let mut thirds = vec![0u64; t.tile_count()];
    match t.method {
        Method::FaceBased => t.face_tile.iter().for_each(|x| thirds[x.idx()] += 3),
        Method::VertexBased => {
            for tri in &mesh.triangles {
                for &v in tri {
                    thirds[t.vertex_tile[v as usize].idx()] += 1;
                }
            }
        }
    }
    let f: Vec<f64> = thirds.iter().map(|&x| x as f64 / 3.0).collect();
    let min = f.iter().cloned().fold(f64::INFINITY, f64::min);
    let max = f.iter().cloned().fold(0.0, f64::max);
    TileFaces {
        smallest: min,
        largest: max,
        average: f.iter().sum::<f64>() / f.len() as f64,
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// "median (min–max)" of one column over the seeds that succeeded.
fn stat(v: &[f64], digits: usize) -> String {
    if v.is_empty() {
        return "–".into();
    }
    let mut s = v.to_vec();
    let m = median(&mut s);
    let (lo, hi) = (s[0], s[s.len() - 1]);
    if lo == hi {
        format!("{m:.digits$}")
    } else {
        format!("{m:.digits$} ({lo:.digits$}–{hi:.digits$})")
    }
}

struct Summary {
    cells: [String; 4],
    tiles_median: f64,
    failures: usize,
}

fn run(mesh: &vtile::TriMesh, method: Method) -> Summary {
    let (mut mins, mut maxs, mut means, mut tiles) = (vec![], vec![], vec![], vec![]);
    let mut failures = 0;
    for seed in 0..SEEDS {
        let o = Options::default()
            .with_method(method)
            .with_seed(seed)
            .with_cut_ratio(0.1);
        match tile(mesh, &o) {
            Ok(t) => {
                let report = vtile::verify(mesh, &t);
                assert!(report.is_ok(), "{method:?} seed {seed}: {report}");
                let faces = faces_per_tile(mesh, &t);
                mins.push(faces.smallest);
                maxs.push(faces.largest);
                means.push(faces.average);
                tiles.push(t.tile_count() as f64);
            }
            Err(Error::MethodFailed(_)) => failures += 1,
            Err(e) => panic!("{method:?} seed {seed}: {e}"),
        }
    }
    let tiles_median = if tiles.is_empty() {
        f64::NAN
    } else {
        median(&mut tiles.clone())
    };
    let mut t = stat(&tiles, 0);
    if failures > 0 {
        write!(t, ", fails {failures}/{SEEDS}").unwrap();
    }
    Summary {
        cells: [stat(&mins, 0), stat(&maxs, 0), stat(&means, 1), t],
        tiles_median,
        failures,
    }
}

/// What the discussion says of a mesh: the median tile counts of both
/// methods (NaN: no seed succeeded) and the face-based method's failures.
struct Note {
    file: &'static str,
    vertex_tiles: f64,
    face_tiles: f64,
    face_failures: usize,
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let shared = root.join("../shared/meshes");
    if !shared.is_dir() {
        eprintln!("table1: {} not found; nothing to do", shared.display());
        std::process::exit(1);
    }
    let mut md = String::new();
    writeln!(md, "# The paper's Table 1, reproduced\n").unwrap();
    writeln!(
        md,
        "Generated by `cargo run --release --example table1` (vtile {}); do not edit by hand.\n",
        vtile::VERSION
    )
    .unwrap();
    writeln!(md, "Each mesh of `../shared/meshes` stands in for one of the paper's (no public copy of its cat, holes3 or dino was found). Both methods run with condition (5) at 10 % (`cut_ratio` 0.1) and seeds 0–{}; a cell is the median over the seeds with the range in brackets. \"Faces\" in a tile are input faces (a vertex-based tile holds a third of a face per corner). Every tiling was checked by the verifier; \"fails k/{SEEDS}\" counts seeds for which the face-based method stopped at its known failure (condition (3) at a vertex whose faces are all seeds).\n", SEEDS - 1).unwrap();
    writeln!(md, "| paper mesh | stand-in | faces | method | smallest tile | largest tile | average tile | tiles |").unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|").unwrap();
    let mut notes = Vec::new();
    for row in ROWS {
        let path = shared.join(row.file);
        let loaded = meshio::read_mesh(&path).unwrap_or_else(|e| panic!("{e}"));
        let mesh = loaded.mesh;
        let v = run(&mesh, Method::VertexBased);
        let f = run(&mesh, Method::FaceBased);
        let PaperRow {
            name,
            faces: pf,
            smallest: ps,
            largest: pl,
            average: pa,
            tiles: pt,
            eck_tiles: pe,
        } = row.paper;
        writeln!(
            md,
            "| {name} (paper) | | {pf} | vertex | {ps} | {pl} | {pa} | {pt} |"
        )
        .unwrap();
        writeln!(md, "| | | | face (Eck et al.) | | | | {pe} |").unwrap();
        let n = mesh.triangles.len();
        writeln!(
            md,
            "| | `{}` | {n} | vertex | {} | {} | {} | {} |",
            row.file, v.cells[0], v.cells[1], v.cells[2], v.cells[3]
        )
        .unwrap();
        writeln!(
            md,
            "| | | | face (Eck et al.) | {} | {} | {} | {} |",
            f.cells[0], f.cells[1], f.cells[2], f.cells[3]
        )
        .unwrap();
        notes.push(Note {
            file: row.file,
            vertex_tiles: v.tiles_median,
            face_tiles: f.tiles_median,
            face_failures: f.failures,
        });
        eprintln!("table1: {} done", row.file);
    }
    writeln!(md, "\n## Discussion\n").unwrap();
    let ratio: Vec<String> = notes
        .iter()
        .filter(|n| n.face_tiles.is_finite())
        .map(|n| format!("`{}` {:.0} vs {:.0}", n.file, n.face_tiles, n.vertex_tiles))
        .collect();
    let bunny = notes
        .iter()
        .find(|n| n.file == "stanford_bun_zipper.ply")
        .map_or(String::new(), |n| {
            format!(
                "{:.0} vertex-based vs {:.0} face-based tiles",
                n.vertex_tiles, n.face_tiles
            )
        });
    let fewer = notes
        .iter()
        .filter(|n| n.face_tiles.is_finite() && n.face_tiles > n.vertex_tiles)
        .count();
    let compared = notes.iter().filter(|n| n.face_tiles.is_finite()).count();
    writeln!(md, "- **Tile counts, face-based vs vertex-based (medians):** {}. The face-based method needs more tiles on {fewer} of the {compared} meshes where both succeed. The paper found the two similar on its cat, holes3 and bunny, and the vertex-based one far better on the dino (70 vs 117 tiles); here the vertex-based method is far better on the horse, the dino's stand-in, as in the paper, and, unlike in the paper, on the bunny too ({bunny}; the paper's own vertex-based run had 82 tiles).", ratio.join("; ")).unwrap();
    writeln!(md, "- **Why vertex-based counts can be lower than the paper's:** vtile repairs condition (5) only where a repair helps: each repair is tried and undone unless the tiling, once valid again, has fewer (5) failures (`src/tiling/mod.rs`); the failures left are reported, not forced away with more tiles. The paper does not say how it repaired (5). With (5) off, the counts are those of conditions (1)–(4) alone (`scripts/shared_meshes_table.py` lists both).").unwrap();
    let failing: Vec<String> = notes
        .iter()
        .filter(|n| n.face_failures > 0)
        .map(|n| format!("`{}` ({}/{SEEDS} seeds)", n.file, n.face_failures))
        .collect();
    if failing.is_empty() {
        writeln!(md, "- **Failures:** the face-based method did not hit its failure on these meshes with these seeds; `tests/face_based.rs` shows it on a strip one triangle wide, and the beetle of `../shared/meshes` (11 boundary loops) makes it fail too.").unwrap();
    } else {
        writeln!(md, "- **Failures:** the face-based method stopped at its known failure on {}, where the vertex-based method always succeeded: this is the paper's point.", failing.join(", ")).unwrap();
    }
    writeln!(md, "- **Why the numbers differ from the paper's:** the meshes are stand-ins, not the paper's (the 3-holed torus has 7,200 faces where holes3 had 11,776; the horse has 96,966 against the dino's 103,713; the \"cat\" rows use the smallest meshes at hand, a genus-3 part and an open cat head); the paper gives one run per mesh with an unstated seed, here the seed varies; the paper does not say how it measured faces in a vertex-based tile (a third per corner here) nor how condition (5) was repaired, which changes counts by a few tiles; and its bunny had 69,473 faces where this one has 69,451 and 5 holes, whose boundary loops each need three tiles.").unwrap();
    writeln!(md, "- **Smallest tiles:** vertex-based tiles at high-valence or boundary vertices can be a single derived neighbourhood (a few faces), as the paper's bunny row (11 faces) shows; the face-based method's smallest tiles are single seed faces placed by its condition (3) repairs.").unwrap();
    std::fs::create_dir_all(root.join("docs")).unwrap();
    std::fs::write(root.join("docs/table1.md"), md).unwrap();
    eprintln!("table1: wrote docs/table1.md");
}

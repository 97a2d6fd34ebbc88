//! `vtile`: tile a mesh, write the tiling, the retriangulated mesh, the base
//! mesh and a report, and verify the result.
//!
//! Exit codes: 0 success, 1 internal error or failed verification, 2 usage
//! error, 3 invalid mesh, 4 I/O or parse error, 5 the method cannot tile the
//! mesh (the face-based method's known failure).

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;
use vtile::{Error, Method, Options, TriMesh};
use vtile_cli::meshio::{self, read_mesh, write_ply, PlyOut};
use vtile_cli::report;
use vtile_shapes as shapes;

const USAGE: &str = "\
usage: vtile [INPUT] [-o OUTDIR] [--tiles N] [--seed S] [--cut-ratio R] [--method vertex|face] [--ascii] [--quiet]

Tiles a triangle mesh (PLY, OBJ, OFF or STL) into Voronoi tiles grown from
vertices, and writes into OUTDIR (default ./vtile-out):
  tiles.ply           the input, vertex property `tile` and vertex colours
  retriangulated.ply  the input split along tile borders, face property `tile`
  base.ply            the Delaunay base mesh, vertex property `seed`
  report.json         statistics and the verification result
With no INPUT, runs on a built-in demo mesh (genus 3, one boundary loop).

options:
  -o, --output DIR    output folder (created if missing)
  --tiles N           at least N tiles (default 0: as few as the conditions allow)
  --seed S            random seed (default 0); the same seed gives the same tiling
  --cut-ratio R       condition (5) threshold in [0, 1) (default 0.1; 0 disables)
  --method M          vertex (default) or face (Eck et al.'s face-based tiling:
                      tiles are sets of faces; tiles.ply then has a face
                      property `tile`, base.ply's `seed` is a face index)
  --ascii             write ASCII PLY instead of binary little-endian
  --quiet             print only errors
  -h, --help          this help
  -V, --version       the version";

struct Args {
    input: Option<PathBuf>,
    out: PathBuf,
    options: Options,
    ascii: bool,
    quiet: bool,
}

enum Parsed {
    Run(Args),
    Exit(ExitCode),
}

fn usage_error(msg: &str) -> Parsed {
    eprintln!("vtile: {msg}\n\n{USAGE}");
    Parsed::Exit(ExitCode::from(2))
}

fn parse_args() -> Parsed {
    let mut a = Args {
        input: None,
        out: PathBuf::from("vtile-out"),
        options: Options::default(),
        ascii: false,
        quiet: false,
    };
    let mut it = std::env::args_os().skip(1);
    while let Some(arg) = it.next() {
        let s = arg.to_string_lossy().into_owned();
        let mut value = |name: &str| -> Result<String, Parsed> {
            it.next()
                .map(|v| v.to_string_lossy().into_owned())
                .ok_or_else(|| usage_error(&format!("{name} needs a value")))
        };
        macro_rules! num {
            ($name:expr, $t:ty) => {
                match value($name) {
                    Ok(v) => match v.parse::<$t>() {
                        Ok(x) => x,
                        Err(_) => {
                            return usage_error(&format!("{}: not a valid number: {v}", $name))
                        }
                    },
                    Err(p) => return p,
                }
            };
        }
        match s.as_str() {
            "-h" | "--help" => {
                println!("{USAGE}");
                return Parsed::Exit(ExitCode::SUCCESS);
            }
            "-V" | "--version" => {
                println!("vtile {}", vtile::VERSION);
                return Parsed::Exit(ExitCode::SUCCESS);
            }
            "-o" | "--output" => match value(&s) {
                Ok(v) => a.out = PathBuf::from(v),
                Err(p) => return p,
            },
            "--tiles" => a.options.target_tiles = num!("--tiles", u32),
            "--seed" => a.options.seed = num!("--seed", u64),
            "--cut-ratio" => {
                let r = num!("--cut-ratio", f64);
                if !Options::CUT_RATIO_RANGE.contains(&r) {
                    return usage_error(&format!("--cut-ratio must be in [0, 1), got {r}"));
                }
                a.options.cut_ratio = r;
            }
            "--method" => match value("--method").as_deref() {
                Ok("vertex") => a.options.method = Method::VertexBased,
                Ok("face") => a.options.method = Method::FaceBased,
                Ok(m) => return usage_error(&format!("--method must be vertex or face, got {m}")),
                Err(_) => return usage_error("--method needs a value"),
            },
            "--ascii" => a.ascii = true,
            "--quiet" | "-q" => a.quiet = true,
            _ if s.starts_with('-') && s.len() > 1 => {
                return usage_error(&format!("unknown option {s}"))
            }
            _ => {
                if a.input.is_some() {
                    return usage_error("only one INPUT mesh is allowed");
                }
                a.input = Some(PathBuf::from(arg));
            }
        }
    }
    Parsed::Run(a)
}

/// A progress bar on stderr, drawn only on a terminal and once a run is long.
struct Progress {
    on: bool,
    start: Instant,
    drawn: bool,
}
impl Progress {
    fn update(&mut self, fraction: f32, stage: &str) {
        if !self.on || self.start.elapsed().as_millis() < 500 {
            return;
        }
        let w = 30;
        let k = ((fraction.clamp(0.0, 1.0) * w as f32) as usize).min(w);
        eprint!(
            "\r[{}{}] {:3.0}% {:<24}",
            "#".repeat(k),
            " ".repeat(w - k),
            fraction * 100.0,
            stage
        );
        let _ = std::io::stderr().flush();
        self.drawn = true;
    }
    fn clear(&mut self) {
        if self.drawn {
            eprint!("\r{:70}\r", "");
            self.drawn = false;
        }
    }
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Parsed::Run(a) => a,
        Parsed::Exit(c) => return c,
    };
    // No panic reaches the user as a backtrace: report it as an internal error.
    std::panic::set_hook(Box::new(|info| {
        eprintln!(
            "\nvtile: internal error (a bug in vtile; please report it with the mesh): {info}"
        );
    }));
    match std::panic::catch_unwind(|| run(&args)) {
        Ok(code) => code,
        Err(_) => ExitCode::from(1),
    }
}

fn run(args: &Args) -> ExitCode {
    let t_read = Instant::now();
    let (name, mesh, polygons_split, format) = match &args.input {
        None => (
            "built-in demo mesh".to_string(),
            shapes::demo(),
            0,
            "generated",
        ),
        Some(p) => match read_mesh(p) {
            Ok(l) => {
                let _ = l.polygon_triangles_added;
                (p.display().to_string(), l.mesh, l.polygons_split, l.format)
            }
            Err(e) => {
                eprintln!("vtile: {e}");
                return ExitCode::from(4);
            }
        },
    };
    let ms_read = t_read.elapsed().as_secs_f64() * 1e3;
    if polygons_split > 0 && !args.quiet {
        eprintln!("vtile: {name}: {polygons_split} polygons with more than 3 corners were split into triangles");
    }
    let mut bar = Progress {
        on: !args.quiet && std::io::stderr().is_terminal(),
        start: Instant::now(),
        drawn: false,
    };
    let result = vtile::tile_with_progress(&mesh, &args.options, &mut |f, s| bar.update(f, s));
    bar.clear();
    let tiling = match result {
        Ok(t) => t,
        Err(e) => {
            eprintln!("vtile: {name}: {e}");
            return ExitCode::from(match e {
                Error::InvalidMesh(_) => 3,
                Error::InvalidOption(_) => 2,
                Error::MethodFailed(_) => 5,
                Error::Internal(_) => 1,
            });
        }
    };
    let t_verify = Instant::now();
    let verdict = vtile::verify(&mesh, &tiling);
    let ms_verify = t_verify.elapsed().as_secs_f64() * 1e3;

    let t_write = Instant::now();
    if let Err(e) = write_outputs(args, &mesh, &tiling) {
        eprintln!("vtile: {e}");
        return ExitCode::from(4);
    }
    let ms_write = t_write.elapsed().as_secs_f64() * 1e3;
    let summary = vtile::summarize(&mesh).expect("validated by tile()");
    let json = report::json(&report::Inputs {
        name: &name,
        mesh: &mesh,
        summary: &summary,
        polygons_split,
        format,
        options: &args.options,
        tiling: &tiling,
        verdict: &verdict,
        ms_read,
        ms_verify,
        ms_write,
    });
    let rpath = args.out.join("report.json");
    if let Err(e) = std::fs::write(&rpath, json) {
        eprintln!("vtile: cannot write {}: {e}", rpath.display());
        return ExitCode::from(4);
    }
    if !verdict.is_ok() {
        eprintln!("vtile: {name}: {verdict}");
        return ExitCode::from(1);
    }
    if !args.quiet {
        let s = &tiling.stats;
        println!(
            "vtile: {name}: {} vertices, {} triangles -> {} tiles ({} restarts, {} condition (5) failures left), verified; wrote {} in {:.0} ms",
            mesh.positions.len(),
            mesh.triangles.len(),
            s.tiles,
            s.restarts,
            s.cut_ratio_violations,
            args.out.display(),
            ms_read + s.ms_connectivity + s.ms_tiling + s.ms_base_mesh + s.ms_retriangulate + ms_verify + ms_write
        );
    }
    ExitCode::SUCCESS
}

fn write_outputs(args: &Args, mesh: &TriMesh, t: &vtile::Tiling) -> Result<(), meshio::IoError> {
    std::fs::create_dir_all(&args.out).map_err(|source| meshio::IoError::Io {
        path: args.out.clone(),
        source,
    })?;
    let tile_color = vtile::tile_colors(t);
    let vtile_ids: Vec<i32> = t
        .vertex_tile
        .iter()
        .map(|x| if x.is_valid() { x.0 as i32 } else { -1 })
        .collect();
    let comment = format!(
        "vtile {} seed {} cut_ratio {}",
        vtile::VERSION,
        args.options.seed,
        args.options.cut_ratio
    );
    // Vertex-based tiles are sets of vertices, face-based ones sets of faces.
    let face_based = t.method == Method::FaceBased;
    let vcolor: Vec<[u8; 3]> = t
        .vertex_tile
        .iter()
        .map(|x| {
            if x.is_valid() {
                tile_color[x.idx()]
            } else {
                vtile::NO_TILE_COLOR
            }
        })
        .collect();
    let in_ftile: Vec<i32> = t
        .face_tile
        .iter()
        .map(|x| if x.is_valid() { x.0 as i32 } else { -1 })
        .collect();
    let in_fcolor: Vec<[u8; 3]> = t
        .face_tile
        .iter()
        .map(|x| {
            if x.is_valid() {
                tile_color[x.idx()]
            } else {
                vtile::NO_TILE_COLOR
            }
        })
        .collect();
    write_ply(
        &args.out.join("tiles.ply"),
        &PlyOut {
            positions: &mesh.positions,
            vertex_int: vec![("tile", &vtile_ids)],
            vertex_color: if face_based { None } else { Some(&vcolor) },
            triangles: &mesh.triangles,
            face_int: if face_based {
                vec![("tile", &in_ftile)]
            } else {
                vec![]
            },
            face_color: if face_based { Some(&in_fcolor) } else { None },
            comments: vec![comment.clone()],
        },
        args.ascii,
    )?;
    let ftile: Vec<i32> = t
        .retriangulated_face_tile
        .iter()
        .map(|x| x.0 as i32)
        .collect();
    let fcolor: Vec<[u8; 3]> = t
        .retriangulated_face_tile
        .iter()
        .map(|x| tile_color[x.idx()])
        .collect();
    write_ply(
        &args.out.join("retriangulated.ply"),
        &PlyOut {
            positions: &t.retriangulated.positions,
            vertex_int: vec![],
            vertex_color: None,
            triangles: &t.retriangulated.triangles,
            face_int: vec![("tile", &ftile)],
            face_color: Some(&fcolor),
            comments: vec![comment.clone()],
        },
        args.ascii,
    )?;
    let seeds: Vec<i32> = if face_based {
        t.tile_seed_face.iter().map(|s| s.0 as i32).collect()
    } else {
        t.tile_seed.iter().map(|s| s.0 as i32).collect()
    };
    write_ply(
        &args.out.join("base.ply"),
        &PlyOut {
            positions: &t.base.positions,
            vertex_int: vec![("seed", &seeds)],
            vertex_color: Some(&tile_color),
            triangles: &t.base.triangles,
            face_int: vec![],
            face_color: None,
            comments: vec![comment],
        },
        args.ascii,
    )
}

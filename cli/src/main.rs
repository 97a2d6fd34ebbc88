//! `vtile`: tile a mesh, write the tiling, the retriangulated mesh, the base
//! mesh and a report, and verify the result.
//!
//! Exit codes: 0 success, 1 internal error or failed verification, 2 usage
//! error, 3 invalid mesh, 4 I/O or parse error, 5 the method cannot tile the
//! mesh (the face-based method's known failure), 6 too large for memory (the
//! mesh, or the remesh at the level asked for; refused before allocating).

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use vtile::param::{Remesh, RemeshOptions};
use vtile::{Error, Method, Options, TriMesh};
use vtile_cli::meshio::{self, read_mesh, write_ply, PlyOut};
use vtile_cli::report;
use vtile_shapes as shapes;

const USAGE: &str = "\
usage: vtile [INPUT] [-o OUTDIR] [--tiles N] [--seed S] [--cut-ratio R] [--method vertex|face] [--remesh-level J] [--f32] [--ascii] [--quiet] [--] [INPUT]

Tiles a triangle mesh (PLY, OBJ, OFF or STL) into Voronoi tiles grown from
vertices, and writes into OUTDIR (default ./vtile-out):
  tiles.ply           the input, vertex property `tile` and vertex colours
  retriangulated.ply  the input split along tile borders, face property `tile`
  base.ply            the Delaunay base mesh, vertex property `seed`
  remesh.ply          with --remesh-level J > 0: the base mesh subdivided J
                      times, every vertex on the input, vertex properties
                      `base_face`, `base_u`, `base_v` (its place on the base
                      mesh); tiles.ply then has them too, for every input vertex
  report.json         statistics and the verification result
With no INPUT, runs on a built-in demo mesh (genus 3, one boundary loop).
Each output is written atomically; the four files of an earlier run in OUTDIR
are removed first, so a failed run leaves none of them behind. OUTDIR must not
hold the input under one of those names.

options:
  -o, --output DIR    output folder (created if missing)
  --tiles N           at least N tiles (default 0: as few as the conditions allow)
  --seed S            random seed (default 0); the same seed gives the same tiling
  --cut-ratio R       condition (5) threshold in [0, 1) (default 0.1; 0 disables)
  --method M          vertex (default) or face (Eck et al.'s face-based tiling:
                      tiles are sets of faces; tiles.ply then has a face
                      property `tile`, base.ply's `seed` is a face index)
  --remesh-level J    parametrize the input over the base mesh (fold-free) and
                      remesh it with subdivision connectivity at level J
                      (default 0: no remesh; the vertex-based method only)
  --f32               round every coordinate to 32-bit float first, as MeshLab,
                      OpenMesh and the C API's vt_tile do: the same tiling
                      as theirs for the same file and seed
  --ascii             write ASCII PLY instead of binary little-endian
  --quiet             print only errors
  -h, --help          this help
  -V, --version       the version
  --                  the end of the options (an INPUT may then start with -)";

struct Args {
    input: Option<PathBuf>,
    out: PathBuf,
    options: Options,
    ascii: bool,
    quiet: bool,
    f32: bool,
    /// `--remesh-level J`: 0, no remesh.
    remesh_level: u32,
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
        f32: false,
        remesh_level: 0,
    };
    let mut it = std::env::args_os().skip(1);
    let mut options_done = false;
    while let Some(arg) = it.next() {
        let s = arg.to_string_lossy().into_owned();
        if options_done || s == "--" {
            if !options_done {
                options_done = true;
                continue;
            }
            if a.input.is_some() {
                return usage_error("only one INPUT mesh is allowed");
            }
            a.input = Some(PathBuf::from(arg));
            continue;
        }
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
                Ok(v) if v.is_empty() => {
                    return usage_error(&format!("{s} needs a folder name, got an empty string"))
                }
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
            "--f32" => a.f32 = true,
            "--remesh-level" => a.remesh_level = num!("--remesh-level", u32),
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

/// The files a run writes into the output folder.
const OUTPUTS: [&str; 5] = [
    "tiles.ply",
    "retriangulated.ply",
    "base.ply",
    "remesh.ply",
    "report.json",
];

/// The output that would replace `input`, if any: same canonical path, or
/// the same file (a hard link, a symbolic link to it).
fn output_over_input(input: &Path, out: &Path) -> Option<PathBuf> {
    let canonical = std::fs::canonicalize(input).ok()?;
    let dir = std::fs::canonicalize(out).ok()?;
    let meta = std::fs::metadata(input).ok()?;
    let same_file = |p: &Path| {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            std::fs::metadata(p).is_ok_and(|m| m.dev() == meta.dev() && m.ino() == meta.ino())
        }
        #[cfg(not(unix))]
        {
            let _ = (p, &meta);
            false
        }
    };
    OUTPUTS
        .iter()
        .map(|f| dir.join(f))
        .find(|p| *p == canonical || same_file(p))
}

/// Removes the outputs of an earlier run, so that a failed run leaves none
/// behind for a script to read.
fn remove_old_outputs(out: &Path) -> Result<(), String> {
    for f in OUTPUTS {
        let p = out.join(f);
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.is_dir() => {
                return Err(format!(
                    "{} is a folder, where vtile writes a file",
                    p.display()
                ))
            }
            Ok(_) => std::fs::remove_file(&p)
                .map_err(|e| format!("cannot remove the earlier output {}: {e}", p.display()))?,
            Err(_) => {}
        }
    }
    Ok(())
}

fn run(args: &Args) -> ExitCode {
    if let Some(input) = &args.input {
        if let Some(p) = output_over_input(input, &args.out) {
            eprintln!(
                "vtile: the output folder {} would overwrite the input {} (as {}): choose another -o",
                args.out.display(),
                input.display(),
                p.file_name().map_or_else(Default::default, |n| n.to_string_lossy())
            );
            return ExitCode::from(2);
        }
    }
    if let Err(e) = remove_old_outputs(&args.out) {
        eprintln!("vtile: {e}");
        return ExitCode::from(4);
    }
    let t_read = Instant::now();
    let (name, mut mesh, loaded) = match &args.input {
        None => ("built-in demo mesh".to_string(), shapes::demo(), None),
        Some(p) => match read_mesh(p) {
            Ok(mut l) => {
                let mesh = std::mem::take(&mut l.mesh);
                (p.display().to_string(), mesh, Some(l))
            }
            Err(e) => {
                eprintln!("vtile: {e}");
                return ExitCode::from(4);
            }
        },
    };
    let (polygons_split, format) = loaded
        .as_ref()
        .map_or((0, "generated"), |l| (l.polygons_split, l.format));
    let mut warnings: Vec<String> = loaded.as_ref().map_or_else(Vec::new, |l| l.notes.clone());
    if !args.quiet {
        for n in &warnings {
            eprintln!("vtile: {name}: {n}");
        }
    }
    // A face with a repeated corner is the file's fault, in the file's terms
    // (the library would see only the triangles of its fan split).
    if let Some(l) = &loaded {
        if let Some(msg) = l.repeated_corner_in(&mesh) {
            eprintln!("vtile: {name}: invalid mesh: {msg}");
            return ExitCode::from(3);
        }
    }
    if args.f32 {
        let r = match &loaded {
            Some(l) => l.round_to_f32(&mut mesh),
            None => meshio::round_to_f32(&mut mesh).map_err(|v| format!("vertex {v}")),
        };
        if let Err(msg) = r {
            eprintln!("vtile: {name}: invalid mesh: {msg}");
            return ExitCode::from(3);
        }
    }
    let ms_read = t_read.elapsed().as_secs_f64() * 1e3;
    if polygons_split > 0 && !args.quiet {
        if polygons_split == 1 {
            eprintln!("vtile: {name}: 1 polygon with more than 3 corners was split into triangles");
        } else {
            eprintln!("vtile: {name}: {polygons_split} polygons with more than 3 corners were split into triangles");
        }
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
            match (&e, &loaded) {
                (Error::InvalidMesh(m), Some(l)) => {
                    eprintln!("vtile: {name}: invalid mesh: {}", l.explain_in(&mesh, m))
                }
                _ => eprintln!("vtile: {name}: {e}"),
            }
            return ExitCode::from(match e {
                Error::InvalidMesh(_) => 3,
                Error::InvalidOption(_) => 2,
                Error::MethodFailed(_) => 5,
                Error::TooLarge(_) => 6,
                Error::Internal(_) => 1,
            });
        }
    };
    let t_verify = Instant::now();
    let verdict = vtile::verify(&mesh, &tiling);
    let ms_verify = t_verify.elapsed().as_secs_f64() * 1e3;

    let summary = vtile::summarize(&mesh).expect("validated by tile()");
    let asked = args.options.target_tiles;
    if tiling.stats.tiles < asked {
        let (one, n, many) = match args.options.method {
            Method::VertexBased => ("vertex", summary.vertices, "vertices with faces"),
            Method::FaceBased => ("triangle", mesh.triangles.len(), "triangles"),
        };
        let w = format!(
            "--tiles {asked}: got {} tiles, fewer than asked: each tile grows from one {one}, and the mesh has {n} {many}",
            tiling.stats.tiles,
        );
        eprintln!("vtile: {name}: {w}");
        warnings.push(w);
    }

    let remesh = if args.remesh_level > 0 && verdict.is_ok() {
        match remesh_checked(&name, &mesh, &tiling, args.remesh_level) {
            Ok(r) => Some(r),
            Err(code) => return code,
        }
    } else {
        None
    };

    let t_write = Instant::now();
    if let Err(e) = write_outputs(args, &mesh, &tiling, remesh.as_ref()) {
        eprintln!("vtile: {e}");
        let _ = remove_old_outputs(&args.out);
        return ExitCode::from(4);
    }
    let ms_write = t_write.elapsed().as_secs_f64() * 1e3;
    let json = report::json(&report::Inputs {
        name: &name,
        mesh: &mesh,
        summary: &summary,
        polygons_split,
        format,
        options: &args.options,
        f32: args.f32,
        warnings: &warnings,
        tiling: &tiling,
        verdict: &verdict,
        remesh: remesh.as_ref(),
        ms_read,
        ms_verify,
        ms_write,
    });
    let rpath = args.out.join("report.json");
    if let Err(e) = meshio::write_atomic(&rpath, |w| w.write_all(json.as_bytes())) {
        eprintln!("vtile: {e}");
        let _ = remove_old_outputs(&args.out);
        return ExitCode::from(4);
    }
    if !verdict.is_ok() {
        eprintln!("vtile: {name}: {verdict}");
        return ExitCode::from(1);
    }
    if !args.quiet {
        let s = &tiling.stats;
        let remeshed = remesh.as_ref().map_or_else(String::new, |r| {
            format!(
                "; remesh level {}: {} triangles, RMS distance {:.2e} of the diagonal, checked",
                r.level,
                r.mesh.triangles.len(),
                r.measures.rms
            )
        });
        println!(
            "vtile: {name}: {} vertices, {} triangles -> {} tiles ({} restarts, {} left), verified{remeshed}; wrote {} in {:.0} ms",
            mesh.positions.len(),
            mesh.triangles.len(),
            s.tiles,
            s.restarts,
            if s.cut_ratio_violations == 1 {
                "1 condition (5) failure".to_string()
            } else {
                format!("{} condition (5) failures", s.cut_ratio_violations)
            },
            args.out.display(),
            ms_read + s.ms_connectivity + s.ms_tiling + s.ms_base_mesh + s.ms_retriangulate + ms_verify + ms_write
                + remesh.as_ref().map_or(0.0, |r| r.measures.milliseconds)
        );
    }
    ExitCode::SUCCESS
}

/// The remesh at `level`, checked from its outputs alone; on failure the
/// message is printed and the exit code returned: 6 for a level too large, 2
/// for a method without parametrization, 1 for a remesh the checker rejects.
fn remesh_checked(
    name: &str,
    mesh: &TriMesh,
    tiling: &vtile::Tiling,
    level: u32,
) -> Result<Remesh, ExitCode> {
    use vtile::param::RemeshError as E;
    let options = RemeshOptions::default().with_level(level);
    let r = vtile::param::remesh(mesh, tiling, &options).map_err(|e| {
        eprintln!("vtile: {name}: --remesh-level {level}: {e}");
        ExitCode::from(match e {
            E::TooLarge { .. } | E::OutOfMemory(_) => 6,
            E::Unsupported(_) => 2,
            E::InvalidMesh(_) => 3,
            E::InvalidTiling(_) | E::Internal(_) => 1,
        })
    })?;
    let check = vtile::param::check(mesh, tiling, &r);
    if !check.is_ok() {
        eprintln!("vtile: {name}: the remesh fails its check (a bug in vtile): {check}");
        return Err(ExitCode::from(1));
    }
    Ok(r)
}

/// The place on the base mesh of each point, as the three PLY properties
/// `base_face` (-1 for none), `base_u`, `base_v`.
fn base_point_columns(points: &[vtile::param::BasePoint]) -> (Vec<i32>, Vec<f32>, Vec<f32>) {
    let face = points
        .iter()
        .map(|p| {
            if p.face == u32::MAX {
                -1
            } else {
                p.face as i32
            }
        })
        .collect();
    let u = points.iter().map(|p| p.u as f32).collect();
    let v = points.iter().map(|p| p.v as f32).collect();
    (face, u, v)
}

fn write_outputs(
    args: &Args,
    mesh: &TriMesh,
    t: &vtile::Tiling,
    remesh: Option<&Remesh>,
) -> Result<(), meshio::IoError> {
    std::fs::create_dir_all(&args.out).map_err(|source| meshio::IoError::Io {
        path: args.out.clone(),
        source,
    })?;
    let tile_color = vtile::tile_colors(t);
    // Tile ids as PLY ints (-1: no tile) and their display colours.
    let ids = |tiles: &[vtile::TileId]| -> Vec<i32> {
        tiles
            .iter()
            .map(|x| if x.is_valid() { x.0 as i32 } else { -1 })
            .collect()
    };
    let colors = |tiles: &[vtile::TileId]| -> Vec<[u8; 3]> {
        tiles
            .iter()
            .map(|x| {
                if x.is_valid() {
                    tile_color[x.idx()]
                } else {
                    vtile::NO_TILE_COLOR
                }
            })
            .collect()
    };
    let comment = format!(
        "vtile {} seed {} cut_ratio {}",
        vtile::VERSION,
        args.options.seed,
        args.options.cut_ratio
    );
    // Vertex-based tiles are sets of vertices, face-based ones sets of faces.
    let face_based = t.method == Method::FaceBased;
    let (vtile_ids, vcolor) = (ids(&t.vertex_tile), colors(&t.vertex_tile));
    let (in_ftile, in_fcolor) = (ids(&t.face_tile), colors(&t.face_tile));
    // With a remesh, every input vertex's place on the base mesh.
    let (in_face, in_u, in_v) = base_point_columns(remesh.map_or(&[], |r| &r.vertex_base[..]));
    let mut tiles_int = vec![("tile", &vtile_ids[..])];
    let mut tiles_float = vec![];
    if remesh.is_some() {
        tiles_int.push(("base_face", &in_face[..]));
        tiles_float = vec![("base_u", &in_u[..]), ("base_v", &in_v[..])];
    }
    write_ply(
        &args.out.join("tiles.ply"),
        &PlyOut {
            positions: &mesh.positions,
            vertex_int: tiles_int,
            vertex_float: tiles_float,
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
    if let Some(r) = remesh {
        let (face, u, v) = base_point_columns(&r.mesh_vertex_base);
        write_ply(
            &args.out.join("remesh.ply"),
            &PlyOut {
                positions: &r.mesh.positions,
                vertex_int: vec![("base_face", &face)],
                vertex_float: vec![("base_u", &u), ("base_v", &v)],
                vertex_color: None,
                triangles: &r.mesh.triangles,
                face_int: vec![],
                face_color: None,
                comments: vec![format!("{comment} remesh_level {}", r.level)],
            },
            args.ascii,
        )?;
    }
    let (ftile, fcolor) = (
        ids(&t.retriangulated_face_tile),
        colors(&t.retriangulated_face_tile),
    );
    write_ply(
        &args.out.join("retriangulated.ply"),
        &PlyOut {
            positions: &t.retriangulated.positions,
            vertex_int: vec![],
            vertex_float: vec![],
            vertex_color: None,
            triangles: &t.retriangulated.triangles,
            face_int: vec![("tile", &ftile)],
            face_color: Some(&fcolor),
            comments: vec![comment.clone()],
        },
        args.ascii,
    )?;
    let seeds: Vec<i32> = t.seeds.indices().map(|s| s as i32).collect();

    write_ply(
        &args.out.join("base.ply"),
        &PlyOut {
            positions: &t.base.positions,
            vertex_int: vec![("seed", &seeds)],
            vertex_float: vec![],
            vertex_color: Some(&tile_color),
            triangles: &t.base.triangles,
            face_int: vec![],
            face_color: None,
            comments: vec![comment],
        },
        args.ascii,
    )
}

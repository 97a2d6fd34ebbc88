//! `vtile`: tile a mesh, write the tiling, the retriangulated mesh, the base
//! mesh and a report, and verify the result.
//!
//! Exit codes: 0 success, 1 internal error or failed verification, 2 usage
//! error, 3 invalid mesh, 4 I/O or parse error, 5 the method cannot tile the
//! mesh (the face-based method's known failure), 6 too large for memory (the
//! mesh, or the remesh at the level asked for; refused before allocating).

use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::str::FromStr;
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

/// Prints `msg` and the usage; the exit code of a usage error.
fn usage_error(msg: &str) -> ExitCode {
    eprintln!("vtile: {msg}\n\n{USAGE}");
    ExitCode::from(2)
}

/// The arguments to run with, or the exit code when there is nothing to
/// run (help, version, a usage error: printed already).
fn parse_args() -> Result<Args, ExitCode> {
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
        if !options_done && s == "--" {
            options_done = true;
        } else if !options_done && s.starts_with('-') && s.len() > 1 {
            parse_option(&s, &mut it, &mut a)?;
        } else {
            if a.input.is_some() {
                return Err(usage_error("only one INPUT mesh is allowed"));
            }
            a.input = Some(PathBuf::from(arg));
        }
    }
    Ok(a)
}

/// Applies option `s` to `a`, taking its value from `it` if it has one;
/// `Err`: stop with this exit code (help, version, a usage error).
fn parse_option(
    s: &str,
    it: &mut impl Iterator<Item = OsString>,
    a: &mut Args,
) -> Result<(), ExitCode> {
    match s {
        "-h" | "--help" => {
            println!("{USAGE}");
            return Err(ExitCode::SUCCESS);
        }
        "-V" | "--version" => {
            println!("vtile {}", vtile::VERSION);
            return Err(ExitCode::SUCCESS);
        }
        "-o" | "--output" => {
            let v = option_value(it, s)?;
            if v.is_empty() {
                return Err(usage_error(&format!(
                    "{s} needs a folder name, got an empty string"
                )));
            }
            a.out = PathBuf::from(v);
        }
        "--tiles" => a.options.target_tiles = option_number(it, "--tiles")?,
        "--seed" => a.options.seed = option_number(it, "--seed")?,
        "--cut-ratio" => {
            let r: f64 = option_number(it, "--cut-ratio")?;
            if !Options::CUT_RATIO_RANGE.contains(&r) {
                return Err(usage_error(&format!(
                    "--cut-ratio must be in [0, 1), got {r}"
                )));
            }
            a.options.cut_ratio = r;
        }
        "--method" => {
            let m = option_value(it, "--method")?;
            a.options.method = match m.as_str() {
                "vertex" => Method::VertexBased,
                "face" => Method::FaceBased,
                m => {
                    return Err(usage_error(&format!(
                        "--method must be vertex or face, got {m}"
                    )))
                }
            }
        }
        "--ascii" => a.ascii = true,
        "--f32" => a.f32 = true,
        "--remesh-level" => a.remesh_level = option_number(it, "--remesh-level")?,
        "--quiet" | "-q" => a.quiet = true,
        _ => return Err(usage_error(&format!("unknown option {s}"))),
    }
    Ok(())
}

/// The value after option `name`.
fn option_value(it: &mut impl Iterator<Item = OsString>, name: &str) -> Result<String, ExitCode> {
    it.next()
        .map(|v| v.to_string_lossy().into_owned())
        .ok_or_else(|| usage_error(&format!("{name} needs a value")))
}

/// The number after option `name`.
fn option_number<T: FromStr>(
    it: &mut impl Iterator<Item = OsString>,
    name: &str,
) -> Result<T, ExitCode> {
    let v = option_value(it, name)?;
    v.parse::<T>()
        .map_err(|_| usage_error(&format!("{name}: not a valid number: {v}")))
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
        Ok(a) => a,
        Err(c) => return c,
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
    match run_passes(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(code) => code,
    }
}

/// The run, pass by pass; a pass that fails has printed why and gives the
/// exit code.
fn run_passes(args: &Args) -> Result<(), ExitCode> {
    prepare_output_folder(args)?;
    let mut input = read_input(args)?;
    let (tiling, verdict) = tile(args, &input)?;
    let ms_verify = verdict.ms;
    // The input's invariants as the verifier counted them.
    let summary = match &verdict.input {
        Some(s) => s.clone(),
        None => vtile::summarize(&input.mesh).expect("validated by tile()"),
    };
    warn_fewer_tiles(args, &mut input, &summary, &tiling);
    let remesh = if args.remesh_level > 0 && verdict.is_ok() {
        Some(remesh_checked(
            &input.name,
            &input.mesh,
            &tiling,
            args.remesh_level,
        )?)
    } else {
        None
    };
    let t_write = Instant::now();
    write_outputs(args, &input.mesh, &tiling, remesh.as_ref())
        .map_err(|e| output_failed(args, e))?;
    let ms_write = ms_since(t_write);
    let json = report::json(&report::Inputs {
        name: &input.name,
        mesh: &input.mesh,
        summary: &summary,
        polygons_split: input.polygons_split,
        format: input.format,
        options: &args.options,
        f32: args.f32,
        warnings: &input.warnings,
        tiling: &tiling,
        verdict: &verdict,
        remesh: remesh.as_ref(),
        ms_read: input.ms_read,
        ms_verify,
        ms_write,
    });
    meshio::write_atomic(&args.out.join("report.json"), |w| {
        w.write_all(json.as_bytes())
    })
    .map_err(|e| output_failed(args, e))?;
    if !verdict.is_ok() {
        eprintln!("vtile: {}: {verdict}", input.name);
        return Err(ExitCode::from(1));
    }
    if !args.quiet {
        let ms = Timings {
            read: input.ms_read,
            verify: ms_verify,
            write: ms_write,
        };
        print_summary(args, &input, &tiling, remesh.as_ref(), &ms);
    }
    Ok(())
}

/// Milliseconds since `t`.
fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Refuses an output folder that would overwrite the input, and removes
/// the outputs of an earlier run.
fn prepare_output_folder(args: &Args) -> Result<(), ExitCode> {
    if let Some(input) = &args.input {
        if let Some(p) = output_over_input(input, &args.out) {
            eprintln!(
                "vtile: the output folder {} would overwrite the input {} (as {}): choose another -o",
                args.out.display(),
                input.display(),
                p.file_name().map_or_else(Default::default, |n| n.to_string_lossy())
            );
            return Err(ExitCode::from(2));
        }
    }
    remove_old_outputs(&args.out).map_err(|e| {
        eprintln!("vtile: {e}");
        ExitCode::from(4)
    })
}

/// Prints a failure to write the outputs and removes those written: exit 4.
fn output_failed(args: &Args, e: meshio::IoError) -> ExitCode {
    eprintln!("vtile: {e}");
    let _ = remove_old_outputs(&args.out);
    ExitCode::from(4)
}

/// The mesh to tile and what the report says of how it was read.
struct Input {
    /// The file, or the demo, as messages name it.
    name: String,
    mesh: TriMesh,
    /// The file as read (its numbering, for messages); `None` for the demo.
    loaded: Option<meshio::Loaded>,
    polygons_split: usize,
    format: &'static str,
    /// The reader's notes, then what the run adds.
    warnings: Vec<String>,
    ms_read: f64,
}

impl Input {
    fn demo() -> Input {
        Input {
            name: "built-in demo mesh".to_string(),
            mesh: shapes::demo(),
            loaded: None,
            polygons_split: 0,
            format: "generated",
            warnings: Vec::new(),
            ms_read: 0.0,
        }
    }

    fn read(path: &Path) -> Result<Input, ExitCode> {
        let mut l = read_mesh(path).map_err(|e| {
            eprintln!("vtile: {e}");
            ExitCode::from(4)
        })?;
        Ok(Input {
            name: path.display().to_string(),
            mesh: std::mem::take(&mut l.mesh),
            polygons_split: l.polygons_split,
            format: l.format,
            warnings: l.notes.clone(),
            loaded: Some(l),
            ms_read: 0.0,
        })
    }

    /// Prints `msg` as the mesh's fault: exit 3.
    fn invalid(&self, msg: &str) -> ExitCode {
        eprintln!("vtile: {}: invalid mesh: {msg}", self.name);
        ExitCode::from(3)
    }

    /// `--f32`: every coordinate rounded to `f32`.
    fn round_to_f32(&mut self) -> Result<(), ExitCode> {
        let r = match &self.loaded {
            Some(l) => l.round_to_f32(&mut self.mesh),
            None => meshio::round_to_f32(&mut self.mesh).map_err(|v| format!("vertex {v}")),
        };
        r.map_err(|msg| self.invalid(&msg))
    }
}

/// Reads the input (or makes the demo) and checks what only the file's
/// terms can say.
fn read_input(args: &Args) -> Result<Input, ExitCode> {
    let t_read = Instant::now();
    let mut input = match &args.input {
        None => Input::demo(),
        Some(p) => Input::read(p)?,
    };
    if !args.quiet {
        for n in &input.warnings {
            eprintln!("vtile: {}: {n}", input.name);
        }
    }
    // A face with a repeated corner is the file's fault, in the file's terms
    // (the library would see only the triangles of its fan split).
    if let Some(l) = &input.loaded {
        if let Some(msg) = l.repeated_corner_in(&input.mesh) {
            return Err(input.invalid(&msg));
        }
    }
    if args.f32 {
        input.round_to_f32()?;
    }
    input.ms_read = ms_since(t_read);
    let name = &input.name;
    let (n, made) = input
        .loaded
        .as_ref()
        .map_or((0, 0), |l| (l.polygons_split, l.polygon_triangles_added));
    if n > 0 && !args.quiet {
        let (polygons, were) = if n == 1 {
            ("polygon", "was")
        } else {
            ("polygons", "were")
        };
        eprintln!(
            "vtile: {name}: {n} {polygons} with more than 3 corners {were} split into {made} triangles"
        );
    }
    Ok(input)
}

/// Tiles the input and verifies the tiling (the input's connectivity built
/// once for both), with a progress bar on a terminal.
fn tile(args: &Args, input: &Input) -> Result<(vtile::Tiling, vtile::Report), ExitCode> {
    let mut bar = Progress {
        on: !args.quiet && std::io::stderr().is_terminal(),
        start: Instant::now(),
        drawn: false,
    };
    let result = vtile::tile_verified(&input.mesh, &args.options, &mut |f, s| bar.update(f, s));
    bar.clear();
    result.map_err(|e| {
        let name = &input.name;
        match (&e, &input.loaded) {
            (Error::InvalidMesh(m), Some(l)) => {
                eprintln!(
                    "vtile: {name}: invalid mesh: {}",
                    l.explain_in(&input.mesh, m)
                )
            }
            _ => eprintln!("vtile: {name}: {e}"),
        }
        ExitCode::from(match e {
            Error::InvalidMesh(_) => 3,
            Error::InvalidOption(_) => 2,
            Error::MethodFailed(_) => 5,
            Error::TooLarge(_) => 6,
            Error::Internal(_) => 1,
        })
    })
}

/// Warns (whatever `--quiet` says) when there are fewer tiles than
/// `--tiles` asked for, and says why.
fn warn_fewer_tiles(
    args: &Args,
    input: &mut Input,
    summary: &vtile::Summary,
    tiling: &vtile::Tiling,
) {
    let asked = args.options.target_tiles;
    if tiling.stats.tiles >= asked {
        return;
    }
    let (one, n, many) = match args.options.method {
        Method::VertexBased => ("vertex", summary.vertices, "vertices with faces"),
        Method::FaceBased => ("triangle", input.mesh.triangles.len(), "triangles"),
    };
    let w = format!(
        "--tiles {asked}: got {} tiles, fewer than asked: each tile grows from one {one}, and the mesh has {n} {many}",
        tiling.stats.tiles,
    );
    eprintln!("vtile: {}: {w}", input.name);
    input.warnings.push(w);
}

/// How long the command line's own passes took, in milliseconds.
struct Timings {
    read: f64,
    verify: f64,
    write: f64,
}

/// The line a successful run prints.
fn print_summary(
    args: &Args,
    input: &Input,
    tiling: &vtile::Tiling,
    remesh: Option<&Remesh>,
    ms: &Timings,
) {
    let s = &tiling.stats;
    let remeshed = remesh.map_or_else(String::new, |r| {
        format!(
            "; remesh level {}: {} triangles, RMS distance {:.2e} of the diagonal, checked",
            r.level,
            r.mesh.triangles.len(),
            r.measures.rms
        )
    });
    println!(
        "vtile: {}: {} vertices, {} triangles -> {} tiles ({} restarts, {} left), verified{remeshed}; wrote {} in {:.0} ms",
        input.name,
        input.mesh.positions.len(),
        input.mesh.triangles.len(),
        s.tiles,
        s.restarts,
        if s.cut_ratio_violations == 1 {
            "1 condition (5) failure".to_string()
        } else {
            format!("{} condition (5) failures", s.cut_ratio_violations)
        },
        args.out.display(),
        ms.read + s.ms_connectivity + s.ms_tiling + s.ms_base_mesh + s.ms_retriangulate + ms.verify + ms.write
            + remesh.map_or(0.0, |r| r.measures.milliseconds)
    );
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
struct BaseColumns {
    face: Vec<i32>,
    u: Vec<f32>,
    v: Vec<f32>,
}

impl BaseColumns {
    fn of(points: &[vtile::param::BasePoint]) -> BaseColumns {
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
        BaseColumns { face, u, v }
    }
}

/// What the PLY files of a run share: the folder, the encoding, the header
/// comment and the tiles' display colours.
struct PlyFiles<'a> {
    out: &'a Path,
    ascii: bool,
    comment: String,
    tile_color: Vec<[u8; 3]>,
}

impl PlyFiles<'_> {
    fn write(&self, name: &str, data: &PlyOut) -> Result<(), meshio::IoError> {
        write_ply(&self.out.join(name), data, self.ascii)
    }

    /// Display colours of `tiles` (grey: no tile).
    fn colors(&self, tiles: &[vtile::TileId]) -> Vec<[u8; 3]> {
        tiles
            .iter()
            .map(|x| {
                if x.is_valid() {
                    self.tile_color[x.idx()]
                } else {
                    vtile::NO_TILE_COLOR
                }
            })
            .collect()
    }
}

/// Tile ids as PLY ints (-1: no tile).
fn tile_ids(tiles: &[vtile::TileId]) -> Vec<i32> {
    tiles
        .iter()
        .map(|x| if x.is_valid() { x.0 as i32 } else { -1 })
        .collect()
}

/// Writes tiles.ply, remesh.ply (with a remesh), retriangulated.ply and
/// base.ply, in that order.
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
    let files = PlyFiles {
        out: &args.out,
        ascii: args.ascii,
        comment: format!(
            "vtile {} seed {} cut_ratio {}",
            vtile::VERSION,
            args.options.seed,
            args.options.cut_ratio
        ),
        tile_color: vtile::tile_colors(t),
    };
    // The input's files and the tiling's on two threads (each file is
    // written and synced apart); a failure is the first in this order, and
    // the caller removes every output after one.
    let inputs = || -> Result<(), meshio::IoError> {
        write_tiles(&files, mesh, t, remesh)?;
        if let Some(r) = remesh {
            write_remesh(&files, r)?;
        }
        Ok(())
    };
    let outputs = || -> Result<(), meshio::IoError> {
        write_retriangulated(&files, t)?;
        write_base(&files, t)
    };
    std::thread::scope(|s| {
        let beside = std::thread::Builder::new().spawn_scoped(s, outputs).ok();
        let first = inputs();
        let second = match beside {
            Some(h) => h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
            None => outputs(),
        };
        first.and(second)
    })
}

/// tiles.ply: the input with its tiles (and, with a remesh, every vertex's
/// place on the base mesh).
fn write_tiles(
    files: &PlyFiles,
    mesh: &TriMesh,
    t: &vtile::Tiling,
    remesh: Option<&Remesh>,
) -> Result<(), meshio::IoError> {
    // Vertex-based tiles are sets of vertices, face-based ones sets of faces.
    let face_based = t.method == Method::FaceBased;
    let (vertex_tile, vertex_color) = (tile_ids(&t.vertex_tile), files.colors(&t.vertex_tile));
    let (face_tile, face_color) = (tile_ids(&t.face_tile), files.colors(&t.face_tile));
    let base = BaseColumns::of(remesh.map_or(&[], |r| &r.vertex_base[..]));
    let mut vertex_int = vec![("tile", &vertex_tile[..])];
    let mut vertex_float = vec![];
    if remesh.is_some() {
        vertex_int.push(("base_face", &base.face[..]));
        vertex_float = vec![("base_u", &base.u[..]), ("base_v", &base.v[..])];
    }
    let mut data = PlyOut {
        vertex_int,
        vertex_float,
        comments: vec![files.comment.clone()],
        ..PlyOut::new(&mesh.positions, &mesh.triangles)
    };
    if face_based {
        data.face_int = vec![("tile", &face_tile)];
        data.face_color = Some(&face_color);
    } else {
        data.vertex_color = Some(&vertex_color);
    }
    files.write("tiles.ply", &data)
}

/// remesh.ply: the remesh, each vertex with its place on the base mesh.
fn write_remesh(files: &PlyFiles, r: &Remesh) -> Result<(), meshio::IoError> {
    let base = BaseColumns::of(&r.mesh_vertex_base);
    files.write(
        "remesh.ply",
        &PlyOut {
            vertex_int: vec![("base_face", &base.face)],
            vertex_float: vec![("base_u", &base.u), ("base_v", &base.v)],
            comments: vec![format!("{} remesh_level {}", files.comment, r.level)],
            ..PlyOut::new(&r.mesh.positions, &r.mesh.triangles)
        },
    )
}

/// retriangulated.ply: the input split along the tile borders, each face
/// with its tile.
fn write_retriangulated(files: &PlyFiles, t: &vtile::Tiling) -> Result<(), meshio::IoError> {
    let tiles = &t.retriangulated_face_tile;
    files.write(
        "retriangulated.ply",
        &PlyOut {
            face_int: vec![("tile", &tile_ids(tiles))],
            face_color: Some(&files.colors(tiles)),
            comments: vec![files.comment.clone()],
            ..PlyOut::new(&t.retriangulated.positions, &t.retriangulated.triangles)
        },
    )
}

/// base.ply: the base mesh, each vertex with its seed.
fn write_base(files: &PlyFiles, t: &vtile::Tiling) -> Result<(), meshio::IoError> {
    let seeds: Vec<i32> = t.seeds.indices().map(|s| s as i32).collect();
    files.write(
        "base.ply",
        &PlyOut {
            vertex_int: vec![("seed", &seeds)],
            vertex_color: Some(&files.tile_color),
            comments: vec![files.comment.clone()],
            ..PlyOut::new(&t.base.positions, &t.base.triangles)
        },
    )
}

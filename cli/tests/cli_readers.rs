//! The `vtile` command line on bad and odd files: the corpus in
//! `cli/tests/corpus/` (small hand-made files, each with the exit code and the
//! message it must give), generated files that are too big to keep (no line
//! breaks, huge tokens), output safety, `--tiles`, `--`, and `--f32`.
//!
//! `VTILE_CLI_BIN=/path/to/vtile cargo test --test cli_readers` runs the
//! same tests against another build (an older one, to see them fail).

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> String {
    std::env::var("VTILE_CLI_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_vtile").to_string())
}

/// Runs the CLI: (exit code, stdout, stderr).
fn vtile<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> (i32, String, String) {
    let out = Command::new(bin()).args(args).output().expect("run vtile");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh, empty folder for one test.
fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vtile-cli-readers-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/corpus")
        .join(name)
}

/// The tetrahedron every corpus file that reads holds (4 vertices, 4 faces).
const TETRA: Size = Size {
    vertices: 4,
    triangles: 4,
};

/// A mesh's size, as report.json gives it.
struct Size {
    vertices: usize,
    triangles: usize,
}

/// (file, exit code, what stderr must contain). Exit 0 files must give the
/// tetrahedron.
const CASES: &[(&str, i32, &str)] = &[
    // A UTF-8 byte-order mark: read as text, first line included.
    ("bom.obj", 0, ""),
    ("bom.off", 0, ""),
    ("bom.ply", 0, ""),
    ("bom-ascii.stl", 0, ""),
    // Old Mac line ends (CR only).
    ("cr-only.obj", 0, ""),
    ("cr-only.off", 0, ""),
    ("cr-only.ply", 0, ""),
    ("cr-only-ascii.stl", 0, ""),
    // Random bytes and plain text are not an empty mesh.
    ("random-bytes.obj", 4, "line 1: '"),
    ("text-not-obj.obj", 4, "no 'v' or 'f' statements; line 1 starts with 'hello'"),
    // Messages in the file's numbering: OBJ from 1, faces before splitting.
    (
        "split-out-of-range.obj",
        3,
        "invalid mesh: face 3 (line 8) refers to vertex 9, but the file has 5 vertices (1 face with an index out of range)",
    ),
    (
        "quad-repeated-corner.obj",
        3,
        "invalid mesh: face 1 (line 5) uses vertex 1 (line 1) twice (1 such face)",
    ),
    (
        "quad-repeated-corner.ply",
        3,
        "invalid mesh: face 0 (line 14) uses vertex 0 (line 10) twice (1 such face)",
    ),
    (
        "non-manifold-edge.obj",
        3,
        "non-manifold edge between vertex 1 (line 1) and vertex 2 (line 2) lies in 3 faces: face 1 (line 6), face 2 (line 7), face 5 (line 10) (1 non-manifold edge)",
    ),
    (
        "duplicate-face.off",
        3,
        "invalid mesh: face 4 (line 11) has the same three vertices (3, 1, 2) as face 3 (line 10) (1 face repeating an earlier one)",
    ),
    // STL vertices are welded corners: named by position and first facet.
    (
        "bowtie-ascii.stl",
        3,
        "invalid mesh: non-manifold vertex at (0, 0, 0) (first in facet 0, line 2): its faces form 2 separate fans (1 non-manifold vertex)",
    ),
    // Non-finite coordinates: exit 3 and the same message in every format.
    ("nan.obj", 3, "vertex 2 (line 2) has a non-finite coordinate, y = NaN (1 such vertex)"),
    ("inf.off", 3, "vertex 2 (line 5) has a non-finite coordinate, y = inf (1 such vertex)"),
    ("nan-ascii.ply", 3, "vertex 1 (line 11) has a non-finite coordinate, y = NaN (1 such vertex)"),
    ("inf-ascii.ply", 3, "vertex 3 (line 13) has a non-finite coordinate, z = -inf (1 such vertex)"),
    ("1e151.off", 3, "vertex 2 (line 5) has a coordinate beyond 1e150, y = 1e151 (1 such vertex)"),
    // Counts that the file cannot hold, refused before allocating.
    ("huge-count.off", 4, "line 2: the header announces 400000000 vertices and 4 faces"),
    ("huge-count.ply", 4, "line 7: the header announces 4000000000 'face' elements"),
    // PLY headers.
    ("colon-property.ply", 0, ""),
    ("binary-le-colon.ply", 0, ""),
    ("binary-be-colon.ply", 0, ""),
    (
        "property-twice.ply",
        4,
        "line 7: invalid ply header: property 'x' of element 'vertex' is declared twice",
    ),
    (
        "element-twice.ply",
        4,
        "line 7: invalid ply header: element 'vertex' is declared twice (first on line 3)",
    ),
    ("both-index-lists.ply", 4, "both 'vertex_indices' and 'vertex_index'"),
    ("bad-value.ply", 4, "line 12: vertex 2: invalid float value 'one' for property 'y'"),
    ("float-index.ply", 4, "line 17: face 3: invalid int value '2.5' for property 'vertex_indices'"),
    // Found by the fuzzer (`ply` target): an oracle that took the echoed
    // `{ ` for debug text; the message is right.
    (
        "fuzz-ply-braces-in-magic.ply",
        4,
        "line 1: expected the magic word 'ply', found '\\u{0}\\u{0}shor{ tp11e' (is this a ply file?)",
    ),
    // Binary STL: the size decides; the count and the size must agree.
    ("solid-header-exact.stl", 0, ""),
    (
        "count-smaller.stl",
        4,
        "binary stl header announces 3 triangles (234 bytes), but the file has 284 bytes, room for 4 triangles",
    ),
    (
        "count-larger.stl",
        4,
        "binary stl header announces 5 triangles (334 bytes), but the file has only 284 bytes, room for 4 triangles",
    ),
    (
        "solid-header-wrong-count.stl",
        4,
        "announces 3 triangles (234 bytes), but the file has 284 bytes, room for 4 triangles (the file starts with 'solid' but holds binary data)",
    ),
    (
        "count-zero.stl",
        0,
        "the binary stl header's triangle count is 0 (as streaming writers leave it); read the 4 triangles the file's size holds",
    ),
    (
        "solid-header-count-zero.stl",
        0,
        "triangle count is 0 (as streaming writers leave it); read the 4 triangles",
    ),
    (
        "solid-header-padding.stl",
        0,
        "2 bytes after the last triangle of the binary stl ignored (padding)",
    ),
];

/// Debug text of Rust types must never reach a message.
fn debug_text(err: &str) -> Option<&'static str> {
    ["Scalar(", "PropertyDef", "Error {", "kind:", "panicked"]
        .into_iter()
        .find(|bad| err.contains(bad))
}

#[test]
fn corpus_files_give_their_exit_code_and_message() {
    let out = tmp("corpus");
    let mut wrong = Vec::new();
    for &(file, code, want) in CASES {
        let (got, _, err) = vtile(&[corpus(file).as_os_str(), "-o".as_ref(), out.as_os_str()]);
        if let Some(bad) = debug_text(&err) {
            wrong.push(format!("{file}: debug text {bad:?} in {err:?}"));
        }
        if got != code || !err.contains(want) {
            wrong.push(format!(
                "{file}: exit {got} (want {code}), stderr {err:?}, want {want:?}"
            ));
            continue;
        }
        if code == 0 {
            let report = std::fs::read_to_string(out.join("report.json")).unwrap();
            let vertices = format!("\"vertices\": {},", TETRA.vertices);
            let triangles = format!("\"triangles\": {},", TETRA.triangles);
            if !report.contains(&vertices) || !report.contains(&triangles) {
                wrong.push(format!("{file}: not the tetrahedron: {report}"));
            }
            if !want.is_empty() && !report.contains(want) {
                wrong.push(format!("{file}: report.json lacks the warning {want:?}"));
            }
        }
    }
    // Every file of the corpus is listed.
    for entry in std::fs::read_dir(corpus("")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if !CASES.iter().any(|c| c.0 == name) {
            wrong.push(format!("{name}: in cli/tests/corpus but not in CASES"));
        }
    }
    let _ = std::fs::remove_dir_all(out);
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn files_without_line_breaks_and_huge_tokens_stay_bounded() {
    let d = tmp("long");
    // 3 MB in one line: refused at the line limit, not read whole.
    let off = d.join("one-line.off");
    let mut s = String::from("OFF 100000 0 0 ");
    while s.len() < 3 << 20 {
        s.push_str("0.125 0.25 0.5 ");
    }
    std::fs::write(&off, &s).unwrap();
    let (code, _, err) = vtile(&[off.as_os_str(), "-o".as_ref(), d.join("o").as_os_str()]);
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("line 1 is longer than 1048576 bytes"), "{err}");
    assert!(err.len() < 400, "{} bytes of message", err.len());
    // No line break at all: a symbolic link to /dev/zero.
    #[cfg(unix)]
    if Path::new("/dev/zero").exists() {
        for ext in ["obj", "off", "ply", "stl"] {
            let z = d.join(format!("zero.{ext}"));
            std::os::unix::fs::symlink("/dev/zero", &z).unwrap();
            let (code, _, err) = vtile(&[z.as_os_str(), "-o".as_ref(), d.join("o").as_os_str()]);
            assert_eq!(code, 4, "{ext}: {err}");
            assert!(err.len() < 400, "{ext}: {err}");
        }
    }
    // A 100 kB token is echoed cut, with an ellipsis.
    let obj = d.join("token.obj");
    std::fs::write(&obj, format!("v 0 0 {}x\n", "7".repeat(100_000))).unwrap();
    let (code, _, err) = vtile(&[obj.as_os_str(), "-o".as_ref(), d.join("o").as_os_str()]);
    assert_eq!(code, 4, "{err}");
    assert!(
        err.contains("line 1: invalid coordinate '7777") && err.contains("…'"),
        "{err}"
    );
    assert!(err.len() < 400, "{} bytes of message", err.len());
    let _ = std::fs::remove_dir_all(d);
}

fn tetra_obj(d: &Path, name: &str) -> PathBuf {
    let p = d.join(name);
    std::fs::write(
        &p,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    p
}

const OUTPUTS: [&str; 4] = ["tiles.ply", "retriangulated.ply", "base.ply", "report.json"];

#[test]
fn outputs_never_replace_the_input_and_a_failed_run_leaves_none() {
    let d = tmp("safety");
    let out = d.join("out");
    let (code, _, err) = vtile(&["-o", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    // Written atomically: exactly the four files, no temporary left.
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut want = OUTPUTS.map(String::from).to_vec();
    want.sort();
    assert_eq!(names, want);
    // Each output as the input, with the folder named in several ways.
    for f in ["retriangulated.ply", "base.ply", "tiles.ply"] {
        let input = out.join(f);
        let before = std::fs::read(&input).unwrap();
        let alias = d.join("out/../out/.");
        for o in [out.as_path(), alias.as_path()] {
            let (code, _, err) = vtile(&[input.as_os_str(), "-o".as_ref(), o.as_os_str()]);
            assert_eq!(code, 2, "{f}: {err}");
            assert!(err.contains("would overwrite the input"), "{err}");
            assert_eq!(std::fs::read(&input).unwrap(), before, "{f} was changed");
        }
    }
    // A hard link to an output, elsewhere, is the same file.
    let link = d.join("hard-link.ply");
    std::fs::hard_link(out.join("base.ply"), &link).unwrap();
    let (code, _, err) = vtile(&[link.as_os_str(), "-o".as_ref(), out.as_os_str()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("(as base.ply)"), "{err}");
    std::fs::remove_file(&link).unwrap();
    // An empty output folder name is a usage error, not the current folder.
    let (code, _, err) = vtile(&["-o", ""]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("empty"), "{err}");
    // A failed run (a parse error, an invalid mesh) removes the outputs of
    // the run before, so that a script cannot read stale files.
    let bad = d.join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\n").unwrap();
    let garbage = d.join("garbage.off");
    std::fs::write(&garbage, "OFF\n3 1\n0 0 0\n").unwrap();
    for (input, code) in [(&bad, 3), (&garbage, 4)] {
        let (c, _, err) = vtile(&[
            tetra_obj(&d, "t.obj").as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ]);
        assert_eq!(c, 0, "{err}");
        let (c, _, err) = vtile(&[input.as_os_str(), "-o".as_ref(), out.as_os_str()]);
        assert_eq!(c, code, "{err}");
        for f in OUTPUTS {
            assert!(
                !out.join(f).exists(),
                "{f} of the earlier run is still there"
            );
        }
    }
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn more_tiles_asked_than_possible_is_reported() {
    let d = tmp("tiles");
    let t = tetra_obj(&d, "t.obj");
    let out = d.join("out");
    let (code, _, err) = vtile(&[
        t.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--tiles".as_ref(),
        "50".as_ref(),
    ]);
    assert_eq!(code, 0, "{err}");
    let want = "--tiles 50: got 4 tiles, fewer than asked: each tile grows from one vertex, and the mesh has 4 vertices with faces";
    assert!(err.contains(want), "{err}");
    let report = std::fs::read_to_string(out.join("report.json")).unwrap();
    assert!(report.contains(want), "{report}");
    // Said even with --quiet: the result is not what was asked for.
    let (_, _, err) = vtile(&[
        t.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--tiles".as_ref(),
        "50".as_ref(),
        "--quiet".as_ref(),
    ]);
    assert!(err.contains(want), "{err}");
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn double_dash_ends_the_options() {
    let d = tmp("dashdash");
    let t = tetra_obj(&d, "-odd name.obj");
    let out = d.join("out");
    let (code, out_text, err) = Command::new(bin())
        .current_dir(&d)
        .args([
            "-o",
            out.to_str().unwrap(),
            "--quiet",
            "--",
            "-odd name.obj",
        ])
        .output()
        .map(|o| {
            (
                o.status.code().unwrap_or(-1),
                String::from_utf8_lossy(&o.stdout).into_owned(),
                String::from_utf8_lossy(&o.stderr).into_owned(),
            )
        })
        .unwrap();
    assert_eq!(code, 0, "{out_text}{err}");
    assert!(out.join("report.json").exists());
    assert!(t.exists());
    // Only one input, after `--` too.
    let (code, _, _) = vtile(&["--", "a.obj", "b.obj"]);
    assert_eq!(code, 2);
    let _ = std::fs::remove_dir_all(d);
}

/// The `tile` vertex property of an ASCII `tiles.ply` (the 4th value).
fn vertex_tiles(ply: &Path) -> Vec<i32> {
    let text = std::fs::read_to_string(ply).unwrap();
    let (header, body) = text.split_once("end_header\n").unwrap();
    let n: usize = header
        .lines()
        .find_map(|l| l.strip_prefix("element vertex "))
        .unwrap()
        .parse()
        .unwrap();
    body.lines()
        .take(n)
        .map(|l| l.split_whitespace().nth(3).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn f32_gives_the_tiling_of_f32_coordinates() {
    // An icosphere, written with 17 significant digits: its exact
    // symmetries make distance ties that rounding to f32 breaks otherwise,
    // so the double and the float tilings differ (seed 2: 5 tiles and 4).
    let mesh = vtile_shapes::icosphere(3);
    let d = tmp("f32");
    let obj = d.join("torus.obj");
    let mut s = String::new();
    for p in &mesh.positions {
        s += &format!("v {:.17e} {:.17e} {:.17e}\n", p.x, p.y, p.z);
    }
    for t in &mesh.triangles {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(&obj, s).unwrap();
    let as_f32: Vec<[f32; 3]> = mesh
        .positions
        .iter()
        .map(|p| [p.x as f32, p.y as f32, p.z as f32])
        .collect();
    let f32_mesh = vtile::TriMesh::from_f32(&as_f32, &mesh.triangles);
    let mut differ = 0;
    for (seed, tiles) in [("2", "0"), ("0", "20")] {
        let options = vtile::Options::default()
            .with_seed(seed.parse().unwrap())
            .with_target_tiles(tiles.parse().unwrap());
        let out = d.join(format!("out-{seed}"));
        let (code, _, err) = vtile(&[
            obj.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--f32",
            "--ascii",
            "--quiet",
            "--seed",
            seed,
            "--tiles",
            tiles,
        ]);
        assert_eq!(code, 0, "{err}");
        let want = vtile::tile(&f32_mesh, &options).unwrap();
        let want: Vec<i32> = want.vertex_tile.iter().map(|t| t.0 as i32).collect();
        assert_eq!(
            vertex_tiles(&out.join("tiles.ply")),
            want,
            "seed {seed}: --f32 is not the f32 tiling"
        );
        // The written coordinates are the f32 ones.
        let l = std::fs::read_to_string(out.join("tiles.ply")).unwrap();
        let first = l
            .split_once("end_header\n")
            .unwrap()
            .1
            .lines()
            .next()
            .unwrap()
            .to_string();
        let x: f64 = first.split_whitespace().next().unwrap().parse().unwrap();
        assert_eq!(x, f64::from(as_f32[0][0]), "{first}");
        assert!(std::fs::read_to_string(out.join("report.json"))
            .unwrap()
            .contains("\"f32\": true"));
        // Without --f32: the tiling of the doubles in the file.
        let (code, _, err) = vtile(&[
            obj.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--ascii",
            "--quiet",
            "--seed",
            seed,
            "--tiles",
            tiles,
        ]);
        assert_eq!(code, 0, "{err}");
        let f64_tiles: Vec<i32> = vtile::tile(&mesh, &options)
            .unwrap()
            .vertex_tile
            .iter()
            .map(|t| t.0 as i32)
            .collect();
        assert_eq!(
            vertex_tiles(&out.join("tiles.ply")),
            f64_tiles,
            "seed {seed}: not the f64 tiling"
        );
        differ += usize::from(f64_tiles != want);
    }
    assert_eq!(
        differ, 2,
        "the test mesh no longer shows the f32/f64 difference"
    );
    let _ = std::fs::remove_dir_all(d);
}

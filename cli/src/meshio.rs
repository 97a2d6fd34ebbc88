//! Mesh file input (PLY, OBJ, OFF, STL) and PLY output for the `vtile` CLI.
//!
//! Reading keeps every vertex exactly as stored and in file order: nothing is
//! welded, removed or reordered, so vertex `i` of the result is vertex `i` of
//! the file. The one exception is STL, a triangle soup without shared
//! vertices, where exactly equal positions are welded (see [`read_mesh`]).
//! Faces with more than three corners are fan-split, `(c0, ci, ci+1)`, and
//! counted in [`Loaded`]. Vertex indices that are out of range are passed
//! through unchanged: the library validates the mesh and reports them.
//!
//! Error messages name the file and a 1-based line (text formats) or a
//! 0-based element such as `face 12` (binary formats).
//!
//! Crates: PLY reading uses `ply-rs-bw`; OBJ, OFF and STL are parsed here.
//! `tobj` renumbers each model's vertices in first-use order and drops
//! unreferenced ones even with `single_index: false` (and reads `f32`
//! without its `use_f64` feature). `stl_io` can take a binary file whose
//! header starts with `solid ` for ASCII, fails on an ASCII file whose first
//! line is just `solid`, reads ASCII coordinates as `f32` and reports no
//! line numbers. PLY is written here, streaming, without building a `Ply`.

use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt;
use std::fs::File;
use std::hash::{BuildHasherDefault, Hasher};
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use glam::DVec3;
use ply_rs_bw::parser::{ParseError as PlyParseError, Parser as PlyParser, Reader as PlyReader};
use ply_rs_bw::ply::{
    BeginList, ElementDef, Encoding, Header, PropertyAccess, PropertyAccessResult, PropertyType,
    ScalarType,
};

/// A mesh read from a file.
pub struct Loaded {
    /// The mesh: vertices in file order, faces fan-split into triangles.
    pub mesh: vtile::TriMesh,
    /// The file format, e.g. `"obj"`, `"ply (binary little endian)"`, `"stl (ascii)"`.
    pub format: &'static str,
    /// Input faces with more than three corners, fan-split into triangles.
    pub polygons_split: usize,
    /// Triangles produced by those splits (a quad gives 2, a pentagon 3).
    pub polygon_triangles_added: usize,
}

/// Failure to read or write a mesh file.
#[derive(Debug)]
pub enum IoError {
    /// The file could not be opened, read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file's content is malformed or unsupported.
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where (`line 12: ...`, `face 7: ...`).
        message: String,
    },
    /// The file name's extension is not a known mesh format.
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IoError::Io { path, source } => {
                write!(f, "i/o error on {}: {}", path.display(), source)
            }
            IoError::Parse { path, message } => {
                write!(f, "cannot parse {}: {}", path.display(), message)
            }
            IoError::UnknownFormat { path } => write!(
                f,
                "unknown mesh format for {} (expected .ply, .obj, .off or .stl)",
                path.display()
            ),
        }
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            IoError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Reads a mesh, choosing the format by the extension (case-insensitive):
/// `.ply` (ASCII, binary little and big endian), `.obj`, `.off`, `.stl`
/// (ASCII and binary).
///
/// Vertices are kept exactly as in the file and in file order, with one
/// exception: STL stores each triangle's corners separately, so corners
/// with exactly equal positions are welded into one vertex, numbered in
/// order of first appearance (`0.0` and `-0.0` count as equal; the first
/// seen is kept). Faces with fewer than three corners are a
/// [`IoError::Parse`] error; faces with more are fan-split and counted.
pub fn read_mesh(path: &Path) -> Result<Loaded, IoError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let result = match ext.as_deref() {
        Some("ply") => open(path).and_then(parse_ply),
        Some("obj") => open(path).and_then(|r| parse_obj(r).map(|b| b.finish("obj"))),
        Some("off") => open(path).and_then(|r| parse_off(r).map(|b| b.finish("off"))),
        Some("stl") => read_stl(path),
        _ => return Err(IoError::UnknownFormat { path: path.into() }),
    };
    result.map_err(|e| e.at(path))
}

/// Data for [`write_ply`]. All per-vertex slices have `positions.len()`
/// entries, all per-face slices `triangles.len()`.
pub struct PlyOut<'a> {
    /// Vertex positions, written as `double x`, `double y`, `double z`.
    pub positions: &'a [glam::DVec3],
    /// Extra `int` vertex properties, e.g. `("tile", ..)`, `("seed", ..)`.
    pub vertex_int: Vec<(&'a str, &'a [i32])>,
    /// Vertex colours, written as `uchar red`, `uchar green`, `uchar blue`.
    pub vertex_color: Option<&'a [[u8; 3]]>,
    /// Triangles, written as `list uchar int vertex_indices`.
    pub triangles: &'a [[u32; 3]],
    /// Extra `int` face properties.
    pub face_int: Vec<(&'a str, &'a [i32])>,
    /// Face colours, written as `uchar red`, `uchar green`, `uchar blue`.
    pub face_color: Option<&'a [[u8; 3]]>,
    /// Header comments, one `comment` line each (line breaks become spaces).
    pub comments: Vec<String>,
}

/// Writes a PLY file: `format ascii 1.0` or `format binary_little_endian 1.0`,
/// `element vertex N` (`double x y z`, then the int properties, then
/// colours), `element face M` (`list uchar int vertex_indices`, then the int
/// properties, then colours). ASCII coordinates are printed in Rust's
/// shortest round-trip form, so both encodings reproduce positions exactly.
///
/// # Panics
///
/// If a property slice's length does not match its element count, a
/// property name is not a single PLY word, or there are more than
/// `i32::MAX` vertices.
pub fn write_ply(path: &Path, data: &PlyOut, ascii: bool) -> Result<(), IoError> {
    check_ply_out(data);
    let io_err = |source| IoError::Io {
        path: path.into(),
        source,
    };
    let file = File::create(path).map_err(io_err)?;
    let mut w = BufWriter::with_capacity(1 << 20, file);
    write_ply_to(&mut w, data, ascii).map_err(io_err)?;
    w.into_inner().map_err(|e| io_err(e.into_error()))?;
    Ok(())
}

// ---------------------------------------------------------------------------
// Shared reading machinery
// ---------------------------------------------------------------------------

/// A read failure before the path is attached.
#[derive(Debug)]
enum Fail {
    Io(io::Error),
    Parse(String),
}

impl From<io::Error> for Fail {
    fn from(e: io::Error) -> Self {
        Fail::Io(e)
    }
}

impl Fail {
    fn at(self, path: &Path) -> IoError {
        match self {
            Fail::Io(source) => IoError::Io {
                path: path.into(),
                source,
            },
            Fail::Parse(message) => IoError::Parse {
                path: path.into(),
                message,
            },
        }
    }
}

fn parse_fail<T>(message: String) -> Result<T, Fail> {
    Err(Fail::Parse(message))
}

fn open(path: &Path) -> Result<BufReader<File>, Fail> {
    Ok(BufReader::with_capacity(1 << 16, File::open(path)?))
}

/// Collects vertices and faces; fan-splits polygons.
#[derive(Default)]
struct Builder {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    polygons_split: usize,
    polygon_triangles_added: usize,
}

impl Builder {
    /// Adds a face of at least three corners.
    fn add_face(&mut self, c: &[u32]) {
        debug_assert!(c.len() >= 3);
        if c.len() == 3 {
            self.triangles.push([c[0], c[1], c[2]]);
        } else {
            self.polygons_split += 1;
            self.polygon_triangles_added += c.len() - 2;
            self.triangles
                .extend(c[1..].windows(2).map(|w| [c[0], w[0], w[1]]));
        }
    }

    fn finish(self, format: &'static str) -> Loaded {
        Loaded {
            mesh: vtile::TriMesh {
                positions: self.positions,
                triangles: self.triangles,
            },
            format,
            polygons_split: self.polygons_split,
            polygon_triangles_added: self.polygon_triangles_added,
        }
    }
}

/// Line reader that tolerates non-UTF-8 bytes (they are replaced, so they
/// can only matter inside a token, where they make it invalid).
struct Lines<R> {
    reader: R,
    buf: Vec<u8>,
    line: usize,
}

impl<R: BufRead> Lines<R> {
    fn new(reader: R) -> Self {
        Lines {
            reader,
            buf: Vec::with_capacity(256),
            line: 0,
        }
    }

    /// The next line (1-based number, text without the comment after
    /// `comment`, if given), or `None` at the end of the file.
    fn next(&mut self, comment: Option<char>) -> io::Result<Option<(usize, Cow<'_, str>)>> {
        self.buf.clear();
        if self.reader.read_until(b'\n', &mut self.buf)? == 0 {
            return Ok(None);
        }
        self.line += 1;
        let mut text = String::from_utf8_lossy(&self.buf);
        if let Some(c) = comment {
            if let Some(i) = text.find(c) {
                match &mut text {
                    Cow::Borrowed(s) => *s = &s[..i],
                    Cow::Owned(s) => s.truncate(i),
                }
            }
        }
        Ok(Some((self.line, text)))
    }
}

/// Parses a coordinate. Rust's float syntax, which also accepts `nan` and
/// `inf`; those are kept, and the library reports them.
fn parse_coord(tok: &str) -> Option<f64> {
    tok.parse::<f64>().ok()
}

/// Parses three coordinates from `toks`.
fn parse_xyz<'a>(
    toks: &mut impl Iterator<Item = &'a str>,
    line: usize,
    what: &str,
) -> Result<DVec3, Fail> {
    let mut p = [0.0f64; 3];
    for (k, c) in p.iter_mut().enumerate() {
        let Some(tok) = toks.next() else {
            return parse_fail(format!(
                "line {line}: expected 3 coordinates for {what}, found {k}"
            ));
        };
        let Some(v) = parse_coord(tok) else {
            return parse_fail(format!(
                "line {line}: invalid coordinate '{tok}' for {what}"
            ));
        };
        *c = v;
    }
    Ok(DVec3::from_array(p))
}

/// Parses a 0-based vertex index (OFF).
fn parse_index(tok: &str, line: usize, face: usize) -> Result<u32, Fail> {
    match tok.parse::<u64>() {
        Ok(v) => u32::try_from(v).or_else(|_| {
            parse_fail(format!(
                "line {line}: face {face}: vertex index {v} does not fit in 32 bits"
            ))
        }),
        Err(_) => parse_fail(format!(
            "line {line}: face {face}: invalid vertex index '{tok}'"
        )),
    }
}

fn too_few_corners<T>(line: usize, face: usize, n: usize) -> Result<T, Fail> {
    parse_fail(format!(
        "line {line}: face {face} has {n} corner{}, a face needs at least 3",
        if n == 1 { "" } else { "s" }
    ))
}

/// Capacity to reserve for a count read from a file, capped so that a bogus
/// count cannot exhaust memory before the data runs out.
fn capped(n: usize) -> usize {
    n.min(1 << 22)
}

// ---------------------------------------------------------------------------
// OBJ
// ---------------------------------------------------------------------------

/// Parses `v` and `f` (also `fo`) statements; everything else (`vt`, `vn`,
/// `l`, `o`, `g`, `usemtl`, ...) is ignored. Indices are global across the
/// file, so all objects and groups end up in one mesh; `v/vt/vn`, `v//vn`
/// and negative (relative) indices are accepted.
fn parse_obj<R: BufRead>(reader: R) -> Result<Builder, Fail> {
    let mut b = Builder::default();
    let mut corners: Vec<u32> = Vec::with_capacity(16);
    let mut face = 0usize;
    let mut lines = Lines::new(reader);
    while let Some((line, text)) = lines.next(Some('#'))? {
        let mut toks = text.split_ascii_whitespace();
        match toks.next() {
            Some("v") => {
                let p = parse_xyz(&mut toks, line, "vertex")?;
                b.positions.push(p);
            }
            Some("f") | Some("fo") => {
                corners.clear();
                for tok in toks {
                    corners.push(obj_corner(tok, b.positions.len(), line, face)?);
                }
                if corners.len() < 3 {
                    return too_few_corners(line, face, corners.len());
                }
                b.add_face(&corners);
                face += 1;
            }
            _ => {}
        }
    }
    Ok(b)
}

/// One `f` corner: `v`, `v/vt`, `v//vn` or `v/vt/vn`; returns the 0-based
/// vertex index. `n_vertices` is the number of `v` lines so far.
fn obj_corner(tok: &str, n_vertices: usize, line: usize, face: usize) -> Result<u32, Fail> {
    let bad = |why: &str| {
        parse_fail(format!(
            "line {line}: face {face}: invalid corner '{tok}': {why}"
        ))
    };
    let mut parts = tok.split('/');
    let v = parts.next().unwrap_or("");
    let mut n_parts = 1;
    for p in parts {
        n_parts += 1;
        if n_parts > 3 {
            return bad("more than 3 '/'-separated parts");
        }
        if !p.is_empty() && p.parse::<i64>().is_err() {
            return bad("texture or normal index is not an integer");
        }
    }
    let Ok(i) = v.parse::<i64>() else {
        return bad("vertex index is not an integer");
    };
    let index = if i > 0 {
        i - 1
    } else if i < 0 {
        let r = n_vertices as i64 + i;
        if r < 0 {
            return bad(&format!(
                "relative index {i} refers before the first vertex ({n_vertices} so far)"
            ));
        }
        r
    } else {
        return bad("vertex index 0 (obj indices start at 1)");
    };
    match u32::try_from(index) {
        Ok(i) => Ok(i),
        Err(_) => bad("vertex index does not fit in 32 bits"),
    }
}

// ---------------------------------------------------------------------------
// OFF
// ---------------------------------------------------------------------------

/// Parses ASCII OFF: an optional `[ST][C][N]OFF` keyword, `nv nf [ne]`
/// (also on the keyword's line), `nv` vertex lines `x y z ...` and `nf`
/// face lines `n i1 .. in ...`. Extra values (normals, colours, texture
/// coordinates) are ignored. `#` starts a comment; blank lines are skipped.
fn parse_off<R: BufRead>(reader: R) -> Result<Builder, Fail> {
    #[derive(PartialEq)]
    enum Stage {
        Keyword,
        Counts,
        Vertices,
        Faces,
        Done,
    }
    let mut b = Builder::default();
    let mut stage = Stage::Keyword;
    let (mut nv, mut nf) = (0usize, 0usize);
    let mut face = 0usize;
    let mut corners: Vec<u32> = Vec::with_capacity(16);
    let mut last_line = 0;
    let mut lines = Lines::new(reader);
    while let Some((line, text)) = lines.next(Some('#'))? {
        last_line = line;
        let mut toks = text.split_ascii_whitespace().peekable();
        let Some(&first) = toks.peek() else {
            continue;
        };
        if stage == Stage::Keyword {
            stage = Stage::Counts;
            if first.parse::<usize>().is_err() {
                // A keyword line, possibly followed by the counts.
                toks.next();
                off_keyword(first, toks.peek().copied(), line)?;
                if toks.peek().is_none() {
                    continue;
                }
            }
        }
        match stage {
            Stage::Keyword | Stage::Done => unreachable!(),
            Stage::Counts => {
                (nv, nf) = off_counts(toks, line)?;
                b.positions.reserve(capped(nv));
                b.triangles.reserve(capped(nf));
                stage = if nv > 0 {
                    Stage::Vertices
                } else if nf > 0 {
                    Stage::Faces
                } else {
                    Stage::Done
                };
            }
            Stage::Vertices => {
                let p = parse_xyz(&mut toks, line, "vertex")?;
                b.positions.push(p);
                if b.positions.len() == nv {
                    stage = if nf > 0 { Stage::Faces } else { Stage::Done };
                }
            }
            Stage::Faces => {
                let Ok(n) = first.parse::<usize>() else {
                    return parse_fail(format!(
                        "line {line}: face {face}: invalid corner count '{first}'"
                    ));
                };
                toks.next();
                if n < 3 {
                    return too_few_corners(line, face, n);
                }
                corners.clear();
                for k in 0..n {
                    let Some(tok) = toks.next() else {
                        return parse_fail(format!(
                            "line {line}: face {face}: expected {n} vertex indices, found {k}"
                        ));
                    };
                    corners.push(parse_index(tok, line, face)?);
                }
                b.add_face(&corners);
                face += 1;
                if face == nf {
                    stage = Stage::Done;
                }
            }
        }
        if stage == Stage::Done {
            break; // anything after the last face is ignored
        }
    }
    match stage {
        Stage::Done => Ok(b),
        Stage::Keyword => parse_fail("empty file: expected 'OFF'".into()),
        Stage::Counts => parse_fail(format!(
            "line {last_line}: unexpected end of file: expected the vertex and face counts"
        )),
        Stage::Vertices => parse_fail(format!(
            "line {last_line}: unexpected end of file: expected {nv} vertices, found {}",
            b.positions.len()
        )),
        Stage::Faces => parse_fail(format!(
            "line {last_line}: unexpected end of file: expected {nf} faces, found {face}"
        )),
    }
}

/// Checks an OFF keyword such as `OFF`, `COFF`, `NOFF`, `STOFF`.
fn off_keyword(kw: &str, next: Option<&str>, line: usize) -> Result<(), Fail> {
    let Some(prefix) = kw.strip_suffix("OFF") else {
        return parse_fail(format!(
            "line {line}: expected 'OFF' or the vertex and face counts, found '{kw}'"
        ));
    };
    if prefix.contains('4') || prefix.contains('n') {
        return parse_fail(format!(
            "line {line}: '{kw}' (not 3-dimensional) is not supported"
        ));
    }
    let known = ["", "C", "N", "NC", "CN", "ST", "STC", "STN", "STNC", "STCN"];
    if !known.contains(&prefix) {
        return parse_fail(format!("line {line}: unknown OFF keyword '{kw}'"));
    }
    if next == Some("BINARY") {
        return parse_fail(format!("line {line}: binary OFF is not supported"));
    }
    Ok(())
}

/// Parses `nv nf [ne]`.
fn off_counts<'a>(
    mut toks: impl Iterator<Item = &'a str>,
    line: usize,
) -> Result<(usize, usize), Fail> {
    let mut counts = [0usize; 2];
    for (c, what) in counts.iter_mut().zip(["vertex", "face"]) {
        let Some(tok) = toks.next() else {
            return parse_fail(format!("line {line}: expected the {what} count"));
        };
        let Ok(v) = tok.parse::<usize>() else {
            return parse_fail(format!("line {line}: invalid {what} count '{tok}'"));
        };
        *c = v;
    }
    // The edge count, if present, is not used (many writers put 0 there).
    if let Some(tok) = toks.next() {
        if tok.parse::<usize>().is_err() {
            return parse_fail(format!("line {line}: invalid edge count '{tok}'"));
        }
    }
    Ok((counts[0], counts[1]))
}

// ---------------------------------------------------------------------------
// PLY reading
// ---------------------------------------------------------------------------

/// A `vertex` element: `x`, `y`, `z` of any scalar type, converted to `f64`
/// (exactly, for every PLY type).
#[derive(Default)]
struct PlyVertex {
    p: [f64; 3],
}

impl PlyVertex {
    fn set(&mut self, name: &str, v: f64) -> PropertyAccessResult {
        let k = match name {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return PropertyAccessResult::Ignored,
        };
        self.p[k] = v;
        PropertyAccessResult::Set
    }
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self::default()
    }
    fn set_char(&mut self, n: &str, v: i8) -> PropertyAccessResult {
        self.set(n, v.into())
    }
    fn set_uchar(&mut self, n: &str, v: u8) -> PropertyAccessResult {
        self.set(n, v.into())
    }
    fn set_short(&mut self, n: &str, v: i16) -> PropertyAccessResult {
        self.set(n, v.into())
    }
    fn set_ushort(&mut self, n: &str, v: u16) -> PropertyAccessResult {
        self.set(n, v.into())
    }
    fn set_int(&mut self, n: &str, v: i32) -> PropertyAccessResult {
        self.set(n, v.into())
    }
    fn set_uint(&mut self, n: &str, v: u32) -> PropertyAccessResult {
        self.set(n, v.into())
    }
    fn set_float(&mut self, n: &str, v: f32) -> PropertyAccessResult {
        self.set(n, v.into())
    }
    fn set_double(&mut self, n: &str, v: f64) -> PropertyAccessResult {
        self.set(n, v)
    }
}

fn is_index_property(name: &str) -> bool {
    name == "vertex_indices" || name == "vertex_index"
}

/// A `face` element: the `vertex_indices` (or `vertex_index`) list, of any
/// integer type. `int` and `uint` lists are filled in place (one allocation
/// per face); the narrower types go through a temporary.
#[derive(Default)]
struct PlyFace {
    unsigned: Vec<u32>,
    signed: Vec<i32>,
}

impl PlyFace {
    fn set_narrow<T: Copy + Into<i32>>(&mut self, n: &str, v: &[T]) -> PropertyAccessResult {
        if !is_index_property(n) {
            return PropertyAccessResult::Ignored;
        }
        self.signed.clear();
        self.signed.extend(v.iter().map(|&x| x.into()));
        PropertyAccessResult::Set
    }

    /// The corners, or the first negative index. Converting an `int` list
    /// reuses its allocation.
    fn into_corners(self) -> Result<Vec<u32>, i32> {
        if self.signed.is_empty() {
            return Ok(self.unsigned);
        }
        match self.signed.iter().find(|&&i| i < 0) {
            Some(&neg) => Err(neg),
            None => Ok(self.signed.into_iter().map(|i| i as u32).collect()),
        }
    }
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        Self::default()
    }
    fn set_list_char(&mut self, n: &str, v: Vec<i8>) -> PropertyAccessResult {
        self.set_narrow(n, &v)
    }
    fn set_list_uchar(&mut self, n: &str, v: Vec<u8>) -> PropertyAccessResult {
        self.set_narrow(n, &v)
    }
    fn set_list_short(&mut self, n: &str, v: Vec<i16>) -> PropertyAccessResult {
        self.set_narrow(n, &v)
    }
    fn set_list_ushort(&mut self, n: &str, v: Vec<u16>) -> PropertyAccessResult {
        self.set_narrow(n, &v)
    }
    fn begin_list_int(&mut self, n: &str, _len: usize) -> BeginList<'_, i32> {
        if is_index_property(n) {
            BeginList::Fill(&mut self.signed)
        } else {
            BeginList::UseSetter
        }
    }
    fn begin_list_uint(&mut self, n: &str, _len: usize) -> BeginList<'_, u32> {
        if is_index_property(n) {
            BeginList::Fill(&mut self.unsigned)
        } else {
            BeginList::UseSetter
        }
    }
}

/// Any other element: read and dropped.
struct PlySkip;

impl PropertyAccess for PlySkip {
    fn new() -> Self {
        PlySkip
    }
}

fn ply_format(e: Encoding) -> &'static str {
    match e {
        Encoding::Ascii => "ply (ascii)",
        Encoding::BinaryLittleEndian => "ply (binary little endian)",
        Encoding::BinaryBigEndian => "ply (binary big endian)",
    }
}

fn parse_ply<R: BufRead>(reader: R) -> Result<Loaded, Fail> {
    let mut reader = PlyReader::new(reader);
    let header = PlyParser::<PlySkip>::new()
        .read_header(&mut reader)
        .map_err(|e| ply_fail(e, "invalid ply header"))?;
    check_ply_header(&header)?;
    let enc = header.encoding;
    // `line()` is the number of the next line, the first after `end_header`.
    let mut line = reader.line().saturating_sub(1);
    let r = reader.get_mut();
    let mut text = Vec::with_capacity(256);
    let vertex_parser = PlyParser::<PlyVertex>::new();
    let face_parser = PlyParser::<PlyFace>::new();
    let skip_parser = PlyParser::<PlySkip>::new();
    let mut b = Builder::default();
    for (name, def) in &header.elements {
        match name.as_str() {
            "vertex" => {
                b.positions.reserve(capped(def.count));
                for i in 0..def.count {
                    let v = read_ply_element(&vertex_parser, r, enc, def, i, &mut line, &mut text)?;
                    b.positions.push(DVec3::from_array(v.p));
                }
            }
            "face" => {
                b.triangles.reserve(capped(def.count));
                for i in 0..def.count {
                    let f = read_ply_element(&face_parser, r, enc, def, i, &mut line, &mut text)?;
                    let at = ply_location(enc, line, "face", i);
                    match f.into_corners() {
                        Err(neg) => {
                            return parse_fail(format!("{at}: negative vertex index {neg}"));
                        }
                        Ok(c) if c.len() < 3 => {
                            return parse_fail(format!(
                                "{at} has {} corner{}, a face needs at least 3",
                                c.len(),
                                if c.len() == 1 { "" } else { "s" }
                            ));
                        }
                        Ok(c) => b.add_face(&c),
                    }
                }
            }
            _ => {
                for i in 0..def.count {
                    read_ply_element(&skip_parser, r, enc, def, i, &mut line, &mut text)?;
                }
            }
        }
    }
    Ok(b.finish(ply_format(enc)))
}

/// Requires `vertex` with scalar `x`, `y`, `z` and `face` with an integer
/// list `vertex_indices` or `vertex_index`.
fn check_ply_header(h: &Header) -> Result<(), Fail> {
    let Some(vertex) = h.elements.get("vertex") else {
        return parse_fail("ply header has no 'vertex' element".into());
    };
    for c in ["x", "y", "z"] {
        match vertex.properties.get(c).map(|p| &p.data_type) {
            Some(PropertyType::Scalar(_)) => {}
            Some(PropertyType::List(..)) => {
                return parse_fail(format!("ply vertex property '{c}' is a list"));
            }
            None => return parse_fail(format!("ply vertex element has no '{c}' property")),
        }
    }
    let Some(face) = h.elements.get("face") else {
        return parse_fail("ply header has no 'face' element (point clouds are not meshes)".into());
    };
    let Some(p) = face
        .properties
        .values()
        .find(|p| is_index_property(&p.name))
    else {
        return parse_fail(
            "ply face element has no 'vertex_indices' or 'vertex_index' property".into(),
        );
    };
    match &p.data_type {
        PropertyType::List(_, ScalarType::Float | ScalarType::Double) => parse_fail(format!(
            "ply face property '{}' is a list of floating-point numbers, expected integers",
            p.name
        )),
        PropertyType::List(..) => Ok(()),
        PropertyType::Scalar(_) => {
            parse_fail(format!("ply face property '{}' is not a list", p.name))
        }
    }
}

fn ply_location(enc: Encoding, line: usize, element: &str, i: usize) -> String {
    match enc {
        Encoding::Ascii => format!("line {line}: {element} {i}"),
        _ => format!("{element} {i}"),
    }
}

/// Reads element `i` of `def`. For ASCII, `line` is the last line read.
fn read_ply_element<E: PropertyAccess, R: BufRead>(
    parser: &PlyParser<E>,
    r: &mut R,
    enc: Encoding,
    def: &ElementDef,
    i: usize,
    line: &mut usize,
    text: &mut Vec<u8>,
) -> Result<E, Fail> {
    let name = &def.name;
    let result = match enc {
        Encoding::Ascii => {
            text.clear();
            if r.read_until(b'\n', text)? == 0 {
                return parse_fail(format!(
                    "line {}: unexpected end of file: expected {} {name} elements, found {i}",
                    *line, def.count
                ));
            }
            *line += 1;
            let Ok(s) = std::str::from_utf8(text) else {
                return parse_fail(format!("line {}: {name} {i}: not ascii text", *line));
            };
            parser.read_ascii_element(s, def)
        }
        Encoding::BinaryLittleEndian => parser.read_little_endian_element(r, def),
        Encoding::BinaryBigEndian => parser.read_big_endian_element(r, def),
    };
    result.map_err(|e| {
        if e.kind() == io::ErrorKind::UnexpectedEof && enc != Encoding::Ascii {
            return Fail::Parse(format!(
                "unexpected end of file in {name} {i} (the header announces {})",
                def.count
            ));
        }
        ply_fail(e, &ply_location(enc, *line, name, i))
    })
}

/// Turns a `ply-rs-bw` error into a one-line message after `at`.
fn ply_fail(e: PlyParseError, at: &str) -> Fail {
    use io::ErrorKind as K;
    if !matches!(
        e.kind(),
        K::InvalidInput | K::InvalidData | K::UnexpectedEof
    ) {
        return Fail::Io(io::Error::new(e.kind(), e.to_string()));
    }
    let at = match e.line() {
        Some(l) if !at.starts_with("line ") => format!("line {l}: {at}"),
        _ => at.to_string(),
    };
    Fail::Parse(format!("{at}: {}", ply_message(&e)))
}

/// The crate's messages look like "Line 4: Couldn't parse line.\n\tString:
/// 'property floot x\n'\n\tError: ParseError { .. }": keep the first
/// sentence and the quoted input, drop the parser's debug output.
fn ply_message(e: &PlyParseError) -> String {
    let full = e.to_string();
    let text = match (e.line(), full.split_once(": ")) {
        (Some(_), Some((prefix, rest))) if prefix.starts_with("Line ") => rest,
        _ => &full[..],
    };
    let (first, rest) = text.split_once('\n').unwrap_or((text, ""));
    let first = first.trim().trim_end_matches('.');
    let mut msg = match first {
        "Parse error" => "invalid value".to_string(),
        _ => {
            let mut m = first.to_string();
            if let Some(c) = m.get(..1) {
                let lower = c.to_ascii_lowercase();
                m.replace_range(..1, &lower);
            }
            m
        }
    };
    for key in ["String: '", "Value: '"] {
        if let Some(i) = rest.find(key) {
            let after = &rest[i + key.len()..];
            let end = after
                .find("'\n")
                .or_else(|| after.rfind('\''))
                .unwrap_or(after.len());
            let quoted = after[..end].trim_end();
            match quoted.char_indices().nth(60) {
                Some((cut, _)) => msg.push_str(&format!(": '{}...'", &quoted[..cut])),
                None => msg.push_str(&format!(": '{quoted}'")),
            }
            break;
        }
    }
    msg
}

// ---------------------------------------------------------------------------
// STL
// ---------------------------------------------------------------------------

/// Chooses binary when the size matches the triangle count in the header
/// (binary files may start with `solid` too), else ASCII when the file
/// starts with `solid`, else binary.
fn read_stl(path: &Path) -> Result<Loaded, Fail> {
    let mut file = File::open(path)?;
    let len = file.metadata()?.len();
    let mut head = Vec::with_capacity(84);
    (&mut file).take(84).read_to_end(&mut head)?;
    let count =
        (head.len() == 84).then(|| u32::from_le_bytes([head[80], head[81], head[82], head[83]]));
    let ascii = head.trim_ascii_start().len() >= 5
        && head.trim_ascii_start()[..5].eq_ignore_ascii_case(b"solid");
    match count {
        Some(n) if len == 84 + 50 * u64::from(n) => {
            parse_binary_stl(BufReader::with_capacity(1 << 16, file), n, len)
        }
        _ if ascii => {
            drop(file);
            parse_ascii_stl(open(path)?)
        }
        Some(n) => parse_binary_stl(BufReader::with_capacity(1 << 16, file), n, len),
        None => parse_fail(
            "file is shorter than a binary stl header (84 bytes) and does not start with 'solid'"
                .into(),
        ),
    }
}

/// Exactly-equal positions share a vertex (`0.0 == -0.0`), numbered in
/// order of first appearance.
#[derive(Default)]
struct Welder {
    map: HashMap<WeldKey, u32, BuildHasherDefault<WeldHasher>>,
}

#[derive(PartialEq, Eq)]
struct WeldKey([u64; 3]);

impl std::hash::Hash for WeldKey {
    fn hash<H: Hasher>(&self, h: &mut H) {
        for &k in &self.0 {
            h.write_u64(k);
        }
    }
}

/// FxHash-style combining with a murmur3 finaliser (coordinates often have
/// all-zero low mantissa bits, which plain FxHash maps to few buckets).
#[derive(Default)]
struct WeldHasher(u64);

impl Hasher for WeldHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut a = [0u8; 8];
            a[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(a));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn finish(&self) -> u64 {
        let mut h = self.0;
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
        h ^ (h >> 33)
    }
}

impl Welder {
    fn vertex(&mut self, b: &mut Builder, p: DVec3) -> u32 {
        let key = WeldKey(p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() }));
        *self.map.entry(key).or_insert_with(|| {
            b.positions.push(p);
            (b.positions.len() - 1) as u32
        })
    }
}

/// Reads `n` triangles from `r`, which is positioned after the 84-byte
/// header of a file of `len` bytes.
fn parse_binary_stl<R: Read>(mut r: R, n: u32, len: u64) -> Result<Loaded, Fail> {
    let need = 84 + 50 * u64::from(n);
    if len < need {
        return parse_fail(format!(
            "binary stl header announces {n} triangles ({need} bytes), but the file has {len} bytes"
        ));
    }
    let mut b = Builder::default();
    b.triangles.reserve(capped(n as usize));
    let mut weld = Welder::default();
    let mut rec = [0u8; 50];
    for _ in 0..n {
        r.read_exact(&mut rec)?;
        let f = |o: usize| {
            f64::from(f32::from_le_bytes([
                rec[o],
                rec[o + 1],
                rec[o + 2],
                rec[o + 3],
            ]))
        };
        // Bytes 0..12 are the normal, 48..50 the attribute count: unused.
        let mut t = [0u32; 3];
        for (k, c) in t.iter_mut().enumerate() {
            let o = 12 + 12 * k;
            *c = weld.vertex(&mut b, DVec3::new(f(o), f(o + 4), f(o + 8)));
        }
        b.triangles.push(t);
    }
    Ok(b.finish("stl (binary)"))
}

/// `solid name` { `facet [normal nx ny nz]` `outer loop` (`vertex x y z`)3+
/// `endloop` `endfacet` } `endsolid [name]`, keywords in any case; several
/// solids in one file are concatenated. Loops of more than three vertices
/// are fan-split.
fn parse_ascii_stl<R: BufRead>(reader: R) -> Result<Loaded, Fail> {
    #[derive(Clone, Copy, PartialEq)]
    enum St {
        Outside,
        InSolid,
        Facet,
        Normal(u8),
        AfterNormal,
        Outer,
        InLoop,
        Vertex(u8),
        AfterLoop,
    }
    let mut b = Builder::default();
    let mut weld = Welder::default();
    let mut st = St::Outside;
    let mut facet = 0usize;
    let mut pts: Vec<DVec3> = Vec::with_capacity(8);
    let mut xyz = [0.0f64; 3];
    let mut corners: Vec<u32> = Vec::with_capacity(8);
    let mut last_line = 0;
    let mut lines = Lines::new(reader);
    while let Some((line, text)) = lines.next(None)? {
        last_line = line;
        for tok in text.split_ascii_whitespace() {
            let is = |kw: &str| tok.eq_ignore_ascii_case(kw);
            let expected = |what: &str| {
                let at = match st {
                    St::Outside | St::InSolid => String::new(),
                    _ => format!("facet {facet}: "),
                };
                parse_fail::<()>(format!("line {line}: {at}expected {what}, found '{tok}'"))
            };
            match st {
                St::Outside if is("solid") => {
                    st = St::InSolid;
                    break; // the rest of the line is the solid's name
                }
                St::Outside => expected("'solid'")?,
                St::InSolid if is("facet") => st = St::Facet,
                St::InSolid if is("endsolid") => {
                    st = St::Outside;
                    break;
                }
                St::InSolid => expected("'facet' or 'endsolid'")?,
                St::Facet if is("normal") => st = St::Normal(0),
                St::Facet | St::AfterNormal if is("outer") => st = St::Outer,
                St::Facet => expected("'normal' or 'outer'")?,
                St::AfterNormal => expected("'outer'")?,
                St::Normal(k) => {
                    if parse_coord(tok).is_none() {
                        expected("a normal coordinate")?;
                    }
                    st = if k == 2 {
                        St::AfterNormal
                    } else {
                        St::Normal(k + 1)
                    };
                }
                St::Outer if is("loop") => st = St::InLoop,
                St::Outer => expected("'loop'")?,
                St::InLoop if is("vertex") => st = St::Vertex(0),
                St::InLoop if is("endloop") => st = St::AfterLoop,
                St::InLoop => expected("'vertex' or 'endloop'")?,
                St::Vertex(k) => {
                    let Some(v) = parse_coord(tok) else {
                        return parse_fail(format!(
                            "line {line}: facet {facet}: invalid coordinate '{tok}'"
                        ));
                    };
                    xyz[k as usize] = v;
                    st = if k == 2 {
                        pts.push(DVec3::from_array(xyz));
                        St::InLoop
                    } else {
                        St::Vertex(k + 1)
                    };
                }
                St::AfterLoop if is("endfacet") => {
                    if pts.len() < 3 {
                        return too_few_corners(line, facet, pts.len());
                    }
                    corners.clear();
                    for &p in &pts {
                        corners.push(weld.vertex(&mut b, p));
                    }
                    pts.clear();
                    b.add_face(&corners);
                    facet += 1;
                    st = St::InSolid;
                }
                St::AfterLoop => expected("'endfacet'")?,
            }
        }
        if st == St::Vertex(1) || st == St::Vertex(2) {
            return parse_fail(format!(
                "line {line}: facet {facet}: expected 3 coordinates after 'vertex'"
            ));
        }
    }
    match st {
        // A missing `endsolid` is tolerated.
        St::Outside | St::InSolid => Ok(b.finish("stl (ascii)")),
        _ => parse_fail(format!(
            "line {last_line}: unexpected end of file inside facet {facet}"
        )),
    }
}

// ---------------------------------------------------------------------------
// PLY writing
// ---------------------------------------------------------------------------

fn check_ply_out(d: &PlyOut) {
    let (nv, nf) = (d.positions.len(), d.triangles.len());
    assert!(
        nv <= i32::MAX as usize,
        "write_ply: {nv} vertices do not fit PLY int indices"
    );
    let check = |element: &str, props: &[(&str, &[i32])], color: Option<usize>, n: usize| {
        for (name, vals) in props {
            assert!(
                !name.is_empty() && name.bytes().all(|c| c.is_ascii_graphic()),
                "write_ply: {element} property name {name:?} is not a single word"
            );
            assert_eq!(
                vals.len(),
                n,
                "write_ply: {element} property {name:?} has {} values for {n} {element}s",
                vals.len()
            );
        }
        if let Some(len) = color {
            assert_eq!(
                len, n,
                "write_ply: {len} {element} colours for {n} {element}s"
            );
        }
    };
    check("vertex", &d.vertex_int, d.vertex_color.map(|c| c.len()), nv);
    check("face", &d.face_int, d.face_color.map(|c| c.len()), nf);
}

fn ply_header(d: &PlyOut, ascii: bool) -> String {
    let mut h = String::with_capacity(512);
    h.push_str("ply\n");
    h.push_str(if ascii {
        "format ascii 1.0\n"
    } else {
        "format binary_little_endian 1.0\n"
    });
    for c in &d.comments {
        let c = c.replace(['\n', '\r'], " ");
        h.push_str("comment");
        if !c.is_empty() {
            h.push(' ');
            h.push_str(&c);
        }
        h.push('\n');
    }
    let mut element =
        |name: &str, n: usize, first: &[&str], ints: &[(&str, &[i32])], color: bool| {
            h.push_str(&format!("element {name} {n}\n"));
            for p in first {
                h.push_str(p);
                h.push('\n');
            }
            for (p, _) in ints {
                h.push_str(&format!("property int {p}\n"));
            }
            if color {
                h.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
            }
        };
    element(
        "vertex",
        d.positions.len(),
        &[
            "property double x",
            "property double y",
            "property double z",
        ],
        &d.vertex_int,
        d.vertex_color.is_some(),
    );
    element(
        "face",
        d.triangles.len(),
        &["property list uchar int vertex_indices"],
        &d.face_int,
        d.face_color.is_some(),
    );
    h.push_str("end_header\n");
    h
}

fn write_ply_to<W: Write>(w: &mut W, d: &PlyOut, ascii: bool) -> io::Result<()> {
    w.write_all(ply_header(d, ascii).as_bytes())?;
    // One record buffer for all elements: no allocation per element.
    let mut rec: Vec<u8> = Vec::with_capacity(256);
    for (i, p) in d.positions.iter().enumerate() {
        rec.clear();
        if ascii {
            // `{:?}` is the shortest representation that parses back to the
            // same f64, with an exponent for very large or small values.
            write!(rec, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
            for (_, v) in &d.vertex_int {
                write!(rec, " {}", v[i])?;
            }
            if let Some(c) = d.vertex_color {
                let [r, g, b] = c[i];
                write!(rec, " {r} {g} {b}")?;
            }
            rec.push(b'\n');
        } else {
            for c in p.to_array() {
                rec.extend_from_slice(&c.to_le_bytes());
            }
            for (_, v) in &d.vertex_int {
                rec.extend_from_slice(&v[i].to_le_bytes());
            }
            if let Some(c) = d.vertex_color {
                rec.extend_from_slice(&c[i]);
            }
        }
        w.write_all(&rec)?;
    }
    for (i, t) in d.triangles.iter().enumerate() {
        rec.clear();
        if ascii {
            write!(rec, "3 {} {} {}", t[0], t[1], t[2])?;
            for (_, v) in &d.face_int {
                write!(rec, " {}", v[i])?;
            }
            if let Some(c) = d.face_color {
                let [r, g, b] = c[i];
                write!(rec, " {r} {g} {b}")?;
            }
            rec.push(b'\n');
        } else {
            rec.push(3);
            for &v in t {
                rec.extend_from_slice(&(v as i32).to_le_bytes());
            }
            for (_, v) in &d.face_int {
                rec.extend_from_slice(&v[i].to_le_bytes());
            }
            if let Some(c) = d.face_color {
                rec.extend_from_slice(&c[i]);
            }
        }
        w.write_all(&rec)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A unique path in the temporary directory; the file is removed on drop.
    struct Temp(PathBuf);

    impl Temp {
        fn new(name: &str) -> Temp {
            static N: AtomicUsize = AtomicUsize::new(0);
            let n = N.fetch_add(1, Ordering::Relaxed);
            let id = std::process::id();
            Temp(std::env::temp_dir().join(format!("vtile-meshio-{id}-{n}-{name}")))
        }
        fn with(name: &str, content: &[u8]) -> Temp {
            let t = Temp::new(name);
            std::fs::write(&t.0, content).unwrap();
            t
        }
    }

    impl Drop for Temp {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    fn load(name: &str, content: &str) -> Loaded {
        let t = Temp::with(name, content.as_bytes());
        match read_mesh(&t.0) {
            Ok(l) => l,
            Err(e) => panic!("{e}"),
        }
    }

    /// The error message for reading `content` as `name`.
    fn parse_error(name: &str, content: &[u8]) -> String {
        let t = Temp::with(name, content);
        match read_mesh(&t.0) {
            Ok(_) => panic!("{name} should not parse"),
            Err(e @ IoError::Parse { .. }) => {
                let msg = e.to_string();
                assert!(msg.starts_with("cannot parse "), "{msg}");
                assert!(msg.contains(name), "{msg}");
                msg
            }
            Err(e) => panic!("expected a parse error, got {e}"),
        }
    }

    fn bits(p: &[DVec3]) -> Vec<[u64; 3]> {
        p.iter().map(|v| v.to_array().map(f64::to_bits)).collect()
    }

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn ply_round_trip_ascii_and_binary() {
        let positions = vec![
            v(0.1, -0.0, 1.0 / 3.0),
            v(1e-300, 1e300, -123_456_789.123_456_79),
            v(f64::MIN_POSITIVE, f64::MAX, -f64::EPSILON),
            v(2.5, 7.0, 1e-7),
        ];
        let triangles = vec![[0, 1, 2], [0, 2, 3], [3, 2, 1]];
        let tile = [0, 1, -1, 7];
        let seed = [i32::MIN, 0, 1, i32::MAX];
        let vcol = [[0, 0, 0], [255, 128, 1], [1, 2, 3], [9, 9, 9]];
        let ftile = [5, -5, 0];
        let fcol = [[10, 20, 30], [255, 255, 255], [0, 0, 0]];
        let data = PlyOut {
            positions: &positions,
            vertex_int: vec![("tile", &tile), ("seed", &seed)],
            vertex_color: Some(&vcol),
            triangles: &triangles,
            face_int: vec![("tile", &ftile)],
            face_color: Some(&fcol),
            comments: vec!["made by vtile".into(), "two\nlines".into()],
        };
        for ascii in [true, false] {
            let t = Temp::new("round.ply");
            write_ply(&t.0, &data, ascii).unwrap();
            let bytes = std::fs::read(&t.0).unwrap();
            let end = bytes
                .windows(11)
                .position(|w| w == b"end_header\n")
                .unwrap()
                + 11;
            let header = std::str::from_utf8(&bytes[..end]).unwrap();
            let format = if ascii {
                "ascii"
            } else {
                "binary_little_endian"
            };
            let expected = format!(
                "ply\nformat {format} 1.0\ncomment made by vtile\ncomment two lines\n\
                 element vertex 4\nproperty double x\nproperty double y\nproperty double z\n\
                 property int tile\nproperty int seed\n\
                 property uchar red\nproperty uchar green\nproperty uchar blue\n\
                 element face 3\nproperty list uchar int vertex_indices\nproperty int tile\n\
                 property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
            );
            assert_eq!(header, expected);
            if !ascii {
                let vertex = 3 * 8 + 2 * 4 + 3;
                let face = 1 + 3 * 4 + 4 + 3;
                assert_eq!(bytes.len(), end + 4 * vertex + 3 * face);
            }
            let l = read_mesh(&t.0).unwrap();
            assert_eq!(bits(&l.mesh.positions), bits(&positions), "ascii: {ascii}");
            assert_eq!(l.mesh.triangles, triangles);
            assert_eq!(l.polygons_split, 0);
            let want = if ascii {
                "ply (ascii)"
            } else {
                "ply (binary little endian)"
            };
            assert_eq!(l.format, want);
        }
    }

    #[test]
    fn ply_write_minimal_and_empty() {
        let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)];
        let data = PlyOut {
            positions: &positions,
            vertex_int: vec![],
            vertex_color: None,
            triangles: &[[0, 1, 2]],
            face_int: vec![],
            face_color: None,
            comments: vec![],
        };
        let t = Temp::new("min.ply");
        write_ply(&t.0, &data, true).unwrap();
        let text = std::fs::read_to_string(&t.0).unwrap();
        assert!(
            text.ends_with("end_header\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n"),
            "{text}"
        );
        let empty = PlyOut {
            positions: &[],
            triangles: &[],
            ..data
        };
        write_ply(&t.0, &empty, false).unwrap();
        let l = read_mesh(&t.0).unwrap();
        assert!(l.mesh.positions.is_empty() && l.mesh.triangles.is_empty());
    }

    #[test]
    fn ply_ascii_variants() {
        // float/uchar coordinates, `vertex_index` with uchar uint8 counts,
        // a quad, an extra element before the faces, CRLF line ends.
        let l = load(
            "variants.PLY",
            "ply\r\nformat ascii 1.0\r\ncomment hi\r\nelement vertex 5\r\n\
             property float x\r\nproperty uchar y\r\nproperty double z\r\n\
             property float nx\r\nelement edge 1\r\nproperty int vertex1\r\n\
             property int vertex2\r\nelement face 2\r\nproperty uchar flags\r\n\
             property list uint8 uint16 vertex_index\r\nend_header\r\n\
             0.5 0 -1 9\r\n1 2 3.25 9\r\n-2e3 255 0 9\r\n0 0 0 9\r\n1 1 1 9\r\n\
             0 1\r\n7 4 0 1 2 3\r\n7 3 4 3 2\r\n",
        );
        assert_eq!(l.format, "ply (ascii)");
        assert_eq!(
            l.mesh.positions,
            [
                v(0.5, 0.0, -1.0),
                v(1.0, 2.0, 3.25),
                v(-2000.0, 255.0, 0.0),
                v(0.0, 0.0, 0.0),
                v(1.0, 1.0, 1.0)
            ]
        );
        assert_eq!(l.mesh.triangles, [[0, 1, 2], [0, 2, 3], [4, 3, 2]]);
        assert_eq!((l.polygons_split, l.polygon_triangles_added), (1, 2));
    }

    #[test]
    fn ply_binary_big_endian_and_index_types() {
        let mut b: Vec<u8> = b"ply\nformat binary_big_endian 1.0\nelement vertex 4\n\
            property float x\nproperty float y\nproperty float z\nelement face 2\n\
            property list uchar uint vertex_indices\nproperty short tag\n\
            element face_extra 0\nend_header\n"
            .to_vec();
        let pts = [
            [0.0f32, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.1, 0.2, 0.3],
        ];
        for p in pts {
            for c in p {
                b.extend_from_slice(&c.to_be_bytes());
            }
        }
        b.push(4);
        for i in [0u32, 1, 2, 3] {
            b.extend_from_slice(&i.to_be_bytes());
        }
        b.extend_from_slice(&7i16.to_be_bytes());
        b.push(3);
        for i in [3u32, 2, 99] {
            b.extend_from_slice(&i.to_be_bytes());
        }
        b.extend_from_slice(&(-1i16).to_be_bytes());
        let t = Temp::with("be.ply", &b);
        let l = read_mesh(&t.0).unwrap();
        assert_eq!(l.format, "ply (binary big endian)");
        let want: Vec<DVec3> = pts
            .iter()
            .map(|p| DVec3::from_array(p.map(f64::from)))
            .collect();
        assert_eq!(l.mesh.positions, want);
        // Out-of-range index 99 is passed through for the library to report.
        assert_eq!(l.mesh.triangles, [[0, 1, 2], [0, 2, 3], [3, 2, 99]]);
        assert_eq!((l.polygons_split, l.polygon_triangles_added), (1, 2));

        // Signed char indices, little endian.
        let mut b: Vec<u8> = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\n\
            property double x\nproperty double y\nproperty double z\nelement face 1\n\
            property list uchar char vertex_indices\nend_header\n"
            .to_vec();
        for c in [0.0f64, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            b.extend_from_slice(&c.to_le_bytes());
        }
        b.extend_from_slice(&[3, 2, 1, 0]);
        let t = Temp::with("le.ply", &b);
        assert_eq!(read_mesh(&t.0).unwrap().mesh.triangles, [[2, 1, 0]]);
    }

    #[test]
    fn obj_polygons_slashes_and_relative_indices() {
        let l = load(
            "mesh.OBJ",
            "# a comment\nmtllib x.mtl\no first\n\
             v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n\
             vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n\
             g quad\nusemtl m\ns 1\n\
             f 1/1/1 2/2/1 3/3/1 4//1   # the quad\n\
             o second\n\
             v 0.1 0.2 0.3\nv 2 2 2\n\
             f -1/-1 -3/2 -2\n\
             l 1 2\n\n\
             f 5//1 6 4/1\n",
        );
        assert_eq!(l.format, "obj");
        assert_eq!(
            l.mesh.positions,
            [
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(1.0, 1.0, 0.0),
                v(0.0, 1.0, 0.0),
                v(0.1, 0.2, 0.3),
                v(2.0, 2.0, 2.0)
            ]
        );
        assert_eq!(
            l.mesh.triangles,
            [[0, 1, 2], [0, 2, 3], [5, 3, 4], [4, 5, 3]]
        );
        assert_eq!((l.polygons_split, l.polygon_triangles_added), (1, 2));
    }

    #[test]
    fn obj_keeps_unreferenced_vertices_and_out_of_range_indices() {
        let l = load(
            "loose.obj",
            "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 2 3 4\nf 2 3 17\n",
        );
        assert_eq!(l.mesh.positions.len(), 4);
        assert_eq!(l.mesh.positions[0], v(9.0, 9.0, 9.0));
        assert_eq!(l.mesh.triangles, [[1, 2, 3], [1, 2, 16]]);
    }

    #[test]
    fn off_quad_comments_and_blank_lines() {
        let l = load(
            "mesh.off",
            "OFF\n# comment line\n\n  5 2 0   # counts\n\n\
             0 0 0\n1 0 0\n# between\n1 1 0\n0 1 0\n0.5 0.5 1 0.1 0.2 0.3 1.0\n\n\
             4 0 1 2 3\n3 4 3 2   255 0 0\n",
        );
        assert_eq!(l.format, "off");
        assert_eq!(l.mesh.positions.len(), 5);
        assert_eq!(l.mesh.positions[4], v(0.5, 0.5, 1.0));
        assert_eq!(l.mesh.triangles, [[0, 1, 2], [0, 2, 3], [4, 3, 2]]);
        assert_eq!((l.polygons_split, l.polygon_triangles_added), (1, 2));

        // Counts on the keyword line, a `COFF` keyword, and no keyword.
        let l = load(
            "c.off",
            "COFF 3 1 3\n0 0 0 1 0 0 1\n1 0 0\n0 1 0\n3 0 1 2\n",
        );
        assert_eq!(l.mesh.triangles, [[0, 1, 2]]);
        let l = load("n.off", "3 1\n0 0 0\n1 0 0\n0 1 0\n3 2 1 0\n");
        assert_eq!(l.mesh.triangles, [[2, 1, 0]]);
    }

    fn stl_binary(header: &[u8], tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut b = vec![b' '; 80];
        b[..header.len()].copy_from_slice(header);
        b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
        for t in tris {
            b.extend_from_slice(&[0u8; 12]);
            for p in t {
                for c in p {
                    b.extend_from_slice(&c.to_le_bytes());
                }
            }
            b.extend_from_slice(&[0, 0]);
        }
        b
    }

    #[test]
    fn stl_ascii_welds_in_first_seen_order() {
        let l = load(
            "mesh.stl",
            "solid\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n\
             vertex 1 1 0\n  endloop\n endfacet\n\
             FACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 1 0\nVERTEX -0 1 0\n\
             ENDLOOP\nENDFACET\nendsolid\n\
             solid second part\nfacet normal 0 0 0 outer loop vertex 0 1 0 vertex 1 1 0 \
             vertex 0.5 2 0 endloop endfacet\nendsolid second part\n",
        );
        assert_eq!(l.format, "stl (ascii)");
        assert_eq!(
            bits(&l.mesh.positions),
            bits(&[
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(1.0, 1.0, 0.0),
                v(-0.0, 1.0, 0.0),
                v(0.5, 2.0, 0.0)
            ])
        );
        assert_eq!(l.mesh.triangles, [[0, 1, 2], [0, 2, 3], [3, 2, 4]]);
    }

    #[test]
    fn stl_binary_welds_even_with_solid_header() {
        let tris = [
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        ];
        for header in [&b"solid exported by a cad tool\n"[..], b"binary"] {
            let t = Temp::with("bin.stl", &stl_binary(header, &tris));
            let l = read_mesh(&t.0).unwrap();
            assert_eq!(l.format, "stl (binary)");
            assert_eq!(
                l.mesh.positions,
                [
                    v(0.0, 0.0, 0.0),
                    v(1.0, 0.0, 0.0),
                    v(0.0, 1.0, 0.0),
                    v(1.0, 1.0, 0.0)
                ]
            );
            assert_eq!(l.mesh.triangles, [[0, 1, 2], [1, 3, 2]]);
        }
    }

    #[test]
    fn malformed_files_name_the_line_or_element() {
        let cases: &[(&str, &[u8], &str)] = &[
            (
                "short.off",
                b"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
                "line 4: expected 3 coordinates for vertex, found 2",
            ),
            (
                "bad.off",
                b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
                "line 6: face 0: invalid vertex index '-1'",
            ),
            (
                "two.off",
                b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n",
                "line 7: face 1 has 2 corners, a face needs at least 3",
            ),
            (
                "trunc.off",
                b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                "line 6: unexpected end of file: expected 2 faces, found 1",
            ),
            (
                "kw.off",
                b"PLY\n3 1 0\n",
                "line 1: expected 'OFF' or the vertex and face counts, found 'PLY'",
            ),
            ("xoff.off", b"XOFF\n", "line 1: unknown OFF keyword 'XOFF'"),
            (
                "4off.off",
                b"4OFF\n",
                "line 1: '4OFF' (not 3-dimensional) is not supported",
            ),
            ("empty.off", b"# nothing\n\n", "empty file: expected 'OFF'"),
            (
                "garbage.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n",
                "line 4: face 0: invalid corner 'x': vertex index is not an integer",
            ),
            (
                "coord.obj",
                b"v 0 0 0\nv 1 zero 0\n",
                "line 2: invalid coordinate 'zero' for vertex",
            ),
            (
                "line.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n",
                "line 5: face 1 has 2 corners, a face needs at least 3",
            ),
            (
                "zero.obj",
                b"v 0 0 0\nf 0 1 2\n",
                "line 2: face 0: invalid corner '0': vertex index 0",
            ),
            (
                "rel.obj",
                b"v 0 0 0\nf -1 -2 -3\n",
                "line 2: face 0: invalid corner '-2': relative index -2",
            ),
            (
                "vt.obj",
                b"v 0 0 0\nf 1/a 1 1\n",
                "line 2: face 0: invalid corner '1/a'",
            ),
            (
                "vertex.ply",
                b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n\
                  property float y\nproperty float z\nelement face 0\n\
                  property list uchar int vertex_indices\nend_header\n0 0 0\n1 oops 0\n",
                "line 11: vertex 1: ",
            ),
            (
                "value.ply",
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
                  property float y\nproperty float z\nelement face 1\n\
                  property list uchar int vertex_indices\nend_header\n0 0 0\n3 0 1.5 2\n",
                "line 11: face 0: couldn't parse element at index 1",
            ),
            (
                "count.ply",
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
                  property float y\nproperty float z\nelement face 1\n\
                  property list uchar int vertex_indices\nend_header\n0 0 0\n3 0 1\n",
                "line 11: face 0: expected 3 list elements, but found only 2",
            ),
            (
                "neg.ply",
                b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
                  property float y\nproperty float z\nelement face 1\n\
                  property list uchar int vertex_indices\nend_header\n\
                  0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
                "line 13: face 0: negative vertex index -1",
            ),
            (
                "corners.ply",
                b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
                  property float y\nproperty float z\nelement face 1\n\
                  property list uchar int vertex_indices\nend_header\n\
                  0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
                "line 13: face 0 has 2 corners, a face needs at least 3",
            ),
            (
                "eof.ply",
                b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
                  property float y\nproperty float z\nelement face 0\n\
                  property list uchar int vertex_indices\nend_header\n0 0 0\n",
                "line 10: unexpected end of file: expected 3 vertex elements, found 1",
            ),
            (
                "header.ply",
                b"ply\nformat ascii 1.0\nelement vertex 3\nproperty floot x\nend_header\n",
                "line 4: invalid ply header: ",
            ),
            (
                "magic.ply",
                b"OFF\n3 1 0\n",
                "line 1: invalid ply header: expected magic number 'ply'",
            ),
            (
                "noface.ply",
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
                  property float y\nproperty float z\nend_header\n0 0 0\n",
                "ply header has no 'face' element",
            ),
            (
                "floatidx.ply",
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
                  property float y\nproperty float z\nelement face 0\n\
                  property list uchar float vertex_indices\nend_header\n0 0 0\n",
                "ply face property 'vertex_indices' is a list of floating-point numbers",
            ),
            (
                "noz.ply",
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
                  property float y\nelement face 0\n\
                  property list uchar int vertex_indices\nend_header\n0 0\n",
                "ply vertex element has no 'z' property",
            ),
            (
                "loop.stl",
                b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                  vertex 0 1 0\nendfacet\nendsolid x\n",
                "line 7: facet 0: expected 'vertex' or 'endloop', found 'endfacet'",
            ),
            (
                "coord.stl",
                b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n\
                  vertex 0 1 0\nendloop\nendfacet\nendsolid x\n",
                "line 5: facet 0: expected 3 coordinates after 'vertex'",
            ),
            (
                "two.stl",
                b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                  endloop\nendfacet\nendsolid x\n",
                "line 7: face 0 has 2 corners, a face needs at least 3",
            ),
            (
                "eof.stl",
                b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
                "line 4: unexpected end of file inside facet 0",
            ),
            (
                "tiny.stl",
                b"\x00\x01garbage",
                "file is shorter than a binary stl header",
            ),
        ];
        let mut wrong = Vec::new();
        for (name, content, want) in cases {
            let msg = parse_error(name, content);
            if !msg.contains(want) {
                wrong.push(format!("{name}: got {msg:?}, want {want:?}"));
            }
        }
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }

    #[test]
    fn truncated_binary_files_name_the_element() {
        let positions = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)];
        let tris = [[0, 1, 2], [2, 1, 0]];
        let data = PlyOut {
            positions: &positions,
            vertex_int: vec![],
            vertex_color: None,
            triangles: &tris,
            face_int: vec![],
            face_color: None,
            comments: vec![],
        };
        let t = Temp::new("trunc.ply");
        write_ply(&t.0, &data, false).unwrap();
        let mut bytes = std::fs::read(&t.0).unwrap();
        let n = bytes.len();
        let msg = parse_error("cut.ply", &bytes[..n - 3]);
        assert!(
            msg.contains("unexpected end of file in face 1 (the header announces 2)"),
            "{msg}"
        );

        // A negative index in a binary file names the face: the last face
        // is `3 a b c`, four bytes each; make `b` negative.
        bytes[n - 8..n - 4].copy_from_slice(&(-4i32).to_le_bytes());
        let msg = parse_error("neg.ply", &bytes);
        assert!(msg.contains(": face 1: negative vertex index -4"), "{msg}");

        let tri = [[[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]; 2];
        let mut stl = stl_binary(b"", &tri);
        stl.truncate(stl.len() - 1);
        let msg = parse_error("cut.stl", &stl);
        assert!(
            msg.contains(
                "binary stl header announces 2 triangles (184 bytes), but the file has 183"
            ),
            "{msg}"
        );
    }

    #[test]
    fn other_errors() {
        let t = Temp::with("mesh.xyz", b"1 2 3\n");
        let e = read_mesh(&t.0).err().unwrap();
        assert!(matches!(e, IoError::UnknownFormat { .. }));
        assert!(e.to_string().starts_with("unknown mesh format for "), "{e}");
        let missing = Temp::new("missing.obj");
        let e = read_mesh(&missing.0).err().unwrap();
        assert!(matches!(e, IoError::Io { .. }), "{e}");
        assert!(e.to_string().contains("missing.obj"), "{e}");
        let e = read_mesh(Path::new("no_extension")).err().unwrap();
        assert!(matches!(e, IoError::UnknownFormat { .. }));
    }
}

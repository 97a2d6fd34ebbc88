//! Mesh file input (PLY, OBJ, OFF, STL) and PLY output for the `vtile` CLI.
//!
//! Reading keeps every vertex exactly as stored and in file order: nothing is
//! welded, removed or reordered, so vertex `i` of the result is vertex `i` of
//! the file. The one exception is STL, a triangle soup without shared
//! vertices, where exactly equal positions are welded (see [`read_mesh`]).
//! Faces with more than three corners are fan-split, `(c0, ci, ci+1)`, and
//! counted in [`Loaded`]. Vertex indices that are out of range are passed
//! through unchanged: the library validates the mesh, and
//! [`Loaded::explain`] turns its message back into the file's numbering.
//!
//! Numbering: messages name elements as the file numbers them, OBJ vertices
//! and faces from 1, OFF, PLY and STL from 0, with the 1-based line for text
//! formats (`line 12: face 7: ...`).
//!
//! Limits, so that memory stays proportional to the mesh: a line is at most
//! [`MAX_LINE`] bytes, echoed tokens are cut to 40 characters (`'abc…'`), and
//! counts in headers (OFF, PLY, binary STL) are checked against the file's
//! size before anything is allocated for them.
//!
//! All four readers are written here (PLY ASCII and binary little and big
//! endian too): `ply-rs-bw` let a property declared twice misalign the
//! columns, refused property names with a colon (`vtile:tile`, which the
//! OpenMesh adapter writes) and leaked debug text into its messages; `tobj`
//! renumbers vertices; `stl_io` guesses ASCII from a `solid` header.

use std::borrow::Cow;
use std::collections::{HashMap, HashSet};
use std::fmt;
use std::fs::File;
use std::hash::{BuildHasherDefault, Hasher};
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use glam::DVec3;
use vtile::{FaceId, MeshError, VertexId};

/// The longest line the text readers accept, in bytes (1 MiB).
pub const MAX_LINE: usize = 1 << 20;

/// Echoed tokens are cut to this many characters.
const MAX_ECHO: usize = 40;

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Stanford PLY, ASCII or binary.
    Ply,
    /// Wavefront OBJ.
    Obj,
    /// Object File Format (ASCII).
    Off,
    /// STL, ASCII or binary.
    Stl,
}

impl Format {
    /// The format for a file name's extension (case-insensitive).
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "ply" => Some(Format::Ply),
            "obj" => Some(Format::Obj),
            "off" => Some(Format::Off),
            "stl" => Some(Format::Stl),
            _ => None,
        }
    }
}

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
    /// Things the user should know about how the file was read (a binary
    /// STL whose count was 0, padding after the last triangle).
    pub notes: Vec<String>,
    /// The file's own numbering, for messages.
    pub numbering: Numbering,
}

/// How the file numbers its elements: maps the mesh's triangles and
/// vertices back to the file's faces, vertices and lines.
#[derive(Default)]
pub struct Numbering {
    /// 1 for OBJ (vertices and faces count from 1), else 0.
    base: u64,
    /// `"face"`, or `"facet"` for STL.
    face_word: &'static str,
    /// The file's face of each triangle.
    tri_face: Vec<u32>,
    /// The line of each file face (text formats; empty for binary ones).
    face_line: Vec<u32>,
    /// The line of each vertex (OBJ, OFF, ASCII PLY; empty otherwise).
    vertex_line: Vec<u32>,
    /// STL: the first facet that uses each (welded) vertex.
    vertex_facet: Vec<u32>,
    /// The first face with a repeated corner, and the number of such faces.
    repeated: Option<RepeatedCorner>,
    repeated_faces: usize,
    /// Number of faces in the file.
    faces: usize,
}

/// A file face that uses a vertex twice.
#[derive(Clone, Copy)]
struct RepeatedCorner {
    face: u32,
    vertex: u32,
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
    let Some(format) = Format::from_path(path) else {
        return Err(IoError::UnknownFormat { path: path.into() });
    };
    let io = |source| IoError::Io {
        path: path.into(),
        source,
    };
    let file = File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if meta.is_dir() {
        return Err(io(io::Error::other("is a directory")));
    }
    // Only a regular file's size is known in advance (not a pipe's or a
    // device's).
    let len = meta.is_file().then_some(meta.len());
    parse(format, BufReader::with_capacity(1 << 16, file), len).map_err(|e| e.at(path))
}

/// Reads a mesh from bytes (the fuzzers' entry point); `name` stands for
/// the file in messages.
#[allow(dead_code)] // for tests and the fuzzers
pub fn read_bytes(format: Format, bytes: &[u8], name: &Path) -> Result<Loaded, IoError> {
    parse(format, bytes, Some(bytes.len() as u64)).map_err(|e| e.at(name))
}

fn parse<R: BufRead>(format: Format, r: R, len: Option<u64>) -> Result<Loaded, Fail> {
    match format {
        Format::Ply => parse_ply(r, len),
        Format::Obj => parse_obj(r).map(|b| b.finish("obj")),
        Format::Off => parse_off(r, len).map(|b| b.finish("off")),
        Format::Stl => parse_stl(r, len),
    }
}

/// Data for [`write_ply`]. All per-vertex slices have `positions.len()`
/// entries, all per-face slices `triangles.len()`.
pub struct PlyOut<'a> {
    /// Vertex positions, written as `double x`, `double y`, `double z`.
    pub positions: &'a [glam::DVec3],
    /// Extra `int` vertex properties, e.g. `("tile", ..)`, `("seed", ..)`.
    pub vertex_int: Vec<(&'a str, &'a [i32])>,
    /// Extra `float` vertex properties, written after the int ones.
    pub vertex_float: Vec<(&'a str, &'a [f32])>,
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

impl<'a> PlyOut<'a> {
    /// Positions and triangles only: no properties, colours or comments.
    pub fn new(positions: &'a [glam::DVec3], triangles: &'a [[u32; 3]]) -> Self {
        PlyOut {
            positions,
            vertex_int: vec![],
            vertex_float: vec![],
            vertex_color: None,
            triangles,
            face_int: vec![],
            face_color: None,
            comments: vec![],
        }
    }
}

/// Writes a PLY file: `format ascii 1.0` or `format binary_little_endian 1.0`,
/// `element vertex N` (`double x y z`, then the int properties, then
/// colours), `element face M` (`list uchar int vertex_indices`, then the int
/// properties, then colours). ASCII coordinates are printed in Rust's
/// shortest round-trip form, so both encodings reproduce positions exactly.
///
/// The file is written atomically: into a temporary file in the same
/// folder, renamed to `path` once complete (a failed write removes it).
///
/// # Panics
///
/// If a property slice's length does not match its element count, a
/// property name is not a single PLY word, or there are more than
/// `i32::MAX` vertices.
pub fn write_ply(path: &Path, data: &PlyOut, ascii: bool) -> Result<(), IoError> {
    check_ply_out(data);
    write_atomic(path, |w| write_ply_to(w, data, ascii))
}

/// Writes `path` through a temporary file in its folder, then renames it:
/// a reader never sees a half-written file, and a failure leaves no file.
pub fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> Result<(), IoError> {
    let name = path
        .file_name()
        .map_or_else(Default::default, |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let io_err = |source| IoError::Io {
        path: path.into(),
        source,
    };
    let result = (|| {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        body(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err)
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

/// `'tok'`, cut to [`MAX_ECHO`] characters with an ellipsis, control
/// characters escaped: a message never echoes a whole line or binary junk.
fn q(tok: &str) -> String {
    let mut s = String::with_capacity(tok.len().min(4 * MAX_ECHO) + 4);
    s.push('\'');
    for (i, c) in tok.chars().enumerate() {
        if i == MAX_ECHO {
            s.push('…');
            break;
        }
        if c.is_control() {
            s.extend(c.escape_default());
        } else {
            s.push(c);
        }
    }
    s.push('\'');
    s
}

/// `n word` or `n words`.
fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else if let Some(stem) = word.strip_suffix("ex") {
        format!("{n} {stem}ices")
    } else {
        format!("{n} {word}s")
    }
}

fn line32(line: u64) -> u32 {
    u32::try_from(line).unwrap_or(u32::MAX)
}

/// Collects vertices and faces; fan-splits polygons and remembers which
/// file face and line each triangle comes from.
#[derive(Default)]
struct Builder {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    polygons_split: usize,
    polygon_triangles_added: usize,
    n: Numbering,
    notes: Vec<String>,
}

impl Builder {
    fn new(base: u64, face_word: &'static str) -> Self {
        let mut b = Builder::default();
        b.n.base = base;
        b.n.face_word = face_word;
        b
    }

    /// Adds a vertex read on `line` (text formats).
    fn vertex(&mut self, p: DVec3, line: Option<u64>) -> Result<(), Fail> {
        if self.positions.len() > u32::MAX as usize {
            return parse_fail(format!("more than {} vertices", u32::MAX));
        }
        self.positions.push(p);
        if let Some(l) = line {
            self.n.vertex_line.push(line32(l));
        }
        Ok(())
    }

    /// Adds a face of at least three corners, read on `line` (text formats).
    fn face(&mut self, c: &[u32], line: Option<u64>) -> Result<(), Fail> {
        debug_assert!(c.len() >= 3);
        let f = self.n.faces;
        if f >= u32::MAX as usize || self.triangles.len() + c.len() > u32::MAX as usize {
            return parse_fail(format!("more than {} faces or triangles", u32::MAX));
        }
        if let Some(v) = repeated_corner(c) {
            if self.n.repeated.is_none() {
                self.n.repeated = Some(RepeatedCorner {
                    face: f as u32,
                    vertex: v,
                });
            }
            self.n.repeated_faces += 1;
        }
        if c.len() == 3 {
            self.triangles.push([c[0], c[1], c[2]]);
        } else {
            self.polygons_split += 1;
            self.polygon_triangles_added += c.len() - 2;
            self.triangles
                .extend(c[1..].windows(2).map(|w| [c[0], w[0], w[1]]));
        }
        self.n.tri_face.resize(self.triangles.len(), f as u32);
        if let Some(l) = line {
            self.n.face_line.push(line32(l));
        }
        self.n.faces += 1;
        Ok(())
    }

    /// The file's number for the next face (for messages while reading).
    fn next_face(&self) -> u64 {
        self.n.faces as u64 + self.n.base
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
            notes: self.notes,
            numbering: self.n,
        }
    }
}

/// A corner that appears twice in a face, if any.
fn repeated_corner(c: &[u32]) -> Option<u32> {
    if c.len() <= 16 {
        for (i, &a) in c.iter().enumerate() {
            if c[i + 1..].contains(&a) {
                return Some(a);
            }
        }
        None
    } else {
        let mut seen = HashSet::with_capacity(c.len());
        c.iter().copied().find(|&a| !seen.insert(a))
    }
}

/// Line reader: `\n`, `\r\n` and a lone `\r` all end a line; a UTF-8
/// byte-order mark at the start of the file is skipped; a line longer than
/// [`MAX_LINE`] is an error (so a file without line breaks cannot grow a
/// line without bound); non-UTF-8 bytes are replaced, so they can only
/// matter inside a token, where they make it invalid.
struct Lines<R> {
    reader: R,
    buf: Vec<u8>,
    line: u64,
    /// Bytes consumed so far (line ends and the byte-order mark included).
    consumed: u64,
    /// The last line ended with `\r`: a `\n` right after it belongs to it.
    pending_cr: bool,
}

impl<R: BufRead> Lines<R> {
    fn new(reader: R) -> Self {
        Lines {
            reader,
            buf: Vec::with_capacity(256),
            line: 0,
            consumed: 0,
            pending_cr: false,
        }
    }

    /// Consumes the `\n` of a `\r\n` whose `\r` ended the last line.
    fn settle_cr(&mut self) -> io::Result<()> {
        if self.pending_cr {
            let avail = self.reader.fill_buf()?;
            if avail.first() == Some(&b'\n') {
                self.reader.consume(1);
                self.consumed += 1;
            }
            self.pending_cr = false;
        }
        Ok(())
    }

    /// The next line's raw bytes into `self.buf`; false at the end of file.
    fn next_raw(&mut self) -> Result<bool, Fail> {
        self.buf.clear();
        self.settle_cr()?;
        let mut any = false;
        loop {
            let avail = match self.reader.fill_buf() {
                Ok(a) => a,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e.into()),
            };
            if avail.is_empty() {
                break;
            }
            any = true;
            match avail.iter().position(|&c| c == b'\n' || c == b'\r') {
                Some(i) => {
                    self.buf.extend_from_slice(&avail[..i]);
                    self.pending_cr = avail[i] == b'\r';
                    self.reader.consume(i + 1);
                    self.consumed += i as u64 + 1;
                    break;
                }
                None => {
                    let n = avail.len();
                    let room = (MAX_LINE + 1).saturating_sub(self.buf.len());
                    self.buf.extend_from_slice(&avail[..n.min(room)]);
                    self.reader.consume(n);
                    self.consumed += n as u64;
                }
            }
            if self.buf.len() > MAX_LINE {
                return parse_fail(format!(
                    "line {} is longer than {MAX_LINE} bytes (1 MiB), the most vtile reads in one line (is this a text file?)",
                    self.line + 1
                ));
            }
        }
        if !any {
            return Ok(false);
        }
        if self.buf.len() > MAX_LINE {
            return parse_fail(format!(
                "line {} is longer than {MAX_LINE} bytes (1 MiB), the most vtile reads in one line (is this a text file?)",
                self.line + 1
            ));
        }
        self.line += 1;
        if self.line == 1 && self.buf.starts_with(b"\xEF\xBB\xBF") {
            self.buf.drain(..3);
        }
        Ok(true)
    }

    /// The next line (1-based number, text without the comment after
    /// `comment`, if given), or `None` at the end of the file.
    fn next(&mut self, comment: Option<char>) -> Result<Option<(u64, Cow<'_, str>)>, Fail> {
        if !self.next_raw()? {
            return Ok(None);
        }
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

    /// The reader, positioned right after the last line read (after a
    /// `\r\n`'s `\n` too).
    fn into_inner(mut self) -> io::Result<R> {
        self.settle_cr()?;
        Ok(self.reader)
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
    line: u64,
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
                "line {line}: invalid coordinate {} for {what}",
                q(tok)
            ));
        };
        *c = v;
    }
    Ok(DVec3::from_array(p))
}

/// Parses a 0-based vertex index (OFF).
fn parse_index(tok: &str, line: u64, face: u64) -> Result<u32, Fail> {
    match tok.parse::<u64>() {
        Ok(v) => u32::try_from(v).or_else(|_| {
            parse_fail(format!(
                "line {line}: face {face}: vertex index {v} does not fit in 32 bits"
            ))
        }),
        Err(_) => parse_fail(format!(
            "line {line}: face {face}: invalid vertex index {}",
            q(tok)
        )),
    }
}

fn too_few_corners<T>(at: &dyn fmt::Display, n: usize) -> Result<T, Fail> {
    parse_fail(format!(
        "{at} has {}, a face needs at least 3",
        plural(n, "corner")
    ))
}

/// Capacity to reserve for a count read from a file, capped so that a bogus
/// count cannot exhaust memory before the data runs out.
fn capped(n: u64) -> usize {
    n.min(1 << 22) as usize
}

// ---------------------------------------------------------------------------
// Messages in the file's numbering
// ---------------------------------------------------------------------------

impl Loaded {
    /// [`Loaded::explain`] for `mesh`, the loaded mesh taken out of `self`
    /// (and perhaps rounded to `f32`).
    pub fn explain_in(&self, mesh: &vtile::TriMesh, e: &MeshError) -> String {
        Ctx {
            mesh,
            numbering: &self.numbering,
        }
        .explain(e)
    }

    /// The library's message for `e`, with the file's face, vertex and line
    /// numbers instead of the triangles and 0-based vertices of the mesh.
    #[allow(dead_code)] // for tests and the fuzzers
    pub fn explain(&self, e: &MeshError) -> String {
        self.explain_in(&self.mesh, e)
    }

    /// [`Loaded::repeated_corner`] for `mesh`, taken out of `self`.
    pub fn repeated_corner_in(&self, mesh: &vtile::TriMesh) -> Option<String> {
        Ctx {
            mesh,
            numbering: &self.numbering,
        }
        .repeated_corner()
    }

    /// A face with a repeated corner (`4 0 1 0 2`): the library would see
    /// only the triangles of its fan split, so the reader says it in the
    /// file's terms. `None` if there is no such face.
    #[allow(dead_code)] // for tests and the fuzzers
    pub fn repeated_corner(&self) -> Option<String> {
        self.repeated_corner_in(&self.mesh)
    }

    /// Rounds every coordinate of `mesh` (taken out of `self`) to the
    /// nearest `f32`, as readers that store floats do; a finite coordinate
    /// beyond the `f32` range is an error naming the vertex.
    pub fn round_to_f32(&self, mesh: &mut vtile::TriMesh) -> Result<(), String> {
        round_to_f32(mesh).map_err(|v| {
            let p = mesh.positions[v as usize];
            let c = p
                .to_array()
                .into_iter()
                .find(|c| c.is_finite() && !(*c as f32).is_finite())
                .expect("round_to_f32 names a vertex with such a coordinate");
            format!(
                "{} has coordinate {} beyond the range of a 32-bit float (--f32)",
                Ctx {
                    mesh,
                    numbering: &self.numbering
                }
                .vertex_ref(v),
                show_f64(c)
            )
        })
    }
}

/// Rounds every coordinate to the nearest `f32` (NaN and infinities stay);
/// the first vertex with a finite coordinate beyond the `f32` range is an
/// error (rounding would make it infinite), and nothing is changed.
pub fn round_to_f32(mesh: &mut vtile::TriMesh) -> Result<(), u32> {
    let overflow = |c: f64| c.is_finite() && !(c as f32).is_finite();
    if let Some(v) = mesh
        .positions
        .iter()
        .position(|p| p.to_array().into_iter().any(overflow))
    {
        return Err(v as u32);
    }
    for p in &mut mesh.positions {
        *p = DVec3::from_array(p.to_array().map(|c| f64::from(c as f32)));
    }
    Ok(())
}

/// A mesh and the file's numbering of it.
struct Ctx<'a> {
    mesh: &'a vtile::TriMesh,
    numbering: &'a Numbering,
}

impl Ctx<'_> {
    fn repeated_corner(&self) -> Option<String> {
        let r = self.numbering.repeated?;
        Some(format!(
            "{} uses {} twice ({})",
            self.face_ref(r.face),
            self.vertex_ref(r.vertex),
            plural(self.numbering.repeated_faces, "such face")
        ))
    }

    fn explain(&self, e: &MeshError) -> String {
        match e {
            MeshError::Empty { .. } => self.empty(),
            MeshError::IndexOutOfRange {
                triangle, index, ..
            } => self.index_out_of_range(*triangle, *index),
            MeshError::NonFiniteCoordinate { vertex, count } => {
                self.non_finite_coordinate(*vertex, *count)
            }
            MeshError::RepeatedIndex { triangle, .. } => self.repeated_index(*triangle),
            MeshError::DuplicateTriangle {
                triangle, first, ..
            } => self.duplicate_triangle(*triangle, *first),
            MeshError::NonManifoldEdge { edge, count, .. } => {
                self.non_manifold_edge(edge.0 .0, edge.1 .0, *count)
            }
            MeshError::NonManifoldVertex {
                vertex,
                fans,
                count,
            } => format!(
                "non-manifold {}: its faces form {fans} separate fans ({})",
                self.vertex_ref(vertex.0),
                plural(*count, "non-manifold vertex")
            ),
        }
    }

    fn empty(&self) -> String {
        let n = self.numbering;
        format!(
            "empty mesh: {} and {} (need at least one face)",
            plural(self.mesh.positions.len(), "vertex"),
            plural(n.faces, n.face_word_or_face())
        )
    }

    fn index_out_of_range(&self, triangle: FaceId, index: u32) -> String {
        let nv = self.mesh.positions.len();
        let faces = self.faces_where(|t| t.iter().any(|&i| i as usize >= nv));
        format!(
            "{} refers to vertex {}, but the file has {} ({} with an index out of range)",
            self.face_ref(self.face_of(triangle.idx())),
            u64::from(index) + self.numbering.base,
            plural(nv, "vertex"),
            plural(faces, "face")
        )
    }

    fn non_finite_coordinate(&self, vertex: VertexId, count: usize) -> String {
        let p = self.mesh.positions[vertex.idx()];
        let (axis, value) = ["x", "y", "z"]
            .into_iter()
            .zip(p.to_array())
            .find(|(_, c)| !(c.is_finite() && c.abs() <= vtile::MAX_COORDINATE))
            .expect("the library names a vertex with such a coordinate");
        let kind = if value.is_finite() {
            "a coordinate beyond 1e150"
        } else {
            "a non-finite coordinate"
        };
        format!(
            "{} has {kind}, {axis} = {} ({}); coordinates must be finite and at most 1e150 in magnitude",
            self.vertex_ref(vertex.0),
            show_f64(value),
            plural(count, "such vertex")
        )
    }

    fn repeated_index(&self, triangle: FaceId) -> String {
        let t = self.mesh.triangles[triangle.idx()];
        let v = if t[0] == t[1] || t[0] == t[2] {
            t[0]
        } else {
            t[1]
        };
        let faces = self.faces_where(|t| t[0] == t[1] || t[1] == t[2] || t[0] == t[2]);
        format!(
            "{} uses {} twice ({})",
            self.face_ref(self.face_of(triangle.idx())),
            self.vertex_ref(v),
            plural(faces, "such face")
        )
    }

    fn duplicate_triangle(&self, triangle: FaceId, first: FaceId) -> String {
        let (fa, fb) = (self.face_of(triangle.idx()), self.face_of(first.idx()));
        let count = self.faces_repeating_earlier().max(1);
        let verts = self.mesh.triangles[triangle.idx()]
            .iter()
            .map(|&v| self.vertex_number(v))
            .collect::<Vec<_>>()
            .join(", ");
        let whole = self.face_is_triangle(fa) && self.face_is_triangle(fb);
        if whole {
            format!(
                "{} has the same three vertices ({verts}) as {} ({} repeating an earlier one)",
                self.face_ref(fa),
                self.face_ref(fb),
                plural(count, "face")
            )
        } else {
            format!(
                "{}, split into triangles, has a triangle with the same three vertices ({verts}) as one of {} ({} repeating an earlier one)",
                self.face_ref(fa),
                self.face_ref(fb),
                plural(count, "face")
            )
        }
    }

    /// Number of file faces holding a triangle that an earlier face holds
    /// too.
    fn faces_repeating_earlier(&self) -> usize {
        let m = self.mesh;
        let mut seen: HashMap<[u32; 3], u32> = HashMap::with_capacity(m.triangles.len());
        let mut dup = vec![false; self.numbering.faces.max(1)];
        for (i, t) in m.triangles.iter().enumerate() {
            let mut k = *t;
            k.sort_unstable();
            let f = self.face_of(i);
            match seen.get(&k) {
                Some(&g) if g != f => dup[f as usize] = true,
                Some(_) => {}
                None => {
                    seen.insert(k, f);
                }
            }
        }
        dup.iter().filter(|&&d| d).count()
    }

    fn non_manifold_edge(&self, a: u32, b: u32, count: usize) -> String {
        let mut faces: Vec<u32> = Vec::new();
        for (i, t) in self.mesh.triangles.iter().enumerate() {
            let has = |x| t.contains(&x);
            if has(a) && has(b) {
                let f = self.face_of(i);
                if faces.last() != Some(&f) {
                    faces.push(f);
                }
            }
        }
        let shown: Vec<String> = faces.iter().take(4).map(|&f| self.face_ref(f)).collect();
        let more = if faces.len() > 4 { ", …" } else { "" };
        format!(
            "non-manifold edge between {} and {} lies in {}: {}{more} ({})",
            self.vertex_ref(a),
            self.vertex_ref(b),
            plural(faces.len(), "face"),
            shown.join(", "),
            plural(count, "non-manifold edge")
        )
    }

    /// The file's face that `triangle` comes from.
    fn face_of(&self, triangle: usize) -> u32 {
        *self
            .numbering
            .tri_face
            .get(triangle)
            .expect("the builder records the face of every triangle")
    }

    fn face_is_triangle(&self, f: u32) -> bool {
        let tf = &self.numbering.tri_face;
        let k = tf.partition_point(|&x| x < f);
        tf.get(k + 1) != Some(&f)
    }

    /// Number of file faces with a triangle that satisfies `bad`.
    fn faces_where(&self, bad: impl Fn(&[u32; 3]) -> bool) -> usize {
        let mut last = None;
        let mut n = 0;
        for (i, t) in self.mesh.triangles.iter().enumerate() {
            if bad(t) {
                let f = self.face_of(i);
                if last != Some(f) {
                    n += 1;
                    last = Some(f);
                }
            }
        }
        n
    }

    /// `face 12 (line 40)`, `facet 3`, in the file's numbering.
    fn face_ref(&self, f: u32) -> String {
        let n = &self.numbering;
        let mut s = format!("{} {}", n.face_word_or_face(), u64::from(f) + n.base);
        if let Some(l) = n.face_line.get(f as usize) {
            s += &format!(" (line {l})");
        }
        s
    }

    /// The file's number for vertex `v` (STL: its position).
    fn vertex_number(&self, v: u32) -> String {
        if !self.numbering.vertex_facet.is_empty() {
            if let Some(p) = self.mesh.positions.get(v as usize) {
                return format!("({}, {}, {})", show_f64(p.x), show_f64(p.y), show_f64(p.z));
            }
        }
        (u64::from(v) + self.numbering.base).to_string()
    }

    /// `vertex 501 (line 503)`; for STL, whose vertices are welded corners,
    /// `vertex at (x, y, z) (first in facet 3, line 20)`.
    fn vertex_ref(&self, v: u32) -> String {
        let n = &self.numbering;
        if let Some(&f) = n.vertex_facet.get(v as usize) {
            let p = self.mesh.positions[v as usize];
            let mut s = format!(
                "vertex at ({}, {}, {}) (first in facet {}",
                show_f64(p.x),
                show_f64(p.y),
                show_f64(p.z),
                f
            );
            if let Some(l) = n.face_line.get(f as usize) {
                s += &format!(", line {l}");
            }
            s.push(')');
            return s;
        }
        let mut s = format!("vertex {}", u64::from(v) + n.base);
        if let Some(l) = n.vertex_line.get(v as usize) {
            s += &format!(" (line {l})");
        }
        s
    }
}

impl Numbering {
    fn face_word_or_face(&self) -> &'static str {
        if self.face_word.is_empty() {
            "face"
        } else {
            self.face_word
        }
    }
}

/// A coordinate for a message: plain, or with an exponent when long.
fn show_f64(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-5..1e16).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

// ---------------------------------------------------------------------------
// OBJ
// ---------------------------------------------------------------------------

/// Parses `v` and `f` (also `fo`) statements; other statements (`vt`, `vn`,
/// `l`, `o`, `g`, `usemtl`, ...) are ignored. Indices are global across the
/// file, so all objects and groups end up in one mesh; `v/vt/vn`, `v//vn`
/// and negative (relative) indices are accepted. A line that does not start
/// with a statement keyword (letters, digits, `_`) is an error, and so is a
/// file with no `v` or `f` statement but other text: a random or binary
/// file is not read as an empty mesh.
fn parse_obj<R: BufRead>(reader: R) -> Result<Builder, Fail> {
    let mut b = Builder::new(1, "face");
    let mut corners: Vec<u32> = Vec::with_capacity(16);
    let mut lines = Lines::new(reader);
    let mut first_unknown: Option<(u64, String)> = None;
    let mut statements = 0usize;
    while let Some((line, text)) = lines.next(Some('#'))? {
        let mut toks = text.split_ascii_whitespace();
        let Some(kw) = toks.next() else {
            continue;
        };
        match kw {
            "v" => {
                let p = parse_xyz(&mut toks, line, "vertex")?;
                b.vertex(p, Some(line))?;
                statements += 1;
            }
            "f" | "fo" => {
                let face = b.next_face();
                corners.clear();
                for tok in toks {
                    corners.push(obj_corner(tok, b.positions.len(), line, face)?);
                }
                if corners.len() < 3 {
                    return too_few_corners(&format!("line {line}: face {face}"), corners.len());
                }
                b.face(&corners, Some(line))?;
                statements += 1;
            }
            _ if kw.bytes().all(|c| c.is_ascii_alphanumeric() || c == b'_') => {
                if first_unknown.is_none() {
                    first_unknown = Some((line, kw.to_string()));
                }
            }
            _ => {
                return parse_fail(format!(
                    "line {line}: {} is not an obj statement (is this an obj file?)",
                    q(kw)
                ))
            }
        }
    }
    if statements == 0 {
        if let Some((line, kw)) = first_unknown {
            return parse_fail(format!(
                "no 'v' or 'f' statements; line {line} starts with {}, not an obj statement vtile reads (is this an obj file?)",
                q(&kw)
            ));
        }
    }
    Ok(b)
}

/// One `f` corner: `v`, `v/vt`, `v//vn` or `v/vt/vn`; returns the 0-based
/// vertex index. `n_vertices` is the number of `v` lines so far.
fn obj_corner(tok: &str, n_vertices: usize, line: u64, face: u64) -> Result<u32, Fail> {
    let bad = |why: &str| {
        parse_fail(format!(
            "line {line}: face {face}: invalid corner {}: {why}",
            q(tok)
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
/// Counts that need more bytes than the file has are refused before
/// anything is allocated (each vertex and face takes a line, at least 2
/// bytes).
fn parse_off<R: BufRead>(reader: R, len: Option<u64>) -> Result<Builder, Fail> {
    let mut off = OffReader {
        b: Builder::new(0, "face"),
        stage: OffStage::Keyword,
        counts: OffCounts {
            vertices: 0,
            faces: 0,
        },
        corners: Vec::with_capacity(16),
    };
    let mut last_line = 0;
    let mut lines = Lines::new(reader);
    while let Some((line, text)) = lines.next(Some('#'))? {
        last_line = line;
        let mut toks = text.split_ascii_whitespace().peekable();
        let Some(&first) = toks.peek() else {
            continue;
        };
        if off.stage == OffStage::Keyword {
            off.stage = OffStage::Counts;
            if first.parse::<u64>().is_err() {
                // A keyword line, possibly followed by the counts.
                toks.next();
                off_keyword(first, toks.peek().copied(), line)?;
                if toks.peek().is_none() {
                    continue;
                }
            }
        }
        match off.stage {
            OffStage::Keyword | OffStage::Done => unreachable!(),
            OffStage::Counts => {
                let counts = off_counts(toks, line)?;
                drop(text);
                let left = len.map(|len| len.saturating_sub(lines.consumed));
                off.start(counts, line, left)?;
            }
            OffStage::Vertices => off.vertex(&mut toks, line)?,
            OffStage::Faces => {
                toks.next();
                off.face(first, toks, line)?;
            }
        }
        if off.stage == OffStage::Done {
            break; // anything after the last face is ignored
        }
    }
    off.finish(last_line)
}

/// Where an OFF reader is in the file.
#[derive(PartialEq)]
enum OffStage {
    Keyword,
    Counts,
    Vertices,
    Faces,
    Done,
}

/// The counts of an OFF header.
struct OffCounts {
    vertices: u64,
    faces: u64,
}

/// Reads an OFF file's lines after the keyword: the counts, then the
/// vertices, then the faces.
struct OffReader {
    b: Builder,
    stage: OffStage,
    counts: OffCounts,
    corners: Vec<u32>,
}

impl OffReader {
    /// Takes the counts read on `line`, checked against the `left` bytes
    /// after it (if known) before anything is allocated.
    fn start(&mut self, counts: OffCounts, line: u64, left: Option<u64>) -> Result<(), Fail> {
        let (nv, nf) = (counts.vertices, counts.faces);
        self.counts = counts;
        if let Some(left) = left {
            let need = nv.saturating_add(nf).saturating_mul(2).saturating_sub(1);
            if nv + nf > 0 && need > left {
                return parse_fail(format!(
                    "line {line}: the header announces {} and {}, which take at least {need} bytes, but only {left} bytes follow",
                    plural(nv as usize, "vertex"),
                    plural(nf as usize, "face")
                ));
            }
        }
        if nv > u64::from(u32::MAX) {
            return parse_fail(format!(
                "line {line}: {nv} vertices: more than {} are not supported",
                u32::MAX
            ));
        }
        self.b.positions.reserve(capped(nv));
        self.b.triangles.reserve(capped(nf));
        self.stage = if nv > 0 {
            OffStage::Vertices
        } else if nf > 0 {
            OffStage::Faces
        } else {
            OffStage::Done
        };
        Ok(())
    }

    /// A vertex line, `x y z ...`.
    fn vertex<'a>(
        &mut self,
        toks: &mut impl Iterator<Item = &'a str>,
        line: u64,
    ) -> Result<(), Fail> {
        let p = parse_xyz(toks, line, "vertex")?;
        self.b.vertex(p, Some(line))?;
        if self.b.positions.len() as u64 == self.counts.vertices {
            self.stage = if self.counts.faces > 0 {
                OffStage::Faces
            } else {
                OffStage::Done
            };
        }
        Ok(())
    }

    /// A face line, `n i1 .. in ...`: `first` is `n`, `toks` the rest.
    fn face<'a>(
        &mut self,
        first: &str,
        mut toks: impl Iterator<Item = &'a str>,
        line: u64,
    ) -> Result<(), Fail> {
        let face = self.b.next_face();
        let Ok(n) = first.parse::<usize>() else {
            return parse_fail(format!(
                "line {line}: face {face}: invalid corner count {}",
                q(first)
            ));
        };
        if n < 3 {
            return too_few_corners(&format!("line {line}: face {face}"), n);
        }
        self.corners.clear();
        for k in 0..n {
            let Some(tok) = toks.next() else {
                return parse_fail(format!(
                    "line {line}: face {face}: expected {n} vertex indices, found {k}"
                ));
            };
            self.corners.push(parse_index(tok, line, face)?);
        }
        self.b.face(&self.corners, Some(line))?;
        if self.b.n.faces as u64 == self.counts.faces {
            self.stage = OffStage::Done;
        }
        Ok(())
    }

    /// The mesh, if the file held all it announced; `last_line` is the
    /// file's last.
    fn finish(self, last_line: u64) -> Result<Builder, Fail> {
        let OffCounts {
            vertices: nv,
            faces: nf,
        } = self.counts;
        match self.stage {
            OffStage::Done => Ok(self.b),
            OffStage::Keyword => parse_fail("empty file: expected 'OFF'".into()),
            OffStage::Counts => parse_fail(format!(
                "line {last_line}: unexpected end of file: expected the vertex and face counts"
            )),
            OffStage::Vertices => parse_fail(format!(
                "line {last_line}: unexpected end of file: expected {nv} vertices, found {}",
                self.b.positions.len()
            )),
            OffStage::Faces => parse_fail(format!(
                "line {last_line}: unexpected end of file: expected {nf} faces, found {}",
                self.b.n.faces
            )),
        }
    }
}

/// Checks an OFF keyword such as `OFF`, `COFF`, `NOFF`, `STOFF`.
fn off_keyword(kw: &str, next: Option<&str>, line: u64) -> Result<(), Fail> {
    let Some(prefix) = kw.strip_suffix("OFF") else {
        return parse_fail(format!(
            "line {line}: expected 'OFF' or the vertex and face counts, found {}",
            q(kw)
        ));
    };
    if prefix.contains('4') || prefix.contains('n') {
        return parse_fail(format!(
            "line {line}: {} (not 3-dimensional) is not supported",
            q(kw)
        ));
    }
    let known = ["", "C", "N", "NC", "CN", "ST", "STC", "STN", "STNC", "STCN"];
    if !known.contains(&prefix) {
        return parse_fail(format!("line {line}: unknown OFF keyword {}", q(kw)));
    }
    if next == Some("BINARY") {
        return parse_fail(format!("line {line}: binary OFF is not supported"));
    }
    Ok(())
}

/// Parses `nv nf [ne]`.
fn off_counts<'a>(mut toks: impl Iterator<Item = &'a str>, line: u64) -> Result<OffCounts, Fail> {
    let mut counts = [0u64; 2];
    for (c, what) in counts.iter_mut().zip(["vertex", "face"]) {
        let Some(tok) = toks.next() else {
            return parse_fail(format!("line {line}: expected the {what} count"));
        };
        let Ok(v) = tok.parse::<u64>() else {
            return parse_fail(format!("line {line}: invalid {what} count {}", q(tok)));
        };
        *c = v;
    }
    // The edge count, if present, is not used (many writers put 0 there).
    if let Some(tok) = toks.next() {
        if tok.parse::<u64>().is_err() {
            return parse_fail(format!("line {line}: invalid edge count {}", q(tok)));
        }
    }
    Ok(OffCounts {
        vertices: counts[0],
        faces: counts[1],
    })
}

// ---------------------------------------------------------------------------
// PLY
// ---------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> u64 {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
    fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }
    fn name(self) -> &'static str {
        match self {
            Scalar::I8 => "char",
            Scalar::U8 => "uchar",
            Scalar::I16 => "short",
            Scalar::U16 => "ushort",
            Scalar::I32 => "int",
            Scalar::U32 => "uint",
            Scalar::F32 => "float",
            Scalar::F64 => "double",
        }
    }
    fn range(self) -> (i64, i64) {
        match self {
            Scalar::I8 => (i8::MIN.into(), i8::MAX.into()),
            Scalar::U8 => (0, u8::MAX.into()),
            Scalar::I16 => (i16::MIN.into(), i16::MAX.into()),
            Scalar::U16 => (0, u16::MAX.into()),
            Scalar::I32 => (i32::MIN.into(), i32::MAX.into()),
            Scalar::U32 => (0, u32::MAX.into()),
            Scalar::F32 | Scalar::F64 => (i64::MIN, i64::MAX),
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Enc {
    Ascii,
    Le,
    Be,
}

impl Enc {
    /// The format as [`Loaded::format`] names it.
    fn format(self) -> &'static str {
        match self {
            Enc::Ascii => "ply (ascii)",
            Enc::Le => "ply (binary little endian)",
            Enc::Be => "ply (binary big endian)",
        }
    }
}

#[derive(Clone, Copy)]
enum Kind {
    Scalar(Scalar),
    List(Scalar, Scalar),
}

/// What a property is used for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Skip,
    Coord(usize),
    Corners,
}

struct Prop {
    name: String,
    kind: Kind,
    role: Role,
}

struct Element {
    name: String,
    count: u64,
    props: Vec<Prop>,
    line: u64,
}

impl Element {
    /// The fewest bytes one element can take: a line of at least 2 bytes
    /// in ASCII, the sizes of its values in binary.
    fn min_bytes(&self, enc: Enc) -> u64 {
        if enc == Enc::Ascii {
            return 2;
        }
        self.props
            .iter()
            .map(|p| {
                let corners = if p.role == Role::Corners { 3 } else { 0 };
                match p.kind {
                    Kind::Scalar(s) => s.size(),
                    Kind::List(c, i) => c.size() + corners * i.size(),
                }
            })
            .sum()
    }
}

/// Reads a PLY header (`ply`, `format`, `comment`/`obj_info`, `element`,
/// `property`, `end_header`), checks it, and reads the elements: `vertex`
/// (`x`, `y`, `z` of any scalar type), `face` (the `vertex_indices` or
/// `vertex_index` list of any integer type); others are skipped. Names
/// are any word (`vtile:tile` included); an element or a property declared
/// twice, or both corner lists, are refused.
fn parse_ply<R: BufRead>(reader: R, len: Option<u64>) -> Result<Loaded, Fail> {
    let mut lines = Lines::new(reader);
    let PlyHeader { enc, mut elements } = read_ply_header(&mut lines)?;
    check_ply_header(&mut elements)?;
    if let Some(len) = len {
        check_ply_body_size(&elements, enc, len.saturating_sub(lines.consumed))?;
    }
    check_ply_elements_have_properties(&elements)?;
    let mut b = ply_builder(&elements)?;
    if enc == Enc::Ascii {
        ply_ascii_body(&mut lines, &elements, &mut b)?;
    } else {
        let mut r = lines.into_inner()?;
        ply_binary_body(&mut r, enc, &elements, &mut b)?;
    }
    Ok(b.finish(enc.format()))
}

/// A PLY header as declared, before its elements' roles are checked.
struct PlyHeader {
    enc: Enc,
    elements: Vec<Element>,
}

/// `line N: invalid ply header: ...`.
fn header_fail<T>(line: u64, message: impl fmt::Display) -> Result<T, Fail> {
    parse_fail(format!("line {line}: invalid ply header: {message}"))
}

/// Reads the header's lines up to `end_header`, each checked on its own.
fn read_ply_header<R: BufRead>(lines: &mut Lines<R>) -> Result<PlyHeader, Fail> {
    let mut enc = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut saw_end = false;
    while let Some((line, text)) = lines.next(None)? {
        let mut toks = text.split_ascii_whitespace();
        let kw = toks.next().unwrap_or("");
        if line == 1 {
            if kw != "ply" || toks.next().is_some() {
                return parse_fail(format!(
                    "line 1: expected the magic word 'ply', found {} (is this a ply file?)",
                    q(text.trim())
                ));
            }
            continue;
        }
        match kw {
            "format" => {
                if enc.is_some() {
                    return header_fail(line, "a second 'format' line");
                }
                enc = Some(ply_format(toks, line)?);
            }
            "comment" | "obj_info" | "" => {}
            "element" => {
                let e = ply_element(toks, line, &elements)?;
                elements.push(e);
            }
            "property" => ply_property(toks, line, &mut elements)?,
            "end_header" => {
                saw_end = true;
                break;
            }
            _ => return header_fail(line, format_args!("unknown keyword {}", q(kw))),
        }
    }
    if lines.line == 0 {
        return parse_fail("empty file: expected the magic word 'ply'".into());
    }
    if !saw_end {
        return parse_fail(format!(
            "line {}: unexpected end of file in the ply header (no 'end_header')",
            lines.line
        ));
    }
    let Some(enc) = enc else {
        return parse_fail("invalid ply header: no 'format' line".into());
    };
    Ok(PlyHeader { enc, elements })
}

/// `format ENCODING 1.0`.
fn ply_format<'a>(mut toks: impl Iterator<Item = &'a str>, line: u64) -> Result<Enc, Fail> {
    let enc = match toks.next() {
        Some("ascii") => Enc::Ascii,
        Some("binary_little_endian") => Enc::Le,
        Some("binary_big_endian") => Enc::Be,
        other => {
            return header_fail(
                line,
                format_args!(
                    "unknown format {}, expected ascii, binary_little_endian or binary_big_endian",
                    q(other.unwrap_or(""))
                ),
            )
        }
    };
    match toks.next() {
        Some("1.0") | Some("1") => Ok(enc),
        v => header_fail(
            line,
            format_args!("format version {}, expected 1.0", q(v.unwrap_or(""))),
        ),
    }
}

/// `element NAME COUNT`, a name not declared before.
fn ply_element<'a>(
    mut toks: impl Iterator<Item = &'a str>,
    line: u64,
    before: &[Element],
) -> Result<Element, Fail> {
    let (Some(name), Some(count), None) = (toks.next(), toks.next(), toks.next()) else {
        return header_fail(line, "expected 'element NAME COUNT'");
    };
    let Ok(count) = count.parse::<u64>() else {
        return header_fail(line, format_args!("invalid element count {}", q(count)));
    };
    if let Some(e) = before.iter().find(|e| e.name == name) {
        return header_fail(
            line,
            format_args!(
                "element {} is declared twice (first on line {})",
                q(name),
                e.line
            ),
        );
    }
    Ok(Element {
        name: name.to_string(),
        count,
        props: Vec::new(),
        line,
    })
}

/// `property TYPE NAME` or `property list COUNT_TYPE TYPE NAME`, added to
/// the last element; a name not declared before in it.
fn ply_property<'a>(
    toks: impl Iterator<Item = &'a str>,
    line: u64,
    elements: &mut [Element],
) -> Result<(), Fail> {
    let Some(e) = elements.last_mut() else {
        return header_fail(line, "'property' before any 'element'");
    };
    let words: Vec<&str> = toks.collect();
    let scalar = |s: &str| {
        Scalar::parse(s).ok_or_else(|| {
            Fail::Parse(format!(
                "line {line}: invalid ply header: unknown property type {}",
                q(s)
            ))
        })
    };
    let (kind, name) = match words.as_slice() {
        ["list", c, i, name] => {
            let c = scalar(c)?;
            if c.is_float() {
                return header_fail(
                    line,
                    format_args!(
                        "the count of list {} is a {}, expected an integer type",
                        q(name),
                        c.name()
                    ),
                );
            }
            (Kind::List(c, scalar(i)?), *name)
        }
        [t, name] if *t != "list" => (Kind::Scalar(scalar(t)?), *name),
        _ => {
            return header_fail(
                line,
                "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'",
            )
        }
    };
    if e.props.iter().any(|p| p.name == name) {
        return header_fail(
            line,
            format_args!(
                "property {} of element {} is declared twice",
                q(name),
                q(&e.name)
            ),
        );
    }
    e.props.push(Prop {
        name: name.to_string(),
        kind,
        role: Role::Skip,
    });
    Ok(())
}

/// Refuses counts that need more than the `left` bytes after the header,
/// before anything is allocated for them.
fn check_ply_body_size(elements: &[Element], enc: Enc, left: u64) -> Result<(), Fail> {
    let mut need = 0u64;
    for e in elements {
        need = need.saturating_add(e.count.saturating_mul(e.min_bytes(enc)));
        // The last ASCII line may lack its line end.
        let need_now = if enc == Enc::Ascii {
            need.saturating_sub(1)
        } else {
            need
        };
        if need_now > left {
            return parse_fail(format!(
                "line {}: the header announces {} {} elements, which with the elements before take at least {need_now} bytes, but only {left} bytes follow the header (the file is cut short, or the count is wrong)",
                e.line, e.count, q(&e.name)
            ));
        }
    }
    Ok(())
}

/// Refuses an element with a count but nothing to read for it.
fn check_ply_elements_have_properties(elements: &[Element]) -> Result<(), Fail> {
    match elements.iter().find(|e| e.count > 0 && e.props.is_empty()) {
        Some(e) => header_fail(
            e.line,
            format_args!(
                "element {} has {} but no properties",
                q(&e.name),
                plural(e.count as usize, "element")
            ),
        ),
        None => Ok(()),
    }
}

/// A builder with room for the header's vertices and faces, at most
/// [`u32::MAX`] of each.
fn ply_builder(elements: &[Element]) -> Result<Builder, Fail> {
    let count = |name: &str| {
        elements
            .iter()
            .find(|e| e.name == name)
            .map_or(0, |e| e.count)
    };
    let (nv, nf) = (count("vertex"), count("face"));
    if nv > u64::from(u32::MAX) || nf > u64::from(u32::MAX) {
        return parse_fail(format!(
            "the header announces {nv} vertices and {nf} faces: more than {} are not supported",
            u32::MAX
        ));
    }
    let mut b = Builder::new(0, "face");
    b.positions.reserve(capped(nv));
    b.triangles.reserve(capped(nf));
    Ok(b)
}

/// Requires `vertex` with scalar `x`, `y`, `z` and `face` with one integer
/// list `vertex_indices` or `vertex_index`; marks their roles.
fn check_ply_header(elements: &mut [Element]) -> Result<(), Fail> {
    let Some(vertex) = elements.iter_mut().find(|e| e.name == "vertex") else {
        return parse_fail("ply header has no 'vertex' element".into());
    };
    for (k, c) in ["x", "y", "z"].into_iter().enumerate() {
        match vertex.props.iter_mut().find(|p| p.name == c) {
            Some(p) => match p.kind {
                Kind::Scalar(_) => p.role = Role::Coord(k),
                Kind::List(..) => {
                    return parse_fail(format!("ply vertex property '{c}' is a list"))
                }
            },
            None => return parse_fail(format!("ply vertex element has no '{c}' property")),
        }
    }
    let Some(face) = elements.iter_mut().find(|e| e.name == "face") else {
        return parse_fail("ply header has no 'face' element (point clouds are not meshes)".into());
    };
    let lists: Vec<usize> = (0..face.props.len())
        .filter(|&i| {
            matches!(
                face.props[i].name.as_str(),
                "vertex_indices" | "vertex_index"
            )
        })
        .collect();
    match lists.as_slice() {
        [] => parse_fail(
            "ply face element has no 'vertex_indices' or 'vertex_index' property".into(),
        ),
        [_, _, ..] => parse_fail(
            "ply face element has both 'vertex_indices' and 'vertex_index': which holds the corners is ambiguous".into(),
        ),
        [i] => {
            let p = &mut face.props[*i];
            match p.kind {
                Kind::List(_, s) if s.is_float() => parse_fail(format!(
                    "ply face property '{}' is a list of floating-point numbers, expected integers",
                    p.name
                )),
                Kind::List(..) => {
                    p.role = Role::Corners;
                    Ok(())
                }
                Kind::Scalar(_) => {
                    parse_fail(format!("ply face property '{}' is not a list", p.name))
                }
            }
        }
    }
}

/// A value read from a PLY body.
#[derive(Clone, Copy)]
enum Val {
    Int(i64),
    Float(f64),
}

impl Val {
    fn as_f64(self) -> f64 {
        match self {
            Val::Int(i) => i as f64,
            Val::Float(f) => f,
        }
    }
}

/// Parses one ASCII value of type `s`; `float` values are rounded to `f32`
/// as a binary file would store them.
fn ascii_value(tok: &str, s: Scalar) -> Option<Val> {
    if s.is_float() {
        let v = tok.parse::<f64>().ok()?;
        Some(Val::Float(if s == Scalar::F32 {
            f64::from(tok.parse::<f32>().ok()?)
        } else {
            v
        }))
    } else {
        let v = tok.parse::<i64>().ok()?;
        let (lo, hi) = s.range();
        (lo..=hi).contains(&v).then_some(Val::Int(v))
    }
}

/// Collects one element's data for the builder.
struct Rec {
    p: [f64; 3],
    corners: Vec<i64>,
    /// The corners as the builder takes them (reused: no allocation per face).
    corners32: Vec<u32>,
}

impl Rec {
    fn new() -> Self {
        Rec {
            p: [0.0; 3],
            corners: Vec::with_capacity(16),
            corners32: Vec::with_capacity(16),
        }
    }
}

/// Where an element is, for messages ("line 12: face 3", or "face 3" in a
/// binary body): formatted only when a message needs it, not per element.
struct At<'a> {
    line: Option<u64>,
    element: &'a str,
    index: u64,
}

impl fmt::Display for At<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        write!(f, "{} {}", self.element, self.index)
    }
}

/// Adds the element read into `rec`: a vertex, a face (its corners
/// checked), nothing for the other elements. `at` is where it is, its line
/// too in a text body.
fn finish_element(e: &Element, rec: &mut Rec, at: &At, b: &mut Builder) -> Result<(), Fail> {
    let line = at.line;
    match e.name.as_str() {
        "vertex" => b.vertex(DVec3::from_array(rec.p), line),
        "face" => {
            if let Some(&neg) = rec.corners.iter().find(|&&c| c < 0) {
                return parse_fail(format!("{at}: negative vertex index {neg}"));
            }
            if let Some(&big) = rec.corners.iter().find(|&&c| c > i64::from(u32::MAX)) {
                return parse_fail(format!("{at}: vertex index {big} does not fit in 32 bits"));
            }
            if rec.corners.len() < 3 {
                return too_few_corners(at, rec.corners.len());
            }
            rec.corners32.clear();
            rec.corners32.extend(rec.corners.iter().map(|&c| c as u32));
            b.face(&rec.corners32, line)
        }
        _ => Ok(()),
    }
}

fn ply_ascii_body<R: BufRead>(
    lines: &mut Lines<R>,
    elements: &[Element],
    b: &mut Builder,
) -> Result<(), Fail> {
    let mut rec = Rec::new();
    for e in elements {
        for i in 0..e.count {
            // Blank lines between elements are skipped.
            let (line, text) = loop {
                match lines.next(None)? {
                    None => {
                        return parse_fail(format!(
                            "line {}: unexpected end of file: expected {} {} elements, found {i}",
                            lines.line,
                            e.count,
                            q(&e.name)
                        ))
                    }
                    Some((l, t)) if !t.trim_ascii().is_empty() => break (l, t),
                    Some(_) => {}
                }
            };
            let at = At {
                line: Some(line),
                element: &e.name,
                index: i,
            };
            ply_ascii_record(&text, e, &at, &mut rec)?;
            drop(text);
            finish_element(e, &mut rec, &at, b)?;
        }
    }
    Ok(())
}

/// Reads one element's line, `text`, into `rec`: every property in order,
/// and nothing after the last.
fn ply_ascii_record(text: &str, e: &Element, at: &At, rec: &mut Rec) -> Result<(), Fail> {
    let mut toks = text.split_ascii_whitespace();
    rec.corners.clear();
    for p in &e.props {
        let mut value = |s: Scalar, what: &str| ascii_property_value(toks.next(), s, what, at, p);
        match p.kind {
            Kind::Scalar(s) => {
                let v = value(s, "the value")?;
                if let Role::Coord(k) = p.role {
                    rec.p[k] = v.as_f64();
                }
            }
            Kind::List(c, s) => {
                let Val::Int(n) = value(c, "the list length")? else {
                    unreachable!("list counts are integers")
                };
                if n < 0 {
                    return parse_fail(format!(
                        "{at}: negative list length {n} for property {}",
                        q(&p.name)
                    ));
                }
                for _ in 0..n {
                    let v = value(s, "an entry")?;
                    if p.role == Role::Corners {
                        if let Val::Int(x) = v {
                            rec.corners.push(x);
                        }
                    }
                }
            }
        }
    }
    if let Some(tok) = toks.next() {
        return parse_fail(format!(
            "{at}: more values than the header declares ({} after the last property)",
            q(tok)
        ));
    }
    Ok(())
}

/// The value `tok` of type `s` (`what`: which value of property `p`, for
/// messages), if the line has one left and it is valid.
fn ascii_property_value(
    tok: Option<&str>,
    s: Scalar,
    what: &str,
    at: &At,
    p: &Prop,
) -> Result<Val, Fail> {
    let Some(tok) = tok else {
        return parse_fail(format!(
            "{at}: the line ends before {what} of property {}",
            q(&p.name)
        ));
    };
    ascii_value(tok, s).ok_or_else(|| {
        Fail::Parse(format!(
            "{at}: invalid {} value {} for property {}",
            s.name(),
            q(tok),
            q(&p.name)
        ))
    })
}

/// The scalar `s` held in `bytes` (exactly its size).
#[inline]
fn scalar_from_bytes(bytes: &[u8], s: Scalar, enc: Enc) -> Val {
    let mut b = [0u8; 8];
    b[..bytes.len()].copy_from_slice(bytes);
    if enc == Enc::Be {
        b[..bytes.len()].reverse();
    }
    match s {
        Scalar::I8 => Val::Int((b[0] as i8).into()),
        Scalar::U8 => Val::Int(b[0].into()),
        Scalar::I16 => Val::Int(i16::from_le_bytes([b[0], b[1]]).into()),
        Scalar::U16 => Val::Int(u16::from_le_bytes([b[0], b[1]]).into()),
        Scalar::I32 => Val::Int(i32::from_le_bytes([b[0], b[1], b[2], b[3]]).into()),
        Scalar::U32 => Val::Int(u32::from_le_bytes([b[0], b[1], b[2], b[3]]).into()),
        Scalar::F32 => Val::Float(f32::from_le_bytes([b[0], b[1], b[2], b[3]]).into()),
        Scalar::F64 => Val::Float(f64::from_le_bytes(b)),
    }
}

/// Where a binary record's bytes come from: `take` gives the next `n`
/// (at most 8: one scalar), `skip` passes over `n`; `None` (`false`) when
/// the source does not hold them.
trait RecordBytes {
    fn take(&mut self, n: usize) -> Result<Option<&[u8]>, Fail>;
    fn skip(&mut self, n: u64) -> Result<bool, Fail>;
}

/// The bytes a buffered reader holds: a record that runs past them is
/// not at hand (and then read from the reader).
struct AtHand<'a> {
    bytes: &'a [u8],
    used: usize,
}

impl RecordBytes for AtHand<'_> {
    fn take(&mut self, n: usize) -> Result<Option<&[u8]>, Fail> {
        let Some(b) = self.bytes.get(self.used..self.used + n) else {
            return Ok(None);
        };
        self.used += n;
        Ok(Some(b))
    }
    fn skip(&mut self, n: u64) -> Result<bool, Fail> {
        match usize::try_from(n) {
            Ok(n) if n <= self.bytes.len() - self.used => {
                self.used += n;
                Ok(true)
            }
            _ => Ok(false),
        }
    }
}

/// The reader itself, scalar by scalar; its end of file is `eof`'s error.
struct FromReader<'a, R, E> {
    r: &'a mut R,
    buf: [u8; 8],
    eof: E,
}

impl<R: Read, E: Fn(io::Error) -> Fail> RecordBytes for FromReader<'_, R, E> {
    fn take(&mut self, n: usize) -> Result<Option<&[u8]>, Fail> {
        self.r.read_exact(&mut self.buf[..n]).map_err(&self.eof)?;
        Ok(Some(&self.buf[..n]))
    }
    fn skip(&mut self, n: u64) -> Result<bool, Fail> {
        let skipped = io::copy(&mut self.r.by_ref().take(n), &mut io::sink())?;
        if skipped < n {
            return Err((self.eof)(io::ErrorKind::UnexpectedEof.into()));
        }
        Ok(true)
    }
}

/// Record `i` of element `e` from `src` into `rec`; false when `src` does
/// not hold all of it.
fn read_record(
    src: &mut impl RecordBytes,
    enc: Enc,
    e: &Element,
    i: u64,
    rec: &mut Rec,
) -> Result<bool, Fail> {
    rec.corners.clear();
    for p in &e.props {
        match p.kind {
            Kind::Scalar(s) => {
                let Some(b) = src.take(s.size() as usize)? else {
                    return Ok(false);
                };
                if let Role::Coord(k) = p.role {
                    rec.p[k] = scalar_from_bytes(b, s, enc).as_f64();
                }
            }
            Kind::List(c, s) => {
                let Some(b) = src.take(c.size() as usize)? else {
                    return Ok(false);
                };
                let Val::Int(n) = scalar_from_bytes(b, c, enc) else {
                    unreachable!("list counts are integers")
                };
                if n < 0 {
                    return parse_fail(format!(
                        "{} {i}: negative list length {n} for property {}",
                        e.name,
                        q(&p.name)
                    ));
                }
                if p.role == Role::Corners {
                    for _ in 0..n {
                        let Some(b) = src.take(s.size() as usize)? else {
                            return Ok(false);
                        };
                        if let Val::Int(x) = scalar_from_bytes(b, s, enc) {
                            rec.corners.push(x);
                        }
                    }
                } else if !src.skip(n as u64 * s.size())? {
                    return Ok(false);
                }
            }
        }
    }
    Ok(true)
}

fn ply_binary_body<R: BufRead>(
    r: &mut R,
    enc: Enc,
    elements: &[Element],
    b: &mut Builder,
) -> Result<(), Fail> {
    let mut rec = Rec::new();
    for e in elements {
        for i in 0..e.count {
            let eof = |e2: io::Error| -> Fail {
                if e2.kind() == io::ErrorKind::UnexpectedEof {
                    Fail::Parse(format!(
                        "unexpected end of file in {} {i} (the header announces {})",
                        e.name, e.count
                    ))
                } else {
                    Fail::Io(e2)
                }
            };
            // From the bytes at hand where they hold the whole record (one
            // call per record, not one read per scalar); a record across
            // the end of the buffer is read from the reader, scalar by
            // scalar.
            let mut at_hand = AtHand {
                bytes: r.fill_buf().map_err(eof)?,
                used: 0,
            };
            if read_record(&mut at_hand, enc, e, i, &mut rec)? {
                let used = at_hand.used;
                r.consume(used);
            } else {
                let mut src = FromReader {
                    r,
                    buf: [0; 8],
                    eof,
                };
                read_record(&mut src, enc, e, i, &mut rec)?;
            }
            let at = At {
                line: None,
                element: &e.name,
                index: i,
            };
            finish_element(e, &mut rec, &at, b)?;
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// STL
// ---------------------------------------------------------------------------

/// Decides ASCII or binary, then reads.
///
/// The size is the strong signal: a file of exactly `84 + 50 n` bytes whose
/// count field says `n` is binary, whatever its header says. Otherwise a
/// file that starts with `solid` (after an optional byte-order mark and
/// blanks) and whose first 512 bytes are text is ASCII. Everything else is
/// binary, where the count field and the size must agree, with two
/// exceptions that are read and reported in [`Loaded::notes`]: a count of 0
/// (left by streaming writers) is replaced by the number of triangles the
/// size holds, and fewer than 50 bytes after the last triangle (padding)
/// are ignored. Any other disagreement is refused with both numbers: vtile
/// does not guess whether the count or the size is wrong. A binary STL must
/// be a regular file (its size decides).
fn parse_stl<R: BufRead>(mut r: R, len: Option<u64>) -> Result<Loaded, Fail> {
    let mut head = Vec::with_capacity(512);
    r.by_ref().take(512).read_to_end(&mut head)?;
    let text = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&head);
    let trimmed = text.trim_ascii_start();
    let solid = trimmed.len() >= 5 && trimmed[..5].eq_ignore_ascii_case(b"solid");
    let texty = !text
        .iter()
        .any(|&c| c < 0x09 || (0x0e..0x20).contains(&c) || c == 0x7f);
    let count =
        (head.len() >= 84).then(|| u32::from_le_bytes([head[80], head[81], head[82], head[83]]));
    let exact = matches!((count, len), (Some(n), Some(l)) if l == 84 + 50 * u64::from(n));
    let rest = io::Cursor::new(head).chain(r);
    if !exact && solid && (texty || count.is_none()) {
        return parse_ascii_stl(rest);
    }
    let Some(n) = count else {
        return parse_fail(
            "file is shorter than a binary stl header (84 bytes) and does not start with 'solid'"
                .into(),
        );
    };
    let Some(len) = len else {
        return parse_fail(
            "a binary stl is read only from a regular file: its size tells whether the triangle count is right".into(),
        );
    };
    let count = binary_stl_count(n, len, solid)?;
    let mut rest = rest;
    io::copy(&mut rest.by_ref().take(84), &mut io::sink())?;
    let mut l = parse_binary_stl(rest, count.triangles)?;
    l.notes.extend(count.notes);
    Ok(l)
}

/// How many triangles a binary STL holds.
struct BinaryStlCount {
    triangles: u64,
    /// How the count was read, if not as the header says.
    notes: Vec<String>,
}

/// The triangles to read from a binary STL of `len` bytes whose header
/// says `n` (see [`parse_stl`]); `solid`: the header starts with `solid`.
fn binary_stl_count(n: u32, len: u64, solid: bool) -> Result<BinaryStlCount, Fail> {
    let but = if solid {
        " (the file starts with 'solid' but holds binary data)"
    } else {
        ""
    };
    let need = 84 + 50 * u64::from(n);
    let room = len.saturating_sub(84) / 50;
    let extra = len.saturating_sub(84) % 50;
    let mut notes = Vec::new();
    let read = if len == need {
        u64::from(n)
    } else if n == 0 && room > 0 {
        notes.push(format!(
            "the binary stl header's triangle count is 0 (as streaming writers leave it); read the {} the file's size holds",
            plural(room as usize, "triangle")
        ));
        room
    } else if room == u64::from(n) {
        u64::from(n)
    } else if n == 0 {
        0
    } else if u64::from(n) > room {
        return parse_fail(format!(
            "binary stl header announces {} ({need} bytes), but the file has only {len} bytes, room for {}{but}",
            plural(n as usize, "triangle"),
            plural(room as usize, "triangle"),
        ));
    } else {
        return parse_fail(format!(
            "binary stl header announces {} ({need} bytes), but the file has {len} bytes, room for {}{but}: the count or the file is wrong, and vtile does not guess which",
            plural(n as usize, "triangle"),
            plural(room as usize, "triangle"),
        ));
    };
    if extra > 0 && (read > 0 || n == 0) {
        notes.push(format!(
            "{} after the last triangle of the binary stl ignored (padding)",
            plural(extra as usize, "byte")
        ));
    }
    if read > u64::from(u32::MAX) {
        return parse_fail(format!(
            "{read} triangles: more than {} are not supported",
            u32::MAX
        ));
    }
    Ok(BinaryStlCount {
        triangles: read,
        notes,
    })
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
    /// The vertex at `p`, added (and noted as first used by the next facet)
    /// if new.
    fn vertex(&mut self, b: &mut Builder, p: DVec3) -> u32 {
        let key = WeldKey(p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() }));
        *self.map.entry(key).or_insert_with(|| {
            b.positions.push(p);
            b.n.vertex_facet.push(b.n.faces as u32);
            (b.positions.len() - 1) as u32
        })
    }
}

/// Reads `n` triangles from `r`, which is positioned after the 84-byte
/// header (the caller checked that the file holds them).
fn parse_binary_stl<R: Read>(mut r: R, n: u64) -> Result<Loaded, Fail> {
    let mut b = Builder::new(0, "facet");
    b.triangles.reserve(capped(n));
    let mut weld = Welder::default();
    let mut rec = [0u8; 50];
    for i in 0..n {
        if let Err(e) = r.read_exact(&mut rec) {
            if e.kind() == io::ErrorKind::UnexpectedEof {
                return parse_fail(format!(
                    "unexpected end of file in facet {i} (the file was expected to hold {n})"
                ));
            }
            return Err(e.into());
        }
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
        b.face(&t, None)?;
    }
    Ok(b.finish("stl (binary)"))
}

/// `solid name` { `facet [normal nx ny nz]` `outer loop` (`vertex x y z`)3+
/// `endloop` `endfacet` } `endsolid [name]`, keywords in any case; several
/// solids in one file are concatenated. Loops of more than three vertices
/// are fan-split.
fn parse_ascii_stl<R: BufRead>(reader: R) -> Result<Loaded, Fail> {
    let mut stl = AsciiStl {
        b: Builder::new(0, "facet"),
        weld: Welder::default(),
        st: StlState::Outside,
        facet_line: 0,
        pts: Vec::with_capacity(8),
        xyz: [0.0; 3],
        corners: Vec::with_capacity(8),
    };
    let mut last_line = 0;
    let mut lines = Lines::new(reader);
    while let Some((line, text)) = lines.next(None)? {
        last_line = line;
        // Messages name the facet being read when the line began.
        let facet = stl.b.n.faces;
        for tok in text.split_ascii_whitespace() {
            if stl.token(tok, line, facet)? == StlLineRest::Skip {
                break;
            }
        }
        if stl.st == StlState::Vertex(1) || stl.st == StlState::Vertex(2) {
            return parse_fail(format!(
                "line {line}: facet {facet}: expected 3 coordinates after 'vertex'"
            ));
        }
    }
    stl.finish(last_line)
}

/// Where an ASCII STL reader is: the keyword or value it expects next.
#[derive(Clone, Copy, PartialEq)]
enum StlState {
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

/// Whether the rest of a line is read after a token.
#[derive(PartialEq)]
enum StlLineRest {
    Read,
    /// After `solid` (the rest is the solid's name) and `endsolid`.
    Skip,
}

/// An ASCII STL reader, one token at a time.
struct AsciiStl {
    b: Builder,
    weld: Welder,
    st: StlState,
    /// The line of the current facet's `facet` keyword.
    facet_line: u64,
    /// The current facet's corners so far.
    pts: Vec<DVec3>,
    /// The current `vertex`'s coordinates so far.
    xyz: [f64; 3],
    corners: Vec<u32>,
}

impl AsciiStl {
    /// Takes one token of `line`; `facet` is the facet read when the line
    /// began.
    fn token(&mut self, tok: &str, line: u64, facet: usize) -> Result<StlLineRest, Fail> {
        use StlState as St;
        let is = |kw: &str| tok.eq_ignore_ascii_case(kw);
        let expected = |what: &str| self.expected(what, tok, line, facet);
        match self.st {
            St::Outside if is("solid") => {
                self.st = St::InSolid;
                return Ok(StlLineRest::Skip);
            }
            St::Outside => expected("'solid'")?,
            St::InSolid if is("facet") => {
                self.st = St::Facet;
                self.facet_line = line;
            }
            St::InSolid if is("endsolid") => {
                self.st = St::Outside;
                return Ok(StlLineRest::Skip);
            }
            St::InSolid => expected("'facet' or 'endsolid'")?,
            St::Facet if is("normal") => self.st = St::Normal(0),
            St::Facet | St::AfterNormal if is("outer") => self.st = St::Outer,
            St::Facet => expected("'normal' or 'outer'")?,
            St::AfterNormal => expected("'outer'")?,
            St::Normal(k) => {
                if parse_coord(tok).is_none() {
                    expected("a normal coordinate")?;
                }
                self.st = if k == 2 {
                    St::AfterNormal
                } else {
                    St::Normal(k + 1)
                };
            }
            St::Outer if is("loop") => self.st = St::InLoop,
            St::Outer => expected("'loop'")?,
            St::InLoop if is("vertex") => self.st = St::Vertex(0),
            St::InLoop if is("endloop") => self.st = St::AfterLoop,
            St::InLoop => expected("'vertex' or 'endloop'")?,
            St::Vertex(k) => self.coordinate(k, tok, line, facet)?,
            St::AfterLoop if is("endfacet") => self.end_facet(line, facet)?,
            St::AfterLoop => expected("'endfacet'")?,
        }
        Ok(StlLineRest::Read)
    }

    /// `line N: [facet F: ]expected WHAT, found 'TOK'`.
    fn expected(&self, what: &str, tok: &str, line: u64, facet: usize) -> Result<(), Fail> {
        let at = match self.st {
            StlState::Outside | StlState::InSolid => String::new(),
            _ => format!("facet {facet}: "),
        };
        parse_fail(format!(
            "line {line}: {at}expected {what}, found {}",
            q(tok)
        ))
    }

    /// Coordinate `k` of a `vertex`; the third completes the corner.
    fn coordinate(&mut self, k: u8, tok: &str, line: u64, facet: usize) -> Result<(), Fail> {
        let Some(v) = parse_coord(tok) else {
            return parse_fail(format!(
                "line {line}: facet {facet}: invalid coordinate {}",
                q(tok)
            ));
        };
        self.xyz[k as usize] = v;
        if k < 2 {
            self.st = StlState::Vertex(k + 1);
            return Ok(());
        }
        if self.pts.len() >= MAX_LINE {
            return parse_fail(format!(
                "line {line}: facet {facet} has more than {MAX_LINE} vertices"
            ));
        }
        self.pts.push(DVec3::from_array(self.xyz));
        self.st = StlState::InLoop;
        Ok(())
    }

    /// `endfacet`: the facet's corners, welded, become a face.
    fn end_facet(&mut self, line: u64, facet: usize) -> Result<(), Fail> {
        if self.pts.len() < 3 {
            return too_few_corners(&format!("line {line}: facet {facet}"), self.pts.len());
        }
        self.corners.clear();
        for &p in &self.pts {
            self.corners.push(self.weld.vertex(&mut self.b, p));
        }
        self.pts.clear();
        self.b.face(&self.corners, Some(self.facet_line))?;
        self.st = StlState::InSolid;
        Ok(())
    }

    /// The mesh, unless the file ends inside a facet; `last_line` is the
    /// file's last.
    fn finish(self, last_line: u64) -> Result<Loaded, Fail> {
        match self.st {
            // A missing `endsolid` is tolerated.
            StlState::Outside | StlState::InSolid => Ok(self.b.finish("stl (ascii)")),
            _ => parse_fail(format!(
                "line {last_line}: unexpected end of file inside facet {}",
                self.b.n.faces
            )),
        }
    }
}

// ---------------------------------------------------------------------------
// PLY writing
// ---------------------------------------------------------------------------

fn check_ply_out<'a>(d: &PlyOut<'a>) {
    let (nv, nf) = (d.positions.len(), d.triangles.len());
    assert!(
        nv <= i32::MAX as usize,
        "write_ply: {nv} vertices do not fit PLY int indices"
    );
    let check = |element: &str, props: &[(&str, usize)], color: Option<usize>, n: usize| {
        for &(name, len) in props {
            assert!(
                !name.is_empty() && name.bytes().all(|c| c.is_ascii_graphic()),
                "write_ply: {element} property name {name:?} is not a single word"
            );
            assert_eq!(
                len, n,
                "write_ply: {element} property {name:?} has {len} values for {n} {element}s"
            );
        }
        if let Some(len) = color {
            assert_eq!(
                len, n,
                "write_ply: {len} {element} colours for {n} {element}s"
            );
        }
    };
    let lens =
        |ints: &[(&'a str, &[i32])], floats: &[(&'a str, &[f32])]| -> Vec<(&'a str, usize)> {
            ints.iter()
                .map(|(n, v)| (*n, v.len()))
                .chain(floats.iter().map(|(n, v)| (*n, v.len())))
                .collect()
        };
    check(
        "vertex",
        &lens(&d.vertex_int, &d.vertex_float),
        d.vertex_color.map(|c| c.len()),
        nv,
    );
    check(
        "face",
        &lens(&d.face_int, &[]),
        d.face_color.map(|c| c.len()),
        nf,
    );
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
    let mut element = |name: &str,
                       n: usize,
                       first: &[&str],
                       ints: &[(&str, &[i32])],
                       floats: &[(&str, &[f32])],
                       color: bool| {
        h.push_str(&format!("element {name} {n}\n"));
        for p in first {
            h.push_str(p);
            h.push('\n');
        }
        for (p, _) in ints {
            h.push_str(&format!("property int {p}\n"));
        }
        for (p, _) in floats {
            h.push_str(&format!("property float {p}\n"));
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
        &d.vertex_float,
        d.vertex_color.is_some(),
    );
    element(
        "face",
        d.triangles.len(),
        &["property list uchar int vertex_indices"],
        &d.face_int,
        &[],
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
            for (_, v) in &d.vertex_float {
                write!(rec, " {:?}", v[i])?;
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
            for (_, v) in &d.vertex_float {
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
            vertex_float: vec![],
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
        let data = PlyOut::new(&positions, &[[0, 1, 2]]);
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

    /// An ASCII PLY file: `nv` vertices of float `x y z`, `nf` faces of
    /// int `vertex_indices`, then `body`.
    macro_rules! xyz_ply {
        ($nv:literal, $nf:literal, $body:literal) => {
            concat!(
                "ply\nformat ascii 1.0\nelement vertex ",
                $nv,
                "\nproperty float x\nproperty float y\nproperty float z\nelement face ",
                $nf,
                "\nproperty list uchar int vertex_indices\nend_header\n",
                $body
            )
            .as_bytes()
        };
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
                "line 4: face 1: invalid corner 'x': vertex index is not an integer",
            ),
            (
                "coord.obj",
                b"v 0 0 0\nv 1 zero 0\n",
                "line 2: invalid coordinate 'zero' for vertex",
            ),
            (
                "line.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n",
                "line 5: face 2 has 2 corners, a face needs at least 3",
            ),
            (
                "zero.obj",
                b"v 0 0 0\nf 0 1 2\n",
                "line 2: face 1: invalid corner '0': vertex index 0 (obj indices start at 1)",
            ),
            (
                "rel.obj",
                b"v 0 0 0\nf -1 -2 -3\n",
                "line 2: face 1: invalid corner '-2': relative index -2",
            ),
            (
                "vt.obj",
                b"v 0 0 0\nf 1/a 1 1\n",
                "line 2: face 1: invalid corner '1/a'",
            ),
            (
                "vertex.ply",
                xyz_ply!(2, 0, "0 0 0\n1 oops 0\n"),
                "line 11: vertex 1: ",
            ),
            (
                "value.ply",
                xyz_ply!(1, 1, "0 0 0\n3 0 1.5 2\n"),
                "line 11: face 0: invalid int value '1.5' for property 'vertex_indices'",
            ),
            (
                "count.ply",
                xyz_ply!(1, 1, "0 0 0\n3 0 1\n"),
                "line 11: face 0: the line ends before an entry of property 'vertex_indices'",
            ),
            (
                "neg.ply",
                xyz_ply!(3, 1, "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                "line 13: face 0: negative vertex index -1",
            ),
            (
                "corners.ply",
                xyz_ply!(3, 1, "0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
                "line 13: face 0 has 2 corners, a face needs at least 3",
            ),
            (
                "eof.ply",
                xyz_ply!(3, 0, "0 0 0\n"),
                "line 10: unexpected end of file: expected 3 'vertex' elements, found 1",
            ),
            (
                "header.ply",
                b"ply\nformat ascii 1.0\nelement vertex 3\nproperty floot x\nend_header\n",
                "line 4: invalid ply header: ",
            ),
            (
                "magic.ply",
                b"OFF\n3 1 0\n",
                "line 1: expected the magic word 'ply', found 'OFF'",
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
                "line 7: facet 0 has 2 corners, a face needs at least 3",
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
        let data = PlyOut::new(&positions, &tris);
        let t = Temp::new("trunc.ply");
        write_ply(&t.0, &data, false).unwrap();
        let mut bytes = std::fs::read(&t.0).unwrap();
        let n = bytes.len();
        let msg = parse_error("cut.ply", &bytes[..n - 3]);
        assert!(
            msg.contains("line 7: the header announces 2 'face' elements, which with the elements before take at least 98 bytes, but only 95 bytes follow"),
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
                "binary stl header announces 2 triangles (184 bytes), but the file has only 183 bytes, room for 1 triangle"
            ),
            "{msg}"
        );
    }

    /// A binary PLY's records are read from the bytes at hand where they
    /// hold a whole record, scalar by scalar across a buffer's end: both
    /// ways give the same mesh, or the same error, whatever the buffer's
    /// size and wherever the file is cut (big-endian too, with a skipped
    /// list, a list of four corners and a negative list length).
    #[test]
    fn binary_ply_records_read_alike_across_buffer_ends() {
        for be in [false, true] {
            let mut body: Vec<u8> = Vec::new();
            let word = |x: [u8; 4]| if be { [x[3], x[2], x[1], x[0]] } else { x };
            for k in 0..5 {
                for c in [k as f32, (k * k) as f32, 1.0] {
                    body.extend(word(c.to_le_bytes()));
                }
                body.push(7); // uchar quality
            }
            let faces: [&[i32]; 3] = [&[0, 1, 2], &[0, 2, 3, 4], &[1, 3, 4]];
            for (f, corners) in faces.iter().enumerate() {
                body.push(2); // list char uchar skipped
                body.extend([9, 9]);
                body.push(corners.len() as u8);
                for &c in corners.iter() {
                    body.extend(word(c.to_le_bytes()));
                }
                body.extend(word((f as i32).to_le_bytes())); // int flags
            }
            let enc = if be {
                "binary_big_endian"
            } else {
                "binary_little_endian"
            };
            let head = format!(
                "ply\nformat {enc} 1.0\nelement vertex 5\nproperty float x\nproperty float y\n\
                 property float z\nproperty uchar quality\nelement face 3\n\
                 property list char uchar skipped\nproperty list uchar int vertex_indices\n\
                 property int flags\nend_header\n"
            );
            let mut file = head.into_bytes();
            let body_at = file.len();
            file.extend(&body);
            let outcome = |result: Result<Loaded, Fail>| match result {
                Ok(l) => format!("{:?} {:?}", l.mesh.positions, l.mesh.triangles),
                Err(Fail::Parse(m)) => m,
                Err(Fail::Io(e)) => format!("io: {e}"),
            };
            let read = |bytes: &[u8], capacity: usize| {
                let r = std::io::BufReader::with_capacity(capacity, bytes);
                outcome(parse(Format::Ply, r, Some(bytes.len() as u64)))
            };
            let mut negative = file.clone();
            // The first face's skipped list, its length as a signed count.
            let at = body_at + 5 * 13;
            negative[at] = 0xff;
            for bytes in [&file[..], &negative[..]] {
                for cut in body_at..=bytes.len() {
                    let b = &bytes[..cut];
                    let at_once = outcome(parse(Format::Ply, b, Some(b.len() as u64)));
                    for capacity in 1..=24 {
                        assert_eq!(
                            read(b, capacity),
                            at_once,
                            "cut at {cut}, buffer {capacity}"
                        );
                    }
                }
            }
            assert!(
                read(&file, 4).contains("[0, 1, 2], [0, 2, 3], [0, 3, 4], [1, 3, 4]"),
                "{}",
                read(&file, 4)
            );
            assert!(read(&file[..file.len() - 1], 4).contains("unexpected end of file in face 2"));
            let msg = read(&negative, 4);
            assert!(
                msg.contains("face 0: negative list length -1 for property 'skipped'"),
                "{msg}"
            );
        }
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

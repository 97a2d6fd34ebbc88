//! The C ABI of vtile: a thin, panic-safe layer over [`vtile_core::tile`] and
//! [`vtile_core::verify`]. Nothing is computed here that the Rust API does
//! not compute; this crate only checks arguments, converts, and copies. It is
//! the only crate of vtile with `unsafe` code: each block says why it holds.
//!
//! `include/vtile.h` is generated from this file by cbindgen (see
//! `capi/cbindgen.toml`; `capi/tests/header.rs` fails when the committed
//! header is stale).
//! The doc comments below are the header's documentation, so they speak C.
//!
//! Conventions (those of rustls-ffi):
//! - every function is prefixed `vt_` and every type `vt_`;
//! - the object comes first, then inputs, then outputs; every buffer comes
//!   with its length in elements (not bytes);
//! - every pointer is checked for NULL (a NULL buffer with length 0 is
//!   allowed); a NULL required pointer gives `VT_ERR_NULL_ARGUMENT`;
//! - outputs are written only when the call returns `VT_OK`;
//! - a panic never crosses the boundary: it becomes `VT_ERR_PANIC`;
//! - every call that returns a `vt_status` sets the calling thread's last
//!   error message (see `vt_last_error`): empty on success, the reason on
//!   failure, naming the offending element and the count of offenders.
#![allow(non_camel_case_types)]

use glam::DVec3;
use std::any::Any;
use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{self, AssertUnwindSafe};
use std::ptr;
use vtile_core::{
    Error, MeshError, Method, NewVertex, Options, Report, RunStats, TileId, TileStats, Tiling,
    TriMesh,
};

/// Major version of the library this header belongs to (as in Cargo.toml).
pub const VT_VERSION_MAJOR: u32 = 0;
/// Minor version of the library this header belongs to.
pub const VT_VERSION_MINOR: u32 = 1;
/// Patch version of the library this header belongs to.
pub const VT_VERSION_PATCH: u32 = 0;

/// The tile of a vertex that lies in no triangle (`vt_result_vertex_tiles`).
pub const VT_NO_TILE: u32 = 0xFFFF_FFFF_u32;
/// The grey level (red = green = blue) every layer shows for a vertex or face
/// in no tile; no tile colour of `vt_result_tile_colors` is this grey.
pub const VT_NO_TILE_GREY: u8 = 128;
/// The largest coordinate magnitude `vt_tile` accepts (1e150): beyond it,
/// squared edge lengths would overflow.
pub const VT_MAX_COORDINATE: f64 = 1e150;
/// "No element": the unused `b` of a face-centroid `vt_new_vertex`.
pub const VT_NO_INDEX: u32 = 0xFFFF_FFFF_u32;
/// `vt_new_vertex.kind` of an edge midpoint: `a` and `b` are the edge's two
/// input vertices, smaller first.
pub const VT_NEW_VERTEX_EDGE_MIDPOINT: u32 = 0;
/// `vt_new_vertex.kind` of a face centroid: `a` is the input triangle and `b`
/// is `VT_NO_INDEX`.
pub const VT_NEW_VERTEX_FACE_CENTROID: u32 = 1;

/// The result of every fallible call. The values are fixed and will not change.
/// `vt_status_str` describes each; `vt_last_error` gives the details.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum vt_status {
    /// Success.
    VT_OK = 0,
    /// A required pointer argument is NULL (or a buffer is NULL but its
    /// length is not 0).
    VT_ERR_NULL_ARGUMENT = 1,
    /// An argument is out of its range: `index_count` not a multiple of 3, a
    /// count that does not fit 32-bit indices, a bad stride, a bad option.
    VT_ERR_INVALID_ARGUMENT = 2,
    /// An output buffer is shorter than the data; nothing was written.
    VT_ERR_BUFFER_TOO_SMALL = 3,
    /// The mesh has no vertices or no triangles.
    VT_ERR_EMPTY_MESH = 4,
    /// A triangle refers to a vertex that does not exist.
    VT_ERR_INDEX_OUT_OF_RANGE = 5,
    /// A vertex has a coordinate that is NaN, infinite, or beyond 1e150 in
    /// magnitude (`VT_MAX_COORDINATE`: squared lengths would overflow).
    VT_ERR_NON_FINITE_COORDINATE = 6,
    /// A triangle uses the same vertex twice.
    VT_ERR_REPEATED_INDEX = 7,
    /// Two triangles have the same three vertices.
    VT_ERR_DUPLICATE_TRIANGLE = 8,
    /// An edge lies in more than two triangles.
    VT_ERR_NON_MANIFOLD_EDGE = 9,
    /// The triangles around a vertex form more than one fan (a bow tie).
    VT_ERR_NON_MANIFOLD_VERTEX = 10,
    /// The requested feature is not available.
    VT_ERR_UNSUPPORTED = 11,
    /// A broken invariant inside vtile: a bug. Please report it with the mesh.
    VT_ERR_INTERNAL = 12,
    /// vtile panicked (a bug); the panic was caught at the boundary.
    VT_ERR_PANIC = 13,
    /// The verifier rejected the result (`vt_tile`: a bug in vtile, no result
    /// is returned; `vt_result_verify`: a check failed); the last error lists why.
    VT_ERR_VERIFICATION_FAILED = 14,
    /// The method cannot tile this mesh: the face-based method's known
    /// failure (condition (3) at a vertex whose faces are all seeds); the
    /// vertex-based method does not fail so.
    VT_ERR_METHOD_FAILED = 15,
    /// What was asked would not fit in memory (a mesh too large to tile on
    /// this machine, a remesh level too high for `vt_remesh_options.max_bytes`
    /// or 32-bit indices); refused before anything is allocated.
    VT_ERR_TOO_LARGE = 16,
}

/// Which tiling algorithm `vt_tile` runs.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum vt_method {
    /// The paper's vertex-based tiling. The default.
    VT_METHOD_VERTEX = 0,
    /// The face-based tiling of Eck et al. (the paper's baseline).
    VT_METHOD_FACE = 1,
}

/// Options of `vt_tile`. Get the defaults from `vt_options_default()` and
/// change the fields you need; passing NULL for the options means the defaults.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct vt_options {
    /// Add farthest-point seeds until at least this many tiles exist; 0 gives
    /// as few tiles as the conditions allow. Default: 0.
    pub target_tiles: u32,
    /// Seed of the random generator; the same seed gives the same result on
    /// every run and machine. Default: 0.
    pub seed: u64,
    /// Condition (5): two adjacent cuts of a tile must together be longer
    /// than this fraction of the tile's perimeter. Range [0, 1) (anything else,
    /// NaN included, gives `VT_ERR_INVALID_ARGUMENT`); 0 disables the
    /// condition. Default: 0.1.
    pub cut_ratio: f64,
    /// The algorithm. Default: `VT_METHOD_VERTEX`.
    pub method: vt_method,
}

/// Progress callback of `vt_tile`: `fraction` runs from 0 to 1, `stage` names
/// the current stage (valid only during the call). It is called on the thread
/// that called `vt_tile` and must return normally (no longjmp, no C++
/// exception).
pub type vt_progress_fn =
    Option<unsafe extern "C" fn(userdata: *mut c_void, fraction: f32, stage: *const c_char)>;

/// Where a vertex of the retriangulated mesh that is not an input vertex comes
/// from: `kind` is `VT_NEW_VERTEX_EDGE_MIDPOINT` (`a`, `b`: the edge's input
/// vertices, smaller first) or `VT_NEW_VERTEX_FACE_CENTROID` (`a`: the input
/// triangle, `b`: `VT_NO_INDEX`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct vt_new_vertex {
    /// `VT_NEW_VERTEX_EDGE_MIDPOINT` or `VT_NEW_VERTEX_FACE_CENTROID`.
    pub kind: u32,
    /// First input vertex of the edge, or the input triangle.
    pub a: u32,
    /// Second input vertex of the edge, or `VT_NO_INDEX`.
    pub b: u32,
}

/// Statistics of one tile.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct vt_tile_stats {
    /// Input vertices in the tile.
    pub vertices: u32,
    /// Triangles of the retriangulated mesh in the tile.
    pub triangles: u32,
    /// Length of the tile's border (cuts and mesh boundary).
    pub perimeter: f64,
    /// Number of cuts (borders shared with one other tile).
    pub cuts: u32,
    /// Number of distinct neighbouring tiles.
    pub neighbours: u32,
}

/// Statistics of a run.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct vt_run_stats {
    /// Number of tiles.
    pub tiles: u32,
    /// Number of restarts of the growth (one per seed added after the first ones).
    pub restarts: u32,
    /// Connected components of the input (each is tiled on its own).
    pub components: u32,
    /// Boundary loops of the input.
    pub boundary_loops: u32,
    /// Input vertices in no triangle; they get no tile.
    pub unreferenced_vertices: u32,
    /// Seeds placed at the start: three per boundary loop, one per closed component.
    pub seeds_initial: u32,
    /// Farthest-point seeds added for `target_tiles`.
    pub seeds_target: u32,
    /// Seeds added because a vertex broke condition (1).
    pub seeds_disk: u32,
    /// Seeds added because a boundary vertex was nearest to an interior-seeded tile (2).
    pub seeds_boundary_seed: u32,
    /// Seeds added because more than three tiles met at a vertex (3); only
    /// the face-based method needs them.
    pub seeds_meeting: u32,
    /// Seeds added for condition (4).
    pub seeds_cuts: u32,
    /// Seeds added so that the base mesh is a simplicial surface.
    pub seeds_simplicial: u32,
    /// Seeds added to repair condition (5).
    pub seeds_cut_ratio: u32,
    /// Pairs (tile, triple point) still failing condition (5) at the end.
    pub cut_ratio_violations: u32,
    /// 1: the verifier accepted the result (with the options' `cut_ratio`).
    /// Always 1, since `vt_tile` returns no result the verifier rejects.
    pub verified: u32,
    /// Milliseconds spent validating and building connectivity.
    pub ms_connectivity: f64,
    /// Milliseconds spent growing tiles and repairing (all restarts).
    pub ms_tiling: f64,
    /// Milliseconds spent building the base mesh.
    pub ms_base_mesh: f64,
    /// Milliseconds spent retriangulating.
    pub ms_retriangulate: f64,
    /// Vertex-based method: of `ms_tiling`, the milliseconds until growth
    /// first reached every vertex and was checked; the rest is what the
    /// later restarts cost (0 for the face-based method).
    pub ms_first_check: f64,
    /// Vertex-based method: the restarts made before that first check.
    pub restarts_first_check: u32,
}

/// The result of `vt_tile`: an opaque handle, freed with `vt_result_free`.
/// Read it with the `vt_result_*` functions; it is never changed after
/// `vt_tile` returns, so it may be read from several threads at once.
pub struct vt_result {
    input: TriMesh,
    tiling: Tiling,
}

// ---------------------------------------------------------------------------
// The panic boundary and the last error.

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: String) {
    let message = CString::new(message.replace('\0', "\\0"))
        .expect("every NUL of the message was escaped as \\0");
    let _ = LAST_ERROR.try_with(|e| *e.borrow_mut() = message);
}

fn clear_last_error() {
    let _ = LAST_ERROR.try_with(|e| {
        if !e.borrow().is_empty() {
            *e.borrow_mut() = CString::default();
        }
    });
}

/// Why a call failed: its status and a message naming the culprit.
type Failure = (vt_status, String);

fn fail<T>(status: vt_status, message: impl Into<String>) -> Result<T, Failure> {
    Err((status, message.into()))
}

fn panic_message(payload: &(dyn Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&'static str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s
    } else {
        "(no message)"
    }
}

/// The panic boundary of every call that returns a `vt_status`: runs `body`,
/// turns a panic into `VT_ERR_PANIC`, and sets the last error message
/// ("`function`: reason", or empty on success).
fn boundary(function: &str, body: impl FnOnce() -> Result<(), Failure>) -> vt_status {
    match panic::catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => {
            clear_last_error();
            vt_status::VT_OK
        }
        Ok(Err((status, message))) => {
            set_last_error(format!("{function}: {message}"));
            status
        }
        Err(payload) => {
            set_last_error(format!(
                "{function}: panic (a bug in vtile): {}",
                panic_message(&*payload)
            ));
            vt_status::VT_ERR_PANIC
        }
    }
}

/// The panic boundary of calls that return a value: `fallback` on a panic.
/// These calls leave the last error message alone.
fn boundary_or<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    panic::catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

fn require<T>(pointer: *const T, name: &str) -> Result<(), Failure> {
    if pointer.is_null() {
        fail(vt_status::VT_ERR_NULL_ARGUMENT, format!("`{name}` is NULL"))
    } else {
        Ok(())
    }
}

fn require_buffer<T>(pointer: *const T, len: usize, name: &str) -> Result<(), Failure> {
    if pointer.is_null() && len != 0 {
        fail(
            vt_status::VT_ERR_NULL_ARGUMENT,
            format!("`{name}` is NULL but its length is {len}"),
        )
    } else {
        Ok(())
    }
}

/// An opaque handle of the C API (`vt_result`, `vt_remesh`): a `Box` handed
/// out by `hand_out` and freed by `free_handle`. The lookup, free, count,
/// copy-out and struct getters below are written once for both.
trait Handle: Sized + 'static {
    /// What the getters read.
    type Inner: 'static;
    /// The handle's parameter name, for messages ("`result` is NULL").
    const NAME: &'static str;
    fn inner(&self) -> &Self::Inner;
}

impl Handle for vt_result {
    type Inner = vt_result;
    const NAME: &'static str = "result";
    fn inner(&self) -> &vt_result {
        self
    }
}

impl Handle for vt_remesh {
    type Inner = vtile_core::param::Remesh;
    const NAME: &'static str = "remesh";
    fn inner(&self) -> &vtile_core::param::Remesh {
        &self.remesh
    }
}

/// What the handle behind `handle` holds, or `VT_ERR_NULL_ARGUMENT`.
///
/// # Safety
/// `handle` is NULL or a live handle (from `hand_out`).
unsafe fn handle_ref<'a, H: Handle>(handle: *const H) -> Result<&'a H::Inner, Failure> {
    require(handle, H::NAME)?;
    // SAFETY: not NULL, and by the caller's contract a live handle: a
    // `Box<H>` from `hand_out` that only `free_handle` releases.
    Ok(unsafe { &*handle }.inner())
}

/// Boxes `value` and writes the new handle into `*out`.
///
/// # Safety
/// `out` is not NULL and writable.
unsafe fn hand_out<H: Handle>(value: H, out: *mut *mut H) {
    let handle = Box::into_raw(Box::new(value));
    // SAFETY: `out` is not NULL and writable by the caller's contract.
    unsafe { out.write_unaligned(handle) };
}

/// Frees a handle; NULL is a no-op.
///
/// # Safety
/// `handle` is NULL or a live handle, freed only once.
unsafe fn free_handle<H: Handle>(handle: *mut H) {
    boundary_or((), || {
        if !handle.is_null() {
            // SAFETY: a live handle is a `Box<H>` made by `Box::into_raw` in
            // `hand_out`, and the caller frees it only once.
            drop(unsafe { Box::from_raw(handle) });
        }
    })
}

/// A count of what the handle behind `handle` holds; 0 for NULL.
///
/// # Safety
/// `handle` is NULL or a live handle.
unsafe fn count_of<H: Handle>(handle: *const H, count: impl FnOnce(&H::Inner) -> usize) -> usize {
    boundary_or(0, || {
        // SAFETY: the caller's contract is `handle_ref`'s.
        unsafe { handle_ref(handle) }.map_or(0, count)
    })
}

/// The boundary, handle lookup and copy of every array getter.
///
/// # Safety
/// `handle` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
unsafe fn getter<'a, H: Handle, T, I: Iterator<Item = T>>(
    function: &str,
    handle: *const H,
    out: *mut T,
    out_len: usize,
    what: &str,
    items: impl FnOnce(&'a H::Inner) -> (usize, I),
) -> vt_status {
    boundary(function, || {
        // SAFETY: the caller's contract is `handle_ref`'s.
        let r: &'a H::Inner = unsafe { handle_ref(handle) }?;
        let (need, items) = items(r);
        // SAFETY: the caller's contract is `copy_out`'s.
        unsafe { copy_out(items, need, out, out_len, what) }
    })
}

/// The boundary, handle lookup and write of every struct getter: `*out =
/// value(what the handle holds)`.
///
/// # Safety
/// `handle` is NULL or a live handle; `out` is NULL or writable.
unsafe fn struct_getter<H: Handle, T>(
    function: &str,
    handle: *const H,
    out: *mut T,
    value: impl FnOnce(&H::Inner) -> T,
) -> vt_status {
    boundary(function, || {
        // SAFETY: the caller's contract is `handle_ref`'s.
        let r = unsafe { handle_ref(handle) }?;
        require(out, "out")?;
        let v = value(r);
        // SAFETY: `out` is not NULL and writable by the caller's contract.
        unsafe { out.write_unaligned(v) };
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// Status, errors, version, options.

fn status_text(status: u32) -> &'static CStr {
    use vt_status::*;
    const TABLE: [(vt_status, &CStr); 17] = [
        (VT_OK, c"success"),
        (VT_ERR_NULL_ARGUMENT, c"a required pointer argument is NULL"),
        (VT_ERR_INVALID_ARGUMENT, c"an argument is out of its range"),
        (VT_ERR_BUFFER_TOO_SMALL, c"an output buffer is too small"),
        (
            VT_ERR_EMPTY_MESH,
            c"the mesh has no vertices or no triangles",
        ),
        (
            VT_ERR_INDEX_OUT_OF_RANGE,
            c"a triangle refers to a vertex that does not exist",
        ),
        (
            VT_ERR_NON_FINITE_COORDINATE,
            c"a vertex has a NaN, infinite or too large coordinate",
        ),
        (
            VT_ERR_REPEATED_INDEX,
            c"a triangle uses the same vertex twice",
        ),
        (
            VT_ERR_DUPLICATE_TRIANGLE,
            c"two triangles have the same three vertices",
        ),
        (
            VT_ERR_NON_MANIFOLD_EDGE,
            c"an edge lies in more than two triangles",
        ),
        (
            VT_ERR_NON_MANIFOLD_VERTEX,
            c"the triangles around a vertex form more than one fan",
        ),
        (
            VT_ERR_UNSUPPORTED,
            c"the requested feature is not available",
        ),
        (VT_ERR_INTERNAL, c"internal error (a bug in vtile)"),
        (VT_ERR_PANIC, c"vtile panicked (a bug in vtile)"),
        (
            VT_ERR_VERIFICATION_FAILED,
            c"the result failed verification",
        ),
        (VT_ERR_METHOD_FAILED, c"the method cannot tile this mesh"),
        (VT_ERR_TOO_LARGE, c"what was asked would not fit in memory"),
    ];
    TABLE
        .iter()
        .find(|(s, _)| *s as u32 == status)
        .map_or(c"unknown status", |(_, text)| text)
}

/// A short static description of `status` (never NULL). It takes the status
/// as an integer so that any value is safe: unknown ones give "unknown status".
#[no_mangle]
pub extern "C" fn vt_status_str(status: u32) -> *const c_char {
    boundary_or(c"unknown status".as_ptr(), || status_text(status).as_ptr())
}

/// The detailed message of the last call on this thread that returned a
/// `vt_status`: empty after `VT_OK`, else "function: reason", naming the
/// offending element and the number of offenders (for instance "vt_tile:
/// invalid mesh: triangle 7 refers to vertex 99, but the mesh has 4 vertices
/// (1 triangle with an index out of range)"). Never NULL; NUL-terminated.
/// The pointer stays valid until the next such call on the same thread;
/// copy the text to keep it.
#[no_mangle]
pub extern "C" fn vt_last_error() -> *const c_char {
    boundary_or(c"".as_ptr(), || {
        LAST_ERROR
            .try_with(|e| e.borrow().as_ptr())
            .unwrap_or(c"".as_ptr())
    })
}

/// The library's version, "MAJOR.MINOR.PATCH" (static, never NULL). Compare
/// with `VT_VERSION_MAJOR`, `VT_VERSION_MINOR`, `VT_VERSION_PATCH` to check
/// that the header and the library match.
#[no_mangle]
pub extern "C" fn vt_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

impl From<&Options> for vt_options {
    fn from(o: &Options) -> Self {
        vt_options {
            target_tiles: o.target_tiles,
            seed: o.seed,
            cut_ratio: o.cut_ratio,
            method: match o.method {
                Method::VertexBased => vt_method::VT_METHOD_VERTEX,
                Method::FaceBased => vt_method::VT_METHOD_FACE,
            },
        }
    }
}

/// The default options (those of NULL options), by value.
#[no_mangle]
pub extern "C" fn vt_options_default() -> vt_options {
    vt_options::from(&Options::default())
}

/// The options behind `opts`, the defaults for NULL.
///
/// # Safety
/// `opts` is NULL or points to a readable `vt_options`.
unsafe fn read_options(opts: *const vt_options) -> Result<Options, Failure> {
    if opts.is_null() {
        return Ok(Options::default());
    }
    const _: () = assert!(std::mem::size_of::<vt_method>() == std::mem::size_of::<u32>());
    // SAFETY: `opts` is not NULL and by the caller's contract points to a
    // readable `vt_options`. Each field is read on its own and unaligned, and
    // `method` is read as the raw `u32` it is in C, so that a value outside
    // the enum (legal in C, undefined behaviour as a Rust enum) is caught below.
    let (target_tiles, seed, cut_ratio, method) = unsafe {
        (
            ptr::addr_of!((*opts).target_tiles).read_unaligned(),
            ptr::addr_of!((*opts).seed).read_unaligned(),
            ptr::addr_of!((*opts).cut_ratio).read_unaligned(),
            ptr::addr_of!((*opts).method).cast::<u32>().read_unaligned(),
        )
    };
    let method = match method {
        m if m == vt_method::VT_METHOD_VERTEX as u32 => Method::VertexBased,
        m if m == vt_method::VT_METHOD_FACE as u32 => Method::FaceBased,
        m => {
            return fail(
                vt_status::VT_ERR_INVALID_ARGUMENT,
                format!(
                    "options method is {m}; expected VT_METHOD_VERTEX (0) or VT_METHOD_FACE (1)"
                ),
            )
        }
    };
    Ok(Options::default()
        .with_target_tiles(target_tiles)
        .with_seed(seed)
        .with_cut_ratio(cut_ratio)
        .with_method(method))
}

// ---------------------------------------------------------------------------
// Tiling.

fn mesh_status(e: &MeshError) -> vt_status {
    match e {
        MeshError::Empty { .. } => vt_status::VT_ERR_EMPTY_MESH,
        MeshError::IndexOutOfRange { .. } => vt_status::VT_ERR_INDEX_OUT_OF_RANGE,
        MeshError::NonFiniteCoordinate { .. } => vt_status::VT_ERR_NON_FINITE_COORDINATE,
        MeshError::RepeatedIndex { .. } => vt_status::VT_ERR_REPEATED_INDEX,
        MeshError::DuplicateTriangle { .. } => vt_status::VT_ERR_DUPLICATE_TRIANGLE,
        MeshError::NonManifoldEdge { .. } => vt_status::VT_ERR_NON_MANIFOLD_EDGE,
        MeshError::NonManifoldVertex { .. } => vt_status::VT_ERR_NON_MANIFOLD_VERTEX,
    }
}

fn error_status(e: &Error) -> vt_status {
    match e {
        Error::InvalidMesh(m) => mesh_status(m),
        Error::InvalidOption(_) => vt_status::VT_ERR_INVALID_ARGUMENT,
        Error::MethodFailed(_) => vt_status::VT_ERR_METHOD_FAILED,
        Error::TooLarge(_) => vt_status::VT_ERR_TOO_LARGE,
        Error::Internal(_) => vt_status::VT_ERR_INTERNAL,
    }
}

/// A coordinate type of the positions buffer.
trait Coordinate: Copy + Into<f64> {
    /// C name, for messages.
    const NAME: &'static str;
}
impl Coordinate for f32 {
    const NAME: &'static str = "float";
}
impl Coordinate for f64 {
    const NAME: &'static str = "double";
}

/// Copies the caller's mesh: `vertex_count` positions of three `T`s each,
/// `stride` bytes apart, and `index_count / 3` triangles.
///
/// # Safety
/// `positions` is valid for reading `(vertex_count - 1) * stride + 3 *
/// size_of::<T>()` bytes (when `vertex_count > 0`) and `indices` for
/// `index_count` `u32`s (when `index_count > 0`); neither needs alignment.
unsafe fn read_mesh<T: Coordinate>(
    positions: *const T,
    vertex_count: usize,
    stride: usize,
    indices: *const u32,
    index_count: usize,
) -> TriMesh {
    let base = positions.cast::<u8>();
    let positions = (0..vertex_count)
        .map(|i| {
            // SAFETY: vertex `i` starts `i * stride` bytes in and its three
            // `T`s lie inside the readable span (the caller's contract); read
            // unaligned, so any stride and any buffer start work.
            let [x, y, z]: [T; 3] =
                unsafe { base.add(i * stride).cast::<[T; 3]>().read_unaligned() };
            DVec3::new(x.into(), y.into(), z.into())
        })
        .collect();
    let triangles = (0..index_count / 3)
        .map(|f| {
            // SAFETY: indices `3 f .. 3 f + 3` are below `index_count`, so
            // readable by the caller's contract; read unaligned.
            unsafe { indices.add(3 * f).cast::<[u32; 3]>().read_unaligned() }
        })
        .collect();
    TriMesh {
        positions,
        triangles,
    }
}

/// Checks that the counts of `vt_tile`'s buffers fit its 32-bit indices.
fn check_counts(vertex_count: usize, index_count: usize) -> Result<(), Failure> {
    use vt_status::VT_ERR_INVALID_ARGUMENT as INVALID;
    if index_count % 3 != 0 {
        return fail(
            INVALID,
            format!("index_count {index_count} is not a multiple of 3"),
        );
    }
    if vertex_count >= u32::MAX as usize {
        return fail(
            INVALID,
            format!(
                "vertex_count {vertex_count} does not fit 32-bit indices (at most {} vertices)",
                u32::MAX - 1
            ),
        );
    }
    if index_count > u32::MAX as usize {
        return fail(
            INVALID,
            format!(
                "index_count {index_count} does not fit 32 bits (at most {})",
                u32::MAX
            ),
        );
    }
    Ok(())
}

/// The stride in bytes between `vertex_count` positions of three `T`s
/// (`stride_bytes`, 0 for tightly packed), checked to hold a position and to
/// keep the buffer inside the address space.
fn position_stride<T: Coordinate>(
    stride_bytes: usize,
    vertex_count: usize,
) -> Result<usize, Failure> {
    use vt_status::VT_ERR_INVALID_ARGUMENT as INVALID;
    let size = 3 * std::mem::size_of::<T>();
    let stride = if stride_bytes == 0 {
        size
    } else {
        stride_bytes
    };
    if stride < size {
        return fail(
            INVALID,
            format!(
                "stride_bytes {stride_bytes} is less than three {}s ({size} bytes); use 0 for tightly packed positions",
                T::NAME
            ),
        );
    }
    if vertex_count > 0
        && (vertex_count - 1)
            .checked_mul(stride)
            .and_then(|s| s.checked_add(size))
            .is_none_or(|span| span > isize::MAX as usize)
    {
        return fail(
            INVALID,
            format!(
                "{vertex_count} vertices with stride_bytes {stride} overflow the address space"
            ),
        );
    }
    Ok(stride)
}

/// Passes the core's progress on to the caller's C callback, with the stage
/// name as a C string (made again only when the stage changes).
struct ProgressToC {
    callback: vt_progress_fn,
    userdata: *mut c_void,
    /// The last stage reported, and it as a C string.
    stage: String,
    stage_c: CString,
}

impl ProgressToC {
    /// # Safety
    /// `callback` is NULL or a C function of its declared type, which may be
    /// called with `userdata` for as long as this lives.
    unsafe fn new(callback: vt_progress_fn, userdata: *mut c_void) -> Self {
        ProgressToC {
            callback,
            userdata,
            stage: String::new(),
            stage_c: CString::default(),
        }
    }

    fn report(&mut self, fraction: f32, name: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if self.stage != name {
            self.stage = name.to_owned();
            self.stage_c = CString::new(name.replace('\0', ""))
                .expect("every NUL of the stage name was removed");
        }
        // SAFETY: `callback` is a C function of this signature (the contract
        // of `new`); `userdata` is passed back untouched and `stage_c`
        // outlives the call.
        unsafe { callback(self.userdata, fraction, self.stage_c.as_ptr()) };
    }
}

/// Checks the arguments of `vt_tile`/`vt_tile_f64`, copies the mesh, tiles
/// it, verifies the result and hands it out through `out`.
///
/// # Safety
/// As `vt_tile`: each non-NULL pointer is valid for what its count says.
#[allow(clippy::too_many_arguments)]
unsafe fn tile_impl<T: Coordinate>(
    opts: *const vt_options,
    positions: *const T,
    vertex_count: usize,
    stride_bytes: usize,
    indices: *const u32,
    index_count: usize,
    progress: vt_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut vt_result,
) -> Result<(), Failure> {
    require(out, "out")?;
    require_buffer(positions, vertex_count, "positions")?;
    require_buffer(indices, index_count, "indices")?;
    check_counts(vertex_count, index_count)?;
    let stride = position_stride::<T>(stride_bytes, vertex_count)?;
    // SAFETY: `opts` is NULL or valid, by the caller's contract.
    let options = unsafe { read_options(opts) }?;
    // SAFETY: the pointers were checked against their counts above, and by
    // the caller's contract each non-NULL one is valid for its count.
    let input = unsafe { read_mesh(positions, vertex_count, stride, indices, index_count) };
    // SAFETY: `progress` is NULL or of its declared type, by the caller's
    // contract, and `userdata` is the caller's for the whole call.
    let mut to_c = unsafe { ProgressToC::new(progress, userdata) };
    let (tiling, report) = vtile_core::tile_verified(&input, &options, &mut |fraction, name| {
        to_c.report(fraction, name)
    })
    .map_err(|e| (error_status(&e), e.to_string()))?;
    // SAFETY: `out` is not NULL (checked above) and writable by the caller's
    // contract.
    unsafe { hand_out(verified_result(input, tiling, &report)?, out) };
    Ok(())
}

/// The handle of a result the verifier accepts. Every layer fails the same
/// way on a result it rejects (the command line exits 1, the plugin refuses):
/// no handle then.
fn verified_result(input: TriMesh, tiling: Tiling, report: &Report) -> Result<vt_result, Failure> {
    if !report.is_ok() {
        return fail(
            vt_status::VT_ERR_VERIFICATION_FAILED,
            format!("the result fails verification (a bug in vtile; please report it with the mesh): {report}"),
        );
    }
    Ok(vt_result { input, tiling })
}

/// Tiles a triangle mesh with `float` positions.
///
/// - `opts`: the options, or NULL for `vt_options_default()`.
/// - `positions`: `vertex_count` vertices, each starting with x, y, z as
///   `float`, `stride_bytes` apart (0 means 12, tightly packed; otherwise at
///   least 12; any alignment). May be NULL when `vertex_count` is 0.
/// - `indices`: `index_count` vertex indices, three per triangle
///   (`index_count` must be a multiple of 3). May be NULL when `index_count`
///   is 0.
/// - `progress`: called with the fraction done and the stage name; may be
///   NULL. `userdata` is passed to it untouched.
/// - `out`: receives a new `vt_result` on `VT_OK` (free it with
///   `vt_result_free`); left untouched on failure.
///
/// Counts must fit 32-bit indices. An invalid mesh gives the status of its
/// first problem (`VT_ERR_EMPTY_MESH` ... `VT_ERR_NON_MANIFOLD_VERTEX`), and
/// `vt_last_error` names the element. The result is checked by the verifier
/// before it is returned: a result it rejects (a bug in vtile) gives
/// `VT_ERR_VERIFICATION_FAILED` and no handle, so `vt_run_stats.verified` of
/// a returned result is always 1.
///
/// # Safety
/// Each non-NULL pointer must be valid for the counts given, and `progress`
/// must be NULL or a function of the declared type.
#[no_mangle]
pub unsafe extern "C" fn vt_tile(
    opts: *const vt_options,
    positions: *const f32,
    vertex_count: usize,
    stride_bytes: usize,
    indices: *const u32,
    index_count: usize,
    progress: vt_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut vt_result,
) -> vt_status {
    boundary("vt_tile", || {
        // SAFETY: the caller's contract is `tile_impl`'s.
        unsafe {
            tile_impl(
                opts,
                positions,
                vertex_count,
                stride_bytes,
                indices,
                index_count,
                progress,
                userdata,
                out,
            )
        }
    })
}

/// `vt_tile` with `double` positions (`stride_bytes` 0 means 24; otherwise at
/// least 24).
///
/// # Safety
/// As `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_tile_f64(
    opts: *const vt_options,
    positions: *const f64,
    vertex_count: usize,
    stride_bytes: usize,
    indices: *const u32,
    index_count: usize,
    progress: vt_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut vt_result,
) -> vt_status {
    boundary("vt_tile_f64", || {
        // SAFETY: the caller's contract is `tile_impl`'s.
        unsafe {
            tile_impl(
                opts,
                positions,
                vertex_count,
                stride_bytes,
                indices,
                index_count,
                progress,
                userdata,
                out,
            )
        }
    })
}

/// Frees a result of `vt_tile`. NULL is a no-op. The handle must not be used
/// afterwards.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`, freed only once.
#[no_mangle]
pub unsafe extern "C" fn vt_result_free(result: *mut vt_result) {
    // SAFETY: the caller's contract is `free_handle`'s.
    unsafe { free_handle(result) }
}

// ---------------------------------------------------------------------------
// Sizes.

/// Number of tiles (and of base-mesh vertices); 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_tile_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.tiling.tile_count()) }
}

/// Number of input vertices (the length of `vt_result_vertex_tiles`); 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_vertex_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.input.vertex_count()) }
}

/// Number of input triangles; 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_triangle_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.input.triangle_count()) }
}

/// Number of base-mesh vertices (one per tile); 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_base_vertex_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.tiling.base.vertex_count()) }
}

/// Number of base-mesh triangles (one per triple point); 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_base_triangle_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.tiling.base.triangle_count()) }
}

/// Number of vertices of the retriangulated mesh: the input vertices, then
/// the new ones; 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_retri_vertex_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.tiling.retriangulated.vertex_count()) }
}

/// Number of triangles of the retriangulated mesh; 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_retri_triangle_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.tiling.retriangulated.triangle_count()) }
}

/// Number of new vertices of the retriangulated mesh (those after the input
/// vertices; the length of `vt_result_new_vertex_sources`); 0 for NULL.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_new_vertex_count(result: *const vt_result) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(result, |r| r.tiling.new_vertex_source.len()) }
}

// ---------------------------------------------------------------------------
// Copy-outs.

/// Copies `items` (`need` of them) into `out` of `out_len` elements, or
/// fails without writing anything.
///
/// # Safety
/// `out` is NULL or valid for writing `out_len` elements.
unsafe fn copy_out<T>(
    items: impl Iterator<Item = T>,
    need: usize,
    out: *mut T,
    out_len: usize,
    what: &str,
) -> Result<(), Failure> {
    require_buffer(out, out_len, "out")?;
    if out_len < need {
        return fail(
            vt_status::VT_ERR_BUFFER_TOO_SMALL,
            format!("`out` holds {out_len} elements, but {what} need {need}"),
        );
    }
    for (i, item) in items.take(need).enumerate() {
        // SAFETY: `i < need <= out_len`, and `out` is valid for `out_len`
        // elements by the caller's contract (not NULL: `need > 0` here).
        unsafe { out.add(i).write_unaligned(item) };
    }
    Ok(())
}

fn tile_index(t: TileId) -> u32 {
    t.0
}

/// The length of a getter's output and its elements.
fn all<I: ExactSizeIterator>(items: I) -> (usize, I) {
    (items.len(), items)
}

fn xyz(positions: &[DVec3]) -> (usize, impl Iterator<Item = f64> + '_) {
    (
        3 * positions.len(),
        positions.iter().flat_map(|p| p.to_array()),
    )
}

fn flat(triangles: &[[u32; 3]]) -> (usize, impl Iterator<Item = u32> + '_) {
    all(triangles.as_flattened().iter().copied())
}

/// Copies the tile of every input vertex (`vt_result_vertex_count`
/// elements; `VT_NO_TILE` for a vertex in no triangle) into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_vertex_tiles(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_vertex_tiles",
            result,
            out,
            out_len,
            "the vertex tiles",
            |r| all(r.tiling.vertex_tile.iter().map(|&t| tile_index(t))),
        )
    }
}

/// Copies the tile of every input triangle (`vt_result_triangle_count`
/// values) into `out`: with `VT_METHOD_FACE` every triangle's tile; with
/// `VT_METHOD_VERTEX` the tile holding all three corners, or `VT_NO_TILE`
/// for a triangle split between tiles (see the retriangulated mesh).
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_face_tiles(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_face_tiles",
            result,
            out,
            out_len,
            "the face tiles",
            |r| all(r.tiling.face_tile.iter().map(|&t| tile_index(t))),
        )
    }
}

/// Copies the seed of every tile (`vt_result_tile_count` indices) into `out`:
/// input vertex indices with `VT_METHOD_VERTEX`, input face indices with
/// `VT_METHOD_FACE` (whose tiles grow from faces).
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_tile_seeds(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_tile_seeds",
            result,
            out,
            out_len,
            "the tile seeds",
            |r| {
                let t = &r.tiling;
                (t.tile_count(), t.seeds.indices())
            },
        )
    }
}

/// Copies a display colour per tile (red, green, blue per tile: 3 *
/// `vt_result_tile_count` bytes) into `out`; adjacent tiles get different
/// colours. The command line, the OpenMesh adapter and the MeshLab plugin all
/// colour with these.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_tile_colors(
    result: *const vt_result,
    out: *mut u8,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_tile_colors",
            result,
            out,
            out_len,
            "the tile colours",
            |r| {
                let c = vtile_core::tile_colors(&r.tiling);
                (3 * c.len(), c.into_iter().flatten())
            },
        )
    }
}

/// Copies the base-mesh positions (x, y, z per vertex: 3 *
/// `vt_result_base_vertex_count` doubles; vertex `i` is tile `i`, at its seed)
/// into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_base_positions(
    result: *const vt_result,
    out: *mut f64,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_base_positions",
            result,
            out,
            out_len,
            "the base positions",
            |r| xyz(&r.tiling.base.positions),
        )
    }
}

/// Copies the base-mesh triangles (3 * `vt_result_base_triangle_count`
/// indices of base vertices, that is of tiles) into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_base_indices(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_base_indices",
            result,
            out,
            out_len,
            "the base indices",
            |r| flat(&r.tiling.base.triangles),
        )
    }
}

/// Copies, for each base triangle, where its triple point is
/// (`vt_result_base_triangle_count` elements) into `out`: the input triangle
/// holding it with `VT_METHOD_VERTEX`, the input vertex with `VT_METHOD_FACE`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_base_face_source(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_base_face_source",
            result,
            out,
            out_len,
            "the base face sources",
            |r| {
                let t = &r.tiling;
                (t.base.triangles.len(), t.triple_points.indices())
            },
        )
    }
}

/// Copies the retriangulated positions (3 * `vt_result_retri_vertex_count`
/// doubles; the input vertices first, unmoved) into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_retri_positions(
    result: *const vt_result,
    out: *mut f64,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_retri_positions",
            result,
            out,
            out_len,
            "the retriangulated positions",
            |r| xyz(&r.tiling.retriangulated.positions),
        )
    }
}

/// Copies the retriangulated triangles (3 * `vt_result_retri_triangle_count`
/// indices) into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_retri_indices(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_retri_indices",
            result,
            out,
            out_len,
            "the retriangulated indices",
            |r| flat(&r.tiling.retriangulated.triangles),
        )
    }
}

/// Copies the tile of every retriangulated triangle
/// (`vt_result_retri_triangle_count` elements) into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_retri_face_tile(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_retri_face_tile",
            result,
            out,
            out_len,
            "the retriangulated face tiles",
            |r| {
                all(r
                    .tiling
                    .retriangulated_face_tile
                    .iter()
                    .map(|&t| tile_index(t)))
            },
        )
    }
}

/// Copies the input triangle every retriangulated triangle lies in
/// (`vt_result_retri_triangle_count` elements) into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_retri_face_source(
    result: *const vt_result,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_retri_face_source",
            result,
            out,
            out_len,
            "the retriangulated face sources",
            |r| all(r.tiling.retriangulated_face_source.iter().map(|f| f.0)),
        )
    }
}

impl From<NewVertex> for vt_new_vertex {
    fn from(n: NewVertex) -> Self {
        match n {
            NewVertex::EdgeMidpoint(a, b) => vt_new_vertex {
                kind: VT_NEW_VERTEX_EDGE_MIDPOINT,
                a: a.0,
                b: b.0,
            },
            NewVertex::FaceCentroid(f) => vt_new_vertex {
                kind: VT_NEW_VERTEX_FACE_CENTROID,
                a: f.0,
                b: VT_NO_INDEX,
            },
        }
    }
}

/// Copies the origin of every new retriangulated vertex
/// (`vt_result_new_vertex_count` elements; element `i` is retriangulated
/// vertex `vt_result_vertex_count + i`) into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_new_vertex_sources(
    result: *const vt_result,
    out: *mut vt_new_vertex,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_new_vertex_sources",
            result,
            out,
            out_len,
            "the new vertex sources",
            |r| all(r.tiling.new_vertex_source.iter().map(|&n| n.into())),
        )
    }
}

impl From<&TileStats> for vt_tile_stats {
    fn from(s: &TileStats) -> Self {
        vt_tile_stats {
            vertices: s.vertices,
            triangles: s.triangles,
            perimeter: s.perimeter,
            cuts: s.cuts,
            neighbours: s.neighbours,
        }
    }
}

/// Copies the statistics of every tile (`vt_result_tile_count` elements)
/// into `out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_result_tile_stats(
    result: *const vt_result,
    out: *mut vt_tile_stats,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_result_tile_stats",
            result,
            out,
            out_len,
            "the tile stats",
            |r| all(r.tiling.tile_stats.iter().map(vt_tile_stats::from)),
        )
    }
}

fn run_stats(s: &RunStats) -> vt_run_stats {
    vt_run_stats {
        tiles: s.tiles,
        restarts: s.restarts,
        components: s.components,
        boundary_loops: s.boundary_loops,
        unreferenced_vertices: s.unreferenced_vertices,
        seeds_initial: s.seeds_initial,
        seeds_target: s.seeds_target,
        seeds_disk: s.seeds_disk,
        seeds_boundary_seed: s.seeds_boundary_seed,
        seeds_meeting: s.seeds_meeting,
        seeds_cuts: s.seeds_cuts,
        seeds_simplicial: s.seeds_simplicial,
        seeds_cut_ratio: s.seeds_cut_ratio,
        cut_ratio_violations: s.cut_ratio_violations,
        verified: 1,
        ms_connectivity: s.ms_connectivity,
        ms_tiling: s.ms_tiling,
        ms_base_mesh: s.ms_base_mesh,
        ms_retriangulate: s.ms_retriangulate,
        ms_first_check: s.ms_first_check,
        restarts_first_check: s.restarts_first_check,
    }
}

/// Copies the run statistics into `*out`.
///
/// # Safety
/// `result` is NULL or a live handle; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn vt_result_run_stats(
    result: *const vt_result,
    out: *mut vt_run_stats,
) -> vt_status {
    // SAFETY: the caller's contract is `struct_getter`'s.
    unsafe {
        struct_getter("vt_result_run_stats", result, out, |r| {
            run_stats(&r.tiling.stats)
        })
    }
}

/// Runs the verifier on the result, against the input it was made from, with
/// condition (5) at `cut_ratio` in [0, 1) (0 skips it). At the options'
/// `cut_ratio` this checks what `vt_tile` promised (the condition (5) failures
/// found are those `vt_run_stats.cut_ratio_violations` reports); at another
/// ratio every condition (5) failure found at that ratio is a failure. `VT_OK`
/// when every check passes, else `VT_ERR_VERIFICATION_FAILED` with the
/// failures in `vt_last_error`; `VT_ERR_INVALID_ARGUMENT` for a `cut_ratio`
/// outside [0, 1) or NaN.
///
/// # Safety
/// `result` is NULL or a live handle from `vt_tile`.
#[no_mangle]
pub unsafe extern "C" fn vt_result_verify(result: *const vt_result, cut_ratio: f64) -> vt_status {
    boundary("vt_result_verify", || {
        // SAFETY: the caller's contract is `handle_ref`'s.
        let r = unsafe { handle_ref(result) }?;
        if !(cut_ratio.is_finite() && Options::CUT_RATIO_RANGE.contains(&cut_ratio)) {
            return fail(
                vt_status::VT_ERR_INVALID_ARGUMENT,
                format!("cut_ratio must be in [0, 1), got {cut_ratio}"),
            );
        }
        let report = vtile_core::verify_at_cut_ratio(&r.input, &r.tiling, cut_ratio);
        if report.is_ok() {
            Ok(())
        } else {
            fail(
                vt_status::VT_ERR_VERIFICATION_FAILED,
                format!("the result fails verification: {report}"),
            )
        }
    })
}

// ---------------------------------------------------------------------------
// Parametrization and remeshing.

/// Options of `vt_remesh_new`. Get the defaults from `vt_remesh_options_default`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct vt_remesh_options {
    /// Subdivision level j: the remesh is the base mesh subdivided 1-to-4 j
    /// times (F_base * 4^j triangles); 0 gives the base mesh itself. Default: 3.
    pub level: u32,
    /// A level whose remesh would need more than this many bytes is refused
    /// with `VT_ERR_TOO_LARGE` before anything is allocated. Default: 4 GiB.
    pub max_bytes: u64,
    /// 1: compute the distances, the stretch and the angles of
    /// `vt_remesh_get_measures`; 0: only the count of flipped parameter
    /// triangles. Default: 1.
    pub measure: u32,
}

/// Quality measures of a remesh (`vt_remesh_get_measures`). Distances are
/// relative to the input's bounding-box diagonal.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct vt_remesh_measures {
    /// Parameter triangles with zero or negative area: always 0.
    pub flipped: u64,
    /// Largest distance from the remesh to the input and back (Hausdorff).
    pub hausdorff: f64,
    /// Root mean square of the two directions' distances.
    pub rms: f64,
    /// Largest distance from the remesh to the input.
    pub max_remesh_to_input: f64,
    /// RMS distance from the remesh to the input.
    pub rms_remesh_to_input: f64,
    /// Largest distance from the input to the remesh.
    pub max_input_to_remesh: f64,
    /// RMS distance from the input to the remesh.
    pub rms_input_to_remesh: f64,
    /// L2 stretch of the parametrization (Sander et al. 2001; 1 is isometric).
    pub l2_stretch: f64,
    /// Share of remesh triangles with a minimum angle below 10 degrees.
    pub min_angle_below_10: f64,
    /// Milliseconds spent parametrizing, remeshing and measuring.
    pub milliseconds: f64,
}

/// A parametrization of a result's input over its base mesh and the remesh
/// with subdivision connectivity: an opaque handle from `vt_remesh_new`, freed
/// with `vt_remesh_free`. It does not refer to the `vt_result` it was made
/// from, which may be freed first.
pub struct vt_remesh {
    remesh: vtile_core::param::Remesh,
}

/// The default remesh options, by value.
#[no_mangle]
pub extern "C" fn vt_remesh_options_default() -> vt_remesh_options {
    let o = vtile_core::param::RemeshOptions::default();
    vt_remesh_options {
        level: o.level,
        max_bytes: o.max_bytes,
        measure: o.measure as u32,
    }
}

fn remesh_status(e: &vtile_core::param::RemeshError) -> vt_status {
    use vtile_core::param::RemeshError as E;
    match e {
        E::InvalidMesh(m) => mesh_status(m),
        E::InvalidTiling(_) => vt_status::VT_ERR_VERIFICATION_FAILED,
        E::Unsupported(_) => vt_status::VT_ERR_UNSUPPORTED,
        E::TooLarge { .. } | E::OutOfMemory(_) => vt_status::VT_ERR_TOO_LARGE,
        E::Internal(_) => vt_status::VT_ERR_INTERNAL,
    }
}

/// Parametrizes the input of `result` over its Delaunay base mesh (every
/// input vertex gets a base triangle and barycentric coordinates, fold-free)
/// and remeshes it: the base mesh subdivided `opts->level` times, every
/// vertex on the input surface, with the input's topology.
///
/// - `result`: a result of the vertex-based method (`VT_ERR_UNSUPPORTED` for
///   the face-based one).
/// - `opts`: the options, or NULL for `vt_remesh_options_default()`.
/// - `out`: receives a new `vt_remesh` on `VT_OK` (free it with
///   `vt_remesh_free`); left untouched on failure.
///
/// A level whose remesh would not fit (`max_bytes`, or 32-bit indices) gives
/// `VT_ERR_TOO_LARGE` before anything is allocated.
///
/// # Safety
/// `result` is NULL or a live handle; `opts` is NULL or readable; `out` is
/// NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_new(
    result: *const vt_result,
    opts: *const vt_remesh_options,
    out: *mut *mut vt_remesh,
) -> vt_status {
    boundary("vt_remesh_new", || {
        // SAFETY: the caller's contract is `handle_ref`'s.
        let r = unsafe { handle_ref(result) }?;
        require(out, "out")?;
        let o = if opts.is_null() {
            vt_remesh_options_default()
        } else {
            // SAFETY: not NULL and readable by the caller's contract; read
            // unaligned, all fields plain integers.
            unsafe { opts.read_unaligned() }
        };
        if o.measure > 1 {
            return fail(
                vt_status::VT_ERR_INVALID_ARGUMENT,
                format!("options measure is {}; expected 0 or 1", o.measure),
            );
        }
        let options = vtile_core::param::RemeshOptions::default()
            .with_level(o.level)
            .with_max_bytes(o.max_bytes)
            .with_measure(o.measure == 1);
        let remesh = vtile_core::param::remesh(&r.input, &r.tiling, &options)
            .map_err(|e| (remesh_status(&e), e.to_string()))?;
        // SAFETY: `out` is not NULL (checked above) and writable by the
        // caller's contract.
        unsafe { hand_out(vt_remesh { remesh }, out) };
        Ok(())
    })
}

/// Frees a remesh; NULL is a no-op.
///
/// # Safety
/// `remesh` is NULL or a live handle from `vt_remesh_new`, freed only once.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_free(remesh: *mut vt_remesh) {
    // SAFETY: the caller's contract is `free_handle`'s.
    unsafe { free_handle(remesh) }
}

/// The remesh's number of vertices; 0 for NULL.
///
/// # Safety
/// `remesh` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_vertex_count(remesh: *const vt_remesh) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(remesh, |r| r.mesh.positions.len()) }
}

/// The remesh's number of triangles (F_base * 4^level); 0 for NULL.
///
/// # Safety
/// `remesh` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_triangle_count(remesh: *const vt_remesh) -> usize {
    // SAFETY: the caller's contract is `count_of`'s.
    unsafe { count_of(remesh, |r| r.mesh.triangles.len()) }
}

/// Copies the remesh's positions (3 * `vt_remesh_vertex_count` doubles: the
/// base vertices first, at the seeds, then the points inside base edges, then
/// those inside base triangles; every one on an input triangle) into `out`.
///
/// # Safety
/// `remesh` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_positions(
    remesh: *const vt_remesh,
    out: *mut f64,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_remesh_positions",
            remesh,
            out,
            out_len,
            "the remesh positions",
            |r| xyz(&r.mesh.positions),
        )
    }
}

/// Copies the remesh's triangles (3 * `vt_remesh_triangle_count` indices;
/// 4^level per base triangle, in base triangle order, oriented like it) into
/// `out`.
///
/// # Safety
/// `remesh` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_indices(
    remesh: *const vt_remesh,
    out: *mut u32,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_remesh_indices",
            remesh,
            out,
            out_len,
            "the remesh indices",
            |r| flat(&r.mesh.triangles),
        )
    }
}

/// A point on the base mesh: base triangle `face` = (B0, B1, B2) and the
/// point (1 - u - v) B0 + u B1 + v B2; `face` is `VT_NO_INDEX` for an input
/// vertex in no triangle.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct vt_base_point {
    /// Base triangle.
    pub face: u32,
    /// Barycentric coordinate of its second corner.
    pub u: f64,
    /// Barycentric coordinate of its third corner.
    pub v: f64,
}

fn base_points(
    points: &[vtile_core::param::BasePoint],
) -> (usize, impl Iterator<Item = vt_base_point> + '_) {
    all(points.iter().map(|p| vt_base_point {
        face: p.face,
        u: p.u,
        v: p.v,
    }))
}

/// Copies the parametrization: the place on the base mesh of every input
/// vertex (`vt_result_vertex_count` points), continuous across base edges and
/// vertices, bijective) into `out`.
///
/// # Safety
/// `remesh` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_input_base_points(
    remesh: *const vt_remesh,
    out: *mut vt_base_point,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_remesh_input_base_points",
            remesh,
            out,
            out_len,
            "the input vertices' base points",
            |r| base_points(&r.vertex_base),
        )
    }
}

/// Copies the place on the base mesh of every remesh vertex
/// (`vt_remesh_vertex_count` points) into `out`.
///
/// # Safety
/// `remesh` is NULL or a live handle; `out` is NULL or valid for `out_len` elements.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_base_points(
    remesh: *const vt_remesh,
    out: *mut vt_base_point,
    out_len: usize,
) -> vt_status {
    // SAFETY: the caller's contract is `getter`'s.
    unsafe {
        getter(
            "vt_remesh_base_points",
            remesh,
            out,
            out_len,
            "the remesh vertices' base points",
            |r| base_points(&r.mesh_vertex_base),
        )
    }
}

fn remesh_measures(r: &vtile_core::param::Remesh) -> vt_remesh_measures {
    let m = &r.measures;
    vt_remesh_measures {
        flipped: m.flipped as u64,
        hausdorff: m.hausdorff,
        rms: m.rms,
        max_remesh_to_input: m.max_remesh_to_input,
        rms_remesh_to_input: m.rms_remesh_to_input,
        max_input_to_remesh: m.max_input_to_remesh,
        rms_input_to_remesh: m.rms_input_to_remesh,
        l2_stretch: m.l2_stretch,
        min_angle_below_10: m.min_angle_below_10,
        milliseconds: m.milliseconds,
    }
}

/// Writes the remesh's measures into `out`.
///
/// # Safety
/// `remesh` is NULL or a live handle; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn vt_remesh_get_measures(
    remesh: *const vt_remesh,
    out: *mut vt_remesh_measures,
) -> vt_status {
    // SAFETY: the caller's contract is `struct_getter`'s.
    unsafe { struct_getter("vt_remesh_get_measures", remesh, out, remesh_measures) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_constants_are_the_core_s() {
        assert_eq!(vtile_core::NO_TILE_COLOR, [VT_NO_TILE_GREY; 3]);
        assert_eq!(VT_MAX_COORDINATE, vtile_core::MAX_COORDINATE);
        assert_eq!(VT_NO_TILE, TileId::INVALID.0);
    }

    fn last_error() -> String {
        // SAFETY: `vt_last_error` returns a NUL-terminated string, valid until
        // the next vtile call on this thread.
        unsafe { CStr::from_ptr(vt_last_error()) }
            .to_str()
            .unwrap()
            .to_owned()
    }

    #[test]
    fn panics_become_a_status_and_a_message() {
        let status = boundary("vt_test", || panic!("boom {}", 42));
        assert_eq!(status, vt_status::VT_ERR_PANIC);
        assert_eq!(last_error(), "vt_test: panic (a bug in vtile): boom 42");
        assert_eq!(boundary("vt_test", || Ok(())), vt_status::VT_OK);
        assert_eq!(last_error(), "");
        assert_eq!(boundary_or(7, || panic!("x")), 7);
    }

    #[test]
    fn version_is_cargo_s() {
        // SAFETY: `vt_version` returns a static NUL-terminated string.
        let v = unsafe { CStr::from_ptr(vt_version()) };
        assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
        let macros = format!("{VT_VERSION_MAJOR}.{VT_VERSION_MINOR}.{VT_VERSION_PATCH}");
        assert_eq!(macros, env!("CARGO_PKG_VERSION"));
    }

    #[test]
    fn every_status_has_a_text() {
        let texts: Vec<&CStr> = (0..=16).map(status_text).collect();
        assert!(texts.iter().all(|t| *t != c"unknown status"));
        let mut sorted = texts.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), texts.len(), "texts are distinct");
        assert_eq!(status_text(17), c"unknown status");
        assert_eq!(status_text(u32::MAX), c"unknown status");
    }

    #[test]
    fn default_options_match_the_rust_defaults() {
        let o = vt_options_default();
        // SAFETY: `o` is a valid `vt_options`.
        assert_eq!(unsafe { read_options(&o) }.unwrap(), Options::default());
        // SAFETY: NULL means defaults.
        assert_eq!(
            unsafe { read_options(ptr::null()) }.unwrap(),
            Options::default()
        );
    }

    #[test]
    fn a_method_outside_the_enum_is_refused() {
        #[repr(C)]
        struct RawOptions {
            target_tiles: u32,
            seed: u64,
            cut_ratio: f64,
            method: u32,
        }
        let raw = RawOptions {
            target_tiles: 0,
            seed: 0,
            cut_ratio: 0.1,
            method: 7,
        };
        let positions = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        let indices = [0u32, 1, 2];
        let mut out: *mut vt_result = ptr::null_mut();
        // SAFETY: `RawOptions` has the layout of `vt_options` with `method` as
        // its raw `u32`; every buffer matches its count.
        let status = unsafe {
            vt_tile(
                (&raw as *const RawOptions).cast(),
                positions.as_ptr(),
                3,
                0,
                indices.as_ptr(),
                3,
                None,
                ptr::null_mut(),
                &mut out,
            )
        };
        assert_eq!(status, vt_status::VT_ERR_INVALID_ARGUMENT);
        assert!(out.is_null());
        assert!(last_error().contains("method is 7"), "{}", last_error());
    }

    #[test]
    fn a_broken_result_fails_verification() {
        // An octahedron, through the C entry point.
        let positions: [f64; 18] = [
            1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
            -1.0,
        ];
        let indices: [u32; 24] = [
            0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5,
        ];
        let mut out: *mut vt_result = ptr::null_mut();
        // SAFETY: the buffers match their counts.
        let status = unsafe {
            vt_tile_f64(
                ptr::null(),
                positions.as_ptr(),
                6,
                0,
                indices.as_ptr(),
                24,
                None,
                ptr::null_mut(),
                &mut out,
            )
        };
        assert_eq!(status, vt_status::VT_OK, "{}", last_error());
        assert_eq!(last_error(), "");
        // SAFETY: `out` is a live handle from `vt_tile_f64`.
        assert_eq!(unsafe { vt_result_verify(out, 0.1) }, vt_status::VT_OK);
        let mut stats = vt_run_stats::default();
        // SAFETY: as above; `stats` is writable.
        assert_eq!(
            unsafe { vt_result_run_stats(out, &mut stats) },
            vt_status::VT_OK
        );
        assert_eq!(stats.verified, 1);

        // Move vertex 0 into another tile: the verifier must notice.
        // SAFETY: `out` is live and not shared.
        let r = unsafe { &mut *out };
        let t = r.tiling.vertex_tile[0];
        let other = TileId((t.0 + 1) % r.tiling.seeds.vertices().len() as u32);
        r.tiling.vertex_tile[0] = if r.tiling.seeds.vertices().len() > 1 {
            other
        } else {
            TileId::INVALID
        };
        // SAFETY: as above.
        let status = unsafe { vt_result_verify(out, 0.1) };
        assert_eq!(status, vt_status::VT_ERR_VERIFICATION_FAILED);
        assert!(
            last_error().starts_with("vt_result_verify: the result fails verification: "),
            "{}",
            last_error()
        );
        // The same broken result never leaves vt_tile: it fails as the
        // command line and the plugin do.
        // SAFETY: `out` is a live handle, read only here.
        let broken = unsafe { &*out };
        let report = vtile_core::verify(&broken.input, &broken.tiling);
        let gate = verified_result(broken.input.clone(), broken.tiling.clone(), &report);
        assert!(
            matches!(gate, Err((vt_status::VT_ERR_VERIFICATION_FAILED, ref m))
            if m.starts_with("the result fails verification (a bug in vtile"))
        );
        // SAFETY: a live handle, freed once.
        unsafe { vt_result_free(out) };
    }

    #[test]
    fn unaligned_strided_positions_are_read() {
        // Each vertex is 8 bytes of padding and three floats (stride 20), and
        // the buffer starts one byte in: every read is unaligned.
        let mut bytes = [0u8; 1 + 3 * 20];
        for v in 0..3 {
            for k in 0..3 {
                let at = 1 + v * 20 + 8 + 4 * k;
                bytes[at..at + 4].copy_from_slice(&((10 * v + k) as f32).to_ne_bytes());
            }
        }
        let mut index_bytes = [0u8; 1 + 12];
        for (k, i) in [2u32, 0, 1].iter().enumerate() {
            index_bytes[1 + 4 * k..5 + 4 * k].copy_from_slice(&i.to_ne_bytes());
        }
        // SAFETY: the buffers hold 3 vertices of stride 20 (from byte 8 of
        // each) and 3 indices.
        let mesh = unsafe {
            read_mesh(
                bytes[9..].as_ptr().cast::<f32>(),
                3,
                20,
                index_bytes[1..].as_ptr().cast::<u32>(),
                3,
            )
        };
        assert_eq!(mesh.positions[2], DVec3::new(20.0, 21.0, 22.0));
        assert_eq!(mesh.positions[0], DVec3::new(0.0, 1.0, 2.0));
        assert_eq!(mesh.triangles, vec![[2, 0, 1]]);
    }
}

#[cfg(test)]
mod header_test;

#[cfg(test)]
mod corpus_test {
    //! The meshes of the command line's corpus of bad and odd files
    //! (`cli/tests/corpus/`), read as the command line reads them, through
    //! `vt_tile_f64` and `vt_tile` as buffers: the same verdict as the core's,
    //! as a status, with the same message, never a panic.
    use super::*;

    fn status_of(mesh: &TriMesh, f32_buffers: bool) -> (vt_status, String) {
        let p64: Vec<f64> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        let p32: Vec<f32> = p64.iter().map(|&x| x as f32).collect();
        let idx: Vec<u32> = mesh.triangles.as_flattened().to_vec();
        let mut out: *mut vt_result = ptr::null_mut();
        // SAFETY: every buffer matches its count; `out` is writable.
        let status = unsafe {
            if f32_buffers {
                vt_tile(
                    ptr::null(),
                    p32.as_ptr(),
                    mesh.positions.len(),
                    0,
                    idx.as_ptr(),
                    idx.len(),
                    None,
                    ptr::null_mut(),
                    &mut out,
                )
            } else {
                vt_tile_f64(
                    ptr::null(),
                    p64.as_ptr(),
                    mesh.positions.len(),
                    0,
                    idx.as_ptr(),
                    idx.len(),
                    None,
                    ptr::null_mut(),
                    &mut out,
                )
            }
        };
        // SAFETY: `vt_last_error` returns a valid NUL-terminated string.
        let message = unsafe { CStr::from_ptr(vt_last_error()) }
            .to_string_lossy()
            .into_owned();
        // SAFETY: NULL or a live handle, freed once.
        unsafe { vt_result_free(out) };
        (status, message)
    }

    #[test]
    fn corpus_meshes_through_the_c_api() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../cli/tests/corpus");
        let mut read = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let Ok(loaded) = vtile_cli::meshio::read_mesh(&path) else {
                continue; // a parse error: the command line's own (exit 4)
            };
            read += 1;
            let name = path.display();
            let core = vtile_core::tile(&loaded.mesh, &Options::default());
            let (status, message) = status_of(&loaded.mesh, false);
            match &core {
                Ok(_) => assert_eq!(status, vt_status::VT_OK, "{name}: {message}"),
                Err(e) => {
                    assert_eq!(status, error_status(e), "{name}: {message}");
                    assert_eq!(message, format!("vt_tile_f64: {e}"), "{name}");
                }
            }
            // Float buffers: the same verdict where rounding keeps the mesh valid.
            let (status32, message32) = status_of(&loaded.mesh, true);
            assert!(
                status32 == status || status32 == vt_status::VT_ERR_NON_FINITE_COORDINATE,
                "{name}: {status32:?} ({message32}) against {status:?}"
            );
        }
        assert!(read >= 20, "only {read} corpus files read");
    }
}

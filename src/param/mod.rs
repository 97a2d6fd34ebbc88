//! Parametrization over the base mesh and remeshing with subdivision
//! connectivity: the stage after tiling (Eck et al. 1995, §3–4).
//!
//! [`remesh`] gives every input vertex a base triangle and barycentric
//! coordinates in it (a [`BasePoint`]), continuous across base edges and base
//! vertices and bijective, and resamples the input on the base mesh
//! subdivided 1-to-4 `level` times. [`check()`] verifies a result from its
//! outputs alone.
//!
//! # The construction
//!
//! It works on the retriangulated mesh of the [`Tiling`] (every triangle in
//! one tile, each tile a disk), refined further where needed, one tile at a
//! time; no global orientation is used, so non-orientable and inconsistently
//! oriented inputs are handled like any other.
//!
//! 1. **Tile onto a convex polygon.** Tile A's border is a cycle of cuts (and,
//!    for a tile on the mesh boundary, one boundary arc through its seed).
//!    Its corners are the triple points (where cut AB meets cut AC), one
//!    middle vertex of every cut (chosen by arc length in a direction fixed by
//!    the vertex ids, so both tiles beside a cut choose the same), the points
//!    where cuts meet the mesh boundary, and the seed when it is on the
//!    boundary. Corners go onto the unit circle in order, the other border
//!    vertices onto the chords between them, both by arc length (blended with
//!    a tenth of the vertex count so that no two coincide). Interior edges
//!    joining two border vertices of one side are split first. Interior
//!    vertices come from one sparse solve with **symmetrised mean-value
//!    weights** (Floater 2003): w_ij = (λ_ij + λ_ji)/2 with λ_ij =
//!    (tan(α/2) + tan(β/2)) / |x_i − x_j|. They are positive for every
//!    triangle shape, so Tutte's and Floater's theorems make the map an
//!    embedding (no fold) onto a convex polygon; symmetric, so the system is
//!    symmetric positive definite and solved by `faer`'s sparse Cholesky
//!    (LU if that fails). Cotangent weights were not used: they turn negative
//!    on obtuse triangles, which the retriangulated mesh (fans of centroids)
//!    has in numbers, and a fold there would need a fallback anyway. Should
//!    rounding still fold a triangle, the tile is solved again with uniform
//!    (Tutte) weights.
//! 2. **Spokes.** Straight segments from the seed's image to every corner are
//!    inserted into the planar triangulation, splitting the edges they cross
//!    (each new vertex on a retriangulated edge, so exactly on an input
//!    triangle). A fan from a point of a convex polygon to its corners never
//!    crosses itself, and every refined triangle lies in one sector
//!    (seed, corner, next corner).
//! 3. **Sectors onto the base.** Each sector has exactly one triple point
//!    p_ABC among its corners and maps affinely onto the third of base
//!    triangle ABC it stands for: seed → A, triple point → the centroid of
//!    ABC, cut middle (or boundary point) → the midpoint of the base edge.
//!    The spoke to a cut's middle is the curve of base edge AB (Eck's curve
//!    seed → cut → seed), the spoke to a triple point runs inside ABC. Cut
//!    vertices get their parameter by arc length along the cut, computed once
//!    in a canonical direction, so the two tiles beside a cut agree exactly
//!    (continuity across base edges); boundary arcs map onto boundary base
//!    edges. An affine map of a non-degenerate triangle keeps every
//!    sub-triangle's orientation, so the map is fold-free by construction.
//! 4. **Smoothing** ([`RemeshOptions::smooth`], on by default). The sector
//!    maps are piecewise affine, so their stretch jumps at the spokes. Each
//!    base triangle's region (the refined triangles charted in it, a disk
//!    whose border lies on the three base edges) is solved again onto the
//!    base triangle, realised equilateral, its border kept: first with the
//!    symmetrised mean-value weights of step 1, then up to five times with
//!    each edge's weight divided by the square root of its two ends' L2
//!    stretch (Yoshizawa, Belyaev and Seidel 2004, symmetrised so that the
//!    weights stay positive and the system SPD). The stretch is weighted by
//!    the sample density wanted, (κ / κ̄)^{2/3} of the surface's curvature
//!    within the region, clamped to [1/4, 4] (the density that minimises the
//!    L2 error of a linear interpolant; signal-specialised stretch, Sander et
//!    al. 2002), so the remesh puts more of its vertices where the surface
//!    bends. Every solve is again a convex combination onto a convex polygon,
//!    no interior edge joining two points of one side, so fold-free; each is
//!    checked against the sector maps' orientations, and the least
//!    (weighted) stretched of the sector maps and the re-solves is kept. The
//!    border is untouched, so continuity across base edges is too.
//! 5. **Diamonds** (with smoothing). Step 4 leaves every base edge on its
//!    curve from step 3, its points spread by arc length, and at low levels
//!    most remesh vertices lie on base edges (9 of a base triangle's 15
//!    lattice points at level 2). So each interior base edge's two regions
//!    are then solved again as one, in edge order: the two base triangles
//!    realised as a rhombus (convex), its outer border kept, everything
//!    inside (the old curve too) placed by the same stretch-minimising
//!    solves; the new curve is the rhombus' diagonal, along which the
//!    refined triangles it crosses are split (new vertices on refined
//!    edges, so on input triangles), each piece charted on its side. Fold-free
//!    for the same reasons (a convex combination onto a convex polygon, each
//!    triangle's orientation checked, pieces of a triangle cut by a line keep
//!    its orientation, checked again in base coordinates; a diamond where
//!    rounding breaks any of it keeps its map). See `diamond.rs`. On the
//!    horse at 15.6 k remesh triangles (level 2) the RMS distance drops by
//!    16 %.
//! 6. **Remesh.** A point of base triangle ABC at level j is located among the
//!    refined triangles charted in ABC (a uniform grid) and placed by
//!    interpolating that triangle's corners: exactly on an input triangle.
//!    Base vertices are the seeds; points on base edges and at base vertices
//!    are computed once and shared, so the remesh is welded by construction
//!    and has the base mesh's topology, which the verifier has shown equal to
//!    the input's.
//!
//! Every refined triangle's parameter triangle is checked for orientation
//! ([`Measures::flipped`], always 0 so far) and [`check()`] checks it again
//! without any orientation: no flat triangle, neighbours on opposite sides
//! of their common edge, and areas adding up to each base triangle's.
//!
//! Only the vertex-based tiling is supported: the face-based one
//! ([`crate::Method::FaceBased`]) gives [`RemeshError::Unsupported`].

mod chart;
pub mod check;
mod diamond;
pub mod measure;
mod sample;

pub use check::{check, CheckReport};
pub use measure::Measures;

use crate::connectivity::Connectivity;
use crate::ids::{FaceId, TileId};
use crate::mesh::{MeshError, TriMesh};
use crate::tiling::{Method, NewVertex, Tiling};
use crate::validate::validate;
use glam::{DVec2, DVec3};
use std::time::Instant;

/// Options of [`remesh`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct RemeshOptions {
    /// Subdivision level j: the remesh has `F_base · 4^j` triangles; 0 gives
    /// the base mesh itself. Default: 3.
    pub level: u32,
    /// A level whose remesh would need more than this many bytes is refused
    /// before anything is allocated ([`RemeshError::TooLarge`]).
    /// Default: 4 GiB.
    pub max_bytes: u64,
    /// Compute the distances, the stretch and the angles ([`Measures`]);
    /// the count of flipped parameter triangles is always computed.
    /// Default: true.
    pub measure: bool,
    /// Re-solve each base triangle's region onto the (equilateral) base
    /// triangle, keeping its border: mean-value weights, then a few
    /// stretch-minimising re-weightings (the stretch weighted by the sample
    /// density the curvature asks for), keeping the least stretched of
    /// these and the sector maps; then each interior base edge's two
    /// regions solved again as one, so that the edge's curve moves too.
    /// False keeps the piecewise-affine sector maps. Both are fold-free and
    /// checked; the re-solves lower the L2 stretch and the RMS distance
    /// (docs/remesh.md).
    /// Default: true.
    pub smooth: bool,
}

impl Default for RemeshOptions {
    fn default() -> Self {
        RemeshOptions {
            level: 3,
            max_bytes: 4 << 30,
            measure: true,
            smooth: true,
        }
    }
}

impl RemeshOptions {
    /// These options with `level`.
    pub const fn with_level(mut self, level: u32) -> Self {
        self.level = level;
        self
    }
    /// These options with `max_bytes`.
    pub const fn with_max_bytes(mut self, max_bytes: u64) -> Self {
        self.max_bytes = max_bytes;
        self
    }
    /// These options with `smooth`.
    pub const fn with_smooth(mut self, smooth: bool) -> Self {
        self.smooth = smooth;
        self
    }
    /// These options with `measure`.
    pub const fn with_measure(mut self, measure: bool) -> Self {
        self.measure = measure;
        self
    }
}

/// A point of the base mesh: base triangle `face` = [B0, B1, B2] and the point
/// (1 − u − v)·B0 + u·B1 + v·B2. `face` is `u32::MAX` for a point that has
/// none (an input vertex in no triangle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BasePoint {
    /// Base triangle.
    pub face: u32,
    /// Barycentric coordinate of its second corner.
    pub u: f64,
    /// Barycentric coordinate of its third corner.
    pub v: f64,
}

impl BasePoint {
    /// No base point.
    pub const NONE: BasePoint = BasePoint {
        face: u32::MAX,
        u: 0.0,
        v: 0.0,
    };
}

/// Internal base point with all three weights (exact zeros on edges).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bp {
    pub face: u32,
    pub w: [f64; 3],
}
impl Bp {
    pub const NONE: Bp = Bp {
        face: u32::MAX,
        w: [0.0; 3],
    };
    fn public(self) -> BasePoint {
        BasePoint {
            face: self.face,
            u: self.w[1],
            v: self.w[2],
        }
    }
}

/// The result of [`remesh`]: plain arrays, for thin C, CLI and plugin layers.
#[derive(Clone, Debug, PartialEq)]
pub struct Remesh {
    /// The subdivision level.
    pub level: u32,
    /// Place on the base mesh of every input vertex ([`BasePoint::NONE`] for
    /// vertices in no triangle).
    pub vertex_base: Vec<BasePoint>,
    /// The parametrized mesh: the retriangulated mesh refined along the
    /// spokes and the base edges' curves (its first vertices are the input's,
    /// unmoved; every triangle lies in one input triangle and is charted in
    /// one base triangle).
    pub refined: TriMesh,
    /// Place on the base mesh of every refined vertex.
    pub refined_vertex_base: Vec<BasePoint>,
    /// Base triangle charting every refined triangle (its corners' parameters
    /// lie in it).
    pub refined_face_base: Vec<u32>,
    /// Input triangle every refined triangle lies in.
    pub refined_face_source: Vec<FaceId>,
    /// The remesh: the base mesh subdivided `level` times, its vertices on
    /// the input. Vertices: the base vertices first (at the seeds), then the
    /// points inside base edges (by edge, from its smaller end), then those
    /// inside base triangles. Triangles oriented like their base triangle,
    /// `4^level` per base triangle in base triangle order.
    pub mesh: TriMesh,
    /// Place on the base mesh of every remesh vertex.
    pub mesh_vertex_base: Vec<BasePoint>,
    /// Input triangle every remesh vertex lies on.
    pub mesh_vertex_source: Vec<FaceId>,
    /// The measures.
    pub measures: Measures,
}

/// Why [`remesh`] failed.
#[derive(Clone, Debug, PartialEq)]
pub enum RemeshError {
    /// The input is not a valid mesh.
    InvalidMesh(MeshError),
    /// The tiling is not a valid tiling of this mesh (the verifier's findings).
    InvalidTiling(String),
    /// The tiling's method is not supported.
    Unsupported(String),
    /// The remesh at this level would not fit.
    TooLarge {
        /// The level asked for.
        level: u32,
        /// Triangles it would have (saturated at `u64::MAX`).
        triangles: u64,
        /// Bytes it would need (saturated at `u64::MAX`).
        bytes: u64,
        /// The limit ([`RemeshOptions::max_bytes`], or what 32-bit indices allow).
        limit: u64,
    },
    /// An allocation failed.
    OutOfMemory(String),
    /// A broken invariant: a bug in vtile. Please report it with the mesh.
    Internal(String),
}

impl std::fmt::Display for RemeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RemeshError::InvalidMesh(e) => write!(f, "invalid mesh: {e}"),
            RemeshError::InvalidTiling(m) => write!(f, "invalid tiling: {m}"),
            RemeshError::Unsupported(m) => write!(f, "unsupported: {m}"),
            RemeshError::TooLarge { level, triangles, bytes, limit } => write!(
                f,
                "remesh level {level} is too large: {triangles} triangles, about {bytes} bytes (limit {limit}); choose a lower level"
            ),
            RemeshError::OutOfMemory(m) => write!(f, "out of memory: {m}"),
            RemeshError::Internal(m) => write!(f, "internal error (a bug in vtile): {m}"),
        }
    }
}

impl std::error::Error for RemeshError {}

impl From<MeshError> for RemeshError {
    fn from(e: MeshError) -> Self {
        RemeshError::InvalidMesh(e)
    }
}

/// Sizes of the remesh at `level` over a base mesh with these counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RemeshSize {
    /// Vertices.
    pub vertices: u64,
    /// Triangles.
    pub triangles: u64,
    /// Bytes the remesh and its per-vertex data need (an estimate from above).
    pub bytes: u64,
}

/// The remesh's size at `level` for a base mesh of `v` vertices, `e` edges
/// and `f` triangles, saturating instead of overflowing.
pub fn remesh_size(v: u64, e: u64, f: u64, level: u32) -> RemeshSize {
    let n: u128 = if level >= 64 {
        u128::MAX
    } else {
        1u128 << level
    };
    let (v, e, f) = (v as u128, e as u128, f as u128);
    let nm1 = n.saturating_sub(1);
    let verts = v
        .saturating_add(e.saturating_mul(nm1))
        .saturating_add(f.saturating_mul(nm1.saturating_mul(n.saturating_sub(2)) / 2));
    let tris = f.saturating_mul(n.saturating_mul(n));
    // Position 24, base point 24, source 4 per vertex; indices 12 and a
    // sampling share of 40 per triangle (measures' spatial index).
    let bytes = verts
        .saturating_mul(52)
        .saturating_add(tris.saturating_mul(52));
    let c = |x: u128| u64::try_from(x).unwrap_or(u64::MAX);
    RemeshSize {
        vertices: c(verts),
        triangles: c(tris),
        bytes: c(bytes),
    }
}

fn try_vec<T: Clone>(n: usize, fill: T, what: &str) -> Result<Vec<T>, RemeshError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| RemeshError::OutOfMemory(format!("{what}: {n} elements")))?;
    v.resize(n, fill);
    Ok(v)
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Parametrizes `mesh` over the base mesh of `tiling` and remeshes it at
/// `options.level` (see the module documentation).
pub fn remesh(
    mesh: &TriMesh,
    tiling: &Tiling,
    options: &RemeshOptions,
) -> Result<Remesh, RemeshError> {
    let t0 = Instant::now();
    let inputs = check_inputs(mesh, tiling, options)?;
    let (refined, kept) = parametrize(mesh, tiling, &inputs, options.smooth)?;
    let ms_param = ms(t0);
    let t1 = Instant::now();
    let sampled = sample_remesh(mesh, tiling, &inputs, &refined, options.level)?;
    let ms_remesh = ms(t1);
    let mut out = assemble(mesh, options.level, refined, kept, sampled);
    out.measures.ms_parametrize = ms_param;
    out.measures.ms_remesh = ms_remesh;
    if options.measure {
        let t2 = Instant::now();
        measure::measure(mesh, &tiling.base, &mut out);
        out.measures.ms_measure = ms(t2);
    }
    out.measures.milliseconds = ms(t0);
    Ok(out)
}

/// What [`remesh`] checked of its inputs and reads from then on.
struct Inputs {
    /// Of the input.
    conn_in: Connectivity,
    /// Of the base mesh.
    conn_b: Connectivity,
    /// Of the retriangulated mesh.
    conn_r: Connectivity,
    /// The remesh's size at the level asked for.
    size: RemeshSize,
}

/// A vertex-based tiling, a valid input, base and retriangulated mesh, a
/// remesh that fits, and a tiling the verifier accepts.
fn check_inputs(
    mesh: &TriMesh,
    tiling: &Tiling,
    options: &RemeshOptions,
) -> Result<Inputs, RemeshError> {
    if tiling.method != Method::VertexBased {
        return Err(RemeshError::Unsupported(
            "remeshing needs the vertex-based tiling (the face-based one is not supported)".into(),
        ));
    }
    let conn_in = validate(mesh)?;
    let conn_b = validate(&tiling.base)
        .map_err(|e| RemeshError::InvalidTiling(format!("the base mesh is not valid: {e}")))?;
    let size = remesh_size(
        tiling.base.positions.len() as u64,
        conn_b.edge_count() as u64,
        tiling.base.triangles.len() as u64,
        options.level,
    );
    check_size(size, options)?;
    let report = crate::verify::verify_at_cut_ratio(mesh, tiling, 0.0);
    if !report.is_ok() {
        return Err(RemeshError::InvalidTiling(report.to_string()));
    }
    let conn_r = validate(&tiling.retriangulated)
        .map_err(|e| RemeshError::InvalidTiling(format!("retriangulated mesh: {e}")))?;
    Ok(Inputs {
        conn_in,
        conn_b,
        conn_r,
        size,
    })
}

/// A remesh of this size must fit in [`RemeshOptions::max_bytes`] and in
/// 32-bit indices.
fn check_size(size: RemeshSize, options: &RemeshOptions) -> Result<(), RemeshError> {
    let index_limit = u32::MAX as u64 - 1;
    if size.bytes > options.max_bytes
        || size.vertices >= index_limit
        || size.triangles >= index_limit
    {
        return Err(RemeshError::TooLarge {
            level: options.level,
            triangles: size.triangles,
            bytes: size.bytes,
            limit: if size.bytes > options.max_bytes {
                options.max_bytes
            } else {
                index_limit
            },
        });
    }
    Ok(())
}

/// Per retriangulated vertex: the base triangle whose triple point it is
/// (the centroid of the base triangle's source face), or `u32::MAX`.
fn triple_faces(mesh: &TriMesh, tiling: &Tiling) -> Result<Vec<u32>, RemeshError> {
    let nv = mesh.positions.len();
    let mut centroid_of = vec![u32::MAX; mesh.triangles.len()];
    for (i, src) in tiling.new_vertex_source.iter().enumerate() {
        if let NewVertex::FaceCentroid(f) = *src {
            centroid_of[f.idx()] = (nv + i) as u32;
        }
    }
    let mut triple_face = vec![u32::MAX; tiling.retriangulated.positions.len()];
    for (bi, f) in tiling.triple_points.in_faces().iter().enumerate() {
        let c = centroid_of[f.idx()];
        if c == u32::MAX {
            return Err(RemeshError::InvalidTiling(format!(
                "base triangle {bi}: input face {f} has no centroid in the retriangulated mesh"
            )));
        }
        triple_face[c as usize] = bi as u32;
    }
    Ok(triple_face)
}

/// Regions and diamonds whose re-solve kept the map they had.
#[derive(Clone, Copy, Default)]
struct Kept {
    regions: usize,
    diamonds: usize,
}

/// The parametrization: every tile's chart, checked to give every
/// retriangulated vertex in a triangle a parameter, and re-solved per base
/// triangle and per base edge if `smooth` (returns how many kept their map).
fn parametrize(
    mesh: &TriMesh,
    tiling: &Tiling,
    inputs: &Inputs,
    smooth: bool,
) -> Result<(chart::Refined, Kept), RemeshError> {
    let retri = &tiling.retriangulated;
    let (nv, nr) = (mesh.positions.len(), retri.positions.len());
    let mut tile_faces: Vec<Vec<u32>> = vec![Vec::new(); tiling.tile_count()];
    for (f, t) in tiling.retriangulated_face_tile.iter().enumerate() {
        tile_faces[t.idx()].push(f as u32);
    }
    let g = chart::Global {
        retri,
        conn: &inputs.conn_r,
        rtile: &tiling.retriangulated_face_tile,
        rsrc: &tiling.retriangulated_face_source,
        triple_face: triple_faces(mesh, tiling)?,
        base: &tiling.base,
        seeds: tiling.seeds.vertices(),
    };
    let mut refined = chart::Refined {
        positions: retri.positions.clone(),
        vparam: vec![Bp::NONE; nr],
        triangles: Vec::with_capacity(retri.triangles.len() * 2),
        tri_base: Vec::with_capacity(retri.triangles.len() * 2),
        tri_source: Vec::with_capacity(retri.triangles.len() * 2),
        flipped: 0,
        uniform_fallbacks: 0,
    };
    let mut scratch = vec![u32::MAX; nr];
    for (t, faces) in tile_faces.iter().enumerate() {
        chart::build_tile(&g, TileId::from(t), faces, &mut refined, &mut scratch)?;
    }
    for v in 0..nr {
        let unref = v < nv && inputs.conn_in.is_unreferenced(crate::VertexId::from(v));
        if !unref && refined.vparam[v].face == u32::MAX {
            return Err(RemeshError::Internal(format!(
                "retriangulated vertex {v} got no parameter"
            )));
        }
    }
    let kept = if smooth {
        let regions = chart::smooth_regions(&tiling.base, &mut refined)?;
        let diamonds = diamond::smooth_diamonds(&tiling.base, &inputs.conn_b, &mut refined)?;
        Kept { regions, diamonds }
    } else {
        Kept::default()
    };
    Ok((refined, kept))
}

/// The result from the parametrization and the samples, with their counts
/// as measures (the rest are measured after).
fn assemble(
    mesh: &TriMesh,
    level: u32,
    refined: chart::Refined,
    kept: Kept,
    sampled: Sampled,
) -> Remesh {
    let refined_vertex_base: Vec<BasePoint> = refined.vparam.iter().map(|p| p.public()).collect();
    Remesh {
        level,
        vertex_base: refined_vertex_base[..mesh.positions.len()].to_vec(),
        refined: TriMesh {
            positions: refined.positions,
            triangles: refined.triangles,
        },
        refined_vertex_base,
        refined_face_base: refined.tri_base,
        refined_face_source: refined.tri_source,
        mesh: sampled.mesh,
        mesh_vertex_base: sampled.base,
        mesh_vertex_source: sampled.source,
        measures: Measures {
            flipped: refined.flipped,
            uniform_fallbacks: refined.uniform_fallbacks,
            region_fallbacks: kept.regions,
            diamonds_kept: kept.diamonds,
            location_misses: sampled.misses,
            ..Default::default()
        },
    }
}

/// The remesh with its per-vertex base points and input triangles.
struct Sampled {
    mesh: TriMesh,
    base: Vec<BasePoint>,
    source: Vec<FaceId>,
    /// Points found outside every parameter triangle by more than 1e-6.
    misses: usize,
}

/// Samples the base mesh subdivided `level` times through the
/// parametrization.
fn sample_remesh(
    mesh: &TriMesh,
    tiling: &Tiling,
    inputs: &Inputs,
    refined: &chart::Refined,
    level: u32,
) -> Result<Sampled, RemeshError> {
    let mut s = Sampler::new(&tiling.base, &inputs.conn_b, refined, level, inputs.size)?;
    s.base_vertices(mesh, tiling, &inputs.conn_in);
    s.edge_points()?;
    s.triangles()?;
    s.finish()
}

/// The charts of the base triangles: the refined triangles charted in each
/// and their parameter triangles.
fn base_charts(
    base: &TriMesh,
    refined: &chart::Refined,
) -> Result<Vec<sample::Chart>, RemeshError> {
    let mut per_face: Vec<Vec<u32>> = vec![Vec::new(); base.triangles.len()];
    for (t, &f) in refined.tri_base.iter().enumerate() {
        per_face[f as usize].push(t as u32);
    }
    per_face
        .into_iter()
        .enumerate()
        .map(|(f, tris)| {
            let uv = tris
                .iter()
                .map(|&t| {
                    let mut q = [DVec2::ZERO; 3];
                    for (q, &v) in q.iter_mut().zip(&refined.triangles[t as usize]) {
                        let w = chart::express(base, refined.vparam[v as usize], f as u32)
                            .ok_or_else(|| {
                                RemeshError::Internal(format!(
                                    "corner {v} of refined triangle {t} is not in its base triangle {f}"
                                ))
                            })?;
                        *q = DVec2::new(w[1], w[2]);
                    }
                    Ok(q)
                })
                .collect::<Result<Vec<_>, RemeshError>>()?;
            Ok(sample::Chart::new(tris, uv))
        })
        .collect()
}

/// The remesh being sampled. Vertices: the base vertices, then the points
/// inside base edges (by edge, from its first end), then those inside base
/// triangles.
struct Sampler<'a> {
    base: &'a TriMesh,
    conn_b: &'a Connectivity,
    refined: &'a chart::Refined,
    charts: Vec<sample::Chart>,
    /// Segments per base edge (2^level).
    n: u32,
    pos: Vec<DVec3>,
    bp: Vec<BasePoint>,
    src: Vec<FaceId>,
    tris: Vec<[u32; 3]>,
    /// The next vertex inside a base triangle.
    next: usize,
    /// Points found outside every parameter triangle by more than 1e-6.
    misses: usize,
}

impl<'a> Sampler<'a> {
    /// The charts and the arrays, allocated (or an out-of-memory error).
    fn new(
        base: &'a TriMesh,
        conn_b: &'a Connectivity,
        refined: &'a chart::Refined,
        level: u32,
        size: RemeshSize,
    ) -> Result<Sampler<'a>, RemeshError> {
        let charts = base_charts(base, refined)?;
        let nverts = size.vertices as usize;
        let pos = try_vec(nverts, DVec3::ZERO, "remesh vertices")?;
        let bp = try_vec(nverts, BasePoint::NONE, "remesh base points")?;
        let src = try_vec(nverts, FaceId::INVALID, "remesh vertex sources")?;
        let mut tris: Vec<[u32; 3]> = Vec::new();
        tris.try_reserve_exact(size.triangles as usize)
            .map_err(|_| {
                RemeshError::OutOfMemory(format!("remesh triangles: {}", size.triangles))
            })?;
        let n = 1u32 << level;
        Ok(Sampler {
            base,
            conn_b,
            refined,
            charts,
            n,
            pos,
            bp,
            src,
            tris,
            next: base.positions.len() + conn_b.edge_count() * (n as usize - 1),
            misses: 0,
        })
    }

    /// Base vertex `x`'s remesh vertex: the seed.
    fn base_vertices(&mut self, mesh: &TriMesh, tiling: &Tiling, conn_in: &Connectivity) {
        let seeds = tiling.seeds.vertices();
        for (f, t) in self.base.triangles.iter().enumerate() {
            for (k, &x) in t.iter().enumerate() {
                let x = x as usize;
                if self.bp[x].face == u32::MAX {
                    let seed = seeds[x];
                    self.pos[x] = mesh.positions[seed.idx()];
                    self.src[x] = conn_in
                        .ring_faces(seed)
                        .iter()
                        .copied()
                        .find(|f| f.is_valid())
                        .expect("a seed is a vertex of its tile's triangles");
                    let mut w = [0.0; 3];
                    w[k] = 1.0;
                    self.bp[x] = BasePoint {
                        face: f as u32,
                        u: w[1],
                        v: w[2],
                    };
                }
            }
        }
    }

    /// Remesh vertex `slot`: the point of weights `w` in base triangle `f`,
    /// through the parametrization.
    fn eval(&mut self, f: u32, w: [f64; 3], slot: usize) -> Result<(), RemeshError> {
        let refined = self.refined;
        let corners = |t: u32| -> [DVec3; 3] {
            refined.triangles[t as usize].map(|v| refined.positions[v as usize])
        };
        let hit = self.charts[f as usize]
            .locate(DVec2::new(w[1], w[2]), corners)
            .ok_or_else(|| {
                RemeshError::Internal(format!("base triangle {f} has an empty chart"))
            })?;
        if hit.slack < -1e-6 {
            self.misses += 1;
        }
        self.pos[slot] = hit.pos;
        self.src[slot] = refined.tri_source[hit.tri as usize];
        self.bp[slot] = BasePoint {
            face: f,
            u: w[1],
            v: w[2],
        };
        Ok(())
    }

    /// Remesh vertex of the point `step` of `n` along base edge `e` from its
    /// first end.
    fn edge_slot(&self, e: usize, step: u32) -> usize {
        self.base.positions.len() + e * (self.n as usize - 1) + step as usize - 1
    }

    /// The points inside base edges, in the first triangle of each.
    fn edge_points(&mut self) -> Result<(), RemeshError> {
        let (n, nf) = (self.n, self.n as f64);
        for e in 0..self.conn_b.edge_count() {
            let [x, y] = self.conn_b.edge(e.into());
            let f = self.conn_b.edge_faces(e.into())[0];
            let why = "a base edge's first triangle has its ends as corners";
            let (ix, iy) = (
                self.base.corner_slot(f, x).expect(why),
                self.base.corner_slot(f, y).expect(why),
            );
            for step in 1..n {
                let mut w = [0.0; 3];
                w[iy] = step as f64 / nf;
                w[ix] = (n - step) as f64 / nf;
                self.eval(f.0, w, self.edge_slot(e, step))?;
            }
        }
        Ok(())
    }

    /// Remesh vertex of the point `step_from_a` of `n` along the side (a, b)
    /// of a base triangle.
    fn side_point(&self, a: u32, b: u32, step_from_a: u32) -> u32 {
        let e = self
            .conn_b
            .find_edge(crate::VertexId(a), crate::VertexId(b))
            .expect("the sides of a base triangle are base edges");
        let [x, _] = self.conn_b.edge(e);
        let step = if x.0 == a {
            step_from_a
        } else {
            self.n - step_from_a
        };
        self.edge_slot(e.idx(), step) as u32
    }

    /// Every base triangle's lattice: its inner points sampled, its
    /// `n²` triangles in rows from corner 0.
    fn triangles(&mut self) -> Result<(), RemeshError> {
        let (n, nf) = (self.n, self.n as f64);
        let mut ids = vec![0u32; ((n + 1) * (n + 1)) as usize];
        let at = |i: u32, k: u32| (k * (n + 1) + i) as usize;
        for f in 0..self.base.triangles.len() {
            let [a, b, c] = self.base.triangles[f];
            for k in 0..=n {
                for i in 0..=(n - k) {
                    let id = if i == 0 && k == 0 {
                        a
                    } else if i == n {
                        b
                    } else if k == n {
                        c
                    } else if k == 0 {
                        self.side_point(a, b, i)
                    } else if i + k == n {
                        self.side_point(b, c, k)
                    } else if i == 0 {
                        self.side_point(a, c, k)
                    } else {
                        let slot = self.next;
                        self.next += 1;
                        let w = [(n - i - k) as f64 / nf, i as f64 / nf, k as f64 / nf];
                        self.eval(f as u32, w, slot)?;
                        slot as u32
                    };
                    ids[at(i, k)] = id;
                }
            }
            for k in 0..n {
                for i in 0..(n - k) {
                    self.tris
                        .push([ids[at(i, k)], ids[at(i + 1, k)], ids[at(i, k + 1)]]);
                    if i + k + 1 < n {
                        self.tris.push([
                            ids[at(i + 1, k)],
                            ids[at(i + 1, k + 1)],
                            ids[at(i, k + 1)],
                        ]);
                    }
                }
            }
        }
        Ok(())
    }

    /// The remesh, once every vertex is made.
    fn finish(self) -> Result<Sampled, RemeshError> {
        let nverts = self.pos.len();
        if self.next != nverts {
            return Err(RemeshError::Internal(format!(
                "{} remesh vertices made, {nverts} expected",
                self.next
            )));
        }
        Ok(Sampled {
            mesh: TriMesh {
                positions: self.pos,
                triangles: self.tris,
            },
            base: self.bp,
            source: self.src,
            misses: self.misses,
        })
    }
}

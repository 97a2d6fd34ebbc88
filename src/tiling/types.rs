//! The options and the result of [`crate::tile`].

use crate::ids::{FaceId, TileId, VertexId};
use crate::mesh::{MeshError, TriMesh};
pub use crate::retriangulate::NewVertex;

/// Which tiling algorithm to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// The paper's vertex-based tiling: tiles are unions of derived
    /// neighbourhoods of vertices. Default.
    #[default]
    VertexBased,
    /// The face-based tiling of Eck et al., the paper's baseline: tiles are
    /// sets of faces. It can fail ([`Error::MethodFailed`]).
    FaceBased,
}

/// Options of [`crate::tile`]. Build them from [`Options::default`] with the
/// `with_*` methods: the struct is `#[non_exhaustive]` so that options can be
/// added without breaking callers.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Options {
    /// Add farthest-point seeds until at least this many tiles exist; 0 gives
    /// as few tiles as the conditions allow. Default: 0.
    pub target_tiles: u32,
    /// Seed of the random generator that places the first seed of each closed
    /// component and the start of each boundary loop's seeds. The same seed
    /// gives the same result on every run and machine. Default: 0.
    pub seed: u64,
    /// Condition (5): two adjacent cuts of a tile must together be longer than
    /// this fraction of the tile's perimeter. 0 disables it. Default: 0.1.
    pub cut_ratio: f64,
    /// The tiling algorithm. Default: [`Method::VertexBased`].
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Options::DEFAULT
    }
}

impl Options {
    /// The defaults, as documented on each field.
    pub const DEFAULT: Options = Options {
        target_tiles: 0,
        seed: 0,
        cut_ratio: 0.1,
        method: Method::VertexBased,
    };

    /// The range `cut_ratio` must lie in: `[0, 1)`.
    pub const CUT_RATIO_RANGE: std::ops::Range<f64> = 0.0..1.0;

    /// These options with [`Options::target_tiles`] set.
    pub const fn with_target_tiles(mut self, target_tiles: u32) -> Self {
        self.target_tiles = target_tiles;
        self
    }

    /// These options with [`Options::seed`] set.
    pub const fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// These options with [`Options::cut_ratio`] set (checked by [`crate::tile`]).
    pub const fn with_cut_ratio(mut self, cut_ratio: f64) -> Self {
        self.cut_ratio = cut_ratio;
        self
    }

    /// These options with [`Options::method`] set.
    pub const fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// Checks every option's range; the message names the option and its range.
    pub fn check(&self) -> Result<(), Error> {
        if !(self.cut_ratio.is_finite() && Self::CUT_RATIO_RANGE.contains(&self.cut_ratio)) {
            return Err(Error::InvalidOption(format!(
                "cut_ratio must be in [0, 1), got {}",
                self.cut_ratio
            )));
        }
        Ok(())
    }
}

/// Statistics of one tile.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TileStats {
    /// Input vertices in the tile (face-based method: corners of its faces).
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
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RunStats {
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
    /// Seeds added because a vertex broke condition (1) (criterion (*)).
    pub seeds_disk: u32,
    /// Seeds added because a boundary vertex (face) was nearest to an interior-seeded tile (2).
    pub seeds_boundary_seed: u32,
    /// Seeds added because more than three tiles met at a vertex (3); only
    /// the face-based method needs them.
    pub seeds_meeting: u32,
    /// Seeds added for condition (4): two tiles sharing several cuts, a cut
    /// closing into a loop, or a tile meeting the boundary along several arcs.
    pub seeds_cuts: u32,
    /// Seeds added so that the base mesh is a simplicial surface (duplicate base
    /// triangles, a cut from boundary to boundary, a base vertex with a bad link).
    pub seeds_simplicial: u32,
    /// Seeds added to repair condition (5).
    pub seeds_cut_ratio: u32,
    /// Pairs (tile, triple point) still failing condition (5) at the end.
    pub cut_ratio_violations: u32,
    /// Milliseconds spent validating and building connectivity (the edges
    /// are numbered beside the growth, on another thread: not counted).
    pub ms_connectivity: f64,
    /// Milliseconds the input's edges took to number, on whichever thread
    /// did it (beside the growth on a large mesh, within `ms_tiling` or
    /// `ms_connectivity`'s caller otherwise): with `ms_connectivity`, the
    /// whole connectivity's work.
    pub ms_edges: f64,
    /// Milliseconds spent growing tiles and repairing (all restarts).
    pub ms_tiling: f64,
    /// Vertex-based method: of `ms_tiling`, the milliseconds until growth
    /// first reached every vertex and was checked; the rest is what the
    /// later restarts cost (0 for the face-based method).
    pub ms_first_check: f64,
    /// Vertex-based method: the restarts made before that first check.
    pub restarts_first_check: u32,
    /// Milliseconds spent building the base mesh.
    pub ms_base_mesh: f64,
    /// Milliseconds spent retriangulating.
    pub ms_retriangulate: f64,
}

/// The seeds of a tiling, by tile id: tile `i` grew from `seeds[i]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seeds {
    /// Vertex-based method: seed vertices.
    Vertices(Vec<VertexId>),
    /// Face-based method: seed faces.
    Faces(Vec<FaceId>),
}

/// Where each base triangle's triple point lies, by base triangle.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TriplePoints {
    /// Vertex-based method: the input triangle holding it (three tiles meet
    /// at its centroid).
    InFaces(Vec<FaceId>),
    /// Face-based method: the input vertex where three tiles meet.
    AtVertices(Vec<VertexId>),
}

impl Seeds {
    /// Number of seeds (of tiles).
    pub fn len(&self) -> usize {
        match self {
            Seeds::Vertices(v) => v.len(),
            Seeds::Faces(f) => f.len(),
        }
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The seed vertices; empty for the face-based method.
    pub fn vertices(&self) -> &[VertexId] {
        match self {
            Seeds::Vertices(v) => v,
            Seeds::Faces(_) => &[],
        }
    }
    /// The seed faces; empty for the vertex-based method.
    pub fn faces(&self) -> &[FaceId] {
        match self {
            Seeds::Vertices(_) => &[],
            Seeds::Faces(f) => f,
        }
    }
    /// Every seed as its index (a vertex or a face, as the method seeds).
    pub fn indices(&self) -> impl Iterator<Item = u32> + '_ {
        // One of the two is empty.
        let (v, f) = (self.vertices(), self.faces());
        v.iter().map(|x| x.0).chain(f.iter().map(|x| x.0))
    }
}

impl TriplePoints {
    /// Number of triple points (of base triangles).
    pub fn len(&self) -> usize {
        match self {
            TriplePoints::InFaces(f) => f.len(),
            TriplePoints::AtVertices(v) => v.len(),
        }
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The input triangles holding them; empty for the face-based method.
    pub fn in_faces(&self) -> &[FaceId] {
        match self {
            TriplePoints::InFaces(f) => f,
            TriplePoints::AtVertices(_) => &[],
        }
    }
    /// The input vertices they are at; empty for the vertex-based method.
    pub fn at_vertices(&self) -> &[VertexId] {
        match self {
            TriplePoints::InFaces(_) => &[],
            TriplePoints::AtVertices(v) => v,
        }
    }
    /// Every triple point as its index (an input face or vertex).
    pub fn indices(&self) -> impl Iterator<Item = u32> + '_ {
        // One of the two is empty.
        let (f, v) = (self.in_faces(), self.at_vertices());
        f.iter().map(|x| x.0).chain(v.iter().map(|x| x.0))
    }
}

/// The result of [`crate::tile`].
#[derive(Clone, Debug, PartialEq)]
pub struct Tiling {
    /// The options that made it (the verifier checks condition (5) at their
    /// `cut_ratio`).
    pub options: Options,
    /// The method that made it (the same as `options.method`).
    pub method: Method,
    /// Tile of every input vertex; `INVALID` for vertices in no triangle, and
    /// for every vertex with the face-based method (its tiles are sets of faces).
    pub vertex_tile: Vec<TileId>,
    /// Tile of every input face: with the face-based method, its tile; with
    /// the vertex-based method, the tile holding all three corners, or
    /// `INVALID` for a face split between tiles.
    pub face_tile: Vec<TileId>,
    /// The seed of every tile, by tile id: vertices (vertex-based method) or
    /// faces (face-based method).
    pub seeds: Seeds,
    /// The Delaunay base mesh: vertex `i` stands for tile `i`, at its seed's
    /// position (the centroid of a seed face); one triangle per triple point,
    /// oriented like the input around it.
    pub base: TriMesh,
    /// Where the triple point of each base triangle is: in an input triangle
    /// (vertex-based method) or at an input vertex (face-based method).
    pub triple_points: TriplePoints,
    /// The retriangulated mesh: the input vertices first (same order, unmoved),
    /// then edge midpoints, then face centroids; every triangle in one tile.
    pub retriangulated: TriMesh,
    /// Tile of every retriangulated triangle.
    pub retriangulated_face_tile: Vec<TileId>,
    /// Input triangle every retriangulated triangle lies in.
    pub retriangulated_face_source: Vec<FaceId>,
    /// Origin of every retriangulated vertex after the input ones.
    pub new_vertex_source: Vec<NewVertex>,
    /// Per-tile statistics, by tile id.
    pub tile_stats: Vec<TileStats>,
    /// Run statistics.
    pub stats: RunStats,
}

/// Why [`crate::tile`] failed.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The input is not a manifold triangle mesh.
    InvalidMesh(MeshError),
    /// An option has a value out of its range.
    InvalidOption(String),
    /// The mesh is too large for this machine's memory: refused before the
    /// tiler allocates.
    TooLarge(String),
    /// The method cannot tile this mesh (the face-based method's known
    /// failure: condition (3) at a vertex whose faces are all seeds).
    MethodFailed(String),
    /// A broken invariant: a bug in vtile. Please report it with the mesh.
    Internal(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::InvalidMesh(e) => write!(f, "invalid mesh: {e}"),
            Error::InvalidOption(m) => write!(f, "invalid option: {m}"),
            Error::TooLarge(m) => write!(f, "{m}"),
            Error::MethodFailed(m) => write!(f, "{m}"),
            Error::Internal(m) => write!(f, "internal error (a bug in vtile): {m}"),
        }
    }
}

impl std::error::Error for Error {}

impl Tiling {
    /// Number of tiles.
    pub fn tile_count(&self) -> usize {
        self.base.positions.len()
    }
}

impl From<MeshError> for Error {
    fn from(e: MeshError) -> Self {
        Error::InvalidMesh(e)
    }
}

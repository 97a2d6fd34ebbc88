//! The input: an indexed triangle mesh, and its validation.

use crate::ids::{FaceId, VertexId};
use glam::DVec3;

/// Centroid of a triangle's corners: `(a + b + c) / 3`, in that order, so
/// that every stage computes the bit-identical point.
#[inline]
pub(crate) fn centroid(a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    (a + b + c) / 3.0
}

/// Midpoint of an edge's endpoints: `(a + b) * 0.5`, the one formula of
/// every stage.
#[inline]
pub(crate) fn midpoint(a: DVec3, b: DVec3) -> DVec3 {
    (a + b) * 0.5
}

/// An indexed triangle mesh: positions and triangles as vertex-index triples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Triangles, three vertex indices each.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// A mesh from `f64` coordinate triples.
    pub fn from_f64(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Self {
        TriMesh {
            positions: positions.iter().map(|p| DVec3::from_array(*p)).collect(),
            triangles: triangles.to_vec(),
        }
    }

    /// A mesh from `f32` coordinate triples (widened to `f64`).
    pub fn from_f32(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> Self {
        TriMesh {
            positions: positions
                .iter()
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                .collect(),
            triangles: triangles.to_vec(),
        }
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The three corners of triangle `f`.
    #[inline]
    pub fn tri(&self, f: FaceId) -> [VertexId; 3] {
        let t = self.triangles[f.idx()];
        [VertexId(t[0]), VertexId(t[1]), VertexId(t[2])]
    }

    /// Position of vertex `v`.
    #[inline]
    pub fn pos(&self, v: VertexId) -> DVec3 {
        self.positions[v.idx()]
    }

    /// Which corner of triangle `f` vertex `v` is: `tri(f)[slot] == v`.
    #[inline]
    pub fn corner_slot(&self, f: FaceId, v: VertexId) -> Option<usize> {
        self.triangles[f.idx()].iter().position(|&x| x == v.0)
    }

    /// Centroid of triangle `f`.
    #[inline]
    pub fn face_centroid(&self, f: FaceId) -> DVec3 {
        let [a, b, c] = self.tri(f);
        centroid(self.pos(a), self.pos(b), self.pos(c))
    }

    /// Appends `other`, shifting its indices (several components in one mesh).
    pub fn append(&mut self, other: &TriMesh) {
        let off = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| [t[0] + off, t[1] + off, t[2] + off]),
        );
    }
}

/// Why a mesh is refused. Each variant names the first offending element and
/// counts all offenders of that kind.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MeshError {
    /// The mesh has no vertices or no triangles.
    Empty {
        /// Number of vertices given.
        vertices: usize,
        /// Number of triangles given.
        triangles: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// First offending triangle.
        triangle: FaceId,
        /// The index it holds.
        index: u32,
        /// Number of vertices.
        vertex_count: usize,
        /// Number of offending triangles.
        count: usize,
    },
    /// A vertex has a NaN or infinite coordinate, or one beyond
    /// [`MAX_COORDINATE`] in magnitude.
    NonFiniteCoordinate {
        /// First offending vertex.
        vertex: VertexId,
        /// Number of offending vertices.
        count: usize,
    },
    /// A triangle uses the same vertex twice.
    RepeatedIndex {
        /// First offending triangle.
        triangle: FaceId,
        /// Number of offending triangles.
        count: usize,
    },
    /// Two triangles have the same three vertices.
    DuplicateTriangle {
        /// The later triangle of the first offending pair.
        triangle: FaceId,
        /// The earlier one it repeats.
        first: FaceId,
        /// Number of triangles that repeat an earlier one.
        count: usize,
    },
    /// An edge lies in more than two triangles.
    NonManifoldEdge {
        /// First offending edge, as its two vertices.
        edge: (VertexId, VertexId),
        /// Number of triangles on that edge.
        triangles: usize,
        /// Number of offending edges.
        count: usize,
    },
    /// The triangles around a vertex form more than one fan (a bow tie).
    NonManifoldVertex {
        /// First offending vertex.
        vertex: VertexId,
        /// Number of fans at it.
        fans: usize,
        /// Number of offending vertices.
        count: usize,
    },
}

impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = plural;
        match self {
            MeshError::Empty { vertices, triangles } => write!(
                f,
                "empty mesh: {} and {} (need at least one triangle)",
                n(*vertices, "vertex"),
                n(*triangles, "triangle")
            ),
            MeshError::IndexOutOfRange { triangle, index, vertex_count, count } => write!(
                f,
                "triangle {triangle} refers to vertex {index}, but the mesh has {} ({} with an index out of range)",
                n(*vertex_count, "vertex"),
                n(*count, "triangle")
            ),
            MeshError::NonFiniteCoordinate { vertex, count } => write!(
                f,
                "vertex {vertex} has a coordinate that is NaN, infinite or beyond 1e150 in magnitude ({}); coordinates must be finite and at most 1e150 in magnitude",
                n(*count, "such vertex")
            ),
            MeshError::RepeatedIndex { triangle, count } => write!(
                f,
                "triangle {triangle} uses the same vertex twice ({})",
                n(*count, "such triangle")
            ),
            MeshError::DuplicateTriangle { triangle, first, count } => write!(
                f,
                "triangle {triangle} has the same three vertices as triangle {first} ({})",
                n(*count, "duplicate triangle")
            ),
            MeshError::NonManifoldEdge { edge, triangles, count } => write!(
                f,
                "non-manifold edge ({}, {}) lies in {} ({})",
                edge.0,
                edge.1,
                n(*triangles, "triangle"),
                n(*count, "non-manifold edge")
            ),
            MeshError::NonManifoldVertex { vertex, fans, count } => write!(
                f,
                "non-manifold vertex {vertex}: its triangles form {fans} separate fans ({})",
                n(*count, "non-manifold vertex")
            ),
        }
    }
}

/// "1 vertex", "2 vertices", "3 triangles".
fn plural(n: usize, word: &str) -> String {
    match (n, word.strip_suffix("ex")) {
        (1, _) => format!("1 {word}"),
        (_, Some(stem)) => format!("{n} {stem}ices"),
        _ => format!("{n} {word}s"),
    }
}

impl std::error::Error for MeshError {}

/// The largest coordinate magnitude accepted: beyond it, squared edge lengths
/// would overflow to infinity.
pub const MAX_COORDINATE: f64 = 1e150;

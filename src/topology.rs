//! Topological invariants of a manifold mesh, per connected component:
//! Euler characteristic, boundary loops, orientability. With the number of
//! components they classify a compact surface up to homeomorphism.

use crate::connectivity::Connectivity;
use crate::ids::{EdgeId, FaceId, VertexId};

/// Invariants of one connected component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ComponentTopology {
    /// V − E + F.
    pub euler: i64,
    /// Number of boundary loops.
    pub boundary_loops: usize,
    /// Whether the faces can be oriented consistently.
    pub orientable: bool,
}

/// Invariants of every component, in component order.
pub fn components(conn: &Connectivity) -> Vec<ComponentTopology> {
    let nc = conn.component_count();
    let mut euler = vec![0i64; nc];
    for v in 0..conn.vertex_count() {
        let c = conn.vertex_component(VertexId::from(v));
        if c.is_valid() {
            euler[c.idx()] += 1;
        }
    }
    for e in 0..conn.edge_count() {
        let [a, _] = conn.edge(e.into());
        euler[conn.vertex_component(a).idx()] -= 1;
    }
    for f in 0..conn.face_count() {
        euler[conn.face_component(FaceId::from(f)).idx()] += 1;
    }
    let mut loops = vec![0usize; nc];
    for lp in conn.boundary_loops() {
        loops[conn.vertex_component(lp[0]).idx()] += 1;
    }
    let orientable = orientability(conn);
    (0..nc)
        .map(|c| ComponentTopology {
            euler: euler[c],
            boundary_loops: loops[c],
            orientable: orientable[c],
        })
        .collect()
}

/// Whether each component is orientable: propagate a flip bit per face across
/// edges; two faces on an edge agree when they run along it in opposite
/// directions.
fn orientability(conn: &Connectivity) -> Vec<bool> {
    let nf = conn.face_count();
    let mut flip = vec![u8::MAX; nf];
    let mut ok = vec![true; conn.component_count()];
    let mut stack = Vec::new();
    // Direction of edge e in face f: +1 if f runs from edge(e)[0] to edge(e)[1],
    // that is if edge(e)[0] is corner i of f where e is edge i (corners i, i + 1).
    let dir = |f: FaceId, e: EdgeId| -> u8 {
        let i = conn
            .edge_slot(f, e)
            .expect("the edges walked are edges of the face");
        u8::from(conn.face(f)[i] == conn.edge(e)[0])
    };
    for f0 in 0..nf {
        if flip[f0] != u8::MAX {
            continue;
        }
        flip[f0] = 0;
        stack.push(FaceId::from(f0));
        while let Some(f) = stack.pop() {
            for e in conn.face_edges(f) {
                let Some(g) = conn.face_across(f, e) else {
                    continue;
                };
                // Oriented directions must differ: dir(f)^flip(f) != dir(g)^flip(g).
                let want = dir(f, e) ^ flip[f.idx()] ^ 1 ^ dir(g, e);
                if flip[g.idx()] == u8::MAX {
                    flip[g.idx()] = want;
                    stack.push(g);
                } else if flip[g.idx()] != want {
                    ok[conn.face_component(f).idx()] = false;
                }
            }
        }
    }
    ok
}

/// Invariants of a whole mesh.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Summary {
    /// Referenced vertices.
    pub vertices: usize,
    /// Edges.
    pub edges: usize,
    /// Triangles.
    pub faces: usize,
    /// Components.
    pub components: usize,
    /// Boundary loops.
    pub boundary_loops: usize,
    /// V − E + F.
    pub euler: i64,
    /// Whether every component is orientable.
    pub orientable: bool,
}

/// Invariants of the whole mesh.
pub fn summary(conn: &Connectivity) -> Summary {
    let comps = components(conn);
    Summary {
        vertices: (0..conn.vertex_count())
            .filter(|&v| !conn.is_unreferenced(VertexId::from(v)))
            .count(),
        edges: conn.edge_count(),
        faces: conn.face_count(),
        components: comps.len(),
        boundary_loops: comps.iter().map(|c| c.boundary_loops).sum(),
        euler: comps.iter().map(|c| c.euler).sum(),
        orientable: comps.iter().all(|c| c.orientable),
    }
}

/// Validates `mesh` and returns its invariants: what the tiling must keep
/// (the base mesh is homeomorphic to the input).
pub fn summarize(mesh: &crate::mesh::TriMesh) -> Result<Summary, crate::mesh::MeshError> {
    Ok(summary(&crate::validate::validate(mesh)?))
}

//! Topological invariants of a manifold mesh, per connected component:
//! Euler characteristic, boundary loops, orientability. With the number of
//! components they classify a compact surface up to homeomorphism.

use crate::connectivity::Connectivity;
use crate::ids::{FaceId, VertexId};
use vtile_prefetch::prefetch;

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
    for &[a, _] in conn.edge_list() {
        euler[conn.vertex_component(a).idx()] -= 1;
    }
    for f in 0..conn.face_count() {
        euler[conn.face_component(FaceId::from(f)).idx()] += 1;
    }
    let mut loops = vec![0usize; nc];
    for lp in conn.boundary_loops().iter() {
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

/// Whether each component is orientable. Each face gets a flip bit; two
/// faces on an edge agree when, flipped as their bits say, they run along
/// it in opposite directions. The bits are kept relative to a root in a
/// union-find over the faces (each face's parity against its parent beside
/// it), visited edge by edge: the edges, their faces and corners are read
/// in order, where a search from face to face would jump around memory (it
/// was most of the verifier's topology time). A component is not orientable
/// when an edge joins two faces of one set whose bits disagree.
fn orientability(conn: &Connectivity) -> Vec<bool> {
    let nf = conn.face_count();
    let mut ok = vec![true; conn.component_count()];
    let mut parent: Vec<u32> = (0..nf as u32).collect();
    let mut parity = vec![0u8; nf];
    // The root of face f and f's parity against it, halving the path.
    let find = |parent: &mut [u32], parity: &mut [u8], mut f: u32| -> (u32, u8) {
        let mut acc = 0;
        loop {
            let up = parent[f as usize];
            if up == f {
                return (f, acc);
            }
            let upup = parent[up as usize];
            if upup == up {
                return (up, acc ^ parity[f as usize]);
            }
            // f now points to its grandparent, with both parities.
            let both = parity[f as usize] ^ parity[up as usize];
            parent[f as usize] = upup;
            parity[f as usize] = both;
            acc ^= both;
            f = upup;
        }
    };
    // Whether face f runs from a to b.
    let runs = |f: FaceId, a: VertexId, b: VertexId| {
        let t = conn.face(f);
        (t[0] == a && t[1] == b) || (t[1] == a && t[2] == b) || (t[2] == a && t[0] == b)
    };
    let (ends, faces) = (conn.edge_list(), conn.edge_face_list());
    let n = ends.len();
    for e in 0..n {
        // The faces of the edges a few places on, asked for ahead (an
        // edge's faces are anywhere in the list).
        if e + 8 < n {
            for &h in &faces[e + 8] {
                if h.is_valid() {
                    prefetch(&parent, h.idx());
                    prefetch(conn.triangles(), h.idx());
                }
            }
        }
        let [f, g] = faces[e];
        if !f.is_valid() || !g.is_valid() {
            continue;
        }
        let [a, b] = ends[e];
        // Running the same way, exactly one of the two must flip.
        let want = u8::from(runs(f, a, b) == runs(g, a, b));
        let (rf, pf) = find(&mut parent, &mut parity, f.0);
        let (rg, pg) = find(&mut parent, &mut parity, g.0);
        if rf == rg {
            if pf ^ pg != want {
                ok[conn.face_component(f).idx()] = false;
            }
        } else {
            // The larger root under the smaller: the result does not depend
            // on how the sets grew.
            let (lo, hi) = (rf.min(rg), rf.max(rg));
            parent[hi as usize] = lo;
            parity[hi as usize] = pf ^ pg ^ want;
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
    summary_of(conn, &components(conn))
}

/// Invariants of the whole mesh, from those of its components.
pub fn summary_of(conn: &Connectivity, comps: &[ComponentTopology]) -> Summary {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use crate::shapes;
    use crate::TriMesh;

    /// Orientability per component, on surfaces orientable or not, with
    /// faces reversed at random (it does not depend on the orientation
    /// given) and several components.
    #[test]
    fn orientability_per_component() {
        let mut several = shapes::torus(12, 8, 1.0, 0.3);
        several.append(&shapes::moebius(20, 3));
        several.append(&shapes::klein_bottle(10, 8));
        several.append(&shapes::disc(3, 12));
        let cases: Vec<(&str, TriMesh, Vec<bool>)> = vec![
            ("icosphere", shapes::icosphere(2), vec![true]),
            ("torus", shapes::torus(16, 8, 1.0, 0.4), vec![true]),
            ("genus 3", shapes::genus(3, 2), vec![true]),
            ("strip", shapes::strip(30, 2), vec![true]),
            ("moebius", shapes::moebius(30, 3), vec![false]),
            ("klein", shapes::klein_bottle(12, 8), vec![false]),
            ("several", several, vec![true, false, false, true]),
        ];
        let mut rng = SplitMix64(7);
        for (name, mesh, want) in cases {
            for round in 0..4 {
                let mut m = mesh.clone();
                if round > 0 {
                    for t in &mut m.triangles {
                        if rng.below(2) == 1 {
                            t.swap(1, 2);
                        }
                    }
                }
                let conn = Connectivity::build(m.vertex_count(), &m.triangles).unwrap();
                assert_eq!(orientability(&conn), want, "{name}, round {round}");
            }
        }
    }
}

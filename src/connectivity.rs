//! Connectivity of a triangle mesh, apart from its geometry: undirected edges,
//! cyclically ordered one-rings (open fans at boundary vertices), boundary loops
//! and connected components. Nothing here looks at a coordinate.
//!
//! Orientation is not assumed: rings are ordered by adjacency through faces, so
//! inconsistently oriented and non-orientable surfaces are handled alike.

use crate::ids::{ComponentId, EdgeId, FaceId, VertexId};
use crate::mesh::MeshError;

/// Connectivity of a validated manifold triangle mesh.
#[derive(Clone, Debug)]
pub struct Connectivity {
    vertex_count: usize,
    triangles: Vec<[u32; 3]>,
    /// Edge `e` joins `edges[e][0] < edges[e][1]`.
    edges: Vec<[VertexId; 2]>,
    /// The one or two faces on each edge (the second is `INVALID` on the boundary).
    edge_faces: Vec<[FaceId; 2]>,
    /// `face_edges[f][i]` joins corners `i` and `i + 1` of `f`.
    face_edges: Vec<[EdgeId; 3]>,
    /// CSR offsets into the ring arrays, one per vertex plus one.
    ring_offset: Vec<u32>,
    /// Neighbours of each vertex in cyclic (or fan) order.
    ring_vertex: Vec<VertexId>,
    /// `ring_face[k]` lies between `ring_vertex[k]` and `ring_vertex[k + 1]`
    /// (cyclically); `INVALID` after the last neighbour of an open fan.
    ring_face: Vec<FaceId>,
    /// Edge from the centre to `ring_vertex[k]`.
    ring_edge: Vec<EdgeId>,
    boundary_vertex: Vec<bool>,
    boundary_loops: Vec<Vec<VertexId>>,
    vertex_component: Vec<ComponentId>,
    face_component: Vec<ComponentId>,
    component_count: usize,
}

fn first_and_count<T: Copy>(found: &mut Option<T>, count: &mut usize, item: T) {
    if found.is_none() {
        *found = Some(item);
    }
    *count += 1;
}

/// The first checks of any triangle list over `vertex_count` vertices: not
/// empty, sizes that fit 32-bit indices, every index in range.
pub fn check_indices(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    let (nv, nf) = (vertex_count, triangles.len());
    if nv == 0 || nf == 0 {
        return Err(MeshError::Empty {
            vertices: nv,
            triangles: nf,
        });
    }
    if nv >= u32::MAX as usize || nf >= u32::MAX as usize / 3 {
        // Indices are u32 with u32::MAX reserved; report as out of range.
        return Err(MeshError::IndexOutOfRange {
            triangle: FaceId(0),
            index: u32::MAX,
            vertex_count: nv,
            count: nf,
        });
    }
    let mut bad = triangles
        .iter()
        .enumerate()
        .filter_map(|(f, t)| t.iter().find(|&&i| i as usize >= nv).map(|&i| (f, i)));
    if let Some((f, index)) = bad.next() {
        return Err(MeshError::IndexOutOfRange {
            triangle: FaceId::from(f),
            index,
            vertex_count: nv,
            count: 1 + bad.count(),
        });
    }
    Ok(())
}

impl Connectivity {
    /// Builds the connectivity of `triangles` over `vertex_count` vertices,
    /// refusing anything that is not a manifold simplicial surface (with
    /// boundary). Unreferenced vertices are allowed: they have an empty ring.
    pub fn build(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Self, MeshError> {
        let (nv, nf) = (vertex_count, triangles.len());
        check_indices(nv, triangles)?;
        // Repeated corners.
        let (mut rep, mut rep_n) = (None, 0);
        for (f, t) in triangles.iter().enumerate() {
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                first_and_count(&mut rep, &mut rep_n, f);
            }
        }
        if let Some(f) = rep {
            return Err(MeshError::RepeatedIndex {
                triangle: FaceId::from(f),
                count: rep_n,
            });
        }

        // Vertex -> faces, by counting sort (faces stay in increasing order).
        let mut vf_offset = vec![0u32; nv + 1];
        for t in triangles {
            for &i in t {
                vf_offset[i as usize + 1] += 1;
            }
        }
        for v in 0..nv {
            vf_offset[v + 1] += vf_offset[v];
        }
        let mut fill = vf_offset.clone();
        let mut vf = vec![FaceId::INVALID; 3 * nf];
        for (f, t) in triangles.iter().enumerate() {
            for &i in t {
                vf[fill[i as usize] as usize] = FaceId::from(f);
                fill[i as usize] += 1;
            }
        }
        drop(fill);

        // Duplicate triangles: group faces by their smallest vertex.
        {
            let mut scratch: Vec<(u32, u32, u32)> = Vec::new();
            let (mut dup, mut dup_n) = (None::<(usize, usize)>, 0usize);
            for v in 0..nv {
                scratch.clear();
                for &f in &vf[vf_offset[v] as usize..vf_offset[v + 1] as usize] {
                    let mut t = triangles[f.idx()];
                    t.sort_unstable();
                    if t[0] as usize == v {
                        scratch.push((t[1], t[2], f.0));
                    }
                }
                scratch.sort_unstable();
                for w in scratch.windows(2) {
                    if w[0].0 == w[1].0 && w[0].1 == w[1].1 {
                        dup_n += 1;
                        let pair = (w[1].2 as usize, w[0].2 as usize);
                        if dup.is_none_or(|d| pair.0 < d.0) {
                            dup = Some(pair);
                        }
                    }
                }
            }
            if let Some((later, first)) = dup {
                return Err(MeshError::DuplicateTriangle {
                    triangle: FaceId::from(later),
                    first: FaceId::from(first),
                    count: dup_n,
                });
            }
        }

        // Rings. For each vertex v, the link is the graph on its neighbours with
        // one edge (a, b) per face (v, a, b). Manifold: every neighbour has link
        // degree 1 or 2 (the edge v-a lies in 1 or 2 faces) and the link is one
        // path or one cycle.
        let mut slot_of = vec![u32::MAX; nv];
        // Per local neighbour: vertex, up to two (face, other neighbour) links.
        let mut local: Vec<(u32, [(u32, u32); 2], u32)> = Vec::new();
        let mut ring_offset = vec![0u32; nv + 1];
        let mut ring_vertex = Vec::with_capacity(2 * nf + nv);
        let mut ring_face = Vec::with_capacity(2 * nf + nv);
        let mut boundary_vertex = vec![false; nv];
        let (mut nme, mut nme_n) = (None::<(u32, u32, usize)>, 0usize);
        let (mut nmv, mut nmv_n) = (None::<(u32, usize)>, 0usize);
        let mut visited_local: Vec<bool> = Vec::new();
        for v in 0..nv {
            local.clear();
            let faces = &vf[vf_offset[v] as usize..vf_offset[v + 1] as usize];
            for &f in faces {
                let t = triangles[f.idx()];
                let k = t.iter().position(|&i| i as usize == v).unwrap_or(0);
                let a = t[(k + 1) % 3];
                let b = t[(k + 2) % 3];
                for (x, y) in [(a, b), (b, a)] {
                    let s = slot_of[x as usize];
                    let s = if s == u32::MAX {
                        slot_of[x as usize] = local.len() as u32;
                        local.push((x, [(u32::MAX, u32::MAX); 2], 0));
                        local.len() - 1
                    } else {
                        s as usize
                    };
                    let entry = &mut local[s];
                    if (entry.2 as usize) < 2 {
                        entry.1[entry.2 as usize] = (f.0, y);
                    }
                    entry.2 += 1;
                }
            }
            for e in &local {
                slot_of[e.0 as usize] = u32::MAX;
            }
            ring_offset[v] = ring_vertex.len() as u32;
            if local.is_empty() {
                continue;
            }
            let mut bad_edge = false;
            for e in &local {
                if e.2 > 2 {
                    bad_edge = true;
                    if (v as u32) < e.0 {
                        nme_n += 1;
                        let cand = (v as u32, e.0, e.2 as usize);
                        if nme.is_none_or(|m| (cand.0, cand.1) < (m.0, m.1)) {
                            nme = Some(cand);
                        }
                    }
                }
            }
            if bad_edge || nme.is_some() {
                continue; // reported below; no ring needed
            }
            // Re-index slots for the walk.
            for (i, e) in local.iter().enumerate() {
                slot_of[e.0 as usize] = i as u32;
            }
            visited_local.clear();
            visited_local.resize(local.len(), false);
            // Start at an end of an open fan (smallest vertex id) if any,
            // otherwise at the neighbour of smallest id: deterministic.
            let start = local
                .iter()
                .enumerate()
                .filter(|(_, e)| e.2 == 1)
                .min_by_key(|(_, e)| e.0)
                .or_else(|| local.iter().enumerate().min_by_key(|(_, e)| e.0))
                .map(|(i, _)| i)
                .unwrap_or(0);
            let open = local[start].2 == 1;
            let mut fans = 0usize;
            let mut cur = start;
            let mut prev_face = u32::MAX;
            visited_local[cur] = true;
            let mut walked = 1usize;
            ring_vertex.push(VertexId(local[cur].0));
            loop {
                let e = &local[cur];
                let next = e.1[..(e.2 as usize).min(2)]
                    .iter()
                    .find(|(f, _)| *f != prev_face)
                    .copied();
                match next {
                    Some((f, y)) => {
                        let ys = slot_of[y as usize] as usize;
                        if visited_local[ys] {
                            // Closed the cycle back at the start.
                            ring_face.push(FaceId(f));
                            break;
                        }
                        ring_face.push(FaceId(f));
                        visited_local[ys] = true;
                        walked += 1;
                        ring_vertex.push(VertexId(y));
                        prev_face = f;
                        cur = ys;
                    }
                    None => {
                        ring_face.push(FaceId::INVALID);
                        break;
                    }
                }
            }
            fans += 1;
            if walked < local.len() {
                // More than one fan: count them for the message.
                let mut rest: Vec<usize> =
                    (0..local.len()).filter(|&i| !visited_local[i]).collect();
                while let Some(s0) = rest.pop() {
                    if visited_local[s0] {
                        continue;
                    }
                    fans += 1;
                    let mut stack = vec![s0];
                    visited_local[s0] = true;
                    while let Some(c) = stack.pop() {
                        let e = &local[c];
                        for &(_, y) in &e.1[..(e.2 as usize).min(2)] {
                            let ys = slot_of[y as usize] as usize;
                            if !visited_local[ys] {
                                visited_local[ys] = true;
                                stack.push(ys);
                            }
                        }
                    }
                }
                nmv_n += 1;
                if nmv.is_none() {
                    nmv = Some((v as u32, fans));
                }
            }
            boundary_vertex[v] = open;
            for e in &local {
                slot_of[e.0 as usize] = u32::MAX;
            }
        }
        if let Some((a, b, n)) = nme {
            return Err(MeshError::NonManifoldEdge {
                edge: (VertexId(a), VertexId(b)),
                triangles: n,
                count: nme_n,
            });
        }
        if let Some((v, fans)) = nmv {
            return Err(MeshError::NonManifoldVertex {
                vertex: VertexId(v),
                fans,
                count: nmv_n,
            });
        }
        ring_offset[nv] = ring_vertex.len() as u32;
        drop(vf);
        drop(vf_offset);

        // Edges: numbered from their smaller endpoint, in ring order.
        let mut edges = Vec::with_capacity(ring_vertex.len() / 2 + 1);
        let mut edge_faces = Vec::with_capacity(ring_vertex.len() / 2 + 1);
        let mut ring_edge = vec![EdgeId::INVALID; ring_vertex.len()];
        let mut face_edges = vec![[EdgeId::INVALID; 3]; nf];
        let corner_slot = |t: &[u32; 3], a: u32, b: u32| -> usize {
            (0..3)
                .find(|&i| {
                    let (x, y) = (t[i], t[(i + 1) % 3]);
                    (x == a && y == b) || (x == b && y == a)
                })
                .unwrap_or(0)
        };
        for v in 0..nv {
            let (lo, hi) = (ring_offset[v] as usize, ring_offset[v + 1] as usize);
            let n = hi - lo;
            for k in lo..hi {
                let a = ring_vertex[k];
                if (v as u32) < a.0 {
                    let e = EdgeId::from(edges.len());
                    edges.push([VertexId::from(v), a]);
                    // Faces on edge v-a: ring_face[k] and ring_face[k-1].
                    let f1 = ring_face[k];
                    let f0 = if k > lo {
                        ring_face[k - 1]
                    } else {
                        ring_face[lo + n - 1]
                    };
                    let pair = match (f0.is_valid(), f1.is_valid()) {
                        (true, true) => [f0, f1],
                        (true, false) => [f0, FaceId::INVALID],
                        (false, true) => [f1, FaceId::INVALID],
                        (false, false) => [FaceId::INVALID, FaceId::INVALID],
                    };
                    edge_faces.push(pair);
                    for f in pair.into_iter().filter(|f| f.is_valid()) {
                        let t = &triangles[f.idx()];
                        face_edges[f.idx()][corner_slot(t, v as u32, a.0)] = e;
                    }
                    ring_edge[k] = e;
                }
            }
        }
        // The other direction of each edge, through a face on it (every face
        // knows its edges by now): constant time per entry whatever the valences.
        for v in 0..nv {
            let (lo, hi) = (ring_offset[v] as usize, ring_offset[v + 1] as usize);
            for k in lo..hi {
                if ring_edge[k].is_valid() {
                    continue;
                }
                let a = ring_vertex[k].0;
                // Faces on edge v-a: ring_face[k] and the one before it.
                let before = if k > lo { k - 1 } else { hi - 1 };
                let f = if ring_face[k].is_valid() {
                    ring_face[k]
                } else {
                    ring_face[before]
                };
                if f.is_valid() {
                    let t = &triangles[f.idx()];
                    ring_edge[k] = face_edges[f.idx()][corner_slot(t, v as u32, a)];
                }
            }
        }

        // Boundary loops, each started at its smallest vertex.
        let mut boundary_loops = Vec::new();
        let mut on_loop = vec![false; nv];
        for v in 0..nv {
            if !boundary_vertex[v] || on_loop[v] {
                continue;
            }
            let mut lp = vec![VertexId::from(v)];
            on_loop[v] = true;
            let mut prev = VertexId::from(v);
            let mut cur = ring_vertex[ring_offset[v] as usize];
            while cur.idx() != v {
                on_loop[cur.idx()] = true;
                lp.push(cur);
                let (lo, hi) = (
                    ring_offset[cur.idx()] as usize,
                    ring_offset[cur.idx() + 1] as usize,
                );
                let (first, last) = (ring_vertex[lo], ring_vertex[hi - 1]);
                let next = if first != prev { first } else { last };
                prev = cur;
                cur = next;
            }
            boundary_loops.push(lp);
        }

        // Components, numbered by their smallest vertex.
        let mut vertex_component = vec![ComponentId::INVALID; nv];
        let mut component_count = 0usize;
        let mut stack = Vec::new();
        for v in 0..nv {
            if vertex_component[v].is_valid() || ring_offset[v] == ring_offset[v + 1] {
                continue;
            }
            let c = ComponentId::from(component_count);
            component_count += 1;
            vertex_component[v] = c;
            stack.push(v);
            while let Some(u) = stack.pop() {
                for k in ring_offset[u] as usize..ring_offset[u + 1] as usize {
                    let w = ring_vertex[k].idx();
                    if !vertex_component[w].is_valid() {
                        vertex_component[w] = c;
                        stack.push(w);
                    }
                }
            }
        }
        let face_component = triangles
            .iter()
            .map(|t| vertex_component[t[0] as usize])
            .collect();

        Ok(Connectivity {
            vertex_count: nv,
            triangles: triangles.to_vec(),
            edges,
            edge_faces,
            face_edges,
            ring_offset,
            ring_vertex,
            ring_face,
            ring_edge,
            boundary_vertex,
            boundary_loops,
            vertex_component,
            face_component,
            component_count,
        })
    }

    /// Number of vertices (referenced or not).
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }
    /// Number of triangles.
    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }
    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }
    /// Corners of face `f`.
    #[inline]
    pub fn face(&self, f: FaceId) -> [VertexId; 3] {
        let t = self.triangles[f.idx()];
        [VertexId(t[0]), VertexId(t[1]), VertexId(t[2])]
    }
    /// Endpoints of edge `e`, smaller first.
    #[inline]
    pub fn edge(&self, e: EdgeId) -> [VertexId; 2] {
        self.edges[e.idx()]
    }
    /// Faces on edge `e`; the second is `INVALID` on a boundary edge.
    #[inline]
    pub fn edge_faces(&self, e: EdgeId) -> [FaceId; 2] {
        self.edge_faces[e.idx()]
    }
    /// The face across edge `e` from face `f` (`e` an edge of `f`); `None`
    /// on a boundary edge.
    #[inline]
    pub fn face_across(&self, f: FaceId, e: EdgeId) -> Option<FaceId> {
        let [a, b] = self.edge_faces[e.idx()];
        debug_assert!(a == f || b == f, "edge {e} is not an edge of face {f}");
        let other = if a == f { b } else { a };
        other.is_valid().then_some(other)
    }
    /// Which corner of face `f` vertex `v` is: `face(f)[slot] == v`.
    #[inline]
    pub fn corner_slot(&self, f: FaceId, v: VertexId) -> Option<usize> {
        self.triangles[f.idx()].iter().position(|&x| x == v.0)
    }
    /// Which edge of face `f` edge `e` is: `face_edges(f)[slot] == e`.
    #[inline]
    pub fn edge_slot(&self, f: FaceId, e: EdgeId) -> Option<usize> {
        self.face_edges[f.idx()].iter().position(|&x| x == e)
    }
    /// Whether `e` lies in one face only.
    #[inline]
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        !self.edge_faces[e.idx()][1].is_valid()
    }
    /// Edges of face `f`: edge `i` joins corners `i` and `i + 1`.
    #[inline]
    pub fn face_edges(&self, f: FaceId) -> [EdgeId; 3] {
        self.face_edges[f.idx()]
    }
    /// Neighbours of `v` in cyclic order (fan order from one boundary
    /// neighbour to the other at a boundary vertex).
    #[inline]
    pub fn ring(&self, v: VertexId) -> &[VertexId] {
        &self.ring_vertex[self.ring_range(v)]
    }
    /// Faces around `v`: entry `k` lies between ring neighbours `k` and `k + 1`;
    /// the last entry is `INVALID` at a boundary vertex.
    #[inline]
    pub fn ring_faces(&self, v: VertexId) -> &[FaceId] {
        &self.ring_face[self.ring_range(v)]
    }
    /// Edges from `v` to its ring neighbours, in ring order.
    #[inline]
    pub fn ring_edges(&self, v: VertexId) -> &[EdgeId] {
        &self.ring_edge[self.ring_range(v)]
    }
    /// Position of `v`'s ring in the flat ring arrays.
    #[inline]
    pub fn ring_range(&self, v: VertexId) -> std::ops::Range<usize> {
        self.ring_offset[v.idx()] as usize..self.ring_offset[v.idx() + 1] as usize
    }
    /// Flat CSR offsets of the rings (`vertex_count + 1` entries).
    pub fn ring_offsets(&self) -> &[u32] {
        &self.ring_offset
    }
    /// All ring neighbours, flat (see [`Self::ring_offsets`]).
    pub fn ring_vertices_flat(&self) -> &[VertexId] {
        &self.ring_vertex
    }
    /// Whether `v` lies on the mesh boundary.
    #[inline]
    pub fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.boundary_vertex[v.idx()]
    }
    /// Whether `v` is in no triangle.
    #[inline]
    pub fn is_unreferenced(&self, v: VertexId) -> bool {
        self.ring_offset[v.idx()] == self.ring_offset[v.idx() + 1]
    }
    /// Boundary loops as cyclic vertex sequences.
    pub fn boundary_loops(&self) -> &[Vec<VertexId>] {
        &self.boundary_loops
    }
    /// Component of `v` (`INVALID` if unreferenced).
    #[inline]
    pub fn vertex_component(&self, v: VertexId) -> ComponentId {
        self.vertex_component[v.idx()]
    }
    /// Component of `f`.
    #[inline]
    pub fn face_component(&self, f: FaceId) -> ComponentId {
        self.face_component[f.idx()]
    }
    /// Number of connected components.
    pub fn component_count(&self) -> usize {
        self.component_count
    }
    /// The edge joining `a` and `b`, if any.
    pub fn find_edge(&self, a: VertexId, b: VertexId) -> Option<EdgeId> {
        let r = self.ring_range(a);
        self.ring_vertex[r.clone()]
            .iter()
            .position(|&x| x == b)
            .map(|k| self.ring_edge[r.start + k])
    }
}

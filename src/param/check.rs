//! The independent checker of a [`Remesh`]: from the input, the tiling's base
//! mesh and the remesh's outputs alone, never from the construction's
//! bookkeeping. No orientation is assumed anywhere, so it applies to
//! non-orientable and inconsistently oriented inputs alike.
//!
//! Checked:
//! - every input vertex in a triangle has a base point with barycentric
//!   coordinates in [0, 1]; the refined mesh starts with the input vertices,
//!   unmoved, and each refined vertex lies on the input triangle of every
//!   refined triangle around it;
//! - the parametrization is bijective: every refined triangle's corners lie
//!   in its base triangle (exactly: a corner in another base triangle may only
//!   have weight on shared base vertices), its parameter triangle has nonzero
//!   area, the two triangles on every edge inside one chart lie on opposite
//!   sides of it, an edge between two charts lies on their common base edge,
//!   a refined boundary edge on a boundary base edge, and the parameter
//!   triangles of each chart cover it once (their areas add up to its area);
//! - the remesh has `F_base · 4^level` triangles and the vertex count of the
//!   subdivided base mesh, each vertex at a distinct lattice point of the base
//!   mesh, on its input triangle, and where the parametrization maps its base
//!   point; and the same Euler characteristic, boundary loops, components and
//!   orientability as the input.

use super::Remesh;
use crate::ids::VertexId;
use crate::mesh::TriMesh;
use crate::tiling::Tiling;
use crate::topology;
use crate::validate::validate;
use glam::{DVec2, DVec3};
use std::collections::{HashMap, HashSet};

/// What [`check`] found.
#[derive(Debug, Default, Clone)]
pub struct CheckReport {
    /// Every failed check, as a sentence naming the element (at most 50).
    pub failures: Vec<String>,
    /// Number of failures (all of them, also those not kept).
    pub failure_count: usize,
    /// Refined triangles with a zero-area or folded parameter triangle.
    pub flipped: usize,
    /// Remesh vertices compared with the parametrization evaluated at their base point.
    pub evaluated: usize,
}

impl CheckReport {
    /// Whether every check passed.
    pub fn is_ok(&self) -> bool {
        self.failure_count == 0
    }
    fn fail(&mut self, msg: String) {
        self.failure_count += 1;
        if self.failures.len() < 50 {
            self.failures.push(msg);
        }
    }
}

impl std::fmt::Display for CheckReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_ok() {
            write!(f, "remesh checked: {} evaluations agree", self.evaluated)
        } else {
            write!(
                f,
                "remesh check failed ({} failures): {}",
                self.failure_count,
                self.failures.join("; ")
            )
        }
    }
}

/// Weights of a base point in base triangle `to` (`None` if it is not there).
fn weights_in(base: &TriMesh, face: u32, u: f64, v: f64, to: u32) -> Option<[f64; 3]> {
    let w = [1.0 - u - v, u, v];
    if face == to {
        return Some(w);
    }
    let src = base.triangles.get(face as usize)?;
    let dst = base.triangles.get(to as usize)?;
    let mut out = [0.0; 3];
    for k in 0..3 {
        if w[k] != 0.0 {
            match dst.iter().position(|&x| x == src[k]) {
                Some(j) => out[j] = w[k],
                // 1 - u - v of a point on an edge is 0 only up to rounding.
                None if w[k].abs() <= 1e-12 => {}
                None => return None,
            }
        }
    }
    Some(out)
}

fn on_triangle(m: &TriMesh, f: usize, p: DVec3, tol: f64) -> bool {
    f < m.triangles.len() && super::measure::point_triangle_distance(m, f, p) <= tol
}

/// Checks `r`, the remesh of `mesh` over `tiling`.
pub fn check(mesh: &TriMesh, tiling: &Tiling, r: &Remesh) -> CheckReport {
    let mut rep = CheckReport::default();
    let base = &tiling.base;
    let nb = base.triangles.len();
    let nv = mesh.positions.len();
    let Ok(conn_in) = validate(mesh) else {
        rep.fail("the input is not a valid mesh".into());
        return rep;
    };
    let Ok(conn_b) = validate(base) else {
        rep.fail("the base mesh is not a valid mesh".into());
        return rep;
    };
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in &mesh.positions {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let tol = 1e-9 * (hi - lo).length().max(1e-300);
    let rf = &r.refined;
    if r.vertex_base.len() != nv
        || rf.positions.len() < nv
        || rf.positions[..nv] != mesh.positions[..]
        || r.refined_vertex_base.len() != rf.positions.len()
        || r.refined_face_base.len() != rf.triangles.len()
        || r.refined_face_source.len() != rf.triangles.len()
        || r.vertex_base[..] != r.refined_vertex_base[..nv]
    {
        rep.fail(
            "the refined mesh's arrays disagree in size or do not start with the input vertices"
                .into(),
        );
        return rep;
    }
    // Base points of input (and refined) vertices.
    let valid_bp = |p: &super::BasePoint| {
        (p.face as usize) < nb
            && p.u.is_finite()
            && p.v.is_finite()
            && p.u >= -1e-12
            && p.v >= -1e-12
            && p.u + p.v <= 1.0 + 1e-12
    };
    for (i, p) in r.refined_vertex_base.iter().enumerate() {
        let unref = i < nv && conn_in.is_unreferenced(VertexId::from(i));
        if unref {
            if p.face != u32::MAX {
                rep.fail(format!("vertex {i} is in no triangle but has a base point"));
            }
        } else if !valid_bp(p) {
            rep.fail(format!(
                "{} vertex {i} has an invalid base point {p:?}",
                if i < nv { "input" } else { "refined" }
            ));
        }
    }
    if !rep.is_ok() {
        return rep;
    }
    let Ok(conn_r) = validate(rf) else {
        rep.fail("the refined mesh is not a valid manifold mesh".into());
        return rep;
    };
    // Parameter triangles.
    let nrt = rf.triangles.len();
    let mut uv = vec![[DVec2::ZERO; 3]; nrt];
    let mut area = vec![0.0f64; nb];
    for t in 0..nrt {
        let f = r.refined_face_base[t];
        let src = r.refined_face_source[t].idx();
        if f as usize >= nb {
            rep.fail(format!(
                "refined triangle {t} has base triangle {f}, out of range"
            ));
            continue;
        }
        for (c, &v) in rf.triangles[t].iter().enumerate() {
            let p = r.refined_vertex_base[v as usize];
            match weights_in(base, p.face, p.u, p.v, f) {
                Some(w) => uv[t][c] = DVec2::new(w[1], w[2]),
                None => rep.fail(format!(
                    "corner {v} of refined triangle {t} is not in its base triangle {f}"
                )),
            }
            if !on_triangle(mesh, src, rf.positions[v as usize], tol) {
                rep.fail(format!(
                    "corner {v} of refined triangle {t} is not on its input triangle {src}"
                ));
            }
        }
        let q = uv[t];
        let a = 0.5 * (q[1] - q[0]).perp_dot(q[2] - q[0]);
        if !(a.abs() > 0.0) {
            rep.flipped += 1;
            rep.fail(format!(
                "refined triangle {t} has a parameter triangle of zero area"
            ));
        }
        area[f as usize] += a.abs();
    }
    for (f, a) in area.iter().enumerate() {
        if (a - 0.5).abs() > 1e-9 {
            rep.fail(format!(
                "the parameter triangles of base triangle {f} cover an area of {a}, not 0.5 (overlap or gap)"
            ));
        }
    }
    // Edges.
    let corner_of = |t: usize, v: u32| rf.triangles[t].iter().position(|&x| x == v).unwrap_or(0);
    for e in 0..conn_r.edge_count() {
        let [a, b] = conn_r.edge(e.into());
        let [f1, f2] = conn_r.edge_faces(e.into());
        if !f2.is_valid() {
            // On a boundary base edge.
            let f = r.refined_face_base[f1.idx()] as usize;
            let t = f1.idx();
            let (wa, wb) = (uv[t][corner_of(t, a.0)], uv[t][corner_of(t, b.0)]);
            let w3 = |q: DVec2| [1.0 - q.x - q.y, q.x, q.y];
            let (xa, xb) = (w3(wa), w3(wb));
            let ok = (0..3).any(|k| {
                xa[k].abs() <= 1e-12 && xb[k].abs() <= 1e-12 && {
                    let bt = base.triangles[f];
                    let (p, q) = (bt[(k + 1) % 3], bt[(k + 2) % 3]);
                    conn_b
                        .find_edge(VertexId(p), VertexId(q))
                        .is_some_and(|be| conn_b.is_boundary_edge(be))
                }
            });
            if !ok {
                rep.fail(format!(
                    "refined boundary edge ({a}, {b}) does not lie on a boundary base edge"
                ));
            }
            continue;
        }
        let (t1, t2) = (f1.idx(), f2.idx());
        let (c1, c2) = (r.refined_face_base[t1], r.refined_face_base[t2]);
        if c1 == c2 {
            let (pa, pb) = (uv[t1][corner_of(t1, a.0)], uv[t1][corner_of(t1, b.0)]);
            let o1 = rf.triangles[t1]
                .iter()
                .find(|&&x| x != a.0 && x != b.0)
                .copied();
            let o2 = rf.triangles[t2]
                .iter()
                .find(|&&x| x != a.0 && x != b.0)
                .copied();
            let (Some(o1), Some(o2)) = (o1, o2) else {
                continue;
            };
            let (q1, q2) = (uv[t1][corner_of(t1, o1)], uv[t2][corner_of(t2, o2)]);
            let s1 = (pb - pa).perp_dot(q1 - pa);
            let s2 = (pb - pa).perp_dot(q2 - pa);
            if !(s1 * s2 < 0.0) {
                rep.flipped += 1;
                rep.fail(format!(
                    "refined triangles {t1} and {t2} fold over their common edge ({a}, {b}) in base triangle {c1}"
                ));
            }
        } else {
            // Both ends on the common base edge of the two charts.
            for v in [a, b] {
                let p = r.refined_vertex_base[v.idx()];
                let (w1, w2) = (
                    weights_in(base, p.face, p.u, p.v, c1),
                    weights_in(base, p.face, p.u, p.v, c2),
                );
                if w1.is_none() || w2.is_none() {
                    rep.fail(format!(
                        "vertex {v} on the edge between base triangles {c1} and {c2} is not on their common edge"
                    ));
                }
            }
        }
    }

    // The remesh.
    let n = 1u64 << r.level.min(31);
    let m = &r.mesh;
    let want_tris = nb as u64 * n * n;
    let want_verts = base.positions.len() as u64
        + conn_b.edge_count() as u64 * (n - 1)
        + nb as u64 * (n - 1) * n.saturating_sub(2) / 2;
    if m.triangles.len() as u64 != want_tris || m.positions.len() as u64 != want_verts {
        rep.fail(format!(
            "the remesh has {} vertices and {} triangles; level {} over {} base triangles needs {want_verts} and {want_tris}",
            m.positions.len(),
            m.triangles.len(),
            r.level,
            nb
        ));
        return rep;
    }
    if r.mesh_vertex_base.len() != m.positions.len()
        || r.mesh_vertex_source.len() != m.positions.len()
    {
        rep.fail("the remesh's per-vertex arrays disagree in size".into());
        return rep;
    }
    match validate(m) {
        Err(e) => rep.fail(format!("the remesh is not a valid manifold mesh: {e}")),
        Ok(cm) => {
            let mut a = topology::components(&conn_in);
            let mut b = topology::components(&cm);
            a.sort_unstable();
            b.sort_unstable();
            if a != b {
                rep.fail(format!(
                    "the remesh's topology {b:?} differs from the input's {a:?}"
                ));
            }
            if let Some(v) = (0..m.positions.len()).find(|&v| cm.is_unreferenced(VertexId::from(v)))
            {
                rep.fail(format!("remesh vertex {v} is in no triangle"));
            }
        }
    }
    let mut keys: HashSet<Vec<(u32, u64)>> = HashSet::with_capacity(m.positions.len());
    for (i, p) in r.mesh_vertex_base.iter().enumerate() {
        if !valid_bp(p) {
            rep.fail(format!("remesh vertex {i} has an invalid base point {p:?}"));
            continue;
        }
        let w = [1.0 - p.u - p.v, p.u, p.v];
        let mut key = Vec::with_capacity(3);
        let mut on_lattice = true;
        for k in 0..3 {
            let x = w[k] * n as f64;
            let xr = x.round();
            if (x - xr).abs() > 1e-6 {
                on_lattice = false;
            }
            if xr != 0.0 {
                key.push((base.triangles[p.face as usize][k], xr as u64));
            }
        }
        key.sort_unstable();
        if !on_lattice {
            rep.fail(format!(
                "remesh vertex {i} is not a lattice point of level {}",
                r.level
            ));
        } else if !keys.insert(key) {
            rep.fail(format!(
                "remesh vertex {i} repeats the base point of another vertex (not welded)"
            ));
        }
        let src = r.mesh_vertex_source[i].idx();
        if !on_triangle(mesh, src, m.positions[i], tol) {
            rep.fail(format!(
                "remesh vertex {i} is not on its input triangle {src}"
            ));
        }
    }
    // The remesh samples the parametrization: evaluate it at each vertex's
    // base point by brute force over the chart (a subset when that is costly).
    let mut by_chart: HashMap<u32, Vec<usize>> = HashMap::new();
    for (t, &f) in r.refined_face_base.iter().enumerate() {
        by_chart.entry(f).or_default().push(t);
    }
    let work: usize = r
        .mesh_vertex_base
        .iter()
        .map(|p| by_chart.get(&p.face).map_or(0, |v| v.len()))
        .sum();
    let stride = (work / 20_000_000).max(1);
    for (i, p) in r.mesh_vertex_base.iter().enumerate().step_by(stride) {
        let Some(tris) = by_chart.get(&p.face) else {
            continue;
        };
        let q = DVec2::new(p.u, p.v);
        let mut best: Option<(f64, [f64; 3], usize)> = None;
        for &t in tris {
            let s = uv[t];
            let d = (s[1] - s[0]).perp_dot(s[2] - s[0]);
            let l1 = (q - s[0]).perp_dot(s[2] - s[0]) / d;
            let l2 = (s[1] - s[0]).perp_dot(q - s[0]) / d;
            let b = [1.0 - l1 - l2, l1, l2];
            let mn = b[0].min(b[1]).min(b[2]);
            if mn.is_finite() && best.is_none_or(|x| mn > x.0) {
                best = Some((mn, b, t));
            }
        }
        let Some((mn, b, t)) = best else { continue };
        rep.evaluated += 1;
        if mn < -1e-6 {
            rep.fail(format!(
                "remesh vertex {i}'s base point is in no parameter triangle"
            ));
            continue;
        }
        let c = rf.triangles[t].map(|v| rf.positions[v as usize]);
        let want = c[0] * b[0] + c[1] * b[1] + c[2] * b[2];
        if (want - m.positions[i]).length() > 1e-6 * (hi - lo).length().max(1e-300) {
            rep.fail(format!(
                "remesh vertex {i} is not where the parametrization maps its base point"
            ));
        }
    }
    rep
}

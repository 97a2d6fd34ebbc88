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
use crate::connectivity::Connectivity;
use crate::ids::{FaceId, VertexId};
use crate::mesh::TriMesh;
use crate::tiling::Tiling;
use crate::topology;
use crate::validate::validate;
use glam::{DVec2, DVec3};
use std::collections::{HashMap, HashSet};
use std::ops::ControlFlow;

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
    // A check that stops early has reported why.
    let _ = run_checks(mesh, tiling, r, &mut rep);
    rep
}

/// The checks in order; stops where the later ones could not run.
fn run_checks(
    mesh: &TriMesh,
    tiling: &Tiling,
    r: &Remesh,
    rep: &mut CheckReport,
) -> ControlFlow<()> {
    let cx = Checker::new(mesh, tiling, r, rep)?;
    cx.refined_arrays(rep)?;
    cx.base_points(rep)?;
    let Ok(conn_r) = validate(&r.refined) else {
        rep.fail("the refined mesh is not a valid manifold mesh".into());
        return ControlFlow::Break(());
    };
    let uv = cx.parameter_triangles(rep);
    cx.edges(&conn_r, &uv, rep);
    cx.remesh_counts(rep)?;
    cx.remesh_topology(rep);
    cx.remesh_vertices(rep);
    cx.remesh_samples_parametrization(&uv, rep);
    ControlFlow::Continue(())
}

/// What every check reads: the input, the base mesh, the result, their
/// connectivities and the tolerances.
struct Checker<'a> {
    mesh: &'a TriMesh,
    base: &'a TriMesh,
    r: &'a Remesh,
    conn_in: Connectivity,
    conn_b: Connectivity,
    /// The input's bounding-box diagonal (at least 1e-300).
    diag: f64,
    /// Distance from an input triangle that counts as on it.
    tol: f64,
}

/// The parameter triangle of every refined triangle in its base triangle
/// (u, v per corner).
type ParamTriangles = Vec<[DVec2; 3]>;

/// Whether a base point is in a base triangle, up to rounding.
fn valid_bp(p: &super::BasePoint, nb: usize) -> bool {
    (p.face as usize) < nb
        && p.u.is_finite()
        && p.v.is_finite()
        && p.u >= -1e-12
        && p.v >= -1e-12
        && p.u + p.v <= 1.0 + 1e-12
}

impl<'a> Checker<'a> {
    /// The input and the base mesh must be valid meshes.
    fn new(
        mesh: &'a TriMesh,
        tiling: &'a Tiling,
        r: &'a Remesh,
        rep: &mut CheckReport,
    ) -> ControlFlow<(), Checker<'a>> {
        let base = &tiling.base;
        let Ok(conn_in) = validate(mesh) else {
            rep.fail("the input is not a valid mesh".into());
            return ControlFlow::Break(());
        };
        let Ok(conn_b) = validate(base) else {
            rep.fail("the base mesh is not a valid mesh".into());
            return ControlFlow::Break(());
        };
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for p in &mesh.positions {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let diag = (hi - lo).length().max(1e-300);
        ControlFlow::Continue(Checker {
            mesh,
            base,
            r,
            conn_in,
            conn_b,
            diag,
            tol: 1e-9 * diag,
        })
    }

    fn nb(&self) -> usize {
        self.base.triangles.len()
    }

    /// The refined mesh's arrays agree in size and start with the input
    /// vertices, unmoved.
    fn refined_arrays(&self, rep: &mut CheckReport) -> ControlFlow<()> {
        let (r, rf, nv) = (self.r, &self.r.refined, self.mesh.positions.len());
        if r.vertex_base.len() != nv
            || rf.positions.len() < nv
            || rf.positions[..nv] != self.mesh.positions[..]
            || r.refined_vertex_base.len() != rf.positions.len()
            || r.refined_face_base.len() != rf.triangles.len()
            || r.refined_face_source.len() != rf.triangles.len()
            || r.vertex_base[..] != r.refined_vertex_base[..nv]
        {
            rep.fail(
                "the refined mesh's arrays disagree in size or do not start with the input vertices"
                    .into(),
            );
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }

    /// Every input vertex in a triangle, and every refined vertex, has a
    /// valid base point; the others none.
    fn base_points(&self, rep: &mut CheckReport) -> ControlFlow<()> {
        let nv = self.mesh.positions.len();
        for (i, p) in self.r.refined_vertex_base.iter().enumerate() {
            let unref = i < nv && self.conn_in.is_unreferenced(VertexId::from(i));
            if unref {
                if p.face != u32::MAX {
                    rep.fail(format!("vertex {i} is in no triangle but has a base point"));
                }
            } else if !valid_bp(p, self.nb()) {
                rep.fail(format!(
                    "{} vertex {i} has an invalid base point {p:?}",
                    if i < nv { "input" } else { "refined" }
                ));
            }
        }
        if rep.is_ok() {
            ControlFlow::Continue(())
        } else {
            ControlFlow::Break(())
        }
    }

    /// The parameter triangles: corners in their base triangle and on their
    /// input triangle, nonzero areas, adding up to each base triangle's.
    fn parameter_triangles(&self, rep: &mut CheckReport) -> ParamTriangles {
        let (r, rf, nb) = (self.r, &self.r.refined, self.nb());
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
                match weights_in(self.base, p.face, p.u, p.v, f) {
                    Some(w) => uv[t][c] = DVec2::new(w[1], w[2]),
                    None => rep.fail(format!(
                        "corner {v} of refined triangle {t} is not in its base triangle {f}"
                    )),
                }
                if !on_triangle(self.mesh, src, rf.positions[v as usize], self.tol) {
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
        uv
    }

    /// The parameter of corner `v` of refined triangle `t`, or a failure if
    /// `v` is not a corner of it.
    fn corner_uv(
        &self,
        uv: &ParamTriangles,
        t: usize,
        v: u32,
        rep: &mut CheckReport,
    ) -> Option<DVec2> {
        match self.r.refined.corner_slot(FaceId::from(t), VertexId(v)) {
            Some(k) => Some(uv[t][k]),
            None => {
                rep.fail(format!(
                    "refined triangle {t} does not have corner {v} of its edge"
                ));
                None
            }
        }
    }

    /// Every refined edge: on a boundary base edge if on the boundary, no
    /// fold inside a chart, on the common base edge between two charts.
    fn edges(&self, conn_r: &Connectivity, uv: &ParamTriangles, rep: &mut CheckReport) {
        for e in 0..conn_r.edge_count() {
            let ends = conn_r.edge(e.into());
            let [f1, f2] = conn_r.edge_faces(e.into());
            if !f2.is_valid() {
                self.boundary_edge(ends, f1.idx(), uv, rep);
                continue;
            }
            let (t1, t2) = (f1.idx(), f2.idx());
            if self.r.refined_face_base[t1] == self.r.refined_face_base[t2] {
                self.chart_edge(ends, [t1, t2], uv, rep);
            } else {
                self.seam_edge(ends, [t1, t2], rep);
            }
        }
    }

    /// A refined boundary edge of triangle `t` lies on a boundary base edge.
    fn boundary_edge(
        &self,
        [a, b]: [VertexId; 2],
        t: usize,
        uv: &ParamTriangles,
        rep: &mut CheckReport,
    ) {
        let f = self.r.refined_face_base[t] as usize;
        let (Some(wa), Some(wb)) = (
            self.corner_uv(uv, t, a.0, rep),
            self.corner_uv(uv, t, b.0, rep),
        ) else {
            return;
        };
        let w3 = |q: DVec2| [1.0 - q.x - q.y, q.x, q.y];
        let (xa, xb) = (w3(wa), w3(wb));
        let ok = (0..3).any(|k| {
            xa[k].abs() <= 1e-12 && xb[k].abs() <= 1e-12 && {
                let bt = self.base.triangles[f];
                let (p, q) = (bt[(k + 1) % 3], bt[(k + 2) % 3]);
                self.conn_b
                    .find_edge(VertexId(p), VertexId(q))
                    .is_some_and(|be| self.conn_b.is_boundary_edge(be))
            }
        });
        if !ok {
            rep.fail(format!(
                "refined boundary edge ({a}, {b}) does not lie on a boundary base edge"
            ));
        }
    }

    /// The two triangles on an edge inside one chart lie on opposite sides of it.
    fn chart_edge(
        &self,
        [a, b]: [VertexId; 2],
        [t1, t2]: [usize; 2],
        uv: &ParamTriangles,
        rep: &mut CheckReport,
    ) {
        let rf = &self.r.refined;
        let c1 = self.r.refined_face_base[t1];
        let (Some(pa), Some(pb)) = (
            self.corner_uv(uv, t1, a.0, rep),
            self.corner_uv(uv, t1, b.0, rep),
        ) else {
            return;
        };
        let opposite = |t: usize| {
            rf.triangles[t]
                .iter()
                .find(|&&x| x != a.0 && x != b.0)
                .copied()
        };
        let (Some(o1), Some(o2)) = (opposite(t1), opposite(t2)) else {
            rep.fail(format!(
                "refined triangles {t1} and {t2} have no corner off their common edge ({a}, {b})"
            ));
            return;
        };
        let (Some(q1), Some(q2)) = (
            self.corner_uv(uv, t1, o1, rep),
            self.corner_uv(uv, t2, o2, rep),
        ) else {
            return;
        };
        let s1 = (pb - pa).perp_dot(q1 - pa);
        let s2 = (pb - pa).perp_dot(q2 - pa);
        if !(s1 * s2 < 0.0) {
            rep.flipped += 1;
            rep.fail(format!(
                "refined triangles {t1} and {t2} fold over their common edge ({a}, {b}) in base triangle {c1}"
            ));
        }
    }

    /// Both ends of an edge between two charts lie on their common base edge.
    fn seam_edge(&self, ends: [VertexId; 2], [t1, t2]: [usize; 2], rep: &mut CheckReport) {
        let (c1, c2) = (self.r.refined_face_base[t1], self.r.refined_face_base[t2]);
        for v in ends {
            let p = self.r.refined_vertex_base[v.idx()];
            let (w1, w2) = (
                weights_in(self.base, p.face, p.u, p.v, c1),
                weights_in(self.base, p.face, p.u, p.v, c2),
            );
            if w1.is_none() || w2.is_none() {
                rep.fail(format!(
                    "vertex {v} on the edge between base triangles {c1} and {c2} is not on their common edge"
                ));
            }
        }
    }

    /// Points per base edge at the remesh's level, plus one.
    fn lattice(&self) -> u64 {
        1u64 << self.r.level.min(31)
    }

    /// The remesh has the subdivided base mesh's counts and per-vertex arrays.
    fn remesh_counts(&self, rep: &mut CheckReport) -> ControlFlow<()> {
        let (n, m, nb) = (self.lattice(), &self.r.mesh, self.nb());
        let want_tris = nb as u64 * n * n;
        let want_verts = self.base.positions.len() as u64
            + self.conn_b.edge_count() as u64 * (n - 1)
            + nb as u64 * (n - 1) * n.saturating_sub(2) / 2;
        if m.triangles.len() as u64 != want_tris || m.positions.len() as u64 != want_verts {
            rep.fail(format!(
                "the remesh has {} vertices and {} triangles; level {} over {} base triangles needs {want_verts} and {want_tris}",
                m.positions.len(),
                m.triangles.len(),
                self.r.level,
                nb
            ));
            return ControlFlow::Break(());
        }
        if self.r.mesh_vertex_base.len() != m.positions.len()
            || self.r.mesh_vertex_source.len() != m.positions.len()
        {
            rep.fail("the remesh's per-vertex arrays disagree in size".into());
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }

    /// The remesh is a valid mesh of the input's topology, every vertex in a
    /// triangle.
    fn remesh_topology(&self, rep: &mut CheckReport) {
        let m = &self.r.mesh;
        match validate(m) {
            Err(e) => rep.fail(format!("the remesh is not a valid manifold mesh: {e}")),
            Ok(cm) => {
                let mut a = topology::components(&self.conn_in);
                let mut b = topology::components(&cm);
                a.sort_unstable();
                b.sort_unstable();
                if a != b {
                    rep.fail(format!(
                        "the remesh's topology {b:?} differs from the input's {a:?}"
                    ));
                }
                if let Some(v) =
                    (0..m.positions.len()).find(|&v| cm.is_unreferenced(VertexId::from(v)))
                {
                    rep.fail(format!("remesh vertex {v} is in no triangle"));
                }
            }
        }
    }

    /// Every remesh vertex at a distinct lattice point of the base mesh and
    /// on its input triangle.
    fn remesh_vertices(&self, rep: &mut CheckReport) {
        let (r, m, n) = (self.r, &self.r.mesh, self.lattice());
        let mut keys: HashSet<Vec<(u32, u64)>> = HashSet::with_capacity(m.positions.len());
        for (i, p) in r.mesh_vertex_base.iter().enumerate() {
            if !valid_bp(p, self.nb()) {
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
                    key.push((self.base.triangles[p.face as usize][k], xr as u64));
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
            if !on_triangle(self.mesh, src, m.positions[i], self.tol) {
                rep.fail(format!(
                    "remesh vertex {i} is not on its input triangle {src}"
                ));
            }
        }
    }

    /// The remesh samples the parametrization: evaluate it at each vertex's
    /// base point by brute force over the chart (a subset when that is costly).
    fn remesh_samples_parametrization(&self, uv: &ParamTriangles, rep: &mut CheckReport) {
        let (r, rf, m) = (self.r, &self.r.refined, &self.r.mesh);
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
            let Some(Located {
                min: mn,
                bary: b,
                tri: t,
            }) = locate(uv, tris, DVec2::new(p.u, p.v))
            else {
                continue;
            };
            rep.evaluated += 1;
            if mn < -1e-6 {
                rep.fail(format!(
                    "remesh vertex {i}'s base point is in no parameter triangle"
                ));
                continue;
            }
            let c = rf.triangles[t].map(|v| rf.positions[v as usize]);
            let want = c[0] * b[0] + c[1] * b[1] + c[2] * b[2];
            if (want - m.positions[i]).length() > 1e-6 * self.diag {
                rep.fail(format!(
                    "remesh vertex {i} is not where the parametrization maps its base point"
                ));
            }
        }
    }
}

/// Where a point is among parameter triangles.
struct Located {
    /// Its smallest barycentric coordinate (negative: outside).
    min: f64,
    /// Its barycentric coordinates in `tri`.
    bary: [f64; 3],
    /// The refined triangle it is least outside of.
    tri: usize,
}

/// Locates `q` among the parameter triangles `tris` (`None` if none gives
/// finite coordinates).
fn locate(uv: &ParamTriangles, tris: &[usize], q: DVec2) -> Option<Located> {
    let mut best: Option<Located> = None;
    for &t in tris {
        let s = uv[t];
        let d = (s[1] - s[0]).perp_dot(s[2] - s[0]);
        let l1 = (q - s[0]).perp_dot(s[2] - s[0]) / d;
        let l2 = (s[1] - s[0]).perp_dot(q - s[0]) / d;
        let b = [1.0 - l1 - l2, l1, l2];
        let mn = b[0].min(b[1]).min(b[2]);
        if mn.is_finite() && best.as_ref().is_none_or(|x| mn > x.min) {
            best = Some(Located {
                min: mn,
                bary: b,
                tri: t,
            });
        }
    }
    best
}

//! Smoothing across base edges: each interior base edge's two regions (a
//! "diamond") solved again as one, so that the curve of the base edge moves
//! too.
//!
//! The per-region re-solve ([`super::chart::smooth_regions`]) keeps every
//! base edge where the sector maps put it: on Eck's curve seed → cut → seed,
//! its points spread by arc length. At low levels most remesh vertices lie on
//! base edges (at level 2, 9 of a base triangle's 15 lattice points), so the
//! curves decide much of the remesh. Here the two base triangles beside an
//! edge, realised as a rhombus (two equilateral triangles), are one convex
//! domain; its outer border (the other four base edges) is kept and
//! everything inside, the old curve included, is solved again with the same
//! stretch-minimising convex-combination weights. The new curve is the
//! rhombus' diagonal: the refined triangles it crosses are split along it
//! (each new vertex on a refined edge, so on an input triangle), and each
//! piece is charted in the base triangle on its side.
//!
//! Fold-free for the same reason as the region solves: a convex combination
//! onto a convex polygon (no interior edge joins two points of one side: the
//! two regions had none, and the old curve is inside now), each triangle's
//! orientation checked against the previous map, and the pieces of a
//! triangle cut by a straight line keep its orientation. Should rounding
//! break any of this, in the solve or in the pieces' base coordinates, the
//! diamond keeps its previous map. Continuity is kept: the outer border is
//! untouched and the new curve's points get one base point, on the edge.

use super::chart::{self, Refined};
use super::{Bp, RemeshError};
use crate::connectivity::Connectivity;
use crate::ids::FaceId;
use crate::mesh::TriMesh;
use glam::{DVec2, DVec3};
use std::collections::HashMap;

/// Re-solves every interior base edge's diamond once, in edge order;
/// returns how many kept their previous map (a solve or a piece that would
/// fold in rounding, or no gain in stretch).
pub(crate) fn smooth_diamonds(
    base: &TriMesh,
    conn_b: &Connectivity,
    r: &mut Refined,
) -> Result<usize, RemeshError> {
    let mut per_face: Vec<Vec<u32>> = vec![Vec::new(); base.triangles.len()];
    for (t, &f) in r.tri_base.iter().enumerate() {
        per_face[f as usize].push(t as u32);
    }
    let mut slot: Vec<u32> = Vec::new();
    let mut kept = 0;
    for e in 0..conn_b.edge_count() {
        let [f1, f2] = conn_b.edge_faces(e.into());
        if !f1.is_valid() || !f2.is_valid() {
            continue;
        }
        let [a, b] = conn_b.edge(e.into()).map(|v| v.0);
        let d = Diamond::new(base, [a, b], [f1.0, f2.0])?;
        let tris: Vec<u32> = per_face[f1.idx()]
            .iter()
            .chain(&per_face[f2.idx()])
            .copied()
            .collect();
        slot.resize(r.positions.len(), u32::MAX);
        let region = chart::gather_region(r, &tris, &mut slot);
        let uv = d.images(base, r, &region)?;
        let (unknown, ni) = chart::number_unknowns(&region.fixed);
        if ni == 0 {
            continue;
        }
        let solved = chart::solve_region(r, &region, &uv, &unknown, ni);
        let Some(q) = solved.filter(|q| q != &uv) else {
            kept += 1;
            continue;
        };
        let Some(cut) = d.cut(base, r, &region, &tris, &uv, &q, &unknown) else {
            kept += 1;
            continue;
        };
        cut.apply(r, &region, &tris, &unknown, [f1.0, f2.0], &mut per_face);
    }
    Ok(kept)
}

/// Rhombus points this close to the diagonal, relative to the triangles'
/// height, are put on it.
const SNAP: f64 = 1e-9;

/// An interior base edge (A, B) and its two triangles, f1 = (A, B, C) above
/// and f2 = (A, B, D) below, realised as the rhombus A = (0, 0), B = (1, 0),
/// C = (1/2, h), D = (1/2, −h).
struct Diamond {
    ends: [u32; 2],
    faces: [u32; 2],
    /// Per face and corner slot, the corner's place in the rhombus.
    corner: [[DVec2; 3]; 2],
    /// Per face, the sign of the map from the rhombus to the face's (u, v).
    uv_sign: [f64; 2],
}

impl Diamond {
    fn new(base: &TriMesh, ends: [u32; 2], faces: [u32; 2]) -> Result<Diamond, RemeshError> {
        let h = chart::equilateral_height();
        let mut corner = [[DVec2::ZERO; 3]; 2];
        let mut uv_sign = [0.0; 2];
        for (fi, &f) in faces.iter().enumerate() {
            let apex = DVec2::new(0.5, if fi == 0 { h } else { -h });
            let t = base.triangles[f as usize];
            if !t.contains(&ends[0]) || !t.contains(&ends[1]) {
                return Err(RemeshError::Internal(format!(
                    "base triangle {f} does not hold its edge ({}, {})",
                    ends[0], ends[1]
                )));
            }
            for k in 0..3 {
                corner[fi][k] = if t[k] == ends[0] {
                    DVec2::ZERO
                } else if t[k] == ends[1] {
                    DVec2::X
                } else {
                    apex
                };
            }
            // (u, v) of the corners are (0, 0), (1, 0), (0, 1) in slot order.
            let c = corner[fi];
            uv_sign[fi] = chart::orient(c[0], c[1], c[2]).signum();
        }
        Ok(Diamond {
            ends,
            faces,
            corner,
            uv_sign,
        })
    }

    /// The place in the rhombus of a point given in face `fi`'s weights.
    fn at(&self, fi: usize, w: [f64; 3]) -> DVec2 {
        let c = self.corner[fi];
        c[0] * w[0] + c[1] * w[1] + c[2] * w[2]
    }

    /// The region's vertices in the rhombus, each through the face it is
    /// charted in (the upper one for points of both).
    fn images(
        &self,
        base: &TriMesh,
        r: &Refined,
        region: &chart::Region,
    ) -> Result<Vec<DVec2>, RemeshError> {
        region
            .verts
            .iter()
            .map(|&v| {
                let p = r.vparam[v as usize];
                let first = usize::from(p.face == self.faces[1]);
                [first, 1 - first]
                    .into_iter()
                    .find_map(|fi| chart::express(base, p, self.faces[fi]).map(|w| self.at(fi, w)))
                    .ok_or_else(|| {
                        RemeshError::Internal(format!(
                            "refined vertex {v} is in neither base triangle {} nor {}",
                            self.faces[0], self.faces[1]
                        ))
                    })
            })
            .collect()
    }

    /// The base point of the rhombus point `q`: in the upper face if `q` is
    /// on or above the diagonal (on the edge exactly when `q.y` is 0), else
    /// in the lower one.
    fn base_point(&self, base: &TriMesh, q: DVec2) -> Bp {
        let fi = usize::from(q.y < 0.0);
        let h = chart::equilateral_height();
        let apex = (q.y.abs() / h).min(1.0);
        let wb = (q.x - 0.5 * apex).clamp(0.0, 1.0 - apex);
        let wa = (1.0 - wb - apex).max(0.0);
        let f = self.faces[fi];
        let t = base.triangles[f as usize];
        let w = t.map(|x| {
            if x == self.ends[0] {
                wa
            } else if x == self.ends[1] {
                wb
            } else {
                apex
            }
        });
        Bp { face: f, w }
    }

    /// The region after solve `q`, cut along the diagonal; `None` if a piece
    /// would not keep its triangle's orientation (in the rhombus or in its
    /// base triangle's coordinates).
    #[allow(clippy::too_many_arguments)]
    fn cut(
        &self,
        base: &TriMesh,
        r: &Refined,
        region: &chart::Region,
        tris: &[u32],
        uv: &[DVec2],
        q: &[DVec2],
        unknown: &[u32],
    ) -> Option<Cut> {
        let nl = region.verts.len();
        let mut q = q.to_vec();
        // A point the solve puts on the diagonal in exact arithmetic comes
        // out a rounding error off it (symmetric inputs): on it, so that no
        // sliver piece is cut off next to it (the pieces are checked below).
        let on_diagonal = SNAP * chart::equilateral_height();
        for (i, p) in q.iter_mut().enumerate() {
            if unknown[i] != u32::MAX && p.y.abs() <= on_diagonal {
                p.y = 0.0;
            }
        }
        let mut cut = Cut {
            q,
            p3: Vec::new(),
            pieces: Vec::with_capacity(tris.len() + tris.len() / 4),
            piece_face: Vec::new(),
            bp: Vec::new(),
        };
        let mut crossing: HashMap<(u32, u32), u32> = HashMap::new();
        let side = |y: f64| {
            if y > 0.0 {
                1i8
            } else if y < 0.0 {
                -1
            } else {
                0
            }
        };
        for (ti, t) in region.tris.iter().enumerate() {
            let s = t.map(|v| side(cut.q[v as usize].y));
            let sign = chart::orient(uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
            let push = |c: &mut Cut, p: [u32; 3]| c.pieces.push((ti as u32, p, sign));
            if !(s.contains(&1) && s.contains(&-1)) {
                push(&mut cut, *t);
                continue;
            }
            let mut cross = |c: &mut Cut, u: u32, w: u32| -> Option<u32> {
                let key = (u.min(w), u.max(w));
                // An edge of the outer border is never crossed (its ends lie
                // on one side); were it, its other triangle would not be split.
                if unknown[key.0 as usize] == u32::MAX && unknown[key.1 as usize] == u32::MAX {
                    return None;
                }
                Some(*crossing.entry(key).or_insert_with(|| {
                    let (u, w) = (key.0 as usize, key.1 as usize);
                    let (qu, qw) = (c.q[u], c.q[w]);
                    let lam = qu.y / (qu.y - qw.y);
                    let id = (nl + c.p3.len()) as u32;
                    let p = |v: usize| r.positions[region.verts[v] as usize];
                    c.p3.push(p(u).lerp(p(w), lam));
                    c.q.push(DVec2::new(qu.x + lam * (qw.x - qu.x), 0.0));
                    id
                }))
            };
            // Rotate (keeping the cyclic order) to the corner on the diagonal,
            // or else to the one alone on its side.
            let k = (0..3)
                .find(|&k| s[k] == 0)
                .or_else(|| (0..3).find(|&k| s[(k + 1) % 3] == s[(k + 2) % 3]))
                .expect("a triangle with corners on both sides has a lone one");
            let [x, y, z] = [t[k], t[(k + 1) % 3], t[(k + 2) % 3]];
            if s[k] == 0 {
                let m = cross(&mut cut, y, z)?;
                push(&mut cut, [x, y, m]);
                push(&mut cut, [x, m, z]);
            } else {
                let (m1, m2) = (cross(&mut cut, x, y)?, cross(&mut cut, x, z)?);
                push(&mut cut, [x, m1, m2]);
                // The quad (m1, y, z, m2) is convex: the better of its diagonals.
                let area = |p: [u32; 3]| {
                    sign.signum()
                        * chart::orient(
                            cut.q[p[0] as usize],
                            cut.q[p[1] as usize],
                            cut.q[p[2] as usize],
                        )
                };
                let (d1, d2) = ([[m1, y, z], [m1, z, m2]], [[m1, y, m2], [y, z, m2]]);
                let worst = |d: &[[u32; 3]; 2]| area(d[0]).min(area(d[1]));
                for p in if worst(&d1) >= worst(&d2) { d1 } else { d2 } {
                    push(&mut cut, p);
                }
            }
        }
        // Every piece keeps its triangle's orientation, in the rhombus and in
        // the (u, v) of the base triangle it goes to.
        cut.bp = (0..cut.q.len())
            .map(|i| {
                if i < nl && unknown[i] == u32::MAX {
                    r.vparam[region.verts[i] as usize]
                } else {
                    self.base_point(base, cut.q[i])
                }
            })
            .collect();
        let mut piece_face = Vec::with_capacity(cut.pieces.len());
        for &(_, p, sign) in &cut.pieces {
            let fi = cut.face_of(&p)?;
            let in_rhombus = chart::orient(
                cut.q[p[0] as usize],
                cut.q[p[1] as usize],
                cut.q[p[2] as usize],
            );
            let w = p.map(|v| chart::express(base, cut.bp[v as usize], self.faces[fi]));
            let [Some(w0), Some(w1), Some(w2)] = w else {
                return None;
            };
            let in_uv = chart::orient(
                DVec2::new(w0[1], w0[2]),
                DVec2::new(w1[1], w1[2]),
                DVec2::new(w2[1], w2[2]),
            );
            if !(in_rhombus * sign > 0.0 && in_uv * sign * self.uv_sign[fi] > 0.0) {
                return None;
            }
            piece_face.push(fi);
        }
        cut.piece_face = piece_face;
        Some(cut)
    }
}

/// A diamond's new map: positions in the rhombus, the new vertices on the
/// diagonal (after the region's), the triangles' pieces.
struct Cut {
    /// Rhombus positions of the region's vertices, then of the new ones.
    q: Vec<DVec2>,
    /// Surface positions of the new vertices.
    p3: Vec<DVec3>,
    /// Per piece: the region triangle it comes from, its corners, that
    /// triangle's orientation in the previous map.
    pieces: Vec<(u32, [u32; 3], f64)>,
    /// Per piece, its base triangle: 0 above the diagonal, 1 below (set once
    /// the pieces are checked).
    piece_face: Vec<usize>,
    /// Base points of every vertex.
    bp: Vec<Bp>,
}

impl Cut {
    /// 0 for a piece on or above the diagonal, 1 below; `None` for a piece
    /// with corners on both sides or all on it.
    fn face_of(&self, p: &[u32; 3]) -> Option<usize> {
        let above = p.iter().any(|&v| self.q[v as usize].y > 0.0);
        let below = p.iter().any(|&v| self.q[v as usize].y < 0.0);
        match (above, below) {
            (true, false) => Some(0),
            (false, true) => Some(1),
            _ => None,
        }
    }

    /// Writes the new map into the refined mesh: moved vertices' base
    /// points, the new vertices, each triangle's first piece in its place and
    /// the others appended (same input triangle), and the two faces' lists.
    fn apply(
        self,
        r: &mut Refined,
        region: &chart::Region,
        tris: &[u32],
        unknown: &[u32],
        faces: [u32; 2],
        per_face: &mut [Vec<u32>],
    ) {
        let nl = region.verts.len();
        let mut gid: Vec<u32> = region.verts.clone();
        for (i, &v) in region.verts.iter().enumerate() {
            if unknown[i] != u32::MAX {
                r.vparam[v as usize] = self.bp[i];
            }
        }
        for (i, p) in self.p3.iter().enumerate() {
            gid.push(r.positions.len() as u32);
            r.positions.push(*p);
            r.vparam.push(self.bp[nl + i]);
        }
        for f in faces {
            per_face[f as usize].clear();
        }
        let mut first = vec![true; tris.len()];
        for (&(ti, p, _), &fi) in self.pieces.iter().zip(&self.piece_face) {
            let g = p.map(|v| gid[v as usize]);
            let parent = tris[ti as usize] as usize;
            let id = if std::mem::take(&mut first[ti as usize]) {
                r.triangles[parent] = g;
                r.tri_base[parent] = faces[fi];
                parent as u32
            } else {
                let src: FaceId = r.tri_source[parent];
                r.triangles.push(g);
                r.tri_base.push(faces[fi]);
                r.tri_source.push(src);
                (r.triangles.len() - 1) as u32
            };
            per_face[faces[fi] as usize].push(id);
        }
    }
}

//! One tile's chart: the tile (a disk of the retriangulated mesh) mapped onto a
//! convex polygon, cut along straight spokes from its seed to its corners, and
//! each sector mapped affinely onto its part of a base triangle.
//!
//! See the module documentation of [`super`] for the construction and why it
//! is fold-free.

use super::{Bp, RemeshError};
use crate::connectivity::Connectivity;
use crate::ids::{FaceId, TileId, VertexId};
use crate::mesh::TriMesh;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::Mat;
use glam::{DVec2, DVec3};
use std::collections::HashMap;

/// What every tile needs from the whole tiling.
pub(crate) struct Global<'a> {
    pub retri: &'a TriMesh,
    pub conn: &'a Connectivity,
    pub rtile: &'a [TileId],
    pub rsrc: &'a [FaceId],
    /// Per retriangulated vertex: the base triangle whose triple point it is, or `u32::MAX`.
    pub triple_face: Vec<u32>,
    pub base: &'a TriMesh,
    pub seeds: &'a [VertexId],
}

/// The refined mesh being assembled, tile by tile.
pub(crate) struct Refined {
    pub positions: Vec<DVec3>,
    pub vparam: Vec<Bp>,
    pub triangles: Vec<[u32; 3]>,
    pub tri_base: Vec<u32>,
    pub tri_source: Vec<FaceId>,
    /// Triangles whose chart image has the wrong orientation or no area.
    pub flipped: usize,
    /// Tiles whose mean-value solve folded (numerically) and fell back to uniform weights.
    pub uniform_fallbacks: usize,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Lab {
    Boundary,
    Nbr(TileId),
}

struct Local {
    glob: Vec<u32>,
    p3: Vec<DVec3>,
    p2: Vec<DVec2>,
    tris: Vec<[u32; 3]>,
    tsrc: Vec<FaceId>,
    tflip: Vec<bool>,
    emap: HashMap<(u32, u32), u32>,
    vtris: Vec<Vec<u32>>,
}

impl Local {
    fn add_tri(&mut self, t: [u32; 3], src: FaceId, flip: bool) -> u32 {
        let i = self.tris.len() as u32;
        self.tris.push(t);
        self.tsrc.push(src);
        self.tflip.push(flip);
        for k in 0..3 {
            self.emap.insert((t[k], t[(k + 1) % 3]), i);
            self.vtris[t[k] as usize].push(i);
        }
        i
    }

    fn set_tri(&mut self, i: u32, t: [u32; 3]) {
        let old = self.tris[i as usize];
        for k in 0..3 {
            let e = (old[k], old[(k + 1) % 3]);
            if self.emap.get(&e) == Some(&i) {
                self.emap.remove(&e);
            }
            let v = &mut self.vtris[old[k] as usize];
            if let Some(p) = v.iter().position(|&x| x == i) {
                v.swap_remove(p);
            }
        }
        self.tris[i as usize] = t;
        for k in 0..3 {
            self.emap.insert((t[k], t[(k + 1) % 3]), i);
            self.vtris[t[k] as usize].push(i);
        }
    }

    /// Splits the interior edge (a, b) at `a + lam (b - a)`; returns the new vertex.
    fn split_edge(&mut self, a: u32, b: u32, lam: f64) -> Result<u32, RemeshError> {
        let (Some(&t1), Some(&t2)) = (self.emap.get(&(a, b)), self.emap.get(&(b, a))) else {
            return Err(RemeshError::Internal(format!(
                "split of edge ({a}, {b}) that is not interior"
            )));
        };
        let x = self.p3.len() as u32;
        self.p3
            .push(self.p3[a as usize].lerp(self.p3[b as usize], lam));
        if !self.p2.is_empty() {
            self.p2
                .push(self.p2[a as usize].lerp(self.p2[b as usize], lam));
        }
        self.glob.push(u32::MAX);
        self.vtris.push(Vec::new());
        for (t, from, to) in [(t1, a, b), (t2, b, a)] {
            let tri = self.tris[t as usize];
            let k = (0..3)
                .find(|&k| tri[k] == from)
                .expect("the triangle found on edge (from, to) has `from` as a corner");
            let o = tri[(k + 2) % 3];
            debug_assert_eq!(tri[(k + 1) % 3], to);
            let (src, fl) = (self.tsrc[t as usize], self.tflip[t as usize]);
            self.set_tri(t, [from, x, o]);
            self.add_tri([x, to, o], src, fl);
        }
        Ok(x)
    }
}

pub(super) fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// tan(θ/2) of the angle between `a` and `b`, kept in a positive range.
fn tan_half(a: DVec3, b: DVec3) -> f64 {
    let t = a.cross(b).length() / (a.length() * b.length() + a.dot(b));
    if t.is_finite() {
        t.clamp(1e-6, 1e6)
    } else {
        1e6
    }
}

/// Exact barycentric helpers in a base triangle.
fn corner_w(base: &TriMesh, f: u32, t: TileId) -> Option<[f64; 3]> {
    let k = base.triangles[f as usize].iter().position(|&x| x == t.0)?;
    let mut w = [0.0; 3];
    w[k] = 1.0;
    Some(w)
}
fn mid_w(base: &TriMesh, f: u32, a: TileId, b: TileId) -> Option<[f64; 3]> {
    let (wa, wb) = (corner_w(base, f, a)?, corner_w(base, f, b)?);
    Some([
        0.5 * (wa[0] + wb[0]),
        0.5 * (wa[1] + wb[1]),
        0.5 * (wa[2] + wb[2]),
    ])
}
const THIRD: [f64; 3] = [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0];
fn lerp3(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

/// Weights this small on a base vertex outside the target triangle are rounding.
pub(crate) const ZERO_TOL: f64 = 1e-12;

/// Expresses `p` in base triangle `f` (exact: moves the nonzero weights to
/// the corners of `f` holding the same base vertices).
pub(crate) fn express(base: &TriMesh, p: Bp, f: u32) -> Option<[f64; 3]> {
    if p.face == f {
        return Some(p.w);
    }
    let src = base.triangles.get(p.face as usize)?;
    let dst = base.triangles.get(f as usize)?;
    let mut w = [0.0; 3];
    for k in 0..3 {
        if p.w[k] != 0.0 {
            match dst.iter().position(|&x| x == src[k]) {
                Some(j) => w[j] = p.w[k],
                // Rounding of a public (u, v) pair: 1 - u - v need not be 0 exactly.
                None if p.w[k].abs() <= ZERO_TOL => {}
                None => return None,
            }
        }
    }
    Some(w)
}

fn internal(tile: TileId, what: &str) -> RemeshError {
    RemeshError::Internal(format!("tile {tile}: {what}"))
}

/// By arc length `num / den`, blended with a tenth of the index `i / k` so
/// that it strictly increases even along zero-length segments.
fn blend_fraction(num: f64, den: f64, i: f64, k: f64) -> f64 {
    let t = if den > 0.0 { num / den } else { i / k };
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        i / k
    };
    0.9 * t + 0.1 * (i / k)
}

/// Parameters of the `steps + 1` vertices of a half cut in base triangle
/// `face`, from its triple point (the centroid) to `mid` (the base edge's
/// midpoint); `dist(j)` is vertex j's arc length from the triple point, of
/// `span` in all.
fn half_cut(
    face: u32,
    mid: [f64; 3],
    steps: usize,
    span: f64,
    dist: impl Fn(usize) -> f64,
) -> Vec<Bp> {
    (0..=steps)
        .map(|j| {
            let w = if j == 0 {
                THIRD
            } else if j == steps {
                mid
            } else {
                let t = blend_fraction(dist(j), span, j as f64, steps as f64);
                lerp3(THIRD, mid, t)
            };
            Bp { face, w }
        })
        .collect()
}

/// Parameters of a cut's vertices (given in walk order), computed in a
/// canonical direction so that both tiles beside it get the same bits.
/// `ends`: the base triangles of the triple points at the two ends (`None`
/// where the cut meets the mesh boundary). Returns the parameters in walk
/// order and the index (walk order) of the cut's middle corner.
fn cut_params(
    g: &Global,
    verts: &[u32],
    a: TileId,
    b: TileId,
    ends: [Option<u32>; 2],
) -> Result<(Vec<Bp>, usize), RemeshError> {
    let last = verts.len() - 1;
    let rev = verts[0] > verts[last];
    let (cv, ce) = if rev {
        (verts.iter().rev().copied().collect(), [ends[1], ends[0]])
    } else {
        (verts.to_vec(), ends)
    };
    let cum = arc_lengths(&g.retri.positions, &cv);
    let total = cum[last];
    let bad = || internal(a, &format!("cut with tile {b} has a broken end"));
    let mid = |f: u32| mid_w(g.base, f, a, b).ok_or_else(bad);
    let (mut out, k) = match ce {
        [Some(t0), Some(t1)] => {
            if verts.len() < 3 {
                return Err(internal(
                    a,
                    &format!("cut with tile {b} has no middle vertex"),
                ));
            }
            // The first inner vertex at half the length or beyond (the last
            // inner one if the last segment holds the half).
            let k = (1..last)
                .find(|&i| cum[i] >= 0.5 * total)
                .unwrap_or(last - 1);
            let (m0, m1) = (mid(t0)?, mid(t1)?);
            let mut out = half_cut(t0, m0, k, cum[k], |j| cum[j]);
            let mut back = half_cut(t1, m1, last - k, total - cum[k], |j| total - cum[last - j]);
            back.pop(); // the middle, set by the first half
            back.reverse();
            out.extend(back);
            (out, k)
        }
        [Some(t0), None] => (half_cut(t0, mid(t0)?, last, total, |j| cum[j]), last),
        [None, Some(t1)] => {
            let mut out = half_cut(t1, mid(t1)?, last, total, |j| total - cum[last - j]);
            out.reverse();
            (out, 0)
        }
        [None, None] => return Err(bad()),
    };
    if rev {
        out.reverse();
        Ok((out, last - k))
    } else {
        Ok((out, k))
    }
}

/// Cumulative arc length along the vertices `path` (0 at the first).
fn arc_lengths(positions: &[DVec3], path: &[u32]) -> Vec<f64> {
    let mut cum = vec![0.0f64; path.len()];
    for i in 1..path.len() {
        cum[i] =
            cum[i - 1] + (positions[path[i] as usize] - positions[path[i - 1] as usize]).length();
    }
    cum
}

/// Builds tile `a`'s chart from its retriangulated triangles `faces` and
/// appends its refined triangles and vertex parameters to `out`.
pub(crate) fn build_tile(
    g: &Global,
    a: TileId,
    faces: &[u32],
    out: &mut Refined,
    scratch: &mut [u32],
) -> Result<(), RemeshError> {
    let (raw, mut l, s) = gather_faces(g, a, faces, scratch)?;
    let flips = orientation_flips(a, &raw)?;
    add_oriented(g, a, faces, &raw, &flips, &mut l)?;
    let border = border_loop(g, a, &l, s)?;
    let bp = border_params(g, a, &border)?;
    split_side_edges(&mut l, &border.lp, &bp.corners)?;
    let (p2, on_border) = place_border(g, a, &border, &bp, l.p3.len())?;
    l.p2 = solve_interior(a, &l, p2, &on_border, out)?;
    let mut sectors = fan_sectors(g, a, &border, &bp, s)?;
    let mut spokes = Vec::new();
    if border.boundary_tile {
        boundary_fans(g, a, &border, &bp, s, &mut sectors, &mut spokes)?;
    }
    seed_spokes(a, &border, &bp, s, &sectors, &mut spokes)?;
    let spoke_of = insert_spokes(a, &mut l, &spokes)?;
    let tri_sector = triangle_sectors(&l, &sectors);
    let chart = Chart {
        border: &border,
        seed: s,
        sectors: &sectors,
        tri_sector: &tri_sector,
        spokes: &spokes,
        spoke_of: &spoke_of,
    };
    let vparam = vertex_params(g, a, &l, &bp, &chart)?;
    emit(g, a, &l, &vparam, &chart, out)
}

/// The local mesh of the tile's triangles (unoriented yet: `raw`, in the
/// order of `faces`) and the seed's local index. `scratch` maps
/// retriangulated vertices to local ones and is all `u32::MAX` again on
/// return.
fn gather_faces(
    g: &Global,
    a: TileId,
    faces: &[u32],
    scratch: &mut [u32],
) -> Result<(Vec<[u32; 3]>, Local, u32), RemeshError> {
    let mut l = Local {
        glob: Vec::new(),
        p3: Vec::new(),
        p2: Vec::new(),
        tris: Vec::new(),
        tsrc: Vec::new(),
        tflip: Vec::new(),
        emap: HashMap::new(),
        vtris: Vec::new(),
    };
    let mut raw: Vec<[u32; 3]> = Vec::with_capacity(faces.len());
    for &f in faces {
        let t = g.retri.triangles[f as usize];
        let mut lt = [0u32; 3];
        for k in 0..3 {
            let v = t[k] as usize;
            if scratch[v] == u32::MAX {
                scratch[v] = l.glob.len() as u32;
                l.glob.push(t[k]);
                l.p3.push(g.retri.positions[v]);
                l.vtris.push(Vec::new());
            }
            lt[k] = scratch[v];
        }
        raw.push(lt);
    }
    let seed_local = scratch[g.seeds[a.idx()].idx()];
    for &v in &l.glob {
        scratch[v as usize] = u32::MAX;
    }
    if seed_local == u32::MAX {
        return Err(internal(a, "its seed is not in the tile"));
    }
    Ok((raw, l, seed_local))
}

/// Which triangles of `raw` to flip so that the disk is oriented
/// consistently (it is orientable even when the surface is not).
fn orientation_flips(a: TileId, raw: &[[u32; 3]]) -> Result<Vec<bool>, RemeshError> {
    let nt = raw.len();
    // The (one or two) triangles on each undirected edge.
    let mut und: HashMap<(u32, u32), [u32; 2]> = HashMap::with_capacity(2 * nt);
    for (i, t) in raw.iter().enumerate() {
        for k in 0..3 {
            let (x, y) = (t[k], t[(k + 1) % 3]);
            let e = und.entry((x.min(y), x.max(y))).or_insert([u32::MAX; 2]);
            if e[0] == u32::MAX {
                e[0] = i as u32;
            } else if e[1] == u32::MAX {
                e[1] = i as u32;
            } else {
                return Err(internal(a, "an edge in three triangles"));
            }
        }
    }
    let has_dir = |t: &[u32; 3], x: u32, y: u32| (0..3).any(|k| t[k] == x && t[(k + 1) % 3] == y);
    let mut flip = vec![u8::MAX; nt];
    let mut stack = Vec::new();
    for f0 in 0..nt {
        if flip[f0] != u8::MAX {
            continue;
        }
        flip[f0] = 0;
        stack.push(f0);
        while let Some(f) = stack.pop() {
            let t = raw[f];
            for k in 0..3 {
                let (x, y) = (t[k], t[(k + 1) % 3]);
                let e = und[&(x.min(y), x.max(y))];
                let o = if e[0] as usize == f { e[1] } else { e[0] };
                if o == u32::MAX {
                    continue;
                }
                let o = o as usize;
                if flip[o] == u8::MAX {
                    // Current oriented edge of f is x->y if not flipped.
                    let (fx, fy) = if flip[f] == 1 { (y, x) } else { (x, y) };
                    // o must run fy->fx.
                    flip[o] = u8::from(!has_dir(&raw[o], fy, fx));
                    stack.push(o);
                }
            }
        }
    }
    Ok(flip.into_iter().map(|f| f == 1).collect())
}

/// Adds the triangles of `raw` to `l`, flipped where `flips` says.
fn add_oriented(
    g: &Global,
    a: TileId,
    faces: &[u32],
    raw: &[[u32; 3]],
    flips: &[bool],
    l: &mut Local,
) -> Result<(), RemeshError> {
    for (i, t) in raw.iter().enumerate() {
        let fl = flips[i];
        let tt = if fl { [t[0], t[2], t[1]] } else { *t };
        if l.emap.contains_key(&(tt[0], tt[1]))
            || l.emap.contains_key(&(tt[1], tt[2]))
            || l.emap.contains_key(&(tt[2], tt[0]))
        {
            return Err(internal(a, "the tile is not an orientable disk"));
        }
        l.add_tri(tt, g.rsrc[faces[i] as usize], fl);
    }
    Ok(())
}

/// A maximal run of border edges with one label: the edges from loop index
/// `start` to `end` (`end` may be n, the loop's start again).
#[derive(Clone, Copy)]
struct Run {
    start: usize,
    end: usize,
    lab: Lab,
}

/// A tile's border loop.
struct Border {
    /// Local vertices in loop order, from the seed (boundary tile) or from a
    /// triple point.
    lp: Vec<u32>,
    /// Their retriangulated vertices.
    lglob: Vec<u32>,
    /// The runs of equal labels, in loop order.
    runs: Vec<Run>,
    /// Whether the tile meets the mesh boundary.
    boundary_tile: bool,
}

impl Border {
    fn len(&self) -> usize {
        self.lp.len()
    }
    /// Position of loop vertex `i` (mod n).
    fn pos(&self, g: &Global, i: usize) -> DVec3 {
        g.retri.positions[self.lglob[i % self.len()] as usize]
    }
    /// The base triangle whose triple point loop vertex `i` (mod n) is.
    fn triple_at(&self, g: &Global, i: usize) -> Option<u32> {
        let f = g.triple_face[self.lglob[i % self.len()] as usize];
        (f != u32::MAX).then_some(f)
    }
    fn first_run(&self) -> Run {
        self.runs[0]
    }
    fn last_run(&self) -> Run {
        self.runs[self.runs.len() - 1]
    }
}

/// The tile's border loop, its edges' labels in runs, checked to be what a
/// tile's border must be.
fn border_loop(g: &Global, a: TileId, l: &Local, s: u32) -> Result<Border, RemeshError> {
    let mut lp = border_cycle(a, l)?;
    let mut lab = edge_labels(g, a, l, &lp)?;
    // Rotate: start at the seed for a boundary tile, at a triple point otherwise.
    let n = lp.len();
    let boundary_tile = lab.contains(&Lab::Boundary);
    let r0 = if boundary_tile {
        lp.iter()
            .position(|&x| x == s)
            .ok_or_else(|| internal(a, "it meets the mesh boundary but its seed is not there"))?
    } else {
        if lp.contains(&s) {
            return Err(internal(a, "its seed is on a cut"));
        }
        (0..n)
            .find(|&i| lab[(i + n - 1) % n] != lab[i])
            .ok_or_else(|| internal(a, "it has one neighbour only"))?
    };
    lp.rotate_left(r0);
    lab.rotate_left(r0);
    let runs = label_runs(&lab);
    check_runs(a, &runs, boundary_tile)?;
    let lglob = lp.iter().map(|&v| l.glob[v as usize]).collect();
    Ok(Border {
        lp,
        lglob,
        runs,
        boundary_tile,
    })
}

/// The border's local vertices in loop order, from the smallest.
fn border_cycle(a: TileId, l: &Local) -> Result<Vec<u32>, RemeshError> {
    let mut next: HashMap<u32, u32> = HashMap::new();
    for t in &l.tris {
        for k in 0..3 {
            let (x, y) = (t[k], t[(k + 1) % 3]);
            if !l.emap.contains_key(&(y, x)) && next.insert(x, y).is_some() {
                return Err(internal(a, "the tile is pinched at a border vertex"));
            }
        }
    }
    let start = next
        .keys()
        .copied()
        .min()
        .ok_or_else(|| internal(a, "no border"))?;
    let mut lp = vec![start];
    let mut cur = next[&start];
    while cur != start {
        lp.push(cur);
        if lp.len() > next.len() {
            return Err(internal(a, "its border does not close"));
        }
        cur = *next
            .get(&cur)
            .ok_or_else(|| internal(a, "its border does not close"))?;
    }
    if lp.len() != next.len() {
        return Err(internal(a, "its border has several loops (not a disk)"));
    }
    Ok(lp)
}

/// The label of every border edge (`lp[i]`, `lp[i + 1]`): the mesh boundary or
/// the tile across it.
fn edge_labels(g: &Global, a: TileId, l: &Local, lp: &[u32]) -> Result<Vec<Lab>, RemeshError> {
    let n = lp.len();
    let label = |x: u32, y: u32| -> Result<Lab, RemeshError> {
        let (gx, gy) = (VertexId(l.glob[x as usize]), VertexId(l.glob[y as usize]));
        let e = g
            .conn
            .find_edge(gx, gy)
            .ok_or_else(|| internal(a, "a border edge not in the mesh"))?;
        let [f1, f2] = g.conn.edge_faces(e);
        if !f2.is_valid() {
            return Ok(Lab::Boundary);
        }
        let (t1, t2) = (g.rtile[f1.idx()], g.rtile[f2.idx()]);
        if t1 == t2 {
            return Err(internal(a, "a border edge inside the tile"));
        }
        Ok(Lab::Nbr(if t1 == a { t2 } else { t1 }))
    };
    (0..n).map(|i| label(lp[i], lp[(i + 1) % n])).collect()
}

/// The runs of equal labels of `lab`, in order.
fn label_runs(lab: &[Lab]) -> Vec<Run> {
    let n = lab.len();
    let mut runs = Vec::new();
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && lab[j] == lab[i] {
            j += 1;
        }
        runs.push(Run {
            start: i,
            end: j,
            lab: lab[i],
        });
        i = j;
    }
    runs
}

/// A tile's border: three cuts or more, each neighbour once, and for a tile
/// on the mesh boundary one boundary arc through the seed (split at it into
/// the first and the last run).
fn check_runs(a: TileId, runs: &[Run], boundary_tile: bool) -> Result<(), RemeshError> {
    if boundary_tile {
        let nb = runs.iter().filter(|r| r.lab == Lab::Boundary).count();
        let ok = runs.len() >= 4
            && runs[0].lab == Lab::Boundary
            && runs[runs.len() - 1].lab == Lab::Boundary
            && nb == 2;
        if !ok {
            return Err(internal(
                a,
                "its mesh-boundary arc is not one arc through its seed",
            ));
        }
    } else if runs.len() < 3 {
        return Err(internal(a, "fewer than three cuts"));
    }
    for w in runs.windows(2) {
        if w[0].lab == w[1].lab {
            return Err(internal(a, "two cuts with the same neighbour"));
        }
    }
    if !boundary_tile && runs[0].lab == runs[runs.len() - 1].lab {
        return Err(internal(a, "two cuts with the same neighbour"));
    }
    Ok(())
}

/// The border vertices' places on the base mesh and the polygon's corners.
struct BorderParams {
    /// Per loop index.
    bparam: Vec<Bp>,
    /// Loop indices of the corners, in loop order.
    corners: Vec<usize>,
}

/// Parameters of the border vertices: every cut by [`cut_params`], the
/// boundary arcs of a boundary tile by arc length; and the corners.
fn border_params(g: &Global, a: TileId, border: &Border) -> Result<BorderParams, RemeshError> {
    let n = border.len();
    let mut bparam = vec![Bp::NONE; n];
    let mut is_corner = vec![false; n];
    cut_side_params(g, a, border, &mut bparam, &mut is_corner)?;
    if border.boundary_tile {
        is_corner[0] = true;
        boundary_arc_params(g, a, border, &mut bparam)?;
    }
    let mut corners = Vec::new();
    for i in 0..n {
        if is_corner[i] {
            corners.push(i);
        }
        if bparam[i].face == u32::MAX {
            return Err(internal(a, "a border vertex without parameter"));
        }
    }
    Ok(BorderParams { bparam, corners })
}

/// Parameters of every cut's vertices; its ends and middle are corners.
fn cut_side_params(
    g: &Global,
    a: TileId,
    border: &Border,
    bparam: &mut [Bp],
    is_corner: &mut [bool],
) -> Result<(), RemeshError> {
    let (n, runs) = (border.len(), &border.runs);
    for (
        ri,
        &Run {
            start: st,
            end: en,
            lab,
        },
    ) in runs.iter().enumerate()
    {
        let Lab::Nbr(b) = lab else { continue };
        let verts: Vec<u32> = (st..=en).map(|i| border.lglob[i % n]).collect();
        let end_kind = |idx: usize, nb: Option<&Run>| -> Result<Option<u32>, RemeshError> {
            match nb.map(|r| r.lab) {
                Some(Lab::Boundary) => Ok(None),
                _ => border.triple_at(g, idx).map(Some).ok_or_else(|| {
                    internal(a, &format!("the cut with tile {b} ends at no triple point"))
                }),
            }
        };
        let prev = if ri == 0 {
            runs.last()
        } else {
            runs.get(ri - 1)
        };
        let nextr = if ri + 1 == runs.len() {
            runs.first()
        } else {
            runs.get(ri + 1)
        };
        let ends = [end_kind(st, prev)?, end_kind(en, nextr)?];
        for f in ends.iter().flatten() {
            let bt = g.base.triangles[*f as usize];
            if !bt.contains(&a.0) || !bt.contains(&b.0) {
                return Err(internal(
                    a,
                    &format!("triple point of base triangle {f} is on the cut with tile {b}"),
                ));
            }
        }
        let (ps, k) = cut_params(g, &verts, a, b, ends)?;
        for (j, p) in ps.into_iter().enumerate() {
            bparam[(st + j) % n] = p;
        }
        is_corner[st % n] = true;
        is_corner[(st + k) % n] = true;
        is_corner[en % n] = true;
    }
    Ok(())
}

/// Parameters of a boundary tile's two boundary arcs, from the seed to q1
/// (the first run) and from q_k to the seed (the last run), by arc length
/// onto the boundary base edges.
fn boundary_arc_params(
    g: &Global,
    a: TileId,
    border: &Border,
    bparam: &mut [Bp],
) -> Result<(), RemeshError> {
    let (n, runs) = (border.len(), &border.runs);
    let (r_first, r_last) = (border.first_run(), border.last_run());
    let (Lab::Nbr(b1), Lab::Nbr(bk)) = (runs[1].lab, runs[runs.len() - 2].lab) else {
        return Err(internal(a, "a boundary arc next to a boundary arc"));
    };
    let f1 = bparam[r_first.end].face; // q1, on the first cut
    let fk = bparam[r_last.start].face; // q_k
    for (st, en, b, f, from_seed) in [
        (r_first.start, r_first.end, b1, f1, true),
        (r_last.start, r_last.end, bk, fk, false),
    ] {
        let mut cum = vec![0.0; en - st + 1];
        for j in 1..cum.len() {
            cum[j] = cum[j - 1] + (border.pos(g, st + j) - border.pos(g, st + j - 1)).length();
        }
        let total = cum[cum.len() - 1];
        let wa = corner_w(g.base, f, a).ok_or_else(|| internal(a, "boundary arc face"))?;
        let m = mid_w(g.base, f, a, b).ok_or_else(|| internal(a, "boundary arc face"))?;
        for j in 0..cum.len() {
            let idx = (st + j) % n;
            let len = (cum.len() - 1) as f64;
            let mut t = if total > 0.0 {
                cum[j] / total
            } else {
                j as f64 / len
            };
            if !from_seed {
                t = 1.0 - t;
            }
            // The arc's end on the cut (q), already set by the cut.
            let at_q = if from_seed {
                j == cum.len() - 1
            } else {
                j == 0
            };
            let w = if idx == 0 {
                wa
            } else if at_q {
                m
            } else {
                lerp3(wa, m, t)
            };
            if idx != 0 && bparam[idx].face != u32::MAX && !at_q {
                return Err(internal(a, "boundary arc overlaps a cut"));
            }
            if idx == 0 || bparam[idx].face == u32::MAX {
                bparam[idx] = Bp { face: f, w };
            }
        }
    }
    Ok(())
}

/// Splits the interior edges joining two border vertices of one side (from
/// a corner to the next), so that the convex-combination map is an
/// embedding.
fn split_side_edges(l: &mut Local, lp: &[u32], corners: &[usize]) -> Result<(), RemeshError> {
    let n = lp.len();
    // The sides (at most two: a corner is on two) each border vertex is on.
    let mut side_of = vec![[u32::MAX; 2]; l.p3.len()];
    let nc = corners.len();
    for ci in 0..nc {
        let (i0, i1) = (corners[ci], corners[(ci + 1) % nc]);
        let i1e = if i1 <= i0 { i1 + n } else { i1 };
        for i in i0..=i1e {
            let e = &mut side_of[lp[i % n] as usize];
            if e[0] == u32::MAX {
                e[0] = ci as u32;
            } else if e[0] != ci as u32 {
                e[1] = ci as u32;
            }
        }
    }
    let shares = |x: u32, y: u32| {
        let [a1, a2] = side_of[x as usize];
        let [b1, b2] = side_of[y as usize];
        a1 != u32::MAX
            && b1 != u32::MAX
            && (a1 == b1 || a1 == b2 || (a2 != u32::MAX && (a2 == b1 || a2 == b2)))
    };
    let mut to_split = Vec::new();
    for t in &l.tris {
        for k in 0..3 {
            let (x, y) = (t[k], t[(k + 1) % 3]);
            if x < y && l.emap.contains_key(&(y, x)) && shares(x, y) {
                to_split.push((x, y));
            }
        }
    }
    for (x, y) in to_split {
        l.split_edge(x, y, 0.5)?;
    }
    Ok(())
}

/// Fraction of the way round the border of every loop index 0..=n: 0.7 by
/// arc length, 0.3 spread evenly over the corners (so that a long cut or
/// arc does not squeeze the others).
fn border_fractions(g: &Global, border: &Border, corners: &[usize]) -> Vec<f64> {
    let n = border.len();
    let mut cum = vec![0.0; n + 1];
    for i in 1..=n {
        cum[i] = cum[i - 1] + (border.pos(g, i) - border.pos(g, i - 1)).length();
    }
    let total = cum[n];
    let nc = corners.len();
    let mut even = vec![0.0; n + 1];
    for ci in 0..nc {
        let i0 = corners[ci];
        let i1 = if ci + 1 == nc { n } else { corners[ci + 1] };
        for i in i0..=i1 {
            even[i] = (ci as f64 + (i - i0) as f64 / (i1 - i0) as f64) / nc as f64;
        }
    }
    (0..=n)
        .map(|i| {
            let arc = if total > 0.0 {
                cum[i] / total
            } else {
                i as f64 / n as f64
            };
            0.7 * arc + 0.3 * even[i]
        })
        .collect()
}

/// The convex polygon: corners on the unit circle, other border vertices on
/// the chords between them (mesh-boundary arcs of a boundary tile on the
/// circle: strictly convex, no squeeze where an arc folds back on itself).
/// Returns the images of the `nl` local vertices (the border's only) and
/// which are on the border.
fn place_border(
    g: &Global,
    a: TileId,
    border: &Border,
    bp: &BorderParams,
    nl: usize,
) -> Result<(Vec<DVec2>, Vec<bool>), RemeshError> {
    let (n, corners, bparam) = (border.len(), &bp.corners, &bp.bparam);
    let frac = border_fractions(g, border, corners);
    let on_circle = |i: usize| {
        border.boundary_tile && (i <= border.first_run().end || i >= border.last_run().start)
    };
    let nc = corners.len();
    let mut p2 = vec![DVec2::ZERO; nl];
    let mut on_border = vec![false; nl];
    for ci in 0..nc {
        let i0 = corners[ci];
        let i1 = if ci + 1 == nc { n } else { corners[ci + 1] };
        let ang = |i: usize| std::f64::consts::TAU * frac[i];
        let (c0, c1) = (DVec2::from_angle(ang(i0)), DVec2::from_angle(ang(i1)));
        let (b0, b1) = (bparam[i0 % n], bparam[i1 % n]);
        for i in i0..i1 {
            p2[border.lp[i] as usize] = if on_circle(i) {
                DVec2::from_angle(ang(i))
            } else if i == i0 {
                c0
            } else {
                c0.lerp(c1, chord_fraction(g, a, b0, b1, bparam[i])?)
            };
            on_border[border.lp[i] as usize] = true;
        }
    }
    Ok((p2, on_border))
}

/// Where on the chord between the images of corners `b0` and `b1` a side's
/// vertex of parameter `p` goes: where the sector's affine map sends it, the
/// same fraction of the way between the corners' parameters.
fn chord_fraction(g: &Global, a: TileId, b0: Bp, b1: Bp, p: Bp) -> Result<f64, RemeshError> {
    let (w, f) = (p.w, p.face);
    let (wa, wb) = (
        express(g.base, b0, f)
            .ok_or_else(|| internal(a, "a side's corner outside its base triangle"))?,
        express(g.base, b1, f)
            .ok_or_else(|| internal(a, "a side's corner outside its base triangle"))?,
    );
    let d = [wb[0] - wa[0], wb[1] - wa[1], wb[2] - wa[2]];
    let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let t = ((w[0] - wa[0]) * d[0] + (w[1] - wa[1]) * d[1] + (w[2] - wa[2]) * d[2]) / dd;
    if !(t > 0.0 && t < 1.0) {
        return Err(internal(
            a,
            "a cut vertex not strictly between its side's corners",
        ));
    }
    Ok(t)
}

/// The images of all local vertices: the border's `p2`, the interior's from
/// one sparse solve with symmetrised mean-value weights, or with uniform
/// weights if that folds in rounding (counted in `out`).
fn solve_interior(
    a: TileId,
    l: &Local,
    mut p2: Vec<DVec2>,
    on_border: &[bool],
    out: &mut Refined,
) -> Result<Vec<DVec2>, RemeshError> {
    let nl = p2.len();
    let mut unknown = vec![u32::MAX; nl];
    let mut ni = 0u32;
    for v in 0..nl {
        if !on_border[v] {
            unknown[v] = ni;
            ni += 1;
        }
    }
    if ni == 0 {
        return Ok(p2);
    }
    for uniform in [false, true] {
        let x = solve_tutte(l, &p2, &unknown, ni as usize, uniform).map_err(|e| internal(a, &e))?;
        let mut q = p2.clone();
        for v in 0..nl {
            if unknown[v] != u32::MAX {
                q[v] = x[unknown[v] as usize];
            }
        }
        let ok = l
            .tris
            .iter()
            .all(|t| orient(q[t[0] as usize], q[t[1] as usize], q[t[2] as usize]) > 0.0);
        if ok || uniform {
            p2 = q;
            if uniform {
                out.uniform_fallbacks += 1;
            }
            break;
        }
    }
    Ok(p2)
}

/// A sector (apex, x, y) of the chart with its base triangle and the images
/// of its corners there.
struct Sector {
    v: [u32; 3],
    face: u32,
    img: [[f64; 3]; 3],
    /// Orientation of the image.
    sign: f64,
}

/// The sector of local vertices `v`, at base points `bps`, in base triangle `face`.
fn sector(
    g: &Global,
    a: TileId,
    v: [u32; 3],
    bps: [Bp; 3],
    face: u32,
) -> Result<Sector, RemeshError> {
    let mut img = [[0.0; 3]; 3];
    for k in 0..3 {
        img[k] = express(g.base, bps[k], face)
            .ok_or_else(|| internal(a, "a sector corner outside its base triangle"))?;
    }
    let [w0, w1, w2] = img;
    let area = (w1[1] - w0[1]) * (w2[2] - w0[2]) - (w2[1] - w0[1]) * (w1[2] - w0[2]);
    if !(area.abs() > 0.0) {
        return Err(internal(a, "a sector with a flat image"));
    }
    Ok(Sector {
        v,
        face,
        img,
        sign: area.signum(),
    })
}

/// The seed of tile `a` as a point of base triangle `f`.
fn seed_bp(g: &Global, a: TileId, f: u32) -> Result<Bp, RemeshError> {
    Ok(Bp {
        face: f,
        w: corner_w(g.base, f, a).ok_or_else(|| internal(a, "seed face"))?,
    })
}

/// The fan of sectors (seed, corner i, corner i + 1), each with exactly one
/// triple point: all of them for an interior tile, those between the first
/// and last triple points for a boundary tile.
fn fan_sectors(
    g: &Global,
    a: TileId,
    border: &Border,
    bp: &BorderParams,
    s: u32,
) -> Result<Vec<Sector>, RemeshError> {
    let corners = &bp.corners;
    let nc = corners.len();
    let boundary_tile = border.boundary_tile;
    let mut sectors = Vec::new();
    let (c_lo, c_hi) = if boundary_tile { (2, nc - 2) } else { (0, nc) };
    for i in c_lo..c_hi {
        let j = if boundary_tile { i + 1 } else { (i + 1) % nc };
        if boundary_tile && j > nc - 2 {
            break;
        }
        let f = match (
            border.triple_at(g, corners[i]),
            border.triple_at(g, corners[j]),
        ) {
            (Some(f), None) | (None, Some(f)) => f,
            _ => return Err(internal(a, "a sector without exactly one triple point")),
        };
        let (ci, cj) = (corners[i], corners[j]);
        sectors.push(sector(
            g,
            a,
            [s, border.lp[ci], border.lp[cj]],
            [seed_bp(g, a, f)?, bp.bparam[ci], bp.bparam[cj]],
            f,
        )?);
    }
    Ok(sectors)
}

/// A straight segment of the chart to insert, with its ends' images in its
/// base triangle.
#[derive(Clone, Copy)]
struct Spoke {
    from: u32,
    to: u32,
    from_img: [f64; 3],
    to_img: [f64; 3],
    face: u32,
}

/// A boundary tile's fans from the first and the last triple point over the
/// boundary arc next to it, and their chords to the arc's vertices (the
/// seed's is a seed spoke; q's is the cut itself).
fn boundary_fans(
    g: &Global,
    a: TileId,
    border: &Border,
    bp: &BorderParams,
    s: u32,
    sectors: &mut Vec<Sector>,
    spokes: &mut Vec<Spoke>,
) -> Result<(), RemeshError> {
    let (n, lp, bparam) = (border.len(), &border.lp, &bp.bparam);
    let nc = bp.corners.len();
    let (q1, qk) = (border.first_run().end, border.last_run().start);
    for (pc, arc) in [
        (2usize, (0..=q1).collect::<Vec<usize>>()),
        (nc - 2, (qk..=n).collect::<Vec<usize>>()),
    ] {
        let c = bp.corners[pc];
        let f = border
            .triple_at(g, c)
            .ok_or_else(|| internal(a, "no triple point next to the boundary"))?;
        let pv = lp[c];
        let pw = express(g.base, bparam[c], f).ok_or_else(|| internal(a, "triple point"))?;
        for w in arc.windows(2) {
            let (x, y) = (lp[w[0] % n], lp[w[1] % n]);
            sectors.push(sector(
                g,
                a,
                [pv, x, y],
                [bparam[c], bparam[w[0] % n], bparam[w[1] % n]],
                f,
            )?);
        }
        for &i in &arc[..arc.len() - 1] {
            let x = lp[i % n];
            if x == s || i % n == q1 || i == qk {
                continue;
            }
            let xw = express(g.base, bparam[i % n], f).ok_or_else(|| internal(a, "arc vertex"))?;
            spokes.push(Spoke {
                from: pv,
                to: x,
                from_img: pw,
                to_img: xw,
                face: f,
            });
        }
    }
    Ok(())
}

/// The spokes from the seed to every corner but itself (and, for a boundary
/// tile, but the ends of the sides through it).
fn seed_spokes(
    a: TileId,
    border: &Border,
    bp: &BorderParams,
    s: u32,
    sectors: &[Sector],
    spokes: &mut Vec<Spoke>,
) -> Result<(), RemeshError> {
    let nc = bp.corners.len();
    for ci in 0..nc {
        let c = border.lp[bp.corners[ci]];
        if c == s || (border.boundary_tile && (ci == 1 || ci == nc - 1)) {
            continue; // the seed itself, or a side through it
        }
        let sc = sectors
            .iter()
            .find(|sc| sc.v.contains(&s) && sc.v.contains(&c))
            .ok_or_else(|| internal(a, "a corner in no sector"))?;
        let at = |x: u32| {
            sc.v.iter()
                .position(|&y| y == x)
                .expect("the sector was chosen for holding s and c")
        };
        spokes.push(Spoke {
            from: s,
            to: c,
            from_img: sc.img[at(s)],
            to_img: sc.img[at(c)],
            face: sc.face,
        });
    }
    Ok(())
}

/// Inserts every spoke into the planar triangulation; returns the spoke
/// each new vertex is on and its place along it (0..1).
fn insert_spokes(
    a: TileId,
    l: &mut Local,
    spokes: &[Spoke],
) -> Result<HashMap<u32, (usize, f64)>, RemeshError> {
    let mut spoke_of = HashMap::new();
    for (k, sp) in spokes.iter().enumerate() {
        insert_spoke(l, sp.from, sp.to, k, &mut spoke_of).map_err(|e| internal(a, &e))?;
    }
    Ok(spoke_of)
}

/// Barycentric coordinates of `x` in the image of sector `sc`.
fn bary_in(l: &Local, sc: &Sector, x: DVec2) -> [f64; 3] {
    let [p0, p1, p2] = sc.v.map(|v| l.p2[v as usize]);
    let d = orient(p0, p1, p2);
    let l1 = orient(p0, x, p2) / d;
    let l2 = orient(p0, p1, x) / d;
    [1.0 - l1 - l2, l1, l2]
}

/// The sector holding `x` (the one it is least outside of).
fn sector_of_point(l: &Local, sectors: &[Sector], x: DVec2) -> usize {
    let mut best = (f64::NEG_INFINITY, 0usize);
    for (k, sc) in sectors.iter().enumerate() {
        let b = bary_in(l, sc, x);
        let m = b[0].min(b[1]).min(b[2]);
        if m > best.0 {
            best = (m, k);
            if m > 0.0 {
                break;
            }
        }
    }
    best.1
}

/// The sector of every local triangle (of its image's centroid).
fn triangle_sectors(l: &Local, sectors: &[Sector]) -> Vec<usize> {
    l.tris
        .iter()
        .map(|t| {
            let cg = (l.p2[t[0] as usize] + l.p2[t[1] as usize] + l.p2[t[2] as usize]) / 3.0;
            sector_of_point(l, sectors, cg)
        })
        .collect()
}

/// The chart after the spokes: what the vertex parameters and the output
/// are read from.
struct Chart<'c> {
    border: &'c Border,
    seed: u32,
    sectors: &'c [Sector],
    tri_sector: &'c [usize],
    spokes: &'c [Spoke],
    spoke_of: &'c HashMap<u32, (usize, f64)>,
}

/// The base point of every local vertex: border vertices from `bp`, the
/// seed, spoke vertices along their spoke, the others by their sector's
/// affine map.
fn vertex_params(
    g: &Global,
    a: TileId,
    l: &Local,
    bp: &BorderParams,
    c: &Chart,
) -> Result<Vec<Bp>, RemeshError> {
    let nl = l.p3.len();
    let mut vparam = vec![Bp::NONE; nl];
    for (i, &v) in c.border.lp.iter().enumerate() {
        vparam[v as usize] = bp.bparam[i];
    }
    for v in 0..nl as u32 {
        if vparam[v as usize].face != u32::MAX {
            continue;
        }
        if v == c.seed {
            vparam[v as usize] = seed_bp(g, a, c.sectors[0].face)?;
            continue;
        }
        if let Some(&(k, t)) = c.spoke_of.get(&v) {
            let sp = c.spokes[k];
            vparam[v as usize] = Bp {
                face: sp.face,
                w: lerp3(sp.from_img, sp.to_img, t),
            };
            continue;
        }
        let Some(&t0) = l.vtris[v as usize].first() else {
            return Err(internal(a, "a vertex in no triangle"));
        };
        let sc = &c.sectors[c.tri_sector[t0 as usize]];
        let b = bary_in(l, sc, l.p2[v as usize]);
        let w = [
            b[0] * sc.img[0][0] + b[1] * sc.img[1][0] + b[2] * sc.img[2][0],
            b[0] * sc.img[0][1] + b[1] * sc.img[1][1] + b[2] * sc.img[2][1],
            b[0] * sc.img[0][2] + b[1] * sc.img[1][2] + b[2] * sc.img[2][2],
        ];
        vparam[v as usize] = Bp { face: sc.face, w };
    }
    Ok(vparam)
}

/// Appends the tile's vertices (the new ones) and triangles, in the input's
/// orientation, to `out`, counting flipped parameter triangles.
fn emit(
    g: &Global,
    a: TileId,
    l: &Local,
    vparam: &[Bp],
    c: &Chart,
    out: &mut Refined,
) -> Result<(), RemeshError> {
    let nl = l.p3.len();
    let mut gid = vec![0u32; nl];
    for v in 0..nl {
        if l.glob[v] != u32::MAX {
            gid[v] = l.glob[v];
            out.vparam[l.glob[v] as usize] = vparam[v];
        } else {
            gid[v] = out.positions.len() as u32;
            out.positions.push(l.p3[v]);
            out.vparam.push(vparam[v]);
        }
    }
    for (ti, &t) in l.tris.iter().enumerate() {
        let k = c.tri_sector[ti];
        let f = c.sectors[k].face;
        let mut uv = [[0.0; 3]; 3];
        for (slot, &v) in uv.iter_mut().zip(&t) {
            *slot = express(g.base, vparam[v as usize], f).ok_or_else(|| {
                internal(
                    a,
                    &format!(
                        "corner {v} of a triangle in sector {k} (base triangle {f}) is at {:?} (spoke {:?}, border {}, seed {})",
                        vparam[v as usize],
                        c.spoke_of.get(&v),
                        c.border.lp.contains(&v),
                        v == c.seed
                    ),
                )
            })?;
        }
        let ar = (uv[1][1] - uv[0][1]) * (uv[2][2] - uv[0][2])
            - (uv[2][1] - uv[0][1]) * (uv[1][2] - uv[0][2]);
        if !(ar * c.sectors[k].sign > 0.0) {
            out.flipped += 1;
        }
        let gt = t.map(|v| gid[v as usize]);
        out.triangles.push(if l.tflip[ti] {
            [gt[0], gt[2], gt[1]]
        } else {
            gt
        });
        out.tri_base.push(f);
        out.tri_source.push(l.tsrc[ti]);
    }
    Ok(())
}

/// Solves for the interior positions with convex-combination weights.
fn solve_tutte(
    l: &Local,
    p2: &[DVec2],
    unknown: &[u32],
    ni: usize,
    uniform: bool,
) -> Result<Vec<DVec2>, String> {
    let weights = edge_weights(&l.tris, &l.p3, uniform);
    weighted_system(&l.tris, &weights, p2, unknown, ni, None).solve()
}

/// A sparse symmetric system for the unknown positions.
struct ConvexSystem {
    /// Matrix entries (row, column, value); repeated entries add up.
    entries: Vec<(usize, usize, f64)>,
    rhs: Vec<DVec2>,
}

/// Per triangle and side k (from corner k to corner k + 1), that side's
/// share of its edge's weight: half the symmetrised mean-value weight
/// (tan(α/2) + tan(β/2)) / 2|x_i − x_j| of the two corners at it, or 1/2
/// with `uniform` (Tutte). An interior edge gets its two triangles' shares.
fn edge_weights(tris: &[[u32; 3]], p3: &[DVec3], uniform: bool) -> Vec<[f64; 3]> {
    if uniform {
        return vec![[0.5; 3]; tris.len()];
    }
    let mut scale = 0.0f64;
    for t in tris {
        for k in 0..3 {
            scale = scale.max((p3[t[k] as usize] - p3[t[(k + 1) % 3] as usize]).length());
        }
    }
    let floor = 1e-12 * scale.max(1e-300);
    tris.iter()
        .map(|t| {
            let p = [p3[t[0] as usize], p3[t[1] as usize], p3[t[2] as usize]];
            let th = [
                tan_half(p[1] - p[0], p[2] - p[0]),
                tan_half(p[2] - p[1], p[0] - p[1]),
                tan_half(p[0] - p[2], p[1] - p[2]),
            ];
            std::array::from_fn(|k| {
                0.25 * (th[k] + th[(k + 1) % 3]) / (p[k] - p[(k + 1) % 3]).length().max(floor)
            })
        })
        .collect()
}

/// The convex-combination system over triangles `tris` with side weights
/// `weights` ([`edge_weights`]): the vertices with an `unknown` index are
/// placed, the others stay at `p2`. With `vertex_scale`, each edge's weight
/// is divided by its two ends' factors (positive), which keeps the weights
/// positive and symmetric.
fn weighted_system(
    tris: &[[u32; 3]],
    weights: &[[f64; 3]],
    p2: &[DVec2],
    unknown: &[u32],
    ni: usize,
    vertex_scale: Option<&[f64]>,
) -> ConvexSystem {
    let mut trip: Vec<(usize, usize, f64)> = Vec::with_capacity(tris.len() * 9);
    let mut rhs = vec![DVec2::ZERO; ni];
    for (t, tw) in tris.iter().zip(weights) {
        for k in 0..3 {
            let (i, j) = (t[k] as usize, t[(k + 1) % 3] as usize);
            let w = match vertex_scale {
                Some(s) => tw[k] / (s[i] * s[j]),
                None => tw[k],
            };
            // Each interior edge appears in two triangles: contributions add up.
            for (x, y) in [(i, j), (j, i)] {
                let ux = unknown[x];
                if ux == u32::MAX {
                    continue;
                }
                trip.push((ux as usize, ux as usize, w));
                let uy = unknown[y];
                if uy == u32::MAX {
                    rhs[ux as usize] += w * p2[y];
                } else {
                    trip.push((ux as usize, uy as usize, -w));
                }
            }
        }
    }
    ConvexSystem { entries: trip, rhs }
}

impl ConvexSystem {
    /// Solves it: sparse Cholesky, LU if that fails.
    fn solve(self) -> Result<Vec<DVec2>, String> {
        self.solve_with(&mut None)
    }

    /// Solves it with `pattern`, made on the first call and reused after:
    /// [`weighted_system`] emits its entries in an order that depends only
    /// on the triangles and the unknowns, so the re-weightings of one region
    /// share the matrix's pattern and its symbolic factorisation.
    fn solve_with(self, pattern: &mut Option<Pattern>) -> Result<Vec<DVec2>, String> {
        let ni = self.rhs.len();
        let p = match pattern {
            Some(p) if p.place.len() == self.entries.len() && p.n == ni => p,
            _ => pattern.insert(Pattern::new(&self.entries, ni)),
        };
        let mut val = vec![0.0f64; p.symbolic.row_idx().len()];
        for (&k, &(_, _, v)) in p.place.iter().zip(&self.entries) {
            val[k as usize] += v;
        }
        let mat = SparseColMatRef::new(p.symbolic.as_ref(), &val);
        let rhs = &self.rhs;
        let b = Mat::<f64>::from_fn(ni, 2, |i, j| if j == 0 { rhs[i].x } else { rhs[i].y });
        let llt = p
            .llt
            .as_ref()
            .and_then(|s| Llt::try_new_with_symbolic(s.clone(), mat, faer::Side::Lower).ok());
        let x = match llt {
            Some(llt) => llt.solve(&b),
            None => mat
                .sp_lu()
                .map_err(|e| format!("sparse factorisation failed: {e:?}"))?
                .solve(&b),
        };
        let out: Vec<DVec2> = (0..ni).map(|i| DVec2::new(x[(i, 0)], x[(i, 1)])).collect();
        if out.iter().any(|p| !p.is_finite()) {
            return Err("the convex-combination solve gave non-finite positions".into());
        }
        Ok(out)
    }
}

/// The sparsity pattern of a convex-combination system and its symbolic
/// Cholesky factorisation, with each entry's place among the values.
struct Pattern {
    /// Unknowns (rows and columns).
    n: usize,
    symbolic: SymbolicSparseColMat<usize>,
    /// Per entry of the system, in its order: the index of its value.
    place: Vec<u32>,
    /// `None` if the symbolic factorisation failed (then LU).
    llt: Option<SymbolicLlt<usize>>,
}

impl Pattern {
    /// Columns by a counting sort, rows sorted within each, repeats merged.
    fn new(entries: &[(usize, usize, f64)], n: usize) -> Pattern {
        let mut start = vec![0usize; n + 1];
        for &(_, c, _) in entries {
            start[c + 1] += 1;
        }
        for c in 0..n {
            start[c + 1] += start[c];
        }
        let mut by_col = vec![0u32; entries.len()];
        let mut next = start.clone();
        for (k, &(_, c, _)) in entries.iter().enumerate() {
            by_col[next[c]] = k as u32;
            next[c] += 1;
        }
        let mut place = vec![0u32; entries.len()];
        let (mut col_ptr, mut row_idx) = (Vec::with_capacity(n + 1), Vec::new());
        col_ptr.push(0usize);
        for c in 0..n {
            let col = &mut by_col[start[c]..start[c + 1]];
            col.sort_unstable_by_key(|&k| (entries[k as usize].0, k));
            for &k in col.iter() {
                let r = entries[k as usize].0;
                if row_idx.len() == *col_ptr.last().expect("pushed first")
                    || row_idx.last() != Some(&r)
                {
                    row_idx.push(r);
                }
                place[k as usize] = (row_idx.len() - 1) as u32;
            }
            col_ptr.push(row_idx.len());
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let llt = SymbolicLlt::try_new(symbolic.as_ref(), faer::Side::Lower).ok();
        Pattern {
            n,
            symbolic,
            place,
            llt,
        }
    }
}

/// Inserts the straight segment from `s` to the border corner `c` into the
/// planar triangulation, splitting the edges it crosses; records the new
/// vertices on it as spoke `ci` in `spoke_of`.
fn insert_spoke(
    l: &mut Local,
    s: u32,
    c: u32,
    ci: usize,
    spoke_of: &mut HashMap<u32, (usize, f64)>,
) -> Result<(), String> {
    let (ps, pc) = (l.p2[s as usize], l.p2[c as usize]);
    let dir = pc - ps;
    let len2 = dir.length_squared();
    if !(len2 > 0.0) {
        return Err("a spoke of zero length".into());
    }
    let tpar = |q: DVec2| (q - ps).dot(dir) / len2;
    let mut v = s;
    let mut t_cur = 0.0;
    let mut steps = 0usize;
    let limit = 4 * l.tris.len() + 16;
    while v != c {
        steps += 1;
        if steps > limit {
            return Err("a spoke walk did not end".into());
        }
        let nxt = spoke_step(l, v, c)?;
        let tn = tpar(l.p2[nxt as usize]);
        if nxt != c && !(tn > t_cur) {
            return Err("a spoke walk went backwards".into());
        }
        if nxt != c {
            spoke_of.insert(nxt, (ci, tn.clamp(0.0, 1.0)));
        }
        t_cur = tn;
        v = nxt;
    }
    Ok(())
}

/// The corner of a triangle at `v` whose angle holds a direction: its other
/// corners `x`, `y` (in order) and the direction's signed sines to them.
struct Wedge {
    x: u32,
    y: u32,
    ox: f64,
    oy: f64,
}

/// The triangle at `v` whose angle holds the direction `d` (the one it is
/// least outside of).
fn wedge_toward(l: &Local, v: u32, d: DVec2) -> Result<Wedge, String> {
    let pv = l.p2[v as usize];
    let mut best: Option<(f64, Wedge)> = None;
    for &ti in &l.vtris[v as usize] {
        let t = l.tris[ti as usize];
        let k = (0..3)
            .find(|&k| t[k] == v)
            .expect("the triangles at a vertex have it as a corner");
        let (x, y) = (t[(k + 1) % 3], t[(k + 2) % 3]);
        let (px, py) = (l.p2[x as usize], l.p2[y as usize]);
        let ox = (px - pv)
            .normalize_or_zero()
            .perp_dot(d.normalize_or_zero());
        let oy = d
            .normalize_or_zero()
            .perp_dot((py - pv).normalize_or_zero());
        let m = ox.min(oy);
        if best.as_ref().is_none_or(|b| m > b.0) {
            best = Some((m, Wedge { x, y, ox, oy }));
        }
    }
    best.map(|b| b.1)
        .ok_or_else(|| "a spoke reached a vertex in no triangle".into())
}

/// One step of the walk from `v` towards `c`: the far end of the edge the
/// segment runs along, or the vertex where it crosses the opposite edge
/// (split there unless it is at an end).
fn spoke_step(l: &mut Local, v: u32, c: u32) -> Result<u32, String> {
    let pv = l.p2[v as usize];
    let d = l.p2[c as usize] - pv;
    let Wedge { x, y, ox, oy } = wedge_toward(l, v, d)?;
    let (px, py) = (l.p2[x as usize], l.p2[y as usize]);
    const EPS: f64 = 1e-10;
    // Along an edge: go to its far end.
    let along = |q: DVec2, o: f64| o.abs() <= EPS && (q - pv).dot(d) > 0.0;
    if x == c || (along(px, ox) && !along(py, oy)) {
        return Ok(x);
    }
    if y == c || along(py, oy) {
        return Ok(y);
    }
    // Cross edge (x, y): v + s (c - v) = x + lam (y - x).
    let e = py - px;
    let den = d.perp_dot(e);
    let lam = (px - pv).perp_dot(d) / den;
    let lam = if lam.is_finite() { lam } else { 0.5 };
    if lam <= 1e-9 {
        Ok(x)
    } else if lam >= 1.0 - 1e-9 {
        Ok(y)
    } else {
        l.split_edge(x, y, lam).map_err(|e| e.to_string())
    }
}

/// One base triangle's region: the refined triangles charted in it.
pub(super) struct Region {
    /// Its refined vertices.
    pub verts: Vec<u32>,
    /// Its triangles over indices into `verts`.
    pub tris: Vec<[u32; 3]>,
    /// Per vertex of `verts`: on the region's border (kept).
    pub fixed: Vec<bool>,
}

/// The region of the refined triangles `tris`; `slot` maps refined
/// vertices to the region's and is all `u32::MAX` again on return.
pub(super) fn gather_region(r: &Refined, tris: &[u32], slot: &mut [u32]) -> Region {
    let mut verts: Vec<u32> = Vec::new();
    // Triangles on each edge: the region's border edges have one.
    let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
    for &t in tris {
        let tri = r.triangles[t as usize];
        for k in 0..3 {
            let v = tri[k];
            if slot[v as usize] == u32::MAX {
                slot[v as usize] = verts.len() as u32;
                verts.push(v);
            }
            let w = tri[(k + 1) % 3];
            *edges.entry((v.min(w), v.max(w))).or_default() += 1;
        }
    }
    let mut fixed = vec![false; verts.len()];
    for (&(a, b), &c) in &edges {
        if c == 1 {
            fixed[slot[a as usize] as usize] = true;
            fixed[slot[b as usize] as usize] = true;
        }
    }
    let local: Vec<[u32; 3]> = tris
        .iter()
        .map(|&t| r.triangles[t as usize].map(|v| slot[v as usize]))
        .collect();
    for &v in &verts {
        slot[v as usize] = u32::MAX;
    }
    Region {
        verts,
        tris: local,
        fixed,
    }
}

/// Height of the equilateral base triangle of side 1.
pub(super) fn equilateral_height() -> f64 {
    0.75f64.sqrt()
}

/// The region's vertices in base triangle `f`, realised equilateral.
fn region_images(
    base: &TriMesh,
    r: &Refined,
    f: u32,
    region: &Region,
) -> Result<Vec<DVec2>, RemeshError> {
    let h = equilateral_height();
    region
        .verts
        .iter()
        .map(|&v| {
            let w = express(base, r.vparam[v as usize], f).ok_or_else(|| {
                RemeshError::Internal(format!("base triangle {f}: a vertex outside it"))
            })?;
            Ok(DVec2::new(w[1] + 0.5 * w[2], w[2] * h))
        })
        .collect()
}

/// How many stretch-minimising re-weightings a region gets at most.
const STRETCH_ITERATIONS: usize = 5;

/// The region's least stretched parametrization among its current map `uv`
/// (the sector maps, or a diamond's map so far), the mean-value re-solve of its interior and up to [`STRETCH_ITERATIONS`]
/// stretch-minimising re-solves (Yoshizawa, Belyaev, Seidel 2004: each
/// vertex's weights divided by its L2 stretch; here by the square root of
/// both ends' stretch, so the weights stay positive and symmetric and every
/// solve is a convex combination, fold-free, by Cholesky). The stretch is
/// weighted by the [`curvature_density`] wanted (signal-specialised
/// stretch, Sander et al. 2002): more parameter area, so more remesh
/// samples, where the surface bends, which lowers the distance of the remesh
/// to the input at the same triangle count. `None` if the
/// first re-solve failed or changed a triangle's orientation (the current
/// map is kept, and counted by the caller); a later one that does stops the
/// iteration.
pub(super) fn solve_region(
    r: &Refined,
    region: &Region,
    uv: &[DVec2],
    unknown: &[u32],
    ni: usize,
) -> Option<Vec<DVec2>> {
    let p3: Vec<DVec3> = region
        .verts
        .iter()
        .map(|&v| r.positions[v as usize])
        .collect();
    let density = curvature_density(region, &p3, uv);
    let mut best = (
        region_stretch(region, &p3, uv, &density).map_or(f64::INFINITY, |s| s.total),
        uv.to_vec(),
    );
    let mut scale = vec![1.0; p3.len()];
    let mut pattern = None;
    let weights = edge_weights(&region.tris, &p3, false);
    for round in 0..=STRETCH_ITERATIONS {
        let solved = solve_scaled(region, &weights, uv, unknown, ni, &scale, &mut pattern);
        let stretch = solved
            .as_ref()
            .and_then(|q| region_stretch(region, &p3, q, &density));
        let (Some(q), Some(stretch)) = (solved, stretch) else {
            if round == 0 {
                return None;
            }
            break;
        };
        if stretch.total < best.0 {
            best = (stretch.total, q);
        }
        for (s, v) in scale.iter_mut().zip(&stretch.per_vertex) {
            *s *= v.sqrt();
        }
    }
    Some(best.1)
}

/// One convex-combination re-solve of the region's interior with weights
/// scaled per vertex, or `None` if it failed or changed the orientation of a
/// triangle against the current map `uv`.
fn solve_scaled(
    region: &Region,
    weights: &[[f64; 3]],
    uv: &[DVec2],
    unknown: &[u32],
    ni: usize,
    scale: &[f64],
    pattern: &mut Option<Pattern>,
) -> Option<Vec<DVec2>> {
    let x = weighted_system(&region.tris, weights, uv, unknown, ni, Some(scale))
        .solve_with(pattern)
        .ok()?;
    let mut q = uv.to_vec();
    for i in 0..q.len() {
        if unknown[i] != u32::MAX {
            q[i] = x[unknown[i] as usize];
        }
    }
    // Same orientation as the sector maps gave, triangle by triangle.
    let ok = region.tris.iter().all(|t| {
        let a0 = orient(uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
        let a1 = orient(q[t[0] as usize], q[t[1] as usize], q[t[2] as usize]);
        a0 * a1 > 0.0
    });
    ok.then_some(q)
}

/// The exponent of the sample density wanted against curvature: a density
/// proportional to κ^{2/3} minimises the L2 error of a piecewise-linear
/// interpolant of a surface with curvature κ at a given vertex count (the
/// error of a triangle of size h is about κ h², and ∫ κ² / ρ² under
/// ∫ ρ = N is least at ρ ∝ κ^{2/3}).
const DENSITY_EXPONENT: f64 = 2.0 / 3.0;

/// The density relative to the region's mean stays within [1/4, 4], so
/// that a crease or a flat part does not take the region's samples all to
/// itself or none.
const DENSITY_CLAMP: f64 = 4.0;

/// Per region vertex, the sample density wanted there relative to the
/// region's mean: (κ / κ̄)^{2/3} clamped to [1/4, 4], with κ the integrated
/// dihedral curvature of the region's inner edges at the vertex (half of
/// angle × length per edge end) per unit of its area. All 1 on a flat region.
/// Each triangle's normal is taken in the orientation its chart `uv` gives
/// it, so that triangles of a non-orientable input met in opposite
/// orientations do not read as a fold.
fn curvature_density(region: &Region, p3: &[DVec3], uv: &[DVec2]) -> Vec<f64> {
    let n = p3.len();
    let mut open: HashMap<(u32, u32), DVec3> = HashMap::new();
    let (mut curv, mut area) = (vec![0.0f64; n], vec![0.0f64; n]);
    for t in &region.tris {
        let p = t.map(|v| p3[v as usize]);
        let c = (p[1] - p[0]).cross(p[2] - p[0]);
        let chart_side = orient(uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
        let normal = c.normalize_or_zero() * chart_side.signum();
        for i in 0..3 {
            area[t[i] as usize] += c.length() / 6.0;
            let (u, v) = (t[i].min(t[(i + 1) % 3]), t[i].max(t[(i + 1) % 3]));
            // The second triangle of an edge closes it: its dihedral angle.
            match open.remove(&(u, v)) {
                Some(other) => {
                    let angle = normal.dot(other).clamp(-1.0, 1.0).acos();
                    let half = 0.5 * angle * (p3[u as usize] - p3[v as usize]).length();
                    curv[u as usize] += half;
                    curv[v as usize] += half;
                }
                None => {
                    open.insert((u, v), normal);
                }
            }
        }
    }
    let kappa: Vec<f64> = (0..n)
        .map(|v| {
            if area[v] > 0.0 {
                curv[v] / area[v]
            } else {
                0.0
            }
        })
        .collect();
    let total_area: f64 = area.iter().sum();
    let mean = kappa.iter().zip(&area).map(|(k, a)| k * a).sum::<f64>() / total_area;
    if !(mean > 0.0 && mean.is_finite()) {
        return vec![1.0; n];
    }
    kappa
        .iter()
        .map(|&k| {
            (k / mean)
                .powf(DENSITY_EXPONENT)
                .clamp(1.0 / DENSITY_CLAMP, DENSITY_CLAMP)
        })
        .collect()
}

/// A region's L2 stretch weighted by the wanted density: over all of it and
/// per vertex (over its triangles), averaged by surface area.
struct RegionStretch {
    total: f64,
    per_vertex: Vec<f64>,
}

/// The L2 stretch of the region's map from parameters `q` onto the surface,
/// each triangle's weighted by the mean `density` of its corners; `None` if
/// a parameter triangle is flat or a value is not finite.
fn region_stretch(
    region: &Region,
    p3: &[DVec3],
    q: &[DVec2],
    density: &[f64],
) -> Option<RegionStretch> {
    let mut num = vec![0.0f64; p3.len()];
    let mut den = vec![0.0f64; p3.len()];
    let (mut total, mut area) = (0.0, 0.0);
    for t in &region.tris {
        let p = t.map(|v| p3[v as usize]);
        let (s2, _) = super::measure::stretch_squared(p, t.map(|v| q[v as usize]))?;
        let rho = t.iter().map(|&v| density[v as usize]).sum::<f64>() / 3.0;
        let a3 = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
        for &v in t {
            num[v as usize] += a3 * rho * s2;
            den[v as usize] += a3;
        }
        total += a3 * rho * s2;
        area += a3;
    }
    let per_vertex = num
        .iter()
        .zip(&den)
        // A vertex with only flat surface triangles around it keeps its weights.
        .map(|(&n, &d)| if d > 0.0 { (n / d).sqrt() } else { 1.0 })
        .collect::<Vec<f64>>();
    let total = if area > 0.0 {
        (total / area).sqrt()
    } else {
        0.0
    };
    (total.is_finite() && per_vertex.iter().all(|s| s.is_finite() && *s > 0.0))
        .then_some(RegionStretch { total, per_vertex })
}

/// Re-solves the interior of every base triangle's region (the refined
/// triangles charted in it) with symmetrised mean-value weights onto the
/// base triangle, realised equilateral: Eck's harmonic step with
/// convex-combination weights, so fold-free again (a convex domain; no
/// interior edge joins two points of one base edge, as the spokes and the
/// split border edges guarantee). The region's border points (on base edges)
/// keep their parameters, so continuity across base edges is untouched. A
/// region whose solve folds in rounding keeps the sector maps; returns their
/// number.
pub(crate) fn smooth_regions(base: &TriMesh, r: &mut Refined) -> Result<usize, RemeshError> {
    let mut per_face: Vec<Vec<u32>> = vec![Vec::new(); base.triangles.len()];
    for (t, &f) in r.tri_base.iter().enumerate() {
        per_face[f as usize].push(t as u32);
    }
    let h = equilateral_height();
    let mut fallbacks = 0;
    let mut slot = vec![u32::MAX; r.positions.len()];
    for (f, tris) in per_face.iter().enumerate() {
        let f = f as u32;
        let region = gather_region(r, tris, &mut slot);
        let uv = region_images(base, r, f, &region)?;
        let (unknown, ni) = number_unknowns(&region.fixed);
        if ni == 0 {
            continue;
        }
        let Some(q) = solve_region(r, &region, &uv, &unknown, ni) else {
            fallbacks += 1;
            continue;
        };
        for (i, &v) in region.verts.iter().enumerate() {
            if unknown[i] != u32::MAX {
                let bv = q[i].y / h;
                let u = q[i].x - 0.5 * bv;
                r.vparam[v as usize] = Bp {
                    face: f,
                    w: [1.0 - u - bv, u, bv],
                };
            }
        }
    }
    Ok(fallbacks)
}

/// Numbers the vertices that are not `fixed` 0, 1, ... (`u32::MAX` for
/// the fixed ones); returns the numbers and their count.
pub(super) fn number_unknowns(fixed: &[bool]) -> (Vec<u32>, usize) {
    let mut unknown = vec![u32::MAX; fixed.len()];
    let mut ni = 0usize;
    for (u, &fx) in unknown.iter_mut().zip(fixed) {
        if !fx {
            *u = ni as u32;
            ni += 1;
        }
    }
    (unknown, ni)
}

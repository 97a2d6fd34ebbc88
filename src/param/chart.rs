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
use faer::sparse::{SparseColMat, Triplet};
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
            let k = (0..3).find(|&k| tri[k] == from).unwrap_or(0);
            let o = tri[(k + 2) % 3];
            debug_assert_eq!(tri[(k + 1) % 3], to);
            let (src, fl) = (self.tsrc[t as usize], self.tflip[t as usize]);
            self.set_tri(t, [from, x, o]);
            self.add_tri([x, to, o], src, fl);
        }
        Ok(x)
    }
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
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
    let n = verts.len();
    let last = n - 1;
    let rev = verts[0] > verts[last];
    let cv: Vec<u32> = if rev {
        verts.iter().rev().copied().collect()
    } else {
        verts.to_vec()
    };
    let ce = if rev { [ends[1], ends[0]] } else { ends };
    let p = &g.retri.positions;
    let mut cum = vec![0.0f64; n];
    for i in 1..n {
        cum[i] = cum[i - 1] + (p[cv[i] as usize] - p[cv[i - 1] as usize]).length();
    }
    let total = cum[last];
    // By arc length, blended with a tenth of the index so that it strictly
    // increases even along zero-length segments.
    let frac = |num: f64, den: f64, i: f64, k: f64| -> f64 {
        let t = if den > 0.0 { num / den } else { i / k };
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            i / k
        };
        0.9 * t + 0.1 * (i / k)
    };
    let bad = || internal(a, &format!("cut with tile {b} has a broken end"));
    let mut out = vec![Bp::NONE; n];
    let k;
    match ce {
        [Some(t0), Some(t1)] => {
            if n < 3 {
                return Err(internal(
                    a,
                    &format!("cut with tile {b} has no middle vertex"),
                ));
            }
            k = (1..last)
                .find(|&i| cum[i] >= 0.5 * total)
                .unwrap_or(last - 1);
            let (m0, m1) = (
                mid_w(g.base, t0, a, b).ok_or_else(bad)?,
                mid_w(g.base, t1, a, b).ok_or_else(bad)?,
            );
            for i in 0..n {
                out[i] = if i == 0 {
                    Bp { face: t0, w: THIRD }
                } else if i == last {
                    Bp { face: t1, w: THIRD }
                } else if i == k {
                    Bp { face: t0, w: m0 }
                } else if i < k {
                    let t = frac(cum[i], cum[k], i as f64, k as f64);
                    Bp {
                        face: t0,
                        w: lerp3(THIRD, m0, t),
                    }
                } else {
                    let t = frac(
                        total - cum[i],
                        total - cum[k],
                        (last - i) as f64,
                        (last - k) as f64,
                    );
                    Bp {
                        face: t1,
                        w: lerp3(THIRD, m1, t),
                    }
                };
            }
        }
        [Some(t0), None] => {
            k = last;
            let m0 = mid_w(g.base, t0, a, b).ok_or_else(bad)?;
            for i in 0..n {
                out[i] = if i == 0 {
                    Bp { face: t0, w: THIRD }
                } else if i == last {
                    Bp { face: t0, w: m0 }
                } else {
                    let t = frac(cum[i], total, i as f64, last as f64);
                    Bp {
                        face: t0,
                        w: lerp3(THIRD, m0, t),
                    }
                };
            }
        }
        [None, Some(t1)] => {
            k = 0;
            let m1 = mid_w(g.base, t1, a, b).ok_or_else(bad)?;
            for i in 0..n {
                out[i] = if i == 0 {
                    Bp { face: t1, w: m1 }
                } else if i == last {
                    Bp { face: t1, w: THIRD }
                } else {
                    let t = frac(total - cum[i], total, (last - i) as f64, last as f64);
                    Bp {
                        face: t1,
                        w: lerp3(THIRD, m1, t),
                    }
                };
            }
        }
        [None, None] => return Err(bad()),
    }
    if rev {
        out.reverse();
        Ok((out, last - k))
    } else {
        Ok((out, k))
    }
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
    // 1. The local mesh.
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
    let s = seed_local;

    // 2. Orient the disk consistently (it is orientable even when the surface is not).
    let nt = raw.len();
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
    drop(und);
    for (i, t) in raw.iter().enumerate() {
        let fl = flip[i] == 1;
        let tt = if fl { [t[0], t[2], t[1]] } else { *t };
        if l.emap.contains_key(&(tt[0], tt[1]))
            || l.emap.contains_key(&(tt[1], tt[2]))
            || l.emap.contains_key(&(tt[2], tt[0]))
        {
            return Err(internal(a, "the tile is not an orientable disk"));
        }
        l.add_tri(tt, g.rsrc[faces[i] as usize], fl);
    }

    // 3. The border loop.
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
    drop(next);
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
    let mut lab0 = Vec::with_capacity(n);
    for i in 0..n {
        lab0.push(label(lp[i], lp[(i + 1) % n])?);
    }
    // Rotate: start at the seed for a boundary tile, at a triple point otherwise.
    let boundary_tile = lab0.contains(&Lab::Boundary);
    let r0 = if boundary_tile {
        lp.iter()
            .position(|&x| x == s)
            .ok_or_else(|| internal(a, "it meets the mesh boundary but its seed is not there"))?
    } else {
        if lp.contains(&s) {
            return Err(internal(a, "its seed is on a cut"));
        }
        (0..n)
            .find(|&i| lab0[(i + n - 1) % n] != lab0[i])
            .ok_or_else(|| internal(a, "it has one neighbour only"))?
    };
    lp.rotate_left(r0);
    lab0.rotate_left(r0);
    let lab = lab0;
    // Runs of equal labels.
    let mut runs: Vec<(usize, usize, Lab)> = Vec::new(); // [start, end] vertex indices (end may be n = 0)
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && lab[j] == lab[i] {
            j += 1;
        }
        runs.push((i, j, lab[i]));
        i = j;
    }
    if boundary_tile {
        // The boundary arc is split at the seed: first and last runs.
        let nb = runs.iter().filter(|r| r.2 == Lab::Boundary).count();
        let ok = runs.len() >= 4
            && runs[0].2 == Lab::Boundary
            && runs[runs.len() - 1].2 == Lab::Boundary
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
        if w[0].2 == w[1].2 {
            return Err(internal(a, "two cuts with the same neighbour"));
        }
    }
    if !boundary_tile && runs[0].2 == runs[runs.len() - 1].2 {
        return Err(internal(a, "two cuts with the same neighbour"));
    }

    // 4. Corners and the parameters of border vertices.
    let mut bparam: Vec<Bp> = vec![Bp::NONE; n]; // per loop index
    let mut is_corner = vec![false; n];
    // Corner list in loop order: (loop index, image in base: Bp).
    let mut corners: Vec<usize> = Vec::new();
    let lglob: Vec<u32> = lp.iter().map(|&v| l.glob[v as usize]).collect();
    let triple_at = |i: usize| -> Option<u32> {
        let f = g.triple_face[lglob[i % n] as usize];
        (f != u32::MAX).then_some(f)
    };
    for (ri, &(st, en, lb)) in runs.iter().enumerate() {
        let Lab::Nbr(b) = lb else { continue };
        let verts: Vec<u32> = (st..=en).map(|i| lglob[i % n]).collect();
        let end_kind =
            |idx: usize, nb: Option<&(usize, usize, Lab)>| -> Result<Option<u32>, RemeshError> {
                match nb.map(|r| r.2) {
                    Some(Lab::Boundary) => Ok(None),
                    _ => triple_at(idx).map(Some).ok_or_else(|| {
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
    let ploop = &g.retri.positions;
    let gp = |i: usize| ploop[lglob[i % n] as usize];
    if boundary_tile {
        is_corner[0] = true;
        let seed_w = |f: u32| corner_w(g.base, f, a);
        // Arc from the seed to q1 (first run) and from q_k to the seed (last run).
        let (r_first, r_last) = (runs[0], runs[runs.len() - 1]);
        let (Lab::Nbr(b1), Lab::Nbr(bk)) = (runs[1].2, runs[runs.len() - 2].2) else {
            return Err(internal(a, "a boundary arc next to a boundary arc"));
        };
        let f1 = bparam[r_first.1].face; // q1, on the first cut
        let fk = bparam[r_last.0].face; // q_k
        for (st, en, b, f, from_seed) in [
            (r_first.0, r_first.1, b1, f1, true),
            (r_last.0, r_last.1, bk, fk, false),
        ] {
            let mut cum = vec![0.0; en - st + 1];
            for j in 1..cum.len() {
                cum[j] = cum[j - 1] + (gp(st + j) - gp(st + j - 1)).length();
            }
            let total = *cum.last().unwrap_or(&0.0);
            let wa = seed_w(f).ok_or_else(|| internal(a, "boundary arc face"))?;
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
    }
    for i in 0..n {
        if is_corner[i] {
            corners.push(i);
        }
        if bparam[i].face == u32::MAX {
            return Err(internal(a, "a border vertex without parameter"));
        }
    }

    // 5. Split interior edges joining two border vertices of one side.
    let mut side_of = vec![(u32::MAX, u32::MAX); l.p3.len()];
    {
        let nc = corners.len();
        for ci in 0..nc {
            let (i0, i1) = (corners[ci], corners[(ci + 1) % nc]);
            let i1e = if i1 <= i0 { i1 + n } else { i1 };
            for i in i0..=i1e {
                let v = lp[i % n] as usize;
                let e = &mut side_of[v];
                if e.0 == u32::MAX {
                    e.0 = ci as u32;
                } else if e.0 != ci as u32 {
                    e.1 = ci as u32;
                }
            }
        }
    }
    let shares = |x: u32, y: u32| {
        let (a1, a2) = side_of[x as usize];
        let (b1, b2) = side_of[y as usize];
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

    // 6. The convex polygon: corners on the unit circle, other border
    //    vertices on the chords, by arc length (blended with the index so
    //    that no two coincide).
    let mut cum = vec![0.0; n + 1];
    for i in 1..=n {
        cum[i] = cum[i - 1] + (gp(i) - gp(i - 1)).length();
    }
    let total = cum[n];
    let nc = corners.len();
    // Fraction of the way round: 0.7 by arc length, 0.3 spread evenly over
    // the corners (so that a long cut or arc does not squeeze the others).
    let mut even = vec![0.0; n + 1];
    for ci in 0..nc {
        let i0 = corners[ci];
        let i1 = if ci + 1 == nc { n } else { corners[ci + 1] };
        for i in i0..=i1 {
            even[i] = (ci as f64 + (i - i0) as f64 / (i1 - i0) as f64) / nc as f64;
        }
    }
    let frac = |i: usize| -> f64 {
        let arc = if total > 0.0 {
            cum[i] / total
        } else {
            i as f64 / n as f64
        };
        0.7 * arc + 0.3 * even[i]
    };
    // Mesh-boundary arcs of a boundary tile lie on the circle (strictly
    // convex: no squeeze where an arc folds back on itself); cut halves on
    // straight chords between corners.
    let on_circle = |i: usize| boundary_tile && (i <= runs[0].1 || i >= runs[runs.len() - 1].0);
    let nl = l.p3.len();
    let mut p2 = vec![DVec2::ZERO; nl];
    let mut on_border = vec![false; nl];
    for ci in 0..nc {
        let i0 = corners[ci];
        let i1 = if ci + 1 == nc { n } else { corners[ci + 1] };
        let ang = |i: usize| std::f64::consts::TAU * frac(i);
        let (c0, c1) = (DVec2::from_angle(ang(i0)), DVec2::from_angle(ang(i1)));
        // On a chord, a vertex goes where the sector's affine map sends its
        // parameter: the same fraction of the way between the corners' images.
        let (b0, b1) = (bparam[i0 % n], bparam[i1 % n]);
        for i in i0..i1 {
            p2[lp[i] as usize] = if on_circle(i) {
                DVec2::from_angle(ang(i))
            } else if i == i0 {
                c0
            } else {
                let w = bparam[i].w;
                let f = bparam[i].face;
                let (wa, wb) = (
                    express(g.base, b0, f)
                        .ok_or_else(|| internal(a, "a side's corner outside its base triangle"))?,
                    express(g.base, b1, f)
                        .ok_or_else(|| internal(a, "a side's corner outside its base triangle"))?,
                );
                let d = [wb[0] - wa[0], wb[1] - wa[1], wb[2] - wa[2]];
                let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let t =
                    ((w[0] - wa[0]) * d[0] + (w[1] - wa[1]) * d[1] + (w[2] - wa[2]) * d[2]) / dd;
                if !(t > 0.0 && t < 1.0) {
                    return Err(internal(
                        a,
                        "a cut vertex not strictly between its side's corners",
                    ));
                }
                c0.lerp(c1, t)
            };
            on_border[lp[i] as usize] = true;
        }
    }
    // Interior: symmetrised mean-value weights, one sparse Cholesky solve.
    let mut unknown = vec![u32::MAX; nl];
    let mut ni = 0u32;
    for v in 0..nl {
        if !on_border[v] {
            unknown[v] = ni;
            ni += 1;
        }
    }
    if ni > 0 {
        let mut solved = false;
        for uniform in [false, true] {
            let x = solve_tutte(&l, &p2, &unknown, ni as usize, uniform)
                .map_err(|e| internal(a, &e))?;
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
                solved = ok;
                break;
            }
        }
        let _ = solved;
    }
    l.p2 = p2;

    // 7. Spokes and sectors. Sector = (apex, x, y) with its base triangle
    //    and the images of its corners there. Interior tile: the fan
    //    (seed, corner i, corner i + 1). Boundary tile: that fan over the
    //    corners between the first and last triple points, and a fan from
    //    each of these two triple points over the boundary arc next to it.
    struct Sector {
        v: [u32; 3],
        face: u32,
        img: [[f64; 3]; 3],
        sign: f64,
    }
    let corner_v: Vec<u32> = corners.iter().map(|&i| lp[i]).collect();
    let corner_bp: Vec<Bp> = corners.iter().map(|&i| bparam[i]).collect();
    let face_of_corner = |ci: usize| triple_at(corners[ci]);
    let mk = |v: [u32; 3], bps: [Bp; 3], face: u32| -> Result<Sector, RemeshError> {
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
    };
    let seed_bp = |f: u32| -> Result<Bp, RemeshError> {
        Ok(Bp {
            face: f,
            w: corner_w(g.base, f, a).ok_or_else(|| internal(a, "seed face"))?,
        })
    };
    let mut sectors: Vec<Sector> = Vec::new();
    let (c_lo, c_hi) = if boundary_tile { (2, nc - 2) } else { (0, nc) };
    for i in c_lo..c_hi {
        let j = if boundary_tile { i + 1 } else { (i + 1) % nc };
        if boundary_tile && j > nc - 2 {
            break;
        }
        let f = match (face_of_corner(i), face_of_corner(j)) {
            (Some(f), None) | (None, Some(f)) => f,
            _ => return Err(internal(a, "a sector without exactly one triple point")),
        };
        sectors.push(mk(
            [s, corner_v[i], corner_v[j]],
            [seed_bp(f)?, corner_bp[i], corner_bp[j]],
            f,
        )?);
    }
    // (from, to, from image, to image, base triangle)
    let mut spokes: Vec<(u32, u32, [f64; 3], [f64; 3], u32)> = Vec::new();
    if boundary_tile {
        for (pc, arc) in [
            (2usize, (0..=runs[0].1).collect::<Vec<usize>>()),
            (nc - 2, (runs[runs.len() - 1].0..=n).collect::<Vec<usize>>()),
        ] {
            let f = face_of_corner(pc)
                .ok_or_else(|| internal(a, "no triple point next to the boundary"))?;
            let pv = corner_v[pc];
            let pw =
                express(g.base, corner_bp[pc], f).ok_or_else(|| internal(a, "triple point"))?;
            for w in arc.windows(2) {
                let (x, y) = (lp[w[0] % n], lp[w[1] % n]);
                sectors.push(mk(
                    [pv, x, y],
                    [corner_bp[pc], bparam[w[0] % n], bparam[w[1] % n]],
                    f,
                )?);
            }
            // Chords from the triple point to the arc's vertices (the seed's
            // is a seed spoke below; q's is the cut itself).
            for &i in &arc[..arc.len() - 1] {
                let x = lp[i % n];
                if x == s || i % n == runs[0].1 || i == runs[runs.len() - 1].0 {
                    continue;
                }
                let xw =
                    express(g.base, bparam[i % n], f).ok_or_else(|| internal(a, "arc vertex"))?;
                spokes.push((pv, x, pw, xw, f));
            }
        }
    }
    for ci in 0..nc {
        let c = corner_v[ci];
        if c == s || (boundary_tile && (ci == 1 || ci == nc - 1)) {
            continue; // the seed itself, or a side through it
        }
        let k = sectors
            .iter()
            .position(|sc| sc.v.contains(&s) && sc.v.contains(&c))
            .ok_or_else(|| internal(a, "a corner in no sector"))?;
        let sc = &sectors[k];
        let at = |x: u32| sc.v.iter().position(|&y| y == x).unwrap_or(0);
        spokes.push((s, c, sc.img[at(s)], sc.img[at(c)], sc.face));
    }
    // Spoke vertex: (spoke index, t along it).
    let mut spoke_of: HashMap<u32, (usize, f64)> = HashMap::new();
    for (k, sp) in spokes.iter().enumerate() {
        insert_spoke(&mut l, sp.0, sp.1, k, &mut spoke_of).map_err(|e| internal(a, &e))?;
    }

    // 8. Sectors of triangles, parameters of vertices.
    let bary_in = |sc: &Sector, x: DVec2| -> [f64; 3] {
        let [p0, p1, p2] = sc.v.map(|v| l.p2[v as usize]);
        let d = orient(p0, p1, p2);
        let l1 = orient(p0, x, p2) / d;
        let l2 = orient(p0, p1, x) / d;
        [1.0 - l1 - l2, l1, l2]
    };
    let sector_of_point = |x: DVec2| -> usize {
        let mut best = (f64::NEG_INFINITY, 0usize);
        for (k, sc) in sectors.iter().enumerate() {
            let b = bary_in(sc, x);
            let m = b[0].min(b[1]).min(b[2]);
            if m > best.0 {
                best = (m, k);
                if m > 0.0 {
                    break;
                }
            }
        }
        best.1
    };
    let ntl = l.tris.len();
    let mut tri_sector = vec![0usize; ntl];
    for (ti, t) in l.tris.iter().enumerate() {
        let cg = (l.p2[t[0] as usize] + l.p2[t[1] as usize] + l.p2[t[2] as usize]) / 3.0;
        tri_sector[ti] = sector_of_point(cg);
    }
    let nl = l.p3.len();
    let mut vparam = vec![Bp::NONE; nl];
    for (i, &v) in lp.iter().enumerate() {
        vparam[v as usize] = bparam[i];
    }
    for v in 0..nl as u32 {
        if vparam[v as usize].face != u32::MAX {
            continue;
        }
        if v == s {
            vparam[v as usize] = seed_bp(sectors[0].face)?;
            continue;
        }
        if let Some(&(k, t)) = spoke_of.get(&v) {
            let sp = spokes[k];
            vparam[v as usize] = Bp {
                face: sp.4,
                w: lerp3(sp.2, sp.3, t),
            };
            continue;
        }
        let Some(&t0) = l.vtris[v as usize].first() else {
            return Err(internal(a, "a vertex in no triangle"));
        };
        let sc = &sectors[tri_sector[t0 as usize]];
        let b = bary_in(sc, l.p2[v as usize]);
        let w = [
            b[0] * sc.img[0][0] + b[1] * sc.img[1][0] + b[2] * sc.img[2][0],
            b[0] * sc.img[0][1] + b[1] * sc.img[1][1] + b[2] * sc.img[2][1],
            b[0] * sc.img[0][2] + b[1] * sc.img[1][2] + b[2] * sc.img[2][2],
        ];
        vparam[v as usize] = Bp { face: sc.face, w };
    }

    // 9. Output.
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
    for ti in 0..ntl {
        let t = l.tris[ti];
        let k = tri_sector[ti];
        let f = sectors[k].face;
        let mut uv = [[0.0; 3]; 3];
        for c in 0..3 {
            let v = t[c];
            uv[c] = express(g.base, vparam[v as usize], f).ok_or_else(|| {
                internal(
                    a,
                    &format!(
                        "corner {v} of a triangle in sector {k} (base triangle {f}) is at {:?} (spoke {:?}, border {}, seed {})",
                        vparam[v as usize],
                        spoke_of.get(&v),
                        lp.contains(&v),
                        v == s
                    ),
                )
            })?;
        }
        let ar = (uv[1][1] - uv[0][1]) * (uv[2][2] - uv[0][2])
            - (uv[2][1] - uv[0][1]) * (uv[1][2] - uv[0][2]);
        if !(ar * sectors[k].sign > 0.0) {
            out.flipped += 1;
        }
        let gt = [gid[t[0] as usize], gid[t[1] as usize], gid[t[2] as usize]];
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
    solve_weighted(&l.tris, &l.p3, p2, unknown, ni, uniform)
}

/// Convex-combination solve over triangles `tris` with 3D positions `p3`:
/// the vertices with an `unknown` index are placed, the others stay at `p2`.
fn solve_weighted(
    tris: &[[u32; 3]],
    p3: &[DVec3],
    p2: &[DVec2],
    unknown: &[u32],
    ni: usize,
    uniform: bool,
) -> Result<Vec<DVec2>, String> {
    let mut trip: Vec<(usize, usize, f64)> = Vec::with_capacity(tris.len() * 9);
    let mut rhs = vec![DVec2::ZERO; ni];
    let mut scale = 0.0f64;
    for t in tris {
        for k in 0..3 {
            scale = scale.max((p3[t[k] as usize] - p3[t[(k + 1) % 3] as usize]).length());
        }
    }
    let floor = 1e-12 * scale.max(1e-300);
    for t in tris {
        let p = [p3[t[0] as usize], p3[t[1] as usize], p3[t[2] as usize]];
        let th = if uniform {
            [1.0; 3]
        } else {
            [
                tan_half(p[1] - p[0], p[2] - p[0]),
                tan_half(p[2] - p[1], p[0] - p[1]),
                tan_half(p[0] - p[2], p[1] - p[2]),
            ]
        };
        for k in 0..3 {
            let (i, j) = (t[k] as usize, t[(k + 1) % 3] as usize);
            let w = if uniform {
                0.5
            } else {
                0.25 * (th[k] + th[(k + 1) % 3]) / (p[k] - p[(k + 1) % 3]).length().max(floor)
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
    trip.sort_unstable_by_key(|x| (x.1, x.0));
    let mut merged: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(trip.len());
    for (r, c, v) in trip {
        match merged.last_mut() {
            Some(m) if m.row == r && m.col == c => m.val += v,
            _ => merged.push(Triplet::new(r, c, v)),
        }
    }
    let mat = SparseColMat::<usize, f64>::try_new_from_triplets(ni, ni, &merged)
        .map_err(|e| format!("sparse matrix: {e:?}"))?;
    let b = Mat::<f64>::from_fn(ni, 2, |i, j| if j == 0 { rhs[i].x } else { rhs[i].y });
    let x = match mat.sp_cholesky(faer::Side::Lower) {
        Ok(llt) => llt.solve(&b),
        Err(_) => mat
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

/// Inserts the straight segment from `s` to the border corner `c` into the
/// planar triangulation, splitting the edges it crosses.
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
        let pv = l.p2[v as usize];
        let d = pc - pv;
        // The triangle at v whose angle holds the direction to c.
        let mut best: Option<(f64, u32, u32, f64, f64)> = None;
        for &ti in &l.vtris[v as usize] {
            let t = l.tris[ti as usize];
            let k = (0..3).find(|&k| t[k] == v).unwrap_or(0);
            let (x, y) = (t[(k + 1) % 3], t[(k + 2) % 3]);
            let (px, py) = (l.p2[x as usize], l.p2[y as usize]);
            let ox = (px - pv)
                .normalize_or_zero()
                .perp_dot(d.normalize_or_zero());
            let oy = d
                .normalize_or_zero()
                .perp_dot((py - pv).normalize_or_zero());
            let m = ox.min(oy);
            if best.is_none_or(|b| m > b.0) {
                best = Some((m, x, y, ox, oy));
            }
        }
        let Some((_, x, y, ox, oy)) = best else {
            return Err("a spoke reached a vertex in no triangle".into());
        };
        let (px, py) = (l.p2[x as usize], l.p2[y as usize]);
        const EPS: f64 = 1e-10;
        // Along an edge: go to its far end.
        let along = |q: DVec2, o: f64| o.abs() <= EPS && (q - pv).dot(d) > 0.0;
        let nxt = if x == c || (along(px, ox) && !along(py, oy)) {
            x
        } else if y == c || along(py, oy) {
            y
        } else {
            // Cross edge (x, y): v + s (c - v) = x + lam (y - x).
            let e = py - px;
            let den = d.perp_dot(e);
            let lam = (px - pv).perp_dot(d) / den;
            let lam = if lam.is_finite() { lam } else { 0.5 };
            if lam <= 1e-9 {
                x
            } else if lam >= 1.0 - 1e-9 {
                y
            } else {
                l.split_edge(x, y, lam).map_err(|e| e.to_string())?
            }
        };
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
    let nb = base.triangles.len();
    let mut per_face: Vec<Vec<u32>> = vec![Vec::new(); nb];
    for (t, &f) in r.tri_base.iter().enumerate() {
        per_face[f as usize].push(t as u32);
    }
    let h = 0.75f64.sqrt();
    let to2 = |w: [f64; 3]| DVec2::new(w[1] + 0.5 * w[2], w[2] * h);
    let mut fallbacks = 0;
    let mut slot = vec![u32::MAX; r.positions.len()];
    for (f, tris) in per_face.iter().enumerate() {
        let f = f as u32;
        // Local vertices and the region's border edges.
        let mut verts: Vec<u32> = Vec::new();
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
        let nl = verts.len();
        let mut fixed = vec![false; nl];
        for (&(a, b), &c) in &edges {
            if c == 1 {
                fixed[slot[a as usize] as usize] = true;
                fixed[slot[b as usize] as usize] = true;
            }
        }
        let mut uv = vec![DVec2::ZERO; nl];
        for (i, &v) in verts.iter().enumerate() {
            let w = express(base, r.vparam[v as usize], f).ok_or_else(|| {
                RemeshError::Internal(format!("base triangle {f}: a vertex outside it"))
            })?;
            uv[i] = to2(w);
        }
        let mut unknown = vec![u32::MAX; nl];
        let mut ni = 0usize;
        for i in 0..nl {
            if !fixed[i] {
                unknown[i] = ni as u32;
                ni += 1;
            }
        }
        let local: Vec<[u32; 3]> = tris
            .iter()
            .map(|&t| r.triangles[t as usize].map(|v| slot[v as usize]))
            .collect();
        for &v in &verts {
            slot[v as usize] = u32::MAX;
        }
        if ni == 0 {
            continue;
        }
        let p3: Vec<DVec3> = verts.iter().map(|&v| r.positions[v as usize]).collect();
        let x = match solve_weighted(&local, &p3, &uv, &unknown, ni, false) {
            Ok(x) => x,
            Err(_) => {
                fallbacks += 1;
                continue;
            }
        };
        let mut q = uv.clone();
        for i in 0..nl {
            if unknown[i] != u32::MAX {
                q[i] = x[unknown[i] as usize];
            }
        }
        // Same orientation as the sector maps gave, triangle by triangle.
        let ok = local.iter().all(|t| {
            let a0 = orient(uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
            let a1 = orient(q[t[0] as usize], q[t[1] as usize], q[t[2] as usize]);
            a0 * a1 > 0.0
        });
        if !ok {
            fallbacks += 1;
            continue;
        }
        for i in 0..nl {
            if unknown[i] != u32::MAX {
                let v = q[i].y / h;
                let u = q[i].x - 0.5 * v;
                r.vparam[verts[i] as usize] = Bp {
                    face: f,
                    w: [1.0 - u - v, u, v],
                };
            }
        }
    }
    Ok(fallbacks)
}
